#include "scene/procedural/strawberry.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <utility>

#include "scene/color.h"
#include "scene/error.h"
#include "scene/rng.h"

namespace berrysynth::scene {
namespace {

using Eigen::Vector2d;
using Eigen::Vector2f;
using Eigen::Vector3d;
using Eigen::Vector3f;
using Eigen::Vector3i;

constexpr double kPi = std::numbers::pi;
constexpr double kGoldenAngle = 2.399963229728653;  // pi * (3 - sqrt(5))
constexpr double kDeg = kPi / 180.0;
constexpr double kMm = 1e-3;

// Each part of the berry draws from its own stream, so that changing the achene count, say,
// leaves the sepals and the shape where they were.
Rng StreamRng(uint64_t seed, uint64_t stream) { return Rng(SplitMix64(seed ^ SplitMix64(stream))); }

double Gaussian(Rng& rng, double sd) { return sd * rng.Normal(); }

Vector3d UnitVector(Rng& rng) {
    const double z = rng.Uniform(-1.0, 1.0);
    const double a = rng.Uniform(0.0, 2.0 * kPi);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {r * std::cos(a), r * std::sin(a), z};
}

enum Stream : uint64_t {
    kShapeStream = 1,
    kColourStream,
    kAcheneStream,
    kSepalStream,
    kStalkStream,
    kFeatureStream,
};

double Clamp01(double x) { return std::clamp(x, 0.0, 1.0); }
double SmoothStep(double e0, double e1, double x) {
    const double t = Clamp01((x - e0) / (e1 - e0));
    return t * t * (3.0 - 2.0 * t);
}

// Decoded in double: the berries were made that way, and the float path differs in the last bit.
Vector3f LinearFromSrgb8(const Vector3d& srgb8) {
    return Vector3d(SrgbToLinear(srgb8.x() / 255.0), SrgbToLinear(srgb8.y() / 255.0),
                    SrgbToLinear(srgb8.z() / 255.0))
        .cast<float>();
}

// sRGB (0-255) anchors of the ripeness scale. White, red and dark red are the reference's sRGB
// values; green and turning are its CIELab centres (60, -14, 38) and (55, 25, 20) converted.
struct ColourStop {
    double ripeness;
    Vector3d srgb;
};
const std::array<ColourStop, 5> kRipenessStops = {{
    {0.00, {143, 150, 76}},
    {0.35, {230, 232, 195}},
    {0.60, {182, 114, 98}},
    {0.85, {185, 30, 38}},
    {1.00, {130, 15, 25}},
}};
const Vector3d kAcheneGreenSrgb(170, 175, 85);
const Vector3d kAcheneYellowSrgb(205, 180, 75);
const Vector3d kAcheneBrownSrgb(120, 60, 40);
const Vector3d kCalyxSrgb(75, 125, 50);
const Vector3d kCalyxDrySrgb(115, 100, 55);
const Vector3d kStalkGreenSrgb(90, 130, 60);
const Vector3d kStalkRedSrgb(130, 90, 60);

// Blended in sRGB so that white to red passes through pink rather than a dark linear mix.
Vector3d RipenessSrgb(double q) {
    q = Clamp01(q);
    for (size_t k = 1; k < kRipenessStops.size(); ++k) {
        const ColourStop& lo = kRipenessStops[k - 1];
        const ColourStop& hi = kRipenessStops[k];
        if (q <= hi.ripeness) {
            const double t = (q - lo.ripeness) / (hi.ripeness - lo.ripeness);
            return lo.srgb + t * (hi.srgb - lo.srgb);
        }
    }
    return kRipenessStops.back().srgb;
}

// Band-limited fBm from a sum of plane waves: smooth, cheap and seedable, which is all the skin
// roughness and the colour blotches need.
class WaveNoise {
  public:
    WaveNoise(Rng& rng, double wavelength_m) {
        double power = 0.0;
        for (int octave = 0; octave < 3; ++octave) {
            const double amplitude = std::pow(0.5, octave);
            const double k = 2.0 * kPi / (wavelength_m * std::pow(0.5, octave));
            for (int i = 0; i < 6; ++i) {
                waves_.push_back({k * UnitVector(rng), rng.Uniform(0.0, 2.0 * kPi), amplitude});
                power += 0.5 * amplitude * amplitude;
            }
        }
        // Unit RMS, so that noise_amplitude reads as a relative standard deviation.
        for (Wave& w : waves_) w.amplitude /= std::sqrt(power);
    }
    double operator()(const Vector3d& p) const {
        double sum = 0.0;
        for (const Wave& w : waves_) sum += w.amplitude * std::sin(w.k.dot(p) + w.phase);
        return sum;
    }

  private:
    struct Wave {
        Vector3d k;
        double phase;
        double amplitude;
    };
    std::vector<Wave> waves_;
};

// Mesh resolution from lod; the body takes most of the budget since it carries the silhouette.
struct Resolution {
    int around;  // body vertices per ring
    int rings;   // body ring intervals from tip to calyx
    bool fine_achenes;
    int sepal_around;
    int sepal_segments;
    int stalk_around;
    int stalk_segments;
};
Resolution ResolutionFor(double lod) {
    auto lerp = [lod](double a, double b) {
        return static_cast<int>(std::lround(a + lod * (b - a)));
    };
    return {lerp(36, 120), lerp(28, 88), lod >= 0.5, lerp(6, 10),
            lerp(6, 16),   lerp(8, 16),  lerp(8, 32)};
}

// The meridian of the undeformed body in the half plane (rho, zeta), zeta measured up from the
// tip, from the tip pole (0, 0) over the shoulder to the calyx pole (0, length): a polyline fine
// enough that linear interpolation is exact at the scale of any mesh built from it.
struct Meridian {
    std::vector<double> arc;  // cumulative arc length, metres
    std::vector<double> rho;
    std::vector<double> zeta;
    std::vector<double> area;  // cumulative area of the surface of revolution, m^2
    size_t widest = 0;         // index of the widest sample (end of the tip-side piece)

    double Length() const { return arc.back(); }
    double MaxZeta() const { return *std::max_element(zeta.begin(), zeta.end()); }

    Vector2d At(double s) const {
        const size_t k = Segment(arc, s);
        const double t = (s - arc[k]) / std::max(arc[k + 1] - arc[k], 1e-300);
        return {rho[k] + t * (rho[k + 1] - rho[k]), zeta[k] + t * (zeta[k + 1] - zeta[k])};
    }
    double AreaAt(double s) const {
        const size_t k = Segment(arc, s);
        const double t = (s - arc[k]) / std::max(arc[k + 1] - arc[k], 1e-300);
        return area[k] + t * (area[k + 1] - area[k]);
    }
    double ArcAtArea(double a) const {
        const size_t k = Segment(area, a);
        const double t = (a - area[k]) / std::max(area[k + 1] - area[k], 1e-300);
        return arc[k] + Clamp01(t) * (arc[k + 1] - arc[k]);
    }
    // The first arc position, from the tip, where zeta reaches z.
    double ArcAtZeta(double z) const {
        for (size_t k = 1; k < zeta.size(); ++k) {
            if (zeta[k] >= z) {
                const double t = (z - zeta[k - 1]) / std::max(zeta[k] - zeta[k - 1], 1e-300);
                return arc[k - 1] + Clamp01(t) * (arc[k] - arc[k - 1]);
            }
        }
        return arc.back();
    }

  private:
    static size_t Segment(const std::vector<double>& v, double x) {
        const auto it = std::upper_bound(v.begin(), v.end(), x);
        const size_t k = static_cast<size_t>(std::max<std::ptrdiff_t>(it - v.begin(), 1)) - 1;
        return std::min(k, v.size() - 2);
    }
};

struct Profile {
    double radius_m;  // R = width / 2
    double length_m;  // tip to calyx centre
    double widest_zeta_m;
    double top_zeta_m;  // shoulder top before the cavity: length + cavity depth
    double cavity_m;
    double cavity_radius_m;
    double tip_a, tip_ae;
    double shoulder_b, shoulder_be;
    double plateau;
};

Profile MakeProfile(const StrawberryParams& p) {
    Profile f;
    f.radius_m = 0.5 * p.width_m;
    f.length_m = p.length_to_width * p.width_m;
    f.widest_zeta_m = p.widest_point * f.length_m;
    f.cavity_radius_m = f.radius_m * std::min(0.8, 0.35 + 0.5 * p.shoulder_plateau);
    // A fraction of a long berry's length would dig a well, not a bowl: cap the depth so the
    // cavity wall stays below about 45 degrees.
    f.cavity_m = std::min(p.calyx_cavity * f.length_m, 0.6 * f.cavity_radius_m);
    f.top_zeta_m = f.length_m + f.cavity_m;
    f.tip_a = p.tip_exponent;
    // A sharper tip (small a) also gets less bulge, or it would still read as a round cap; above 1
    // the tangent at the apex stays horizontal, so the tip normal is well defined.
    f.tip_ae = std::clamp(0.75 + 0.6 * p.tip_exponent, 1.4, 2.2);
    f.shoulder_b = p.shoulder_exponent;
    f.shoulder_be = 2.0;
    f.plateau = p.shoulder_plateau;
    return f;
}

// Two superellipse pieces joined at the widest point (reference 2.1), a flat top of radius
// plateau * R and a cavity of depth cavity_m pressed into the top, so that the calyx centre lands
// at exactly length_m above the tip.
Meridian BuildMeridian(const Profile& f) {
    constexpr int kSamples = 1024;
    std::vector<Vector2d> pts;
    pts.reserve(2 * kSamples + kSamples / 4 + 2);
    const double r = f.radius_m;
    for (int k = 0; k <= kSamples; ++k) {
        // Quadratic spacing: rho grows like sqrt(zeta) at the apex.
        const double x = std::pow(static_cast<double>(k) / kSamples, 2.0);
        const double g = std::pow(std::max(0.0, 1.0 - std::pow(1.0 - x, f.tip_a)), 1.0 / f.tip_ae);
        pts.emplace_back(r * g, f.widest_zeta_m * x);
    }
    const size_t widest = pts.size() - 1;
    for (int k = 1; k <= kSamples; ++k) {
        const double u = 1.0 - std::pow(1.0 - static_cast<double>(k) / kSamples, 2.0);
        const double se =
            std::pow(std::max(0.0, 1.0 - std::pow(u, f.shoulder_b)), 1.0 / f.shoulder_be);
        pts.emplace_back(r * (f.plateau + (1.0 - f.plateau) * se),
                         f.widest_zeta_m + (f.top_zeta_m - f.widest_zeta_m) * u);
    }
    if (f.plateau > 0.0) {
        const int n = kSamples / 4;
        for (int k = 1; k <= n; ++k) {
            pts.emplace_back(r * f.plateau * (1.0 - static_cast<double>(k) / n), f.top_zeta_m);
        }
    }
    for (size_t k = widest + 1; k < pts.size(); ++k) {
        const double x = pts[k].x() / f.cavity_radius_m;
        const double bump = x < 1.0 ? (1.0 - x * x) * (1.0 - x * x) : 0.0;
        // The cap keeps the cavity from reaching down past the widest section on extreme shapes.
        const double depth = std::min(f.cavity_m * bump, 0.8 * (pts[k].y() - f.widest_zeta_m));
        pts[k].y() -= depth;
    }
    pts.back() = Vector2d(0.0, f.length_m);

    Meridian m;
    for (size_t k = 0; k < pts.size(); ++k) {
        if (k > 0 && (pts[k] - pts[k - 1]).norm() < 1e-12) continue;
        if (k == widest) m.widest = m.arc.size();
        if (m.arc.empty()) {
            m.arc.push_back(0.0);
            m.area.push_back(0.0);
        } else {
            const double ds = (pts[k] - Vector2d(m.rho.back(), m.zeta.back())).norm();
            m.arc.push_back(m.arc.back() + ds);
            m.area.push_back(m.area.back() + kPi * (pts[k].x() + m.rho.back()) * ds);
        }
        m.rho.push_back(pts[k].x());
        m.zeta.push_back(pts[k].y());
    }
    return m;
}

// The deformed body before bend: radial factors for ellipticity, lobes and noise on top of the
// meridian. Being radial they leave both poles on the axis, which keeps stem and tip exact.
class BodySurface {
  public:
    BodySurface(const StrawberryParams& p, const Profile& f, Meridian m, Rng& rng)
        : meridian_(std::move(m)),
          length_m_(f.length_m),
          widest_point_(p.widest_point),
          ellipticity_(p.ellipticity),
          ellipse_phase_(rng.Uniform(0.0, kPi)),
          noise_amplitude_(p.noise_amplitude),
          noise_(rng, 0.5 * f.radius_m),
          widest_zeta_m_(f.widest_zeta_m),
          cavity_radius_m_(f.cavity_radius_m),
          notch_m_(p.notch * f.length_m),
          shoulder_tilt_(p.shoulder_tilt),
          tip_offset_m_(p.tip_offset * f.radius_m) {
        for (int k = 0; k < 3; ++k) {
            lobe_amplitude_[k] = p.lobe_amplitude * rng.Uniform(0.3, 1.0);
            lobe_phase_[k] = rng.Uniform(0.0, 2.0 * kPi);
        }
        // A stream of their own, so that berries without these features keep their shape.
        Rng features = StreamRng(p.seed, kFeatureStream);
        notch_phase_ = features.Uniform(0.0, kPi);
        tilt_phase_ = features.Uniform(0.0, 2.0 * kPi);
        const double tip_phase = features.Uniform(0.0, 2.0 * kPi);
        tip_direction_ = Vector2d(std::cos(tip_phase), std::sin(tip_phase));
    }

    const Meridian& meridian() const { return meridian_; }
    double length_m() const { return length_m_; }

    Vector3d Position(double s, double phi) const {
        const Vector2d rz = meridian_.At(s);
        const double c = std::cos(phi);
        const double sn = std::sin(phi);
        // Divided by (1 + e) so the ellipse's long axis keeps the requested radius.
        double factor =
            (1.0 + ellipticity_ * std::cos(2.0 * (phi - ellipse_phase_))) / (1.0 + ellipticity_);
        const double w = std::exp(-std::pow((rz.y() / length_m_ - widest_point_) / 0.35, 2.0));
        double lobes = 0.0;
        for (int k = 0; k < 3; ++k) {
            lobes += lobe_amplitude_[k] * std::cos((k + 1) * phi + lobe_phase_[k]);
        }
        factor *= 1.0 + w * lobes;
        factor *= 1.0 + noise_amplitude_ * noise_(Vector3d(rz.x() * c, rz.x() * sn, rz.y()));
        const double rho = rz.x() * factor;
        Vector3d x(rho * c, rho * sn, rz.y() - length_m_);
        // Each feature only where it is asked for: adding a zero could still flip a -0's sign.
        const double above_widest = SmoothStep(widest_zeta_m_, length_m_, rz.y());
        if (notch_m_ > 0.0) {
            // Across the shoulders, fading to nothing at the calyx centre so the stem stays put.
            const double groove = std::pow(std::cos(phi - notch_phase_), 8.0);
            x.z() -= notch_m_ * above_widest * std::min(1.0, rho / cavity_radius_m_) * groove;
        }
        if (shoulder_tilt_ > 0.0) {
            x.z() += shoulder_tilt_ * rho * std::cos(phi - tilt_phase_) * above_widest;
        }
        if (tip_offset_m_ > 0.0) {
            const double below = std::max(0.0, 1.0 - rz.y() / widest_zeta_m_);
            x.head<2>() += tip_offset_m_ * below * below * tip_direction_;
        }
        return x;
    }

    // Outward unit normal of the smooth (pit-free) surface.
    Vector3d Normal(double s, double phi) const {
        const double total = meridian_.Length();
        const double hs = 1e-4 * total;
        const double s0 = std::max(0.0, s - hs);
        const double s1 = std::min(total, s + hs);
        const double hp = 1e-4;
        const Vector3d ds = Position(s1, phi) - Position(s0, phi);
        const Vector3d dphi = Position(s, phi + hp) - Position(s, phi - hp);
        const Vector3d n = dphi.cross(ds);
        if (n.norm() < 1e-18) return Vector3d(0.0, 0.0, s < 0.5 * total ? -1.0 : 1.0);
        return n.normalized();
    }
    // Unit tangent along the meridian, from the tip toward the calyx.
    Vector3d MeridianTangent(double s, double phi) const {
        const double total = meridian_.Length();
        const double hs = 1e-4 * total;
        const Vector3d d =
            Position(std::min(total, s + hs), phi) - Position(std::max(0.0, s - hs), phi);
        return d.normalized();
    }

  private:
    Meridian meridian_;
    double length_m_;
    double widest_point_;
    double ellipticity_;
    double ellipse_phase_;
    std::array<double, 3> lobe_amplitude_{};
    std::array<double, 3> lobe_phase_{};
    double noise_amplitude_;
    WaveNoise noise_;
    double widest_zeta_m_, cavity_radius_m_;
    double notch_m_, shoulder_tilt_, tip_offset_m_;
    double notch_phase_, tilt_phase_;
    Vector2d tip_direction_;
};

// Triangles for a stack of rings (ring-major, `around` vertices each) closed by a pole vertex at
// each end. Outward-facing when d(position)/d(angle) x d(position)/d(ring) points out of the solid.
void AddCappedTube(std::vector<Vector3i>& tris, int first_pole, int first_ring, int rings,
                   int around, int last_pole) {
    auto at = [&](int ring, int i) { return first_ring + ring * around + (i % around); };
    for (int i = 0; i < around; ++i) tris.emplace_back(first_pole, at(0, i + 1), at(0, i));
    for (int j = 0; j + 1 < rings; ++j) {
        for (int i = 0; i < around; ++i) {
            tris.emplace_back(at(j, i), at(j, i + 1), at(j + 1, i + 1));
            tris.emplace_back(at(j, i), at(j + 1, i + 1), at(j + 1, i));
        }
    }
    for (int i = 0; i < around; ++i)
        tris.emplace_back(at(rings - 1, i), at(rings - 1, i + 1), last_pole);
}

// A texture coordinate around a ring without a seam: mirrored at half a turn, so that the
// single, unduplicated vertex column at angle 0 keeps the body watertight by index.
float MirroredU(double angle) {
    const double f = angle / (2.0 * kPi);
    return static_cast<float>(1.0 - std::abs(1.0 - 2.0 * (f - std::floor(f))));
}

struct Achene {
    double s;
    double phi;
    Vector3d base;    // on the smooth surface
    Vector3d normal;  // outward
    Vector3d centre;
    Eigen::Matrix3d axes;  // columns: semi-axes (long toward the tip, across, along the normal)
    Vector3d srgb;
};

struct PitShape {
    double depth_m;  // of the Gaussian pit at the achene centre
    double sigma_m;
    double ring_m;  // height of the ring bulge of raised achenes
    double top_m;   // achene's top above the undisplaced surface
};

PitShape PitFor(AcheneInsertion insertion, double size, double grid_spacing_m) {
    PitShape pit{0.0, 0.6 * kMm * size, 0.0, 0.0};
    switch (insertion) {
        case AcheneInsertion::kSunken:
            pit.depth_m = 0.55 * kMm * size;
            break;
        case AcheneInsertion::kLevel:
            pit.depth_m = 0.15 * kMm * size;
            break;
        case AcheneInsertion::kRaised:
            pit.ring_m = 0.12 * kMm * size;
            break;
    }
    // A pit narrower than the vertex spacing would alias into random dents: widen it to what the
    // mesh can carry and keep its volume roughly, so low lods look dimpled rather than torn.
    const double sigma = std::max(pit.sigma_m, 0.7 * grid_spacing_m);
    pit.depth_m *= pit.sigma_m / sigma;
    pit.ring_m *= pit.sigma_m / sigma;
    pit.sigma_m = sigma;
    switch (insertion) {
        case AcheneInsertion::kSunken:
            pit.top_m = -0.15 * pit.depth_m;
            break;
        case AcheneInsertion::kLevel:
            pit.top_m = 0.10 * kMm * size;
            break;
        case AcheneInsertion::kRaised:
            pit.top_m = 0.35 * kMm * size;
            break;
    }
    return pit;
}

// Achenes on a golden-angle spiral, evenly by area: the i-th sits where the cumulative area of
// the achene band reaches (i + 1/2) / N of its total (reference 2.3).
std::vector<Achene> PlaceAchenes(const StrawberryParams& p, const BodySurface& body,
                                 const PitShape& pit, double size, Rng& rng) {
    const Meridian& m = body.meridian();
    const double length = body.length_m();
    const double s_lo = m.ArcAtZeta(0.02 * length);
    const double s_hi = m.ArcAtZeta(m.MaxZeta() - p.neck_band * length);
    const double a_lo = m.AreaAt(s_lo);
    const double a_hi = m.AreaAt(s_hi);
    const int n = p.achene_count;
    const double spacing = std::sqrt((a_hi - a_lo) / std::max(n, 1));
    const double phi0 = rng.Uniform(0.0, 2.0 * kPi);

    std::vector<Achene> achenes;
    achenes.reserve(n);
    for (int i = 0; i < n; ++i) {
        Achene a;
        const double u = (i + 0.5) / n;
        a.s = m.ArcAtArea(a_lo + u * (a_hi - a_lo));
        a.s = std::clamp(a.s + rng.Uniform(-0.15, 0.15) * spacing, s_lo, s_hi);
        const double rho = std::max(m.At(a.s).x(), spacing);
        a.phi = phi0 + i * kGoldenAngle + Gaussian(rng, 3.0 * kDeg) +
                rng.Uniform(-0.15, 0.15) * spacing / rho;
        a.base = body.Position(a.s, a.phi);
        a.normal = body.Normal(a.s, a.phi);
        const Vector3d toward_tip = -body.MeridianTangent(a.s, a.phi);
        const Vector3d e1 = (toward_tip - a.normal * a.normal.dot(toward_tip)).normalized();
        const Vector3d e2 = a.normal.cross(e1);
        const double jitter = rng.Uniform(0.8, 1.2);
        const Vector3d semi = Vector3d(0.6, 0.4, 0.3) * kMm * size * jitter;
        a.axes.col(0) = e1 * semi.x();
        a.axes.col(1) = e2 * semi.y();
        a.axes.col(2) = a.normal * semi.z();
        a.centre = a.base + a.normal * (pit.top_m - semi.z());
        // Achenes go from yellow-green on green fruit to yellow, and darken in the sun.
        const Vector3d yellow = kAcheneGreenSrgb + std::min(1.0, p.ripeness / 0.6) *
                                                       (kAcheneYellowSrgb - kAcheneGreenSrgb);
        const double dark = p.ripeness * rng.Uniform(0.0, p.achene_darkening);
        a.srgb = yellow + dark * (kAcheneBrownSrgb - yellow);
        achenes.push_back(a);
    }
    return achenes;
}

// Displacement of the skin along its normal by the pits (or rings) of the nearby achenes. The
// deepest pit and the highest ring win rather than adding up, so crowded achenes on a small berry
// cannot sum into a trench.
double PitDisplacement(const Vector3d& x, const std::vector<Achene>& achenes, const PitShape& pit) {
    const double reach = 4.0 * pit.sigma_m;
    double deepest = 0.0;
    double highest = 0.0;
    for (const Achene& a : achenes) {
        const Vector3d d = x - a.base;
        if (std::abs(d.z()) > reach) continue;
        const double r2 = d.squaredNorm();
        if (r2 > reach * reach) continue;
        deepest =
            std::max(deepest, pit.depth_m * std::exp(-r2 / (2.0 * pit.sigma_m * pit.sigma_m)));
        if (pit.ring_m > 0.0) {
            const double w = 0.35 * pit.sigma_m;
            const double dr = std::sqrt(r2) - pit.sigma_m;
            highest = std::max(highest, pit.ring_m * std::exp(-dr * dr / (2.0 * w * w)));
        }
    }
    return highest - deepest;
}

// Unit sphere as an octahedron, subdivided once for the finer lods.
Mesh UnitAcheneSphere(bool fine) {
    Mesh s;
    s.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int sx = 0; sx < 2; ++sx) {
        for (int sy = 0; sy < 2; ++sy) {
            for (int sz = 0; sz < 2; ++sz) {
                const Vector3i t(sx, 2 + sy, 4 + sz);
                // One minus sign per reflection: an odd number flips the winding.
                s.triangles.push_back((sx + sy + sz) % 2 == 0 ? t : Vector3i(t[0], t[2], t[1]));
            }
        }
    }
    if (fine) {
        std::map<std::pair<int, int>, int> mid;
        auto midpoint = [&](int a, int b) {
            const auto key = std::minmax(a, b);
            const auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            s.positions.push_back((s.positions[a] + s.positions[b]).normalized());
            return mid[key] = static_cast<int>(s.positions.size()) - 1;
        };
        std::vector<Vector3i> fine_tris;
        for (const Vector3i& t : s.triangles) {
            const int ab = midpoint(t[0], t[1]);
            const int bc = midpoint(t[1], t[2]);
            const int ca = midpoint(t[2], t[0]);
            fine_tris.emplace_back(t[0], ab, ca);
            fine_tris.emplace_back(ab, t[1], bc);
            fine_tris.emplace_back(ca, bc, t[2]);
            fine_tris.emplace_back(ab, bc, ca);
        }
        s.triangles = std::move(fine_tris);
    }
    return s;
}

// The height of the fruit's upper surface above the tip at radius rho, along one azimuth (the
// deformation is radial, so an azimuth stays a plane through the axis).
class UpperSurface {
  public:
    UpperSurface(const BodySurface& body, double phi) {
        const Meridian& m = body.meridian();
        const double s0 = m.arc[m.widest];
        constexpr int kSamples = 256;
        for (int k = 0; k <= kSamples; ++k) {
            const double s = s0 + (m.Length() - s0) * k / kSamples;
            const Vector3d x = body.Position(s, phi);
            pts_.emplace_back(std::hypot(x.x(), x.y()), x.z() + body.length_m());
        }
    }
    // -infinity outside the fruit's radius: nothing to follow there.
    double HeightAt(double rho) const {
        double best = -std::numeric_limits<double>::infinity();
        for (size_t k = 1; k < pts_.size(); ++k) {
            const Vector2d& a = pts_[k - 1];
            const Vector2d& b = pts_[k];
            if (rho < std::min(a.x(), b.x()) || rho > std::max(a.x(), b.x())) continue;
            const double t = (rho - a.x()) / (b.x() - a.x() == 0.0 ? 1.0 : b.x() - a.x());
            best = std::max(best, a.y() + Clamp01(t) * (b.y() - a.y()));
        }
        return best;
    }

  private:
    std::vector<Vector2d> pts_;
};

struct SepalSpec {
    double phi;
    double length_m;
    double width_m;
    double gap_m;  // clearance above the fruit where the sepal lies on it
    double elevation;
    double curl;
    double fold;  // rise of the edges per unit half width (mid-rib V)
    double thickness_m;
    double dryness;
    Vector3d srgb;
};

// A sepal as a thin closed shell around a centre line that leaves the calyx centre at its
// elevation, curls, and is pushed up onto the fruit wherever it would enter it; so clasping
// sepals follow the cavity and shoulder, spreading and reflexed ones lift off (reference 2.4).
Mesh BuildSepal(const SepalSpec& spec, const BodySurface& body, double start_rho_m,
                const Resolution& res) {
    const UpperSurface upper(body, spec.phi);
    constexpr int kSteps = 96;
    const double step = spec.length_m / kSteps;
    std::vector<Vector2d> line;
    line.emplace_back(start_rho_m, upper.HeightAt(start_rho_m) + spec.gap_m);
    for (int k = 1; k <= kSteps; ++k) {
        const double angle = spec.elevation + spec.curl * k / kSteps;
        const Vector2d prev = line.back();
        Vector2d next = prev + step * Vector2d(std::cos(angle), std::sin(angle));
        for (int iter = 0; iter < 3; ++iter) {
            const double floor = upper.HeightAt(next.x()) + spec.gap_m;
            if (next.y() >= floor) break;
            next.y() = floor;
            next = prev + step * (next - prev).normalized();
        }
        next.y() = std::max(next.y(), upper.HeightAt(next.x()) + spec.gap_m);
        line.push_back(next);
    }

    const double c = std::cos(spec.phi);
    const double sn = std::sin(spec.phi);
    const double length = body.length_m();
    auto to_3d = [&](const Vector2d& q) { return Vector3d(q.x() * c, q.x() * sn, q.y() - length); };
    auto centre_at = [&](double u, Vector3d* tangent) {
        const double x = u * kSteps;
        const int k = std::clamp(static_cast<int>(x), 0, kSteps - 1);
        const Vector3d a = to_3d(line[k]);
        const Vector3d b = to_3d(line[k + 1]);
        *tangent = (b - a).normalized();
        return Vector3d(a + (x - k) * (b - a));
    };

    Mesh sepal;
    const Vector3d across(-sn, c, 0.0);
    const int around = res.sepal_around;
    const int segments = res.sepal_segments;
    Vector3d tangent;
    sepal.positions.push_back(centre_at(0.0, &tangent).cast<float>());
    sepal.uvs.emplace_back(0.5f, 0.0f);
    for (int i = 1; i < segments; ++i) {
        const double u = static_cast<double>(i) / segments;
        const Vector3d centre = centre_at(u, &tangent);
        const Vector3d up = tangent.cross(across).normalized();
        const double half_width =
            0.5 * spec.width_m * std::sin(kPi * std::pow(u, 0.7)) * (1.0 - 0.3 * u);
        const double half_thick = 0.5 * spec.thickness_m * (1.0 - 0.4 * u);
        for (int k = 0; k < around; ++k) {
            const double theta = 2.0 * kPi * k / around;
            const Vector3d offset = across * (half_width * std::cos(theta)) +
                                    up * (half_thick * std::sin(theta) +
                                          spec.fold * half_width * std::abs(std::cos(theta)));
            sepal.positions.push_back((centre + offset).cast<float>());
            sepal.uvs.emplace_back(MirroredU(theta), static_cast<float>(u));
        }
    }
    sepal.positions.push_back(centre_at(1.0, &tangent).cast<float>());
    sepal.uvs.emplace_back(0.5f, 1.0f);
    const int last = static_cast<int>(sepal.positions.size()) - 1;
    AddCappedTube(sepal.triangles, 0, 1, segments - 1, around, last);

    sepal.colors.reserve(sepal.positions.size());
    for (const Vector2f& uv : sepal.uvs) {
        const double dry = spec.dryness * SmoothStep(0.6, 1.0, uv.y());
        sepal.colors.push_back(LinearFromSrgb8(spec.srgb + dry * (kCalyxDrySrgb - spec.srgb)));
    }
    sepal.normals.assign(sepal.positions.size(), Vector3f::UnitZ());
    return sepal;
}

Mesh BuildCalyx(const StrawberryParams& p, const BodySurface& body, const Resolution& res) {
    Rng rng = StreamRng(p.seed, kSepalStream);
    const double radius = 0.5 * p.width_m;
    const double calyx_radius = p.calyx_ratio * radius;
    const int inner = p.sepal_count >= 8 ? (p.sepal_count + 1) / 2 : p.sepal_count;
    const int outer = p.sepal_count - inner;
    const double phi0 = rng.Uniform(0.0, 2.0 * kPi);
    // Sepals start just outside the stalk, so the stalk's collar hides where they meet.
    const double start_rho = std::min(std::max(0.9 * p.peduncle_radius_m, 0.4 * kMm), 0.3 * radius);

    Mesh calyx;
    for (int whorl = 0; whorl < 2; ++whorl) {
        const int count = whorl == 0 ? inner : outer;
        for (int j = 0; j < count; ++j) {
            SepalSpec s;
            const double offset = whorl == 0 ? 0.0 : kPi / inner;
            s.phi = phi0 + offset + 2.0 * kPi * j / count + Gaussian(rng, 6.0 * kDeg);
            // The epicalyx (outer whorl) is shorter and lies under the sepals, nearer the fruit.
            s.length_m = calyx_radius * rng.Uniform(0.85, 1.15) * (whorl == 0 ? 1.0 : 0.8);
            s.width_m = s.length_m * rng.Uniform(0.3, 0.45);
            s.gap_m = (whorl == 0 ? 0.45 : 0.25) * kMm;
            switch (p.sepal_attitude) {
                case SepalAttitude::kClasping:
                    s.elevation = rng.Uniform(-60, -25) * kDeg;
                    break;
                case SepalAttitude::kSpreading:
                    s.elevation = rng.Uniform(-15, 15) * kDeg;
                    break;
                case SepalAttitude::kReflexed:
                    s.elevation = rng.Uniform(20, 70) * kDeg;
                    break;
            }
            s.curl = rng.Uniform(-0.3, 0.3);
            s.fold = std::tan(rng.Uniform(5, 15) * kDeg);
            s.thickness_m = rng.Uniform(0.2, 0.4) * kMm;
            s.dryness = rng.Uniform(0.0, 0.8);
            s.srgb = kCalyxSrgb +
                     Vector3d(rng.Uniform(-12, 12), rng.Uniform(-12, 12), rng.Uniform(-8, 8));
            calyx.Append(BuildSepal(s, body, start_rho, res));
        }
    }
    return calyx;
}

// A quadratic Bezier tube from just inside the calyx upward, tilted from the berry axis by
// 10-30 degrees and curving away toward the truss, with a collar where it meets the fruit; and
// its centreline from where its peduncle_length_m begins (it starts `inside` below) to its end.
void BuildPeduncle(const StrawberryParams& p, const Resolution& res, Mesh& stalk, std::vector<Vector3f>& centreline) {
    stalk.material = Material{0.55f, 0.03f};
    if (p.peduncle_length_m <= 0.0) return;
    Rng rng = StreamRng(p.seed, kStalkStream);
    const double radius = p.peduncle_radius_m;
    const double inside = std::min(1.5 * kMm, 0.1 * p.width_m * p.length_to_width);
    const Vector3d p0(0.0, 0.0, -inside);
    const double tilt0 = rng.Uniform(10, 30) * kDeg;
    const double az0 = rng.Uniform(0.0, 2.0 * kPi);
    const double tilt1 = tilt0 + rng.Uniform(15, 45) * kDeg;
    const double az1 = az0 + Gaussian(rng, 20.0 * kDeg);
    auto dir = [](double tilt, double az) {
        return Vector3d(std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az),
                        std::cos(tilt));
    };
    Vector3d d0 = dir(tilt0, az0);
    Vector3d d1 = dir(tilt1, az1);
    auto bezier = [&](double t, double scale) {
        const Vector3d b1 = p0 + scale * d0;
        const Vector3d b2 = b1 + scale * d1;
        return Vector3d((1 - t) * (1 - t) * p0 + 2 * (1 - t) * t * b1 + t * t * b2);
    };
    // Arc length is linear in the control-arm scale, so one measurement fixes it.
    constexpr int kArcSamples = 256;
    auto arc_length = [&](double scale) {
        double total = 0.0;
        for (int k = 1; k <= kArcSamples; ++k) {
            total += (bezier(double(k) / kArcSamples, scale) -
                      bezier(double(k - 1) / kArcSamples, scale))
                         .norm();
        }
        return total;
    };
    const double scale = (p.peduncle_length_m + inside) / arc_length(1.0);

    const int around = res.stalk_around;
    const int segments = res.stalk_segments;
    std::vector<Vector3d> centres;
    for (int i = 0; i <= segments; ++i) centres.push_back(bezier(double(i) / segments, scale));
    const double total = arc_length(scale);
    const Vector3d green =
        kStalkGreenSrgb + p.ripeness * rng.Uniform(0.2, 0.6) * (kStalkRedSrgb - kStalkGreenSrgb);

    stalk.positions.push_back(centres.front().cast<float>());
    stalk.uvs.emplace_back(0.5f, 0.0f);
    Vector3d tangent = (centres[1] - centres[0]).normalized();
    Vector3d b1 = tangent.unitOrthogonal();
    double arc = 0.0;
    for (int i = 0; i <= segments; ++i) {
        if (i > 0) arc += (centres[i] - centres[i - 1]).norm();
        const Vector3d next_tangent = i < segments ? (centres[i + 1] - centres[i]).normalized()
                                                   : (centres[i] - centres[i - 1]).normalized();
        tangent = i == 0 ? tangent : (tangent + next_tangent).normalized();
        b1 = (b1 - tangent * tangent.dot(b1)).normalized();  // parallel transport
        const Vector3d b2 = tangent.cross(b1);
        const double collar = 0.5 * std::exp(-std::max(0.0, arc - inside) / (2.0 * radius));
        const double r = radius * (1.0 + collar) * (1.0 - 0.15 * arc / total);
        for (int k = 0; k < around; ++k) {
            const double theta = 2.0 * kPi * k / around;
            const Vector3d x = centres[i] + r * (std::cos(theta) * b1 + std::sin(theta) * b2);
            stalk.positions.push_back(x.cast<float>());
            stalk.uvs.emplace_back(MirroredU(theta), static_cast<float>(arc / total));
        }
        tangent = next_tangent;
    }
    stalk.positions.push_back(centres.back().cast<float>());
    stalk.uvs.emplace_back(0.5f, 1.0f);
    AddCappedTube(stalk.triangles, 0, 1, segments + 1, around,
                  static_cast<int>(stalk.positions.size()) - 1);
    stalk.colors.assign(stalk.positions.size(), LinearFromSrgb8(green));
    ComputeVertexNormals(stalk);

    // The centreline in kCentrelinePoints equal steps of arc length, by interpolating a fine
    // table of the curve's arc length.
    constexpr int kCentrelinePoints = 33;
    std::vector<Vector3d> curve;
    std::vector<double> curve_arc{0.0};
    for (int k = 0; k <= kArcSamples; ++k) {
        curve.push_back(bezier(double(k) / kArcSamples, scale));
        if (k > 0) curve_arc.push_back(curve_arc.back() + (curve[k] - curve[k - 1]).norm());
    }
    size_t j = 1;
    for (int i = 0; i < kCentrelinePoints; ++i) {
        const double s = inside + (curve_arc.back() - inside) * i / (kCentrelinePoints - 1);
        while (j + 1 < curve.size() && curve_arc[j] < s) ++j;
        const double t = std::clamp((s - curve_arc[j - 1]) / (curve_arc[j] - curve_arc[j - 1]), 0.0, 1.0);
        centreline.push_back((curve[j - 1] + t * (curve[j] - curve[j - 1])).cast<float>());
    }
}

// Largest extent of the points perpendicular to `axis`, over 180 caliper directions.
double CaliperWidth(const std::vector<Vector3f>& points, size_t count, const Vector3d& axis) {
    const Vector3d u1 = axis.unitOrthogonal();
    const Vector3d u2 = axis.cross(u1);
    double best = 0.0;
    for (int k = 0; k < 180; ++k) {
        const double a = kPi * k / 180.0;
        const Vector3f d = (std::cos(a) * u1 + std::sin(a) * u2).cast<float>();
        float lo = std::numeric_limits<float>::max();
        float hi = -lo;
        for (size_t i = 0; i < count; ++i) {
            const float x = d.dot(points[i]);
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
        best = std::max(best, static_cast<double>(hi - lo));
    }
    return best;
}

}  // namespace

std::string ShapeName(StrawberryShape shape) {
    switch (shape) {
        case StrawberryShape::kConical:
            return "conical";
        case StrawberryShape::kLongConical:
            return "long_conical";
        case StrawberryShape::kGlobose:
            return "globose";
        case StrawberryShape::kCordate:
            return "cordate";
        case StrawberryShape::kBiconical:
            return "biconical";
        case StrawberryShape::kWedged:
            return "wedged";
        case StrawberryShape::kOvoid:
            return "ovoid";
        case StrawberryShape::kOblate:
            return "oblate";
    }
    BERRYSYNTH_CHECK(false && "unknown StrawberryShape");
    return "";
}

std::optional<StrawberryShape> ParseShape(std::string_view name) {
    for (StrawberryShape s : kStrawberryShapes) {
        if (ShapeName(s) == name) return s;
    }
    return std::nullopt;
}

std::string AcheneInsertionName(AcheneInsertion insertion) {
    switch (insertion) {
        case AcheneInsertion::kSunken:
            return "sunken";
        case AcheneInsertion::kLevel:
            return "level";
        case AcheneInsertion::kRaised:
            return "raised";
    }
    BERRYSYNTH_CHECK(false && "unknown AcheneInsertion");
    return "";
}

std::optional<AcheneInsertion> ParseAcheneInsertion(std::string_view name) {
    for (AcheneInsertion a :
         {AcheneInsertion::kSunken, AcheneInsertion::kLevel, AcheneInsertion::kRaised}) {
        if (AcheneInsertionName(a) == name) return a;
    }
    return std::nullopt;
}

std::string SepalAttitudeName(SepalAttitude attitude) {
    switch (attitude) {
        case SepalAttitude::kClasping:
            return "clasping";
        case SepalAttitude::kSpreading:
            return "spreading";
        case SepalAttitude::kReflexed:
            return "reflexed";
    }
    BERRYSYNTH_CHECK(false && "unknown SepalAttitude");
    return "";
}

std::optional<SepalAttitude> ParseSepalAttitude(std::string_view name) {
    for (SepalAttitude a :
         {SepalAttitude::kClasping, SepalAttitude::kSpreading, SepalAttitude::kReflexed}) {
        if (SepalAttitudeName(a) == name) return a;
    }
    return std::nullopt;
}

std::string RipenessName(double ripeness) {
    BERRYSYNTH_CHECK(ripeness >= 0.0 && ripeness <= 1.0);
    if (ripeness < 0.175) return "green";
    if (ripeness < 0.475) return "white";
    if (ripeness < 0.725) return "turning";
    if (ripeness < 0.925) return "red";
    return "dark_red";
}

StrawberryParams DefaultStrawberry(StrawberryShape shape) {
    StrawberryParams p;
    p.shape = shape;
    // length_to_width, widest_point, tip_exponent, shoulder_exponent, plateau, cavity, ellipticity
    auto set = [&p](double lw, double tw, double a, double b, double plateau, double cavity,
                    double e) {
        p.length_to_width = lw;
        p.widest_point = tw;
        p.tip_exponent = a;
        p.shoulder_exponent = b;
        p.shoulder_plateau = plateau;
        p.calyx_cavity = cavity;
        p.ellipticity = e;
    };
    switch (shape) {
        case StrawberryShape::kConical:
            set(1.10, 0.70, 1.45, 2.5, 0.10, 0.04, 0.05);
            break;
        case StrawberryShape::kLongConical:
            set(1.40, 0.75, 1.30, 2.5, 0.10, 0.04, 0.05);
            break;
        case StrawberryShape::kGlobose:
            set(0.95, 0.50, 2.00, 2.0, 0.05, 0.05, 0.04);
            break;
        // Wide, raised shoulders around a deep cavity read as the heart's notch from the side.
        case StrawberryShape::kCordate:
            set(1.15, 0.72, 1.30, 2.5, 0.25, 0.09, 0.06);
            break;
        case StrawberryShape::kBiconical:
            set(1.30, 0.50, 1.30, 1.45, 0.00, 0.03, 0.05);
            break;
        case StrawberryShape::kWedged:
            set(1.20, 0.85, 1.20, 5.0, 0.35, 0.05, 0.15);
            break;
        case StrawberryShape::kOvoid:
            set(1.25, 0.60, 2.00, 2.0, 0.05, 0.04, 0.04);
            break;
        case StrawberryShape::kOblate:
            set(0.75, 0.55, 2.00, 2.5, 0.15, 0.10, 0.05);
            break;
    }
    return p;
}

void ValidateStrawberryParams(const StrawberryParams& p) {
    if (std::find(kStrawberryShapes.begin(), kStrawberryShapes.end(), p.shape) ==
        kStrawberryShapes.end()) {
        ThrowBadInput("strawberry: unknown shape");
    }
    const std::string prefix = "strawberry: ";
    CheckRange(prefix + "width_m", p.width_m, 0.0, 0.2, true);
    CheckRange(prefix + "length_to_width", p.length_to_width, 0.3, 4.0);
    CheckRange(prefix + "widest_point", p.widest_point, 0.2, 0.9);
    CheckRange(prefix + "tip_exponent", p.tip_exponent, 1.05, 4.0);
    CheckRange(prefix + "shoulder_exponent", p.shoulder_exponent, 1.05, 8.0);
    CheckRange(prefix + "shoulder_plateau", p.shoulder_plateau, 0.0, 0.6);
    CheckRange(prefix + "calyx_cavity", p.calyx_cavity, 0.0, 0.2);
    CheckRange(prefix + "neck_band", p.neck_band, 0.0, 0.3);
    CheckRange(prefix + "ellipticity", p.ellipticity, 0.0, 0.3);
    CheckRange(prefix + "lobe_amplitude", p.lobe_amplitude, 0.0, 0.15);
    CheckRange(prefix + "bend", p.bend, -0.3, 0.3);
    CheckRange(prefix + "noise_amplitude", p.noise_amplitude, 0.0, 0.08);
    CheckRange(prefix + "notch", p.notch, 0.0, 0.1);
    CheckRange(prefix + "shoulder_tilt", p.shoulder_tilt, 0.0, 0.1);
    CheckRange(prefix + "tip_offset", p.tip_offset, 0.0, 0.1);
    CheckRange(prefix + "achene_count", p.achene_count, 0, 1000);
    CheckRange(prefix + "sepal_count", p.sepal_count, 5, 12);
    CheckRange(prefix + "calyx_ratio", p.calyx_ratio, 0.3, 1.6);
    CheckRange(prefix + "ripeness", p.ripeness, 0.0, 1.0);
    CheckRange(prefix + "hue_deg", p.hue_deg, -30.0, 30.0);
    CheckRange(prefix + "saturation", p.saturation, 0.0, 2.0);
    CheckRange(prefix + "value", p.value, 0.0, 2.0);
    CheckRange(prefix + "achene_darkening", p.achene_darkening, 0.0, 1.0);
    CheckRange(prefix + "peduncle_length_m", p.peduncle_length_m, 0.0, 0.3);
    CheckRange(prefix + "peduncle_radius_m", p.peduncle_radius_m, 0.0, 0.005, true);
    CheckRange(prefix + "roughness", p.roughness, 0.0, 1.0);
    CheckRange(prefix + "specular", p.specular, 0.0, 1.0);
    CheckRange(prefix + "lod", p.lod, 0.0, 1.0);
    switch (p.achene_insertion) {
        case AcheneInsertion::kSunken:
        case AcheneInsertion::kLevel:
        case AcheneInsertion::kRaised:
            break;
        default:
            ThrowBadInput("strawberry: unknown achene_insertion");
    }
    switch (p.sepal_attitude) {
        case SepalAttitude::kClasping:
        case SepalAttitude::kSpreading:
        case SepalAttitude::kReflexed:
            break;
        default:
            ThrowBadInput("strawberry: unknown sepal_attitude");
    }
}

Strawberry GenerateStrawberry(const StrawberryParams& p) {
    ValidateStrawberryParams(p);
    const Resolution res = ResolutionFor(p.lod);
    const Profile profile = MakeProfile(p);
    Rng shape_rng = StreamRng(p.seed, kShapeStream);
    const BodySurface body(p, profile, BuildMeridian(profile), shape_rng);
    const Meridian& m = body.meridian();
    const double total_arc = m.Length();
    const double length = profile.length_m;

    // Achenes first: the body's pits are carved where they sit.
    const double grid_spacing =
        std::max(2.0 * kPi * profile.radius_m / res.around, total_arc / res.rings);
    const double band_area = m.AreaAt(m.ArcAtZeta(m.MaxZeta() - p.neck_band * length)) -
                             m.AreaAt(m.ArcAtZeta(0.02 * length));
    const double spacing = std::sqrt(band_area / std::max(p.achene_count, 1));
    // Crowded achenes shrink rather than overlap (2.5 mm spacing fits a 1.2 mm achene).
    const double size = std::clamp(spacing / (2.5 * kMm), 0.45, 1.0);
    const PitShape pit = PitFor(p.achene_insertion, size, grid_spacing);
    Rng achene_rng = StreamRng(p.seed, kAcheneStream);
    const std::vector<Achene> achenes = PlaceAchenes(p, body, pit, size, achene_rng);

    Strawberry berry;
    Mesh& fruit = berry.fruit;
    fruit.material = Material{static_cast<float>(p.roughness), static_cast<float>(p.specular)};

    // Body: tip pole, rings equally spaced in arc length, calyx pole.
    Rng colour_rng = StreamRng(p.seed, kColourStream);
    const WaveNoise blotches(colour_rng, 0.4 * profile.radius_m);
    const double max_zeta = m.MaxZeta();
    // Colour develops from the tip upward: the tip runs ahead of the shoulders, most of all
    // half way through ripening.
    const double lag = 0.1 + 1.2 * p.ripeness * (1.0 - p.ripeness);
    const HsvJitter skin_jitter{p.hue_deg, p.saturation, p.value};
    // Only when asked: the round trip through HSV is not exact in the last bit.
    const bool jitter_skin = p.hue_deg != 0.0 || p.saturation != 1.0 || p.value != 1.0;
    auto add_body_vertex = [&](double s, double phi, bool pole) {
        Vector3d x = body.Position(s, phi);
        const double pit_m = pole ? 0.0 : PitDisplacement(x, achenes, pit);
        if (pit_m != 0.0) x += body.Normal(s, phi) * pit_m;
        const double zeta = m.At(s).y();
        const double q = p.ripeness + lag * (0.5 - zeta / max_zeta) + 0.05 * blotches(x);
        fruit.positions.push_back(x.cast<float>());
        Vector3d srgb8 = RipenessSrgb(q);
        if (jitter_skin) srgb8 = 255.0 * JitterHsv(srgb8 / 255.0, skin_jitter);
        fruit.colors.push_back(LinearFromSrgb8(srgb8));
        fruit.uvs.emplace_back(MirroredU(phi), static_cast<float>(s / total_arc));
    };
    add_body_vertex(0.0, 0.0, true);
    for (int j = 1; j < res.rings; ++j) {
        const double s = total_arc * j / res.rings;
        for (int i = 0; i < res.around; ++i) add_body_vertex(s, 2.0 * kPi * i / res.around, false);
    }
    add_body_vertex(total_arc, 0.0, true);
    AddCappedTube(fruit.triangles, 0, 1, res.rings - 1, res.around,
                  static_cast<int>(fruit.positions.size()) - 1);
    berry.body_vertex_count = static_cast<int>(fruit.positions.size());
    berry.body_triangle_count = static_cast<int>(fruit.triangles.size());
    const Vector3d tip0 = fruit.positions.front().cast<double>();
    const Vector3d stem0 = fruit.positions[berry.body_vertex_count - 1].cast<double>();

    const Mesh sphere = UnitAcheneSphere(res.fine_achenes);
    for (const Achene& a : achenes) {
        Mesh shell;
        for (const Vector3f& v : sphere.positions) {
            shell.positions.push_back((a.centre + a.axes * v.cast<double>()).cast<float>());
        }
        shell.triangles = sphere.triangles;
        shell.colors.assign(shell.positions.size(), LinearFromSrgb8(a.srgb));
        shell.normals.assign(shell.positions.size(), Vector3f::UnitZ());
        fruit.Append(shell);
        berry.achene_centres.push_back(a.centre.cast<float>());
    }
    if (p.calyx) fruit.Append(BuildCalyx(p, body, res));

    // Bend: shear the fruit sideways by beta * length * d^2, d the depth below the calyx as a
    // fraction of the length, so the calyx stays put and the tip swings out.
    const double bend_phi = shape_rng.Uniform(0.0, 2.0 * kPi);
    const Vector3d bend_dir(std::cos(bend_phi), std::sin(bend_phi), 0.0);
    auto bend = [&](const Vector3d& x) {
        const double d = std::clamp(-x.z() / length, 0.0, 1.0);
        return Vector3d(x + p.bend * length * d * d * bend_dir);
    };
    // Then rescale along and across the new stem-tip axis so that length and width come out as
    // requested whatever bend, ellipticity, lobes, noise and pits did to them.
    const Vector3d stem = bend(stem0);
    const Vector3d tip = bend(tip0);
    const Vector3d axis = (tip - stem).normalized();
    for (Vector3f& x : fruit.positions) x = bend(x.cast<double>()).cast<float>();
    const double k_along = length / (tip - stem).norm();
    const double k_across =
        p.width_m / CaliperWidth(fruit.positions, berry.body_vertex_count, axis);
    auto rescale = [&](const Vector3d& x) {
        const Vector3d q = x - stem;
        const double along = axis.dot(q);
        return Vector3d(stem + axis * along * k_along + (q - axis * along) * k_across);
    };
    for (Vector3f& x : fruit.positions) x = rescale(x.cast<double>()).cast<float>();
    for (Vector3f& c : berry.achene_centres) c = rescale(bend(c.cast<double>())).cast<float>();
    ComputeVertexNormals(fruit);
    berry.stem = stem.cast<float>();
    berry.tip = rescale(tip).cast<float>();
    BuildPeduncle(p, res, berry.peduncle, berry.peduncle_centreline);
    return berry;
}

}  // namespace berrysynth::scene

#include "scene/procedural/strawberry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <utility>

#include "scene/color.h"
#include "scene/error.h"

namespace berrysynth::scene {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;
using Eigen::Vector3i;

constexpr double kPi = 3.14159265358979323846;

// Watertight and consistently oriented: every directed edge of triangles [begin, end) occurs once
// and its reverse occurs once.
::testing::AssertionResult ClosedAndOriented(const Mesh& mesh, int begin, int end) {
    std::map<std::pair<int, int>, int> edges;
    for (int t = begin; t < end; ++t) {
        const Vector3i& tri = mesh.triangles[t];
        for (int k = 0; k < 3; ++k) ++edges[{tri[k], tri[(k + 1) % 3]}];
    }
    for (const auto& [edge, count] : edges) {
        if (count != 1) {
            return ::testing::AssertionFailure() << "edge " << edge.first << "-" << edge.second
                                                 << " used " << count << " times one way";
        }
        const auto reverse = edges.find({edge.second, edge.first});
        if (reverse == edges.end()) {
            return ::testing::AssertionFailure()
                   << "edge " << edge.first << "-" << edge.second << " has no twin";
        }
    }
    return ::testing::AssertionSuccess();
}

double SignedVolume(const Mesh& mesh, int begin, int end) {
    double v = 0.0;
    for (int t = begin; t < end; ++t) {
        const Vector3i& tri = mesh.triangles[t];
        const Vector3d a = mesh.positions[tri[0]].cast<double>();
        const Vector3d b = mesh.positions[tri[1]].cast<double>();
        const Vector3d c = mesh.positions[tri[2]].cast<double>();
        v += a.dot(b.cross(c)) / 6.0;
    }
    return v;
}

// Largest extent perpendicular to the axis over 360 directions (finer than the generator's own).
double CaliperWidth(const Mesh& mesh, int vertex_count, const Vector3d& axis) {
    const Vector3d u1 = axis.unitOrthogonal();
    const Vector3d u2 = axis.cross(u1);
    double best = 0.0;
    for (int k = 0; k < 360; ++k) {
        const Vector3d d = std::cos(kPi * k / 360) * u1 + std::sin(kPi * k / 360) * u2;
        double lo = std::numeric_limits<double>::max();
        double hi = -lo;
        for (int i = 0; i < vertex_count; ++i) {
            const double x = d.dot(mesh.positions[i].cast<double>());
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
        best = std::max(best, hi - lo);
    }
    return best;
}

int ConnectedComponents(const Mesh& mesh) {
    std::vector<int> parent(mesh.positions.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (const Vector3i& t : mesh.triangles) {
        parent[find(t[1])] = find(t[0]);
        parent[find(t[2])] = find(t[0]);
    }
    int count = 0;
    for (size_t i = 0; i < parent.size(); ++i) count += find(static_cast<int>(i)) == int(i);
    return count;
}

double Length(const StrawberryParams& p) { return p.length_to_width * p.width_m; }

// A few berries far from the presets, with every deformation switched on.
std::vector<StrawberryParams> VariedBerries() {
    std::vector<StrawberryParams> out;
    StrawberryParams a = DefaultStrawberry(StrawberryShape::kWedged);
    a.bend = 0.12;
    a.ellipticity = 0.25;
    a.lobe_amplitude = 0.1;
    a.noise_amplitude = 0.05;
    a.achene_insertion = AcheneInsertion::kRaised;
    a.sepal_attitude = SepalAttitude::kClasping;
    a.seed = 7;
    out.push_back(a);
    StrawberryParams b = DefaultStrawberry(StrawberryShape::kLongConical);
    b.width_m = 0.02;
    b.length_to_width = 2.0;
    b.bend = -0.2;
    b.achene_count = 500;
    b.sepal_count = 5;
    b.sepal_attitude = SepalAttitude::kReflexed;
    b.lod = 1.0;
    b.seed = 99;
    out.push_back(b);
    StrawberryParams c = DefaultStrawberry(StrawberryShape::kOblate);
    c.width_m = 0.045;
    c.calyx_cavity = 0.2;
    c.shoulder_plateau = 0.6;
    c.achene_insertion = AcheneInsertion::kLevel;
    c.sepal_count = 12;
    c.lod = 0.0;
    c.seed = 1234567;
    out.push_back(c);
    StrawberryParams d = DefaultStrawberry(StrawberryShape::kBiconical);
    d.widest_point = 0.2;
    d.tip_exponent = 4.0;
    d.shoulder_exponent = 1.05;
    d.calyx_cavity = 0.2;
    d.achene_count = 0;
    d.seed = 3;
    out.push_back(d);
    StrawberryParams e = DefaultStrawberry(StrawberryShape::kCordate);
    e.notch = 0.1;
    e.shoulder_tilt = 0.1;
    e.tip_offset = 0.1;
    e.seed = 11;
    out.push_back(e);
    return out;
}

std::vector<StrawberryParams> AllBerries() {
    std::vector<StrawberryParams> out;
    for (StrawberryShape s : kStrawberryShapes) out.push_back(DefaultStrawberry(s));
    for (const StrawberryParams& p : VariedBerries()) out.push_back(p);
    return out;
}

std::string Describe(const StrawberryParams& p) {
    return ShapeName(p.shape) + " seed " + std::to_string(p.seed);
}

TEST(StrawberryTest, NamesRoundTrip) {
    for (StrawberryShape s : kStrawberryShapes) EXPECT_EQ(ParseShape(ShapeName(s)), s);
    EXPECT_EQ(ShapeName(StrawberryShape::kLongConical), "long_conical");
    EXPECT_EQ(ParseShape("cordate"), StrawberryShape::kCordate);
    EXPECT_FALSE(ParseShape("Conical").has_value());
    EXPECT_FALSE(ParseShape("reniform").has_value());
    EXPECT_EQ(ParseAcheneInsertion("raised"), AcheneInsertion::kRaised);
    EXPECT_EQ(ParseSepalAttitude("reflexed"), SepalAttitude::kReflexed);
    EXPECT_FALSE(ParseSepalAttitude("upright").has_value());
}

TEST(StrawberryTest, RipenessNames) {
    EXPECT_EQ(RipenessName(0.0), "green");
    EXPECT_EQ(RipenessName(0.35), "white");
    EXPECT_EQ(RipenessName(0.6), "turning");
    EXPECT_EQ(RipenessName(0.85), "red");
    EXPECT_EQ(RipenessName(1.0), "dark_red");
    EXPECT_EQ(RipenessName(0.17), "green");
    EXPECT_EQ(RipenessName(0.18), "white");
    EXPECT_EQ(RipenessName(0.93), "dark_red");
}

TEST(StrawberryTest, PresetsFollowTheReferenceTable) {
    for (StrawberryShape s : kStrawberryShapes) {
        const StrawberryParams p = DefaultStrawberry(s);
        EXPECT_EQ(p.shape, s);
        EXPECT_NO_THROW(ValidateStrawberryParams(p)) << ShapeName(s);
    }
    EXPECT_LT(DefaultStrawberry(StrawberryShape::kOblate).length_to_width, 0.85);
    EXPECT_GE(DefaultStrawberry(StrawberryShape::kLongConical).length_to_width, 1.2);
    EXPECT_GE(DefaultStrawberry(StrawberryShape::kWedged).shoulder_exponent, 4.0);
    EXPECT_LT(DefaultStrawberry(StrawberryShape::kBiconical).shoulder_exponent, 1.7);
}

TEST(StrawberryTest, BodyIsWatertightAndEveryPartClosed) {
    for (const StrawberryParams& p : AllBerries()) {
        SCOPED_TRACE(Describe(p));
        const Strawberry b = GenerateStrawberry(p);
        const Mesh& f = b.fruit;
        ASSERT_GT(b.body_triangle_count, 0);
        EXPECT_TRUE(ClosedAndOriented(f, 0, b.body_triangle_count));
        for (int t = 0; t < b.body_triangle_count; ++t) {
            ASSERT_LT(f.triangles[t].maxCoeff(), b.body_vertex_count);
            const Vector3d a = f.positions[f.triangles[t][0]].cast<double>();
            const Vector3d e1 = f.positions[f.triangles[t][1]].cast<double>() - a;
            const Vector3d e2 = f.positions[f.triangles[t][2]].cast<double>() - a;
            ASSERT_GT(e1.cross(e2).norm(), 1e-14) << "degenerate body triangle " << t;
        }
        // Achenes and sepals are closed shells of their own, and so is the stalk.
        EXPECT_TRUE(ClosedAndOriented(f, 0, static_cast<int>(f.TriangleCount())));
        EXPECT_TRUE(ClosedAndOriented(b.peduncle, 0, static_cast<int>(b.peduncle.TriangleCount())));
        EXPECT_EQ(ConnectedComponents(f), 1 + p.achene_count + p.sepal_count);
        EXPECT_EQ(ConnectedComponents(b.peduncle), 1);
    }
}

TEST(StrawberryTest, NormalsPointOutward) {
    for (const StrawberryParams& p : AllBerries()) {
        SCOPED_TRACE(Describe(p));
        const Strawberry b = GenerateStrawberry(p);
        const Mesh& f = b.fruit;
        const double volume = SignedVolume(f, 0, b.body_triangle_count);
        // Positive, and of the order of a prolate spheroid of the same width and length.
        const double spheroid = kPi / 6.0 * p.width_m * p.width_m * Length(p);
        EXPECT_GT(volume, 0.3 * spheroid);
        EXPECT_LT(volume, 1.5 * spheroid);
        EXPECT_GT(SignedVolume(b.peduncle, 0, static_cast<int>(b.peduncle.TriangleCount())), 0.0);

        const Vector3d centre = 0.5 * (b.stem + b.tip).cast<double>();
        int outward = 0;
        for (int i = 0; i < b.body_vertex_count; ++i) {
            const Vector3d n = f.normals[i].cast<double>();
            EXPECT_NEAR(n.norm(), 1.0, 1e-4);
            outward += n.dot(f.positions[i].cast<double>() - centre) > 0.0;
        }
        EXPECT_GT(outward, 0.98 * b.body_vertex_count);
        // Stored vertex normals agree with the winding.
        int agree = 0;
        for (int t = 0; t < b.body_triangle_count; ++t) {
            const Vector3i& tri = f.triangles[t];
            const Vector3f face = (f.positions[tri[1]] - f.positions[tri[0]])
                                      .cross(f.positions[tri[2]] - f.positions[tri[0]]);
            agree += face.dot(f.normals[tri[0]] + f.normals[tri[1]] + f.normals[tri[2]]) > 0.0f;
        }
        EXPECT_GT(agree, 0.99 * b.body_triangle_count);
    }
}

TEST(StrawberryTest, StemAndTipWhereTheParametersPutThem) {
    for (const StrawberryParams& p : AllBerries()) {
        SCOPED_TRACE(Describe(p));
        const Strawberry b = GenerateStrawberry(p);
        const double length = Length(p);
        EXPECT_LT(b.stem.norm(), 1e-9);
        EXPECT_NEAR((b.tip - b.stem).norm(), length, 1e-6);
        // Both are body vertices: the tip pole first, the calyx pole last.
        EXPECT_LT((b.fruit.positions.front() - b.tip).norm(), 1e-6);
        EXPECT_LT((b.fruit.positions[b.body_vertex_count - 1] - b.stem).norm(), 1e-6);
        const Vector3d axis = (b.tip - b.stem).cast<double>().normalized();
        if (p.tip_offset > 0.0 && p.bend == 0.0) {
            // The tip leaves the axis by about its offset times the radius.
            EXPECT_NEAR(std::hypot(b.tip.x(), b.tip.y()), p.tip_offset * 0.5 * p.width_m,
                        0.15 * p.tip_offset * 0.5 * p.width_m);
        } else if (p.bend == 0.0) {
            EXPECT_LT((b.tip - Vector3f(0, 0, -length)).norm(), 1e-6);
        } else {
            // Bend swings the tip sideways by roughly beta * length.
            EXPECT_NEAR(std::hypot(b.tip.x(), b.tip.y()), std::abs(p.bend) * length, 0.02 * length);
        }
        // The tip is the body's extreme point along the axis; the shoulders rise above the stem
        // point by no more than the cavity (plus the deformations).
        double lo = 0.0;
        double hi = 0.0;
        for (int i = 0; i < b.body_vertex_count; ++i) {
            const double x = axis.dot(b.fruit.positions[i].cast<double>());
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
        EXPECT_LE(hi, length * 1.005);
        EXPECT_GE(lo, -length * (p.calyx_cavity + 0.02));
    }
}

// The highest point of the shoulders (along -axis from the stem) in each of 36 azimuth sectors
// around the axis: a notch lowers two opposite sectors, a tilt raises one side.
std::vector<double> ShoulderTops(const Strawberry& b) {
    const Vector3d axis = (b.tip - b.stem).cast<double>().normalized();
    const Vector3d u1 = axis.unitOrthogonal();
    const Vector3d u2 = axis.cross(u1);
    std::vector<double> top(36, -1.0);
    for (int i = 0; i < b.body_vertex_count; ++i) {
        const Vector3d x = b.fruit.positions[i].cast<double>() - b.stem.cast<double>();
        const double height = -axis.dot(x);
        const double across = (x + axis * height).norm();
        if (across < 0.5 * 0.5 * b.tip.norm()) continue;  // the cavity around the calyx
        const double phi = std::atan2(u2.dot(x), u1.dot(x));
        const int sector = std::clamp(static_cast<int>((phi + kPi) / (2 * kPi) * 36), 0, 35);
        top[sector] = std::max(top[sector], height);
    }
    return top;
}

double Spread(const std::vector<double>& v) {
    return *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
}

TEST(StrawberryTest, ShapeFeaturesDoWhatTheyName) {
    const StrawberryParams plain = DefaultStrawberry(StrawberryShape::kCordate);
    const double length = Length(plain);
    const double radius = 0.5 * plain.width_m;
    const double plain_spread = Spread(ShoulderTops(GenerateStrawberry(plain)));

    StrawberryParams notched = plain;
    notched.notch = 0.1;
    const std::vector<double> tops = ShoulderTops(GenerateStrawberry(notched));
    EXPECT_GT(Spread(tops), plain_spread + 0.3 * notched.notch * length);
    // Two lobes: the lowest sector and the one opposite it are both low.
    const int low = static_cast<int>(std::min_element(tops.begin(), tops.end()) - tops.begin());
    const double mid = 0.5 * (*std::max_element(tops.begin(), tops.end()) + tops[low]);
    EXPECT_LT(std::min({tops[(low + 17) % 36], tops[(low + 18) % 36], tops[(low + 19) % 36]}),
              mid);

    StrawberryParams tilted = plain;
    tilted.shoulder_tilt = 0.1;
    EXPECT_GT(Spread(ShoulderTops(GenerateStrawberry(tilted))),
              plain_spread + tilted.shoulder_tilt * radius);

    StrawberryParams offset = plain;
    offset.tip_offset = 0.1;
    const Strawberry b = GenerateStrawberry(offset);
    EXPECT_LT(b.stem.norm(), 1e-9);
    EXPECT_NEAR((b.tip - b.stem).norm(), length, 1e-6);
    EXPECT_NEAR(std::hypot(b.tip.x(), b.tip.y()), offset.tip_offset * radius,
                0.15 * offset.tip_offset * radius);
}

// Hue in degrees of an sRGB colour (the hexcone model, written here from its definition).
double HueDeg(const Vector3d& c) {
    const double max = c.maxCoeff(), min = c.minCoeff();
    if (max == min) return 0;
    double h = max == c.x() ? (c.y() - c.z()) / (max - min)
               : max == c.y() ? 2 + (c.z() - c.x()) / (max - min)
                              : 4 + (c.x() - c.y()) / (max - min);
    return std::fmod(60 * h + 360, 360);
}

Vector3d Srgb(const Vector3f& linear) {
    return Vector3d(LinearToSrgb(static_cast<double>(linear.x())),
                    LinearToSrgb(static_cast<double>(linear.y())),
                    LinearToSrgb(static_cast<double>(linear.z())));
}

TEST(StrawberryTest, SkinColourJittersInHsvAndAchenesDarken) {
    const StrawberryParams plain = DefaultStrawberry(StrawberryShape::kConical);
    const Strawberry a = GenerateStrawberry(plain);
    StrawberryParams turned = plain;
    turned.hue_deg = 20;
    turned.value = 0.5;
    const Strawberry b = GenerateStrawberry(turned);
    ASSERT_EQ(a.body_vertex_count, b.body_vertex_count);
    std::vector<double> hue_shift, value_ratio;
    for (int i = 0; i < a.body_vertex_count; ++i) {
        EXPECT_EQ(a.fruit.positions[i], b.fruit.positions[i]);
        const Vector3d ca = Srgb(a.fruit.colors[i]), cb = Srgb(b.fruit.colors[i]);
        hue_shift.push_back(std::fmod(HueDeg(cb) - HueDeg(ca) + 540, 360) - 180);
        value_ratio.push_back(cb.maxCoeff() / ca.maxCoeff());
    }
    std::sort(hue_shift.begin(), hue_shift.end());
    std::sort(value_ratio.begin(), value_ratio.end());
    EXPECT_NEAR(hue_shift[hue_shift.size() / 2], 20, 0.5);
    EXPECT_NEAR(value_ratio[value_ratio.size() / 2], 0.5, 0.01);

    // The colour of the shell around each achene centre: with no darkening they are all alike.
    auto achene_colours = [](const Strawberry& s) {
        std::vector<Vector3f> out;
        for (const Vector3f& c : s.achene_centres) {
            int best = s.body_vertex_count;
            for (int i = s.body_vertex_count; i < static_cast<int>(s.fruit.positions.size()); ++i) {
                if ((s.fruit.positions[i] - c).squaredNorm() <
                    (s.fruit.positions[best] - c).squaredNorm()) {
                    best = i;
                }
            }
            out.push_back(s.fruit.colors[best]);
        }
        return out;
    };
    StrawberryParams bright = plain;
    bright.achene_darkening = 0;
    const std::vector<Vector3f> yellow = achene_colours(GenerateStrawberry(bright));
    const std::vector<Vector3f> varied = achene_colours(a);
    ASSERT_EQ(yellow.size(), varied.size());
    int darker = 0;
    for (size_t i = 0; i < yellow.size(); ++i) {
        EXPECT_EQ(yellow[i], yellow.front());
        darker += varied[i].sum() < yellow[i].sum() - 1e-3f;
    }
    EXPECT_GT(darker, static_cast<int>(0.9 * varied.size()));
}

TEST(StrawberryTest, LengthAndWidthWithinTwoPercent) {
    for (const StrawberryParams& p : AllBerries()) {
        SCOPED_TRACE(Describe(p));
        const Strawberry b = GenerateStrawberry(p);
        const Vector3d axis = (b.tip - b.stem).cast<double>();
        EXPECT_NEAR(axis.norm(), Length(p), 0.02 * Length(p));
        EXPECT_NEAR(CaliperWidth(b.fruit, b.body_vertex_count, axis.normalized()), p.width_m,
                    0.02 * p.width_m);
    }
}

TEST(StrawberryTest, AcheneCountAndPlacement) {
    for (int count : {0, 1, 20, 220, 500}) {
        StrawberryParams p = DefaultStrawberry(StrawberryShape::kConical);
        p.achene_count = count;
        const Strawberry b = GenerateStrawberry(p);
        ASSERT_EQ(static_cast<int>(b.achene_centres.size()), count);
        EXPECT_EQ(ConnectedComponents(b.fruit), 1 + count + p.sepal_count);
        const double length = Length(p);
        double top = -1.0;
        for (int i = 0; i < b.body_vertex_count; ++i) {
            top = std::max(top, static_cast<double>(b.fruit.positions[i].z()));
        }
        for (const Vector3f& c : b.achene_centres) {
            // None in the neck band below the shoulder top, none on the apex.
            EXPECT_LT(c.z(), top - 0.9 * p.neck_band * length);
            EXPECT_GT((c - b.tip).norm(), 0.01 * length);
            // On the skin: within a millimetre of some body vertex.
            double nearest = 1.0;
            for (int i = 0; i < b.body_vertex_count; ++i) {
                nearest = std::min(nearest, static_cast<double>((b.fruit.positions[i] - c).norm()));
            }
            EXPECT_LT(nearest, 1e-3 + 0.5 * p.width_m / 36.0);
        }
    }
}

TEST(StrawberryTest, AchenesSpreadEvenlyBySurfaceArea) {
    StrawberryParams p = DefaultStrawberry(StrawberryShape::kGlobose);
    p.achene_count = 400;
    p.ellipticity = 0.0;
    p.lobe_amplitude = 0.0;
    p.noise_amplitude = 0.0;
    const Strawberry b = GenerateStrawberry(p);
    // Nearest-neighbour distances of an even spread stay within a narrow band around the mean.
    std::vector<double> nn;
    for (size_t i = 0; i < b.achene_centres.size(); ++i) {
        double best = 1.0;
        for (size_t j = 0; j < b.achene_centres.size(); ++j) {
            if (i != j) {
                best = std::min(best, double((b.achene_centres[i] - b.achene_centres[j]).norm()));
            }
        }
        nn.push_back(best);
    }
    const double mean = std::accumulate(nn.begin(), nn.end(), 0.0) / nn.size();
    int close = 0;
    for (double d : nn) close += d < 0.4 * mean;
    EXPECT_LT(close, 0.02 * nn.size());
}

TEST(StrawberryTest, DeterministicForASeedAndDifferentForAnother) {
    StrawberryParams p = DefaultStrawberry(StrawberryShape::kCordate);
    p.seed = 42;
    const Strawberry a = GenerateStrawberry(p);
    const Strawberry b = GenerateStrawberry(p);
    ASSERT_EQ(a.fruit.positions.size(), b.fruit.positions.size());
    for (size_t i = 0; i < a.fruit.positions.size(); ++i) {
        ASSERT_EQ(a.fruit.positions[i], b.fruit.positions[i]) << i;
        ASSERT_EQ(a.fruit.colors[i], b.fruit.colors[i]) << i;
    }
    ASSERT_EQ(a.peduncle.positions, b.peduncle.positions);
    EXPECT_EQ(a.tip, b.tip);

    p.seed = 43;
    const Strawberry c = GenerateStrawberry(p);
    ASSERT_EQ(a.fruit.positions.size(), c.fruit.positions.size());
    double moved = 0.0;
    for (int i = 0; i < a.body_vertex_count; ++i) {
        moved = std::max(moved, double((a.fruit.positions[i] - c.fruit.positions[i]).norm()));
    }
    EXPECT_GT(moved, 1e-4);
    EXPECT_NE(a.peduncle.positions, c.peduncle.positions);
}

TEST(StrawberryTest, TriangleBudgetFollowsLod) {
    StrawberryParams p = DefaultStrawberry(StrawberryShape::kConical);
    size_t previous = 0;
    for (double lod : {0.0, 0.25, 0.5, 0.75, 1.0}) {
        p.lod = lod;
        const Strawberry b = GenerateStrawberry(p);
        const size_t n = b.fruit.TriangleCount();
        EXPECT_GT(n, previous) << "lod " << lod;
        previous = n;
        if (lod == 0.0) {
            EXPECT_GE(n, 2000u);
            EXPECT_LE(n, 8000u);
        }
        if (lod == 1.0) {
            EXPECT_GE(n, 20000u);
            EXPECT_LE(n, 40000u);
        }
    }
}

TEST(StrawberryTest, ColourRipensFromTheTipUp) {
    auto tip_and_top = [](double ripeness) {
        StrawberryParams p = DefaultStrawberry(StrawberryShape::kConical);
        p.ripeness = ripeness;
        const Strawberry b = GenerateStrawberry(p);
        // Average over the lowest and highest tenth of the body's vertices by height.
        std::vector<std::pair<float, Vector3f>> v;
        for (int i = 0; i < b.body_vertex_count; ++i) {
            v.emplace_back(b.fruit.positions[i].z(), b.fruit.colors[i]);
        }
        std::sort(v.begin(), v.end(),
                  [](const auto& x, const auto& y) { return x.first < y.first; });
        Vector3f low = Vector3f::Zero();
        Vector3f high = Vector3f::Zero();
        const size_t n = v.size() / 10;
        for (size_t i = 0; i < n; ++i) {
            low += v[i].second / n;
            high += v[v.size() - 1 - i].second / n;
        }
        return std::make_pair(low, high);
    };
    const auto [green_tip, green_top] = tip_and_top(0.0);
    EXPECT_GT(green_tip.y(), green_tip.x());  // green dominates
    EXPECT_GT(green_top.y(), green_top.x());
    const auto [turning_tip, turning_top] = tip_and_top(0.6);
    // Redder at the tip: lower green/red ratio.
    EXPECT_LT(turning_tip.y() / turning_tip.x(), turning_top.y() / turning_top.x());
    const auto [red_tip, red_top] = tip_and_top(0.85);
    EXPECT_GT(red_tip.x(), 4.0f * red_tip.y());
    for (const Vector3f& c :
         GenerateStrawberry(DefaultStrawberry(StrawberryShape::kOvoid)).fruit.colors) {
        ASSERT_GE(c.minCoeff(), 0.0f);
        ASSERT_LE(c.maxCoeff(), 1.0f);
    }
}

TEST(StrawberryTest, AttributesAndMaterials) {
    const Strawberry b = GenerateStrawberry(DefaultStrawberry(StrawberryShape::kGlobose));
    for (const Mesh* m : {&b.fruit, &b.peduncle}) {
        EXPECT_EQ(m->normals.size(), m->positions.size());
        EXPECT_EQ(m->colors.size(), m->positions.size());
        EXPECT_EQ(m->uvs.size(), m->positions.size());
        for (const Eigen::Vector2f& uv : m->uvs) {
            ASSERT_GE(uv.minCoeff(), 0.0f);
            ASSERT_LE(uv.maxCoeff(), 1.0f);
        }
    }
    EXPECT_NEAR(b.fruit.material.roughness, 0.3f, 1e-6);
    EXPECT_NEAR(b.fruit.material.specular, 0.05f, 1e-6);
}

TEST(StrawberryTest, PeduncleLeavesTheCalyxUpward) {
    StrawberryParams p = DefaultStrawberry(StrawberryShape::kConical);
    p.peduncle_length_m = 0.06;
    const Strawberry b = GenerateStrawberry(p);
    const Bounds bounds = ComputeBounds(b.peduncle);
    EXPECT_LT(bounds.min.z(), 0.0f);  // starts inside the fruit, so no gap shows at the calyx
    EXPECT_GT(bounds.max.z(), 0.5 * p.peduncle_length_m);
    EXPECT_LT(bounds.max.z(), 1.1 * p.peduncle_length_m);
    double nearest = 1.0;
    for (const Vector3f& x : b.peduncle.positions) nearest = std::min(nearest, double(x.norm()));
    EXPECT_LT(nearest, 2.0 * p.peduncle_radius_m);

    p.peduncle_length_m = 0.0;
    EXPECT_TRUE(GenerateStrawberry(p).peduncle.positions.empty());
}

TEST(StrawberryTest, SepalsSitOnTopOfTheFruit) {
    for (SepalAttitude attitude :
         {SepalAttitude::kClasping, SepalAttitude::kSpreading, SepalAttitude::kReflexed}) {
        StrawberryParams p = DefaultStrawberry(StrawberryShape::kConical);
        p.sepal_attitude = attitude;
        p.achene_count = 0;
        const Strawberry b = GenerateStrawberry(p);
        double lowest = 0.0;
        for (size_t i = b.body_vertex_count; i < b.fruit.positions.size(); ++i) {
            lowest = std::min(lowest, double(b.fruit.positions[i].z()));
        }
        // The calyx stays in the upper part of the berry whatever its attitude.
        EXPECT_GT(lowest, -0.6 * Length(p)) << SepalAttitudeName(attitude);
    }
}

TEST(StrawberryTest, WithoutCalyxTheBodyIsTheWholeFruitAndStemAndTipStay) {
    StrawberryParams p = DefaultStrawberry(StrawberryShape::kConical);
    p.achene_count = 0;
    const Strawberry with = GenerateStrawberry(p);
    p.calyx = false;
    const Strawberry bare = GenerateStrawberry(p);
    // With no achenes, the body is everything but the sepals.
    EXPECT_GT(with.fruit.positions.size(), with.body_vertex_count);
    EXPECT_EQ(bare.fruit.positions.size(), bare.body_vertex_count);
    EXPECT_EQ(bare.body_vertex_count, with.body_vertex_count);
    EXPECT_EQ(bare.stem, with.stem);
    EXPECT_EQ(bare.tip, with.tip);
}

void ExpectBadInput(StrawberryParams p, const std::string& expected) {
    try {
        GenerateStrawberry(p);
        ADD_FAILURE() << "no error for " << expected;
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), Error::Kind::kBadInput);
        EXPECT_EQ(std::string(e.what()), expected);
    }
}

TEST(StrawberryTest, BadParamsThrowWithClearMessages) {
    const StrawberryParams ok = DefaultStrawberry(StrawberryShape::kConical);
    StrawberryParams p = ok;
    p.width_m = 0.0;
    ExpectBadInput(p, "strawberry: width_m = 0 is outside its valid range (0, 0.2]");
    p.width_m = 0.25;
    ExpectBadInput(p, "strawberry: width_m = 0.25 is outside its valid range (0, 0.2]");
    p.width_m = std::numeric_limits<double>::quiet_NaN();
    ExpectBadInput(p, "strawberry: width_m = NaN is outside its valid range (0, 0.2]");
    p = ok;
    p.sepal_count = 4;
    ExpectBadInput(p, "strawberry: sepal_count = 4 is outside its valid range [5, 12]");
    p.sepal_count = 13;
    ExpectBadInput(p, "strawberry: sepal_count = 13 is outside its valid range [5, 12]");
    p = ok;
    p.ripeness = 1.5;
    ExpectBadInput(p, "strawberry: ripeness = 1.5 is outside its valid range [0, 1]");
    p = ok;
    p.lod = -0.1;
    ExpectBadInput(p, "strawberry: lod = -0.1 is outside its valid range [0, 1]");
    p = ok;
    p.achene_count = -1;
    ExpectBadInput(p, "strawberry: achene_count = -1 is outside its valid range [0, 1000]");
    p = ok;
    p.bend = std::numeric_limits<double>::infinity();
    ExpectBadInput(p, "strawberry: bend = inf is outside its valid range [-0.3, 0.3]");
    p = ok;
    p.sepal_attitude = static_cast<SepalAttitude>(7);
    ExpectBadInput(p, "strawberry: unknown sepal_attitude");
    p = ok;
    p.shape = static_cast<StrawberryShape>(42);
    ExpectBadInput(p, "strawberry: unknown shape");
    p = ok;
    p.notch = 0.2;
    ExpectBadInput(p, "strawberry: notch = 0.2 is outside its valid range [0, 0.1]");
    p = ok;
    p.tip_offset = -0.01;
    ExpectBadInput(p, "strawberry: tip_offset = -0.01 is outside its valid range [0, 0.1]");
}

}  // namespace
}  // namespace berrysynth::scene

#include "renderer/active_stereo.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>
#include <unordered_map>

#include "scene/error.h"
#include "scene/rng.h"

namespace berrysynth::renderer {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180;

// Salts: the dot pattern (from the pattern seed) and the IR noise (from the frame's seed).
constexpr uint64_t kPatternSalt = 0x4952444f54533031ULL;  // "IRDOTS01"
constexpr uint64_t kIrNoiseSalt = 0x49524e4f49534531ULL;  // "IRNOISE1"
constexpr uint64_t kSpeckleSalt = 0x5350454b4c453031ULL;  // "SPEKLE01"

// The slide's pixel pitch and a dot's angular size (Gaussian sigma). The D4xx dot's size was
// not found; 0.1° is about 0.7 px of a D435 640x480 stream, so that a dot covers a pixel or two
// as in the white paper's IR images (our choice, UNVERIFIED).
constexpr double kSlidePitchDeg = 0.05;
constexpr double kDotSigmaDeg = 0.1;

// The auto exposure's target: the left image's 98th percentile of what it sees (surfaces only)
// at this level, so that sunlit leaves and the dots on near surfaces do not clip (our choice;
// the D4's AE set point is a firmware setting we did not find).
constexpr double kIrTargetDn = 220;
constexpr double kIrTargetQuantile = 0.98;

// Typical NIR (~850 nm) diffuse reflectances, UNVERIFIED for strawberry cultivars: green
// leaves reflect 0.4-0.6 beyond the red edge (the NIR plateau of vegetation, e.g. Gates et al.
// 1965, "Spectral properties of plants", Applied Optics 4(1)); ripe red fruit lose their red
// pigment's absorption there and reflect about as much (our reading of the strawberry spectra
// of Liu et al. 2014, PLoS ONE 9(2) e87818, which measured 405-970 nm); white petals more.
constexpr double kLeafIr = 0.5, kFruitIr = 0.45, kFlowerIr = 0.6;

// Subpixel refinement of StereoSGBM's disparity. SGBM's parabola through three aggregated
// costs locks to whole pixels: on a fronto-parallel wall (one disparity everywhere) its RMS
// followed the distance of that disparity from an integer (0.47-3.4 times Intel's 0.08 px at
// 0.3-2 m, tests/renderer/active_stereo_validation.cpp), a term Intel's formula lacks. Per
// matched pixel, d = n + f (n SGBM's disparity rounded) minimises the SSD over the matching
// window between the left image at +f/2 and the right one at -n - f/2, both interpolated
// linearly (each shifted by half: both are blurred alike at every fraction). The SSD is then
// quadratic in f on either side of 0, so each side's minimum is closed form (no iteration); a
// pixel keeps SGBM's value where the minimum lies more than 1 px from it. The images are blurred first
// (kRefineBlurPx): the dots are about 0.7 px (sigma) and some 9 px apart, and linear
// interpolation of such sharp, sparse texture errs with the fraction; the blur took the wall's
// RMS from 0.54-0.78 to 0.35-0.46 times Intel's and removed its dependence on the fraction
// (measured 2026-12-21). It costs about a quarter of StereoSGBM's time (docs/performance.md).
constexpr double kRefineBlurPx = 1.0;

// CV_32F disparity where `disparity16` (StereoSGBM's, 1/16 px) is at least min_disparity16.
cv::Mat RefineDisparity(const cv::Mat& left8, const cv::Mat& right8, const cv::Mat& disparity16, int min_disparity16, int block) {
    cv::Mat left, right;
    left8.convertTo(left, CV_32F);
    right8.convertTo(right, CV_32F);
    cv::GaussianBlur(left, left, cv::Size(), kRefineBlurPx, kRefineBlurPx, cv::BORDER_REPLICATE);
    cv::GaussianBlur(right, right, cv::Size(), kRefineBlurPx, kRefineBlurPx, cv::BORDER_REPLICATE);
    const int rows = left.rows, cols = left.cols, h = block / 2;
    cv::Mat out(rows, cols, CV_32F, cv::Scalar(0));
    // A row's pixels in order, each window's sums from its left neighbour's where both are whole
    // and share n; rows on OpenCV's threads.
    cv::parallel_for_(cv::Range(0, rows), [&](const cv::Range& range) {
        for (int y = range.start; y < range.end; ++y) {
            const short* d16 = disparity16.ptr<short>(y);
            float* o = out.ptr<float>(y);
            const int y0 = std::max(0, y - h), y1 = std::min(rows - 1, y + h);
            // e = E - f/2 q with E = r(u - n) - l(u), q the sum of the two samples' steps:
            // towards u - n - 1 and u + 1 for f >= 0 (q+), u - n + 1 and u - 1 for f < 0 (q-).
            // The window's sums of E q+, q+ q+, E q-, q- q-, and one column's added with `sign`.
            double sums[4] = {0, 0, 0, 0};
            const auto add_column = [&](int u, int n, double sign) {
                float c[4] = {0, 0, 0, 0};
                for (int v = y0; v <= y1; ++v) {
                    const float* l = left.ptr<float>(v);
                    const float* r = right.ptr<float>(v) - n;
                    const float e = r[u] - l[u];
                    const float q_pos = (r[u] - r[u - 1]) + (l[u + 1] - l[u]), q_neg = (r[u + 1] - r[u]) + (l[u] - l[u - 1]);
                    c[0] += e * q_pos;
                    c[1] += q_pos * q_pos;
                    c[2] += e * q_neg;
                    c[3] += q_neg * q_neg;
                }
                for (int k = 0; k < 4; ++k) sums[k] += sign * c[k];
            };
            int whole_n = -1;  // n of the left neighbour's window where it was whole, else -1
            for (int x = 0; x < cols; ++x) {
                const int previous_n = whole_n;
                whole_n = -1;
                if (d16[x] < min_disparity16) continue;
                const float start = d16[x] / 16.0f;
                const int n = (d16[x] + 8) >> 4;
                // The window's columns whose samples both images hold.
                const int x0 = std::max({x - h, n + 1, 1}), x1 = std::min(x + h, cols - 2);
                o[x] = start;
                if (x0 > x1) continue;
                const bool whole = x0 == x - h && x1 == x + h;
                if (whole && previous_n == n) {
                    add_column(x + h, n, 1);
                    add_column(x - h - 1, n, -1);
                } else {
                    std::fill(std::begin(sums), std::end(sums), 0.0);
                    for (int u = x0; u <= x1; ++u) add_column(u, n, 1);
                }
                if (whole) whole_n = n;
                const double eq_pos = sums[0], qq_pos = sums[1], eq_neg = sums[2], qq_neg = sums[3];
                // Each side's least squares f; where both hold one, the one with the smaller SSD
                // (the larger (E.q)^2 / q.q); where neither does, the kink at f = 0.
                const double f_pos = qq_pos > 0 ? 2 * eq_pos / qq_pos : -1, f_neg = qq_neg > 0 ? 2 * eq_neg / qq_neg : 1;
                double f = 0;
                if (f_pos >= 0 && (f_neg >= 0 || eq_pos * eq_pos * qq_neg >= eq_neg * eq_neg * qq_pos)) {
                    f = f_pos;
                } else if (f_neg < 0) {
                    f = f_neg;
                }
                if (std::abs(n + f - start) <= 1) o[x] = static_cast<float>(n + f);
            }
        }
    });
    return out;
}

double Luminance(const Eigen::Vector3f& rgb) { return 0.2126 * rgb.x() + 0.7152 * rgb.y() + 0.0722 * rgb.z(); }

}  // namespace

DotPattern MakeDotPattern(const scene::RealSenseCamera& camera, int64_t pattern_seed) {
    DotPattern p;
    p.hfov_deg = camera.projector_hfov_deg;
    p.vfov_deg = camera.projector_vfov_deg;
    p.dots = camera.projector_dots;
    p.seed = pattern_seed;
    const double tx = std::tan(0.5 * p.hfov_deg * kDegree), ty = std::tan(0.5 * p.vfov_deg * kDegree);
    const int w = static_cast<int>(std::ceil(p.hfov_deg / kSlidePitchDeg));
    const int h = static_cast<int>(std::ceil(p.vfov_deg / kSlidePitchDeg));
    p.fx = 0.5 * w / tx, p.fy = 0.5 * h / ty;
    p.cx = 0.5 * w - 0.5, p.cy = 0.5 * h - 0.5;
    p.slide = cv::Mat::zeros(h, w, CV_32F);
    // One dot per cell of a grid with the field's aspect (jittered within its cell): a
    // diffractive element's pattern is pseudo-random but evenly spread, never clumped.
    const int nx = std::max(1, static_cast<int>(std::lround(std::sqrt(p.dots * tx / ty))));
    const int ny = std::max(1, static_cast<int>(std::lround(static_cast<double>(p.dots) / nx)));
    const double sigma = kDotSigmaDeg * kDegree * p.fx;  // slide pixels near the centre
    const int radius = static_cast<int>(std::ceil(3 * sigma));
    scene::Rng rng(scene::SplitMix64(static_cast<uint64_t>(pattern_seed) ^ kPatternSalt));
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
            const double u = (i + rng.Uniform()) / nx * w - 0.5, v = (j + rng.Uniform()) / ny * h - 0.5;
            const double strength = 0.6 + 0.4 * rng.Uniform();
            const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
            for (int y = std::max(0, y0 - radius); y <= std::min(h - 1, y0 + radius); ++y) {
                float* row = p.slide.ptr<float>(y);
                for (int x = std::max(0, x0 - radius); x <= std::min(w - 1, x0 + radius); ++x) {
                    const double r2 = (x - u) * (x - u) + (y - v) * (y - v);
                    row[x] += static_cast<float>(strength * std::exp(-0.5 * r2 / (sigma * sigma)));
                }
            }
        }
    }
    return p;
}

double IrReflectance(const scene::Instance& inst) {
    switch (inst.category) {
        case scene::Category::kFruit: return kFruitIr;
        case scene::Category::kPlant:
        case scene::Category::kPeduncle: return kLeafIr;
        case scene::Category::kFlower: return kFlowerIr;
        case scene::Category::kGround:
        case scene::Category::kOther: break;
    }
    Eigen::Vector3f albedo = Eigen::Vector3f::Zero();
    if (inst.material.color) {
        albedo = *inst.material.color;
    } else {
        const std::vector<Eigen::Vector3f>& colors = inst.asset->mesh.colors;
        for (const Eigen::Vector3f& c : colors) albedo += c;
        if (!colors.empty()) albedo /= static_cast<float>(colors.size());
    }
    return std::clamp(Luminance(albedo.cwiseProduct(inst.material.tint)), 0.0, 1.0);
}

// Standard normals from `rng` in turn, two from each Rng::NormalPair.
class PairedNormals {
public:
    explicit PairedNormals(scene::Rng& rng) : rng_(rng) {}
    double Next() {
        if (has_spare_) {
            has_spare_ = false;
            return spare_;
        }
        const auto [first, second] = rng_.NormalPair();
        spare_ = second;
        has_spare_ = true;
        return first;
    }

private:
    scene::Rng& rng_;
    double spare_ = 0;
    bool has_spare_ = false;
};

cv::Mat ShadeIr(const IrSurface& s, const scene::FrameDescription& frame, const Emitter& emitter,
                const DotPattern& pattern, const std::vector<double>& reflectance, double speckle_contrast,
                uint64_t seed, int imager) {
    const uint64_t speckle_base = scene::SplitMix64(seed ^ kSpeckleSalt);
    const scene::CameraIntrinsics& k = frame.camera;
    BERRYSYNTH_CHECK(!frame.lights.empty() && !frame.lights[0].directional && frame.lights[0].shadows);
    BERRYSYNTH_CHECK(reflectance.size() == frame.instances.size());
    const Eigen::Isometry3d camera_from_world = frame.world_from_camera.inverse();
    // Per instance: its IR reflectance and the lighting pass's specular parameters.
    struct Surface {
        float rho, f0, a2, k;
    };
    std::unordered_map<uint16_t, Surface> by_id;
    for (size_t i = 0; i < frame.instances.size(); ++i) {
        const scene::Instance& inst = frame.instances[i];
        const scene::Material& m = inst.asset->mesh.material;
        const float roughness = inst.material.roughness.value_or(m.roughness);
        const float a = std::max(roughness * roughness, 1e-3f);
        by_id[inst.instance_id] = {static_cast<float>(reflectance[i]), inst.material.specular.value_or(m.specular), a * a,
                                   (roughness + 1) * (roughness + 1) / 8};
    }
    // The frame's lights after the emitter, in the imager's frame, NIR taken as their visible
    // luminance (daylight carries about as much at 850 nm; our choice), with their shadow masks.
    struct Light {
        bool directional;
        Eigen::Vector3f vector;  // towards the light, or its position
        float e;
        const cv::Mat* lit;
    };
    std::vector<Light> lights;
    size_t mask = 1;
    for (size_t i = 1; i < std::min<size_t>(frame.lights.size(), scene::kMaxLights); ++i) {
        const scene::Light& l = frame.lights[i];
        const Eigen::Vector3f v = l.directional
                                      ? Eigen::Vector3f((camera_from_world.linear() * -l.direction_world.normalized()).cast<float>())
                                      : Eigen::Vector3f((camera_from_world * l.position_world).cast<float>());
        lights.push_back({l.directional, v, static_cast<float>(Luminance(l.radiance)), l.shadows ? &s.lit[mask++] : nullptr});
    }
    const Eigen::Vector3f up = (camera_from_world.linear() * Eigen::Vector3d::UnitZ()).cast<float>();
    const float sky = static_cast<float>(Luminance(frame.ambient_sky)), ground = static_cast<float>(Luminance(frame.ambient_ground));
    const Eigen::Vector3f e_pos = emitter.position.cast<float>();
    const Eigen::Matrix3f emitter_from_imager = emitter.imager_from_emitter.transpose().cast<float>();
    const float power = static_cast<float>(emitter.power);

    cv::Mat out(k.height, k.width, CV_32F, cv::Scalar(0));
    const cv::Mat& emitter_lit = s.lit[0];
    for (int y = 0; y < k.height; ++y) {
        scene::Rng rng(scene::SplitMix64(speckle_base ^ (static_cast<uint64_t>(imager) << 32 | static_cast<uint64_t>(y))));
        PairedNormals normal(rng);
        const float* z_row = s.depth_m.ptr<float>(y);
        const uint16_t* id_row = s.instance_ids.ptr<uint16_t>(y);
        const cv::Vec3f* n_row = s.normals.ptr<cv::Vec3f>(y);
        float* o = out.ptr<float>(y);
        for (int x = 0; x < k.width; ++x) {
            // Laser speckle: the imagers, 50 mm apart, see independent grain, so the two images of
            // a dot differ, which is what limits a real matcher's subpixel precision. Without it
            // this one is 2.5 times more precise than Intel's Z^2 0.08 / (f B) on a textureless
            // wall; speckle_contrast 0.2 (chosen among 0, 0.2, 0.4, 0.6 on that test) brings the
            // RMS to 0.94-1.12 of it at 0.3-2 m (0.91-1.05 with Rng::Normal's draws). Gaussian rather than the gamma statistics of
            // partially developed speckle, and grain per pixel: our simplifications. Drawn for
            // every pixel, so that the streams stay aligned whatever the scene.
            const float grain = static_cast<float>(std::max(0.0, 1 + speckle_contrast * normal.Next()));
            const float z = z_row[x];
            if (!(z > 0)) continue;
            const Surface& m = by_id.at(id_row[x]);
            const Eigen::Vector3f p(z * static_cast<float>((x - k.cx) / k.fx), z * static_cast<float>((y - k.cy) / k.fy), z);
            const Eigen::Vector3f n(n_row[x][0], n_row[x][1], n_row[x][2]);
            const Eigen::Vector3f v = -p.normalized();
            const float ndv = std::max(n.dot(v), 1e-4f);
            float c = m.rho * (ground + (sky - ground) * (0.5f + 0.5f * n.dot(up)));
            // The lighting pass's BRDF for one light of irradiance e (normal to it) from l.
            const auto shade = [&](const Eigen::Vector3f& l, float e) {
                const float ndl = n.dot(l);
                if (ndl <= 0) return 0.0f;
                const Eigen::Vector3f h = (l + v).normalized();
                const float ndh = std::max(n.dot(h), 0.0f);
                const float dd = ndh * ndh * (m.a2 - 1) + 1;
                const float ggx = m.a2 / (static_cast<float>(kPi) * dd * dd);
                const float vis = 1 / ((ndl * (1 - m.k) + m.k) * (ndv * (1 - m.k) + m.k) * 4);
                const float t = 1 - std::max(h.dot(v), 0.0f), t2 = t * t;
                const float fresnel = m.f0 + (1 - m.f0) * t2 * t2 * t;
                return e * ndl * (m.rho * (1 - m.f0) + static_cast<float>(kPi) * ggx * vis * fresnel);
            };
            for (const Light& l : lights) {
                if (l.lit && l.lit->at<uint8_t>(y, x) == 0) continue;
                if (l.directional) {
                    c += shade(l.vector, l.e);
                } else {
                    const Eigen::Vector3f d = l.vector - p;
                    const float r2 = std::max(d.squaredNorm(), 1e-6f);
                    c += shade(d / std::sqrt(r2), l.e / r2);
                }
            }
            if (emitter_lit.at<uint8_t>(y, x) != 0) {
                const Eigen::Vector3f d = e_pos - p;  // towards the emitter
                const Eigen::Vector3f q = emitter_from_imager * -d;  // the point, emitter frame
                if (q.z() > 0) {
                    const float u = static_cast<float>(pattern.fx) * q.x() / q.z() + static_cast<float>(pattern.cx);
                    const float w = static_cast<float>(pattern.fy) * q.y() / q.z() + static_cast<float>(pattern.cy);
                    if (u >= 0 && w >= 0 && u < pattern.slide.cols - 1 && w < pattern.slide.rows - 1) {
                        const int u0 = static_cast<int>(u), w0 = static_cast<int>(w);
                        const float fu = u - u0, fw = w - w0;
                        const float* r0 = pattern.slide.ptr<float>(w0);
                        const float* r1 = pattern.slide.ptr<float>(w0 + 1);
                        const float dot = (1 - fw) * ((1 - fu) * r0[u0] + fu * r0[u0 + 1]) + fw * ((1 - fu) * r1[u0] + fu * r1[u0 + 1]);
                        const float r2 = std::max(d.squaredNorm(), 1e-6f);
                        if (dot > 0) c += shade(d / std::sqrt(r2), power * dot / r2) * grain;
                    }
                }
            }
            o[x] = c;
        }
    }
    return out;
}

double IrExposureGain(const cv::Mat& left, const scene::StereoModel& model) {
    BERRYSYNTH_CHECK(left.type() == CV_32F && left.isContinuous());
    std::vector<float> lit;
    std::copy_if(left.begin<float>(), left.end<float>(), std::back_inserter(lit), [](float v) { return v > 0; });
    if (lit.empty()) return model.ir_exposure;
    const auto at = lit.begin() + static_cast<std::ptrdiff_t>(kIrTargetQuantile * (lit.size() - 1));
    std::nth_element(lit.begin(), at, lit.end());
    return kIrTargetDn / *at * model.ir_exposure;
}

cv::Mat ExposeIr(const cv::Mat& radiance, double gain, const scene::StereoModel& model, uint64_t seed, int imager) {
    BERRYSYNTH_CHECK(radiance.type() == CV_32F);
    const uint64_t base = scene::SplitMix64(seed ^ kIrNoiseSalt);
    const double full_well = model.ir_full_well_e, read2 = model.ir_read_noise_e * model.ir_read_noise_e;
    cv::Mat image(radiance.size(), CV_8U);
    for (int y = 0; y < radiance.rows; ++y) {
        scene::Rng rng(scene::SplitMix64(base ^ (static_cast<uint64_t>(imager) << 32 | static_cast<uint64_t>(y))));
        PairedNormals normal(rng);
        const float* r = radiance.ptr<float>(y);
        uint8_t* o = image.ptr<uint8_t>(y);
        for (int x = 0; x < radiance.cols; ++x) {
            double dn = std::min(255.0, gain * r[x]);  // the pixel's well is full at 255
            const double noise = normal.Next();  // drawn for every pixel: streams stay aligned
            if (full_well > 0) dn += std::sqrt(dn / 255 * full_well + read2) * noise * 255 / full_well;
            o[x] = static_cast<uint8_t>(std::clamp(std::lround(dn), 0L, 255L));
        }
    }
    return image;
}

StereoDepthResult MatchIrPair(const IrPair& ir, const StereoDepthParams& p) {
    BERRYSYNTH_CHECK(ir.left.type() == CV_8U && ir.right.type() == CV_8U && ir.left.size() == ir.right.size());
    const int rows = ir.left.rows, cols = ir.left.cols;
    const int shift = static_cast<int>(std::lround(p.disparity_shift_px));
    // StereoSGBM searches a multiple of 16 disparities: the D4's 126 rounded up, the two extra
    // refused below (Min-Z).
    const int search = (p.disparity_search_px + 15) / 16 * 16;
    const int block = std::max(1, static_cast<int>(std::lround(p.block_size_px))) | 1;
    // StereoSGBM leaves its left `shift + search` columns unmatched; padding both images by as
    // many black columns lets every pixel whose match lies in the right image be matched, as the
    // D4 does (its band grows with the disparity, not with the search range).
    const int pad = shift + search;
    cv::Mat left, right;
    cv::copyMakeBorder(ir.left, left, 0, 0, pad, 0, cv::BORDER_CONSTANT, 0);
    cv::copyMakeBorder(ir.right, right, 0, 0, pad, 0, cv::BORDER_CONSTANT, 0);
    // P1, P2: OpenCV's suggested smoothness penalties for a one-channel image.
    const cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(
        shift, search, block, 8 * block * block, 32 * block * block, std::max(1, static_cast<int>(std::lround(p.lr_agree_threshold))),
        63, static_cast<int>(std::lround(p.second_peak_threshold)), 0, 0, cv::StereoSGBM::MODE_SGBM_3WAY);
    cv::Mat disparity16;
    sgbm->compute(left, right, disparity16);
    disparity16 = disparity16.colRange(pad, pad + cols);
    const cv::Mat disparity = RefineDisparity(ir.left, ir.right, disparity16, shift * 16, block);

    // Texture: pixels of the window whose step to their left neighbour exceeds the difference
    // threshold; a window with fewer than the count threshold has too little texture to trust.
    cv::Mat step;
    cv::Mat shifted;
    cv::copyMakeBorder(ir.left.colRange(0, cols - 1), shifted, 0, 0, 1, 0, cv::BORDER_REPLICATE);
    cv::absdiff(ir.left, shifted, step);
    cv::Mat textured = step > p.texture_difference_threshold;
    cv::Mat texture_count;
    cv::boxFilter(textured / 255, texture_count, CV_32F, cv::Size(block, block), cv::Point(-1, -1), false);

    StereoDepthResult out;
    out.depth_m = cv::Mat(rows, cols, CV_32F, cv::Scalar(0));
    out.reason = cv::Mat(rows, cols, CV_8U, cv::Scalar(0));
    // Score: each pixel's absolute difference to its match, averaged over the window below.
    cv::Mat difference(rows, cols, CV_32F, cv::Scalar(255));
    for (int y = 0; y < rows; ++y) {
        const short* d = disparity16.ptr<short>(y);
        const uint8_t* l = ir.left.ptr<uint8_t>(y);
        const uint8_t* r = ir.right.ptr<uint8_t>(y);
        float* o = difference.ptr<float>(y);
        for (int x = 0; x < cols; ++x) {
            if (d[x] < shift * 16) continue;
            const int xr = x - (d[x] + 8) / 16;
            if (xr >= 0) o[x] = static_cast<float>(std::abs(l[x] - r[xr]));
        }
    }
    cv::Mat score;
    cv::blur(difference, score, cv::Size(block, block));

    const double fb = p.fx_px * p.baseline_m;
    const double d_max = p.disparity_shift_px + p.disparity_search_px;
    for (int y = 0; y < rows; ++y) {
        const short* d16 = disparity16.ptr<short>(y);
        const float* refined = disparity.ptr<float>(y);
        const float* count = texture_count.ptr<float>(y);
        const float* sc = score.ptr<float>(y);
        float* o = out.depth_m.ptr<float>(y);
        uint8_t* why = out.reason.ptr<uint8_t>(y);
        for (int x = 0; x < cols; ++x) {
            const auto invalid = [&](DepthInvalid r) { why[x] = static_cast<uint8_t>(r); };
            if (d16[x] < shift * 16) {
                invalid(DepthInvalid::kNoMatch);  // no unique match, or the left-right check
                continue;
            }
            const double d = refined[x];
            if (p.invalid_band && x - d < 0) {
                invalid(DepthInvalid::kBand);
                continue;
            }
            if (count[x] < p.texture_count_threshold) {
                invalid(DepthInvalid::kTexture);
                continue;
            }
            if (sc[x] > p.score_threshold) {
                invalid(DepthInvalid::kScore);
                continue;
            }
            if (d > d_max) {
                invalid(DepthInvalid::kTooNear);
                continue;
            }
            if (d <= 0 || fb / d > p.max_range_m) {
                invalid(DepthInvalid::kTooFar);
                continue;
            }
            o[x] = static_cast<float>(fb / d);
        }
    }
    return out;
}

}  // namespace berrysynth::renderer

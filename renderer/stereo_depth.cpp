#include "renderer/stereo_depth.h"

#include <algorithm>
#include <cmath>

#include "scene/error.h"
#include "scene/rng.h"

namespace berrysynth::renderer {
namespace {

// Salts the frame seed so that the model's streams never coincide with the sampler's.
constexpr uint64_t kStereoSalt = 0x5354455245304431ULL;  // "STERE0D1"

StereoDepthResult Ideal(const cv::Mat& left_depth_m) {
    StereoDepthResult out;
    out.depth_m = left_depth_m.clone();
    out.reason = cv::Mat(left_depth_m.size(), CV_8U, cv::Scalar(0));
    for (int y = 0; y < left_depth_m.rows; ++y) {
        const float* z = left_depth_m.ptr<float>(y);
        uint8_t* r = out.reason.ptr<uint8_t>(y);
        for (int x = 0; x < left_depth_m.cols; ++x) {
            if (!(z[x] > 0)) r[x] = static_cast<uint8_t>(DepthInvalid::kNoSurface);
        }
    }
    return out;
}

// Disparity of an ideal depth; "no surface" is infinitely far, disparity 0.
cv::Mat Disparity(const cv::Mat& depth_m, double fb) {
    cv::Mat d(depth_m.size(), CV_32F);
    for (int y = 0; y < depth_m.rows; ++y) {
        const float* z = depth_m.ptr<float>(y);
        float* o = d.ptr<float>(y);
        for (int x = 0; x < depth_m.cols; ++x) o[x] = z[x] > 0 ? static_cast<float>(fb / z[x]) : 0;
    }
    return d;
}

// The right image's column whose centre is nearest to x (both the forward map and the test use it,
// so that a pixel always finds its own landing column).
int NearestColumn(double x) { return static_cast<int>(std::floor(x + 0.5)); }

// The right imager's disparity, mapped forward from the left's (0 = nothing seen): on a rectified
// pair the left pixel x of disparity d is seen at x - d in the right image, on the same row. Each
// left pixel lands on the right column nearest to x - d; two neighbours on one surface (disparity
// within 1 px) also cover the columns whose centres lie between their landing points, linearly
// interpolated; a column keeps the largest disparity (the nearest surface).
cv::Mat RightDisparity(const cv::Mat& disparity) {
    const int cols = disparity.cols;
    cv::Mat right(disparity.size(), CV_32F, cv::Scalar(0));
    for (int y = 0; y < disparity.rows; ++y) {
        const float* d = disparity.ptr<float>(y);
        float* r = right.ptr<float>(y);
        const auto keep = [&](int c, float value) {
            if (c >= 0 && c < cols) r[c] = std::max(r[c], value);
        };
        for (int x = 0; x < cols; ++x) {
            if (!(d[x] > 0)) continue;
            const double c0 = x - d[x];
            keep(NearestColumn(c0), d[x]);
            if (x + 1 == cols || !(d[x + 1] > 0) || std::abs(d[x + 1] - d[x]) >= 1) continue;
            const double c1 = x + 1 - d[x + 1];
            const int first = std::max(0, static_cast<int>(std::ceil(std::min(c0, c1))));
            const int last = std::min(cols - 1, static_cast<int>(std::floor(std::max(c0, c1))));
            for (int c = first; c <= last; ++c) {
                keep(c, static_cast<float>(d[x] + (c - c0) / (c1 - c0) * (d[x + 1] - d[x])));
            }
        }
    }
    return right;
}

}  // namespace

StereoDepthParams StereoDepthParams::Off() {
    StereoDepthParams p;
    p.enabled = false;
    return p;
}

StereoDepthParams StereoDepthParams::ForRealSense(const scene::RealSenseCamera& camera,
                                                  const scene::CameraIntrinsics& depth_stream) {
    StereoDepthParams p;
    p.fx_px = depth_stream.fx;
    p.baseline_m = camera.baseline_m;
    p.disparity_search_px = camera.disparity_search_px;
    p.max_range_m = camera.max_range_m;
    return p;
}

StereoDepthParams StereoDepthParams::ForFrame(const scene::FrameDescription::StereoDepth& stereo) {
    StereoDepthParams p = ForRealSense(stereo.camera, stereo.stream);
    static_cast<scene::StereoModel&>(p) = stereo.model;
    return p;
}

StereoDepthResult ApplyStereoDepthModel(const StereoDepthInput& in, const StereoDepthParams& p,
                                        uint64_t seed) {
    BERRYSYNTH_CHECK(in.left_depth_m.type() == CV_32F && !in.left_depth_m.empty());
    if (!p.enabled) return Ideal(in.left_depth_m);
    BERRYSYNTH_CHECK(p.fx_px > 0 && p.baseline_m > 0 && p.disparity_search_px > 0);
    const int rows = in.left_depth_m.rows, cols = in.left_depth_m.cols;
    const bool has_color = !in.color_bgr.empty();
    if (has_color) {
        BERRYSYNTH_CHECK(in.color_bgr.type() == CV_8UC3 &&
                         in.color_bgr.size() == in.left_depth_m.size());
    }
    const double fb = p.fx_px * p.baseline_m;
    const cv::Mat disparity = Disparity(in.left_depth_m, fb);
    const cv::Mat right_disparity = p.occlusion ? RightDisparity(disparity) : cv::Mat();
    const double d_max = p.disparity_shift_px + p.disparity_search_px;
    const uint64_t base = scene::SplitMix64(seed ^ kStereoSalt);

    StereoDepthResult out;
    out.depth_m = cv::Mat(rows, cols, CV_32F, cv::Scalar(0));
    out.reason = cv::Mat(rows, cols, CV_8U, cv::Scalar(0));
    for (int y = 0; y < rows; ++y) {
        const float* z_row = in.left_depth_m.ptr<float>(y);
        const float* d_row = disparity.ptr<float>(y);
        float* o = out.depth_m.ptr<float>(y);
        uint8_t* why = out.reason.ptr<uint8_t>(y);
        for (int x = 0; x < cols; ++x) {
            const auto invalid = [&](DepthInvalid r) { why[x] = static_cast<uint8_t>(r); };

            const float z = z_row[x];
            if (!(z > 0)) {
                invalid(DepthInvalid::kNoSurface);
                continue;
            }
            double d = d_row[x];
            if (d > d_max) {
                invalid(DepthInvalid::kTooNear);
                continue;
            }
            // The match of (x, y) sits at x - d in the right image (§2.4).
            const double x_right = x - d;
            if (p.invalid_band && x_right < 0) {
                invalid(DepthInvalid::kBand);
                continue;
            }
            if (p.occlusion && x_right >= -0.5) {
                if (right_disparity.at<float>(y, NearestColumn(x_right)) - d > p.lr_tolerance_px) {
                    invalid(DepthInvalid::kOccluded);
                    continue;
                }
            }
            // One stream per pixel, keyed by its index, with a fixed number of draws taken before
            // any random branch: the deterministic tests above need none.
            scene::Rng rng(scene::SplitMix64(base ^ (static_cast<uint64_t>(y) * cols + x)));
            const double n = rng.Normal();
            const double u_speckle = rng.Uniform(), u_edge = rng.Uniform();
            const double u_flying = rng.Uniform(), w_flying = rng.Uniform();
            const double u_texture = rng.Uniform();
            // Discontinuities: a plane of any slant has zero second differences of disparity,
            // so the largest one through the pixel (horizontal, vertical, both diagonals) finds
            // steps and folds without flagging tilted ground. Its neighbours' range decides how
            // far a flying pixel may land.
            const auto disparity_at = [&](int xx, int yy) { return disparity.at<float>(yy, xx); };
            double second = 0;
            float lo = d_row[x], hi = d_row[x];
            for (const auto& [dx, dy] :
                 {std::pair{1, 0}, std::pair{0, 1}, std::pair{1, 1}, std::pair{1, -1}}) {
                const int xa = x - dx, ya = y - dy, xb = x + dx, yb = y + dy;
                if (xa < 0 || xb >= cols || std::min(ya, yb) < 0 || std::max(ya, yb) >= rows)
                    continue;
                const float a = disparity_at(xa, ya), b = disparity_at(xb, yb);
                second = std::max(second, std::abs(a - 2.0 * d_row[x] + b));
                lo = std::min({lo, a, b}), hi = std::max({hi, a, b});
            }
            if (second > p.edge_threshold_px) {
                if (u_edge < p.edge_dropout_probability) {
                    invalid(DepthInvalid::kEdge);
                    continue;
                }
                // A block matcher's window straddles both surfaces: somewhere in between.
                if (u_flying < p.flying_pixel_probability) d = lo + w_flying * (hi - lo);
            }
            if (u_speckle < p.speckle_dropout_probability) {
                invalid(DepthInvalid::kSpeckle);
                continue;
            }
            double s = p.subpixel_px;
            if (has_color) {
                const cv::Vec3b bgr = in.color_bgr.at<cv::Vec3b>(y, x);
                const double luma = 0.114 * bgr[0] + 0.587 * bgr[1] + 0.299 * bgr[2];
                if (luma <= p.dark_luma) {
                    if (u_texture < p.dark_dropout_probability) {
                        invalid(DepthInvalid::kDark);
                        continue;
                    }
                    s *= p.dark_subpixel_factor;
                } else if (luma >= p.specular_luma) {
                    if (u_texture < p.specular_dropout_probability) {
                        invalid(DepthInvalid::kSpecular);
                        continue;
                    }
                    s *= p.specular_subpixel_factor;
                }
            }
            double d_measured = d + s * n;
            if (p.disparity_step_px > 0) {
                d_measured = std::round(d_measured / p.disparity_step_px) * p.disparity_step_px;
            }
            if (d_measured > d_max) {
                invalid(DepthInvalid::kTooNear);
                continue;
            }
            if (d_measured <= 0 || d_measured < p.disparity_shift_px ||
                fb / d_measured > p.max_range_m) {
                invalid(DepthInvalid::kTooFar);
                continue;
            }
            o[x] = static_cast<float>(fb / d_measured);
        }
    }
    return out;
}

}  // namespace berrysynth::renderer

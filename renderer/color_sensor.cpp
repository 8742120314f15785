#include "renderer/color_sensor.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "scene/color.h"
#include "scene/error.h"
#include "scene/rng.h"

namespace berrysynth::renderer {
namespace {

// Salts the frame seed so that the noise never repeats the sampler's or the stereo model's draws.
constexpr uint64_t kColorNoiseSalt = 0x636f6c6f726e6f69ULL;  // "colornoi"

// Linear light to sRGB 8-bit through a table fine enough that the darkest sRGB step (3e-4 in
// linear) spans several entries; pow() per value would cost more than the noise itself.
constexpr int kEncodeSteps = 1 << 14;

}  // namespace

bool ActsOnLight(const scene::ColorSensor& sensor) {
    return sensor.aperture_m > 0 || sensor.vignetting > 0 || sensor.full_well_e > 0;
}

void ApplyDefocus(const scene::ColorSensor& sensor, const scene::CameraIntrinsics& camera, const cv::Mat& depth_m,
                  cv::Mat& color_bgr) {
    BERRYSYNTH_CHECK(sensor.aperture_m > 0 && sensor.focus_distance_m > 0 && color_bgr.type() == CV_32FC3 &&
                     depth_m.type() == CV_32F && depth_m.size() == color_bgr.size());
    cv::Mat radius(depth_m.size(), CV_32F);
    const float scale = static_cast<float>(0.5 * camera.fx * sensor.aperture_m);
    for (int y = 0; y < depth_m.rows; ++y) {
        for (int x = 0; x < depth_m.cols; ++x) {
            const float z = depth_m.at<float>(y, x);
            radius.at<float>(y, x) = std::min(kMaxDefocusRadiusPx, scale * std::abs(1 / sensor.focus_distance_m - (z > 0 ? 1 / z : 0.0f)));
        }
    }
    // Each pixel searches as far as the largest disc near it reaches.
    cv::Mat reach;
    const int r_max = static_cast<int>(std::ceil(kMaxDefocusRadiusPx));
    cv::dilate(radius, reach, cv::Mat::ones(2 * r_max + 1, 2 * r_max + 1, CV_8U));
    const cv::Mat in = color_bgr.clone();
    const auto farther = [](float a, float b) { return (a <= 0 ? INFINITY : a) > (b <= 0 ? INFINITY : b); };
    cv::parallel_for_(cv::Range(0, in.rows), [&](const cv::Range& rows) {
        for (int y = rows.start; y < rows.end; ++y) {
            for (int x = 0; x < in.cols; ++x) {
                const int r = static_cast<int>(std::ceil(reach.at<float>(y, x)));
                const float own = radius.at<float>(y, x), z = depth_m.at<float>(y, x);
                cv::Vec3f sum(0, 0, 0);
                float weight = 0;
                for (int v = std::max(0, y - r); v <= std::min(in.rows - 1, y + r); ++v) {
                    for (int u = std::max(0, x - r); u <= std::min(in.cols - 1, x + r); ++u) {
                        const float d2 = static_cast<float>((u - x) * (u - x) + (v - y) * (v - y));
                        const float rn = std::max(0.5f, radius.at<float>(v, u));
                        if (d2 > rn * rn) continue;
                        if (farther(depth_m.at<float>(v, u), z) && d2 > own * own) continue;
                        const float w = 1 / (rn * rn);
                        sum += w * in.at<cv::Vec3f>(v, u);
                        weight += w;
                    }
                }
                color_bgr.at<cv::Vec3f>(y, x) = sum / weight;
            }
        }
    });
}

void ApplyColorSensor(const scene::ColorSensor& sensor, const scene::CameraIntrinsics& camera,
                      uint64_t seed, cv::Mat& color_bgr) {
    BERRYSYNTH_CHECK(sensor.vignetting >= 0 && sensor.vignetting <= 1 && sensor.full_well_e >= 0 && sensor.read_noise_e >= 0);
    if (!ActsOnLight(sensor)) {
        BERRYSYNTH_CHECK(color_bgr.type() == CV_8UC3);
        return;
    }
    BERRYSYNTH_CHECK(color_bgr.type() == CV_32FC3);
    static const std::vector<uint8_t> encode = [] {
        std::vector<uint8_t> e(kEncodeSteps + 1);
        for (int i = 0; i <= kEncodeSteps; ++i) {
            e[i] = scene::LinearToSrgb8(static_cast<float>(i) / kEncodeSteps);
        }
        return e;
    }();
    cv::Mat out(color_bgr.size(), CV_8UC3);
    double r2_corner = 0;
    for (const double x : {-0.5, color_bgr.cols - 0.5}) {
        for (const double y : {-0.5, color_bgr.rows - 0.5}) {
            r2_corner = std::max(r2_corner, (x - camera.cx) * (x - camera.cx) + (y - camera.cy) * (y - camera.cy));
        }
    }
    const float full_well = sensor.full_well_e;
    const float read2 = sensor.read_noise_e * sensor.read_noise_e;
    const uint64_t base = scene::SplitMix64(seed ^ kColorNoiseSalt);
    for (int y = 0; y < color_bgr.rows; ++y) {
        scene::Rng rng(scene::SplitMix64(base ^ static_cast<uint64_t>(y)));
        // Marsaglia's polar method in float, both values of each pair used: no trigonometry
        // (~10 % faster than double Box-Muller on the flat-patch test; the noise is most of
        // the sensor's ~25 ms per 640x480 frame).
        float spare = 0;
        bool has_spare = false;
        const auto normal = [&] {
            if (has_spare) {
                has_spare = false;
                return spare;
            }
            float u, v, s;
            do {
                u = static_cast<float>(2 * rng.Uniform() - 1);
                v = static_cast<float>(2 * rng.Uniform() - 1);
                s = u * u + v * v;
            } while (s >= 1 || s == 0);
            const float m = std::sqrt(-2 * std::log(s) / s);
            spare = v * m;
            has_spare = true;
            return u * m;
        };
        const double dy2 = (y - camera.cy) * (y - camera.cy);
        const cv::Vec3f* in = color_bgr.ptr<cv::Vec3f>(y);
        cv::Vec3b* row = out.ptr<cv::Vec3b>(y);
        for (int x = 0; x < color_bgr.cols; ++x) {
            const float vignette = static_cast<float>(1 - sensor.vignetting * ((x - camera.cx) * (x - camera.cx) + dy2) / r2_corner);
            for (int c = 0; c < 3; ++c) {
                float value = std::max(in[x][c], 0.0f) * vignette;
                if (full_well > 0) {
                    const float electrons = value * full_well;
                    value = (electrons + normal() * std::sqrt(electrons + read2)) / full_well;
                }
                row[x][c] = encode[static_cast<size_t>(std::lround(std::clamp(value, 0.0f, 1.0f) * kEncodeSteps))];
            }
        }
    }
    color_bgr = out;
}

}  // namespace berrysynth::renderer

#include "renderer/antialias.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "scene/color.h"
#include "scene/error.h"

namespace berrysynth::renderer {
namespace {

// Relative depth steps: an edge between surfaces of one instance (a leaf over another of its
// plant); the same surface within the resolve's tolerance.
constexpr float kEdgeStep = 0.02f;
constexpr float kSameSurface = 0.05f;

bool Steps(uint16_t id_a, float z_a, uint16_t id_b, float z_b) {
    return id_a != id_b || std::abs(z_a - z_b) > kEdgeStep * std::max(z_a, z_b);
}

// Colour in linear light and back, for CV_8UC3 sRGB and CV_32FC3 linear pixels.
struct Srgb8 {
    using Pixel = cv::Vec3b;
    static cv::Vec3f ToLinear(const Pixel& p) {
        const std::array<float, 256>& linear = scene::Srgb8ToLinear();
        return {linear[p[0]], linear[p[1]], linear[p[2]]};
    }
    static Pixel FromLinear(const cv::Vec3f& c) { return {scene::LinearToSrgb8(c[0]), scene::LinearToSrgb8(c[1]), scene::LinearToSrgb8(c[2])}; }
};
struct Linear {
    using Pixel = cv::Vec3f;
    static cv::Vec3f ToLinear(const Pixel& p) { return p; }
    static Pixel FromLinear(const cv::Vec3f& c) { return c; }
};

template <typename Encoding>
void Resolve(cv::Mat& color, const cv::Mat& raster_depth_m, const cv::Mat& instance_ids, const std::vector<cv::Point>& pixels, int n,
             const std::vector<SubpixelHit>& hits) {
    using Pixel = typename Encoding::Pixel;
    const cv::Mat shaded = color.clone();  // the sources, before any pixel is resolved
    for (size_t p = 0; p < pixels.size(); ++p) {
        const cv::Point& at = pixels[p];
        cv::Vec3f sum(0, 0, 0);
        for (int k = 0; k < n * n; ++k) {
            const SubpixelHit& hit = hits[p * n * n + k];
            const cv::Point2f s = SubpixelPosition(at, k, n);
            cv::Point source = at;
            float nearest = std::numeric_limits<float>::infinity();
            for (int y = std::max(at.y - 1, 0); y <= std::min(at.y + 1, color.rows - 1); ++y) {
                for (int x = std::max(at.x - 1, 0); x <= std::min(at.x + 1, color.cols - 1); ++x) {
                    const float shaded_z = raster_depth_m.at<float>(y, x);
                    if (instance_ids.at<uint16_t>(y, x) != hit.instance_id) continue;
                    if (hit.instance_id == 0 ? shaded_z != 0 : std::abs(shaded_z - hit.depth_m) > kSameSurface * hit.depth_m) continue;
                    const float d = (x - s.x) * (x - s.x) + (y - s.y) * (y - s.y);
                    if (d < nearest) nearest = d, source = {x, y};
                }
            }
            sum += Encoding::ToLinear(shaded.at<Pixel>(source));
        }
        color.at<Pixel>(at) = Encoding::FromLinear(sum / static_cast<float>(n * n));
    }
}

}  // namespace

std::vector<cv::Point> EdgePixels(const cv::Mat& instance_ids, const cv::Mat& depth_m) {
    BERRYSYNTH_CHECK(instance_ids.type() == CV_16U && depth_m.type() == CV_32F && instance_ids.size() == depth_m.size());
    cv::Mat edge = cv::Mat::zeros(instance_ids.size(), CV_8U);
    for (int y = 0; y < edge.rows; ++y) {
        for (int x = 0; x < edge.cols; ++x) {
            const uint16_t id = instance_ids.at<uint16_t>(y, x);
            const float z = depth_m.at<float>(y, x);
            if (x + 1 < edge.cols && Steps(id, z, instance_ids.at<uint16_t>(y, x + 1), depth_m.at<float>(y, x + 1))) {
                edge.at<uint8_t>(y, x) = edge.at<uint8_t>(y, x + 1) = 1;
            }
            if (y + 1 < edge.rows && Steps(id, z, instance_ids.at<uint16_t>(y + 1, x), depth_m.at<float>(y + 1, x))) {
                edge.at<uint8_t>(y, x) = edge.at<uint8_t>(y + 1, x) = 1;
            }
        }
    }
    // By 4x4 tiles, so that the subpixel rays' packets stay within a few pixels of each other.
    std::vector<cv::Point> pixels;
    for (int ty = 0; ty < edge.rows; ty += 4) {
        for (int tx = 0; tx < edge.cols; tx += 4) {
            for (int y = ty; y < std::min(ty + 4, edge.rows); ++y) {
                for (int x = tx; x < std::min(tx + 4, edge.cols); ++x) {
                    if (edge.at<uint8_t>(y, x)) pixels.emplace_back(x, y);
                }
            }
        }
    }
    return pixels;
}

cv::Point2f SubpixelPosition(const cv::Point& pixel, int k, int n) {
    return {pixel.x + (k % n + 0.5f) / n - 0.5f, pixel.y + (k / n + 0.5f) / n - 0.5f};
}

void ResolveCoverage(cv::Mat& color, const cv::Mat& raster_depth_m, const cv::Mat& instance_ids, const std::vector<cv::Point>& pixels,
                     int n, const std::vector<SubpixelHit>& hits) {
    BERRYSYNTH_CHECK(hits.size() == pixels.size() * n * n && color.size() == instance_ids.size() && raster_depth_m.size() == color.size());
    if (color.type() == CV_8UC3) Resolve<Srgb8>(color, raster_depth_m, instance_ids, pixels, n, hits);
    else Resolve<Linear>(color, raster_depth_m, instance_ids, pixels, n, hits);
}

}  // namespace berrysynth::renderer

#include "renderer/distortion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "renderer/ray_caster.h"
#include "scene/error.h"

namespace berrysynth::renderer {
namespace {

// The extent, in normalised undistorted coordinates, of the rays through a distorted image:
// its border (where a monotonic lens puts the extremes) densely, its interior coarsely (so that
// a lens that is not monotonic still cannot hide an extreme there).
struct RayBounds {
    double x_min = std::numeric_limits<double>::infinity(), y_min = x_min;
    double x_max = -x_min, y_max = -x_min;
    void Add(const Eigen::Vector3d& ray) {
        x_min = std::min(x_min, ray.x()), x_max = std::max(x_max, ray.x());
        y_min = std::min(y_min, ray.y()), y_max = std::max(y_max, ray.y());
    }
};

RayBounds BoundsOfRays(const scene::CameraIntrinsics& k) {
    RayBounds b;
    // Pixel centres, not the pixels' outer edges: only centres are ever looked up.
    const double u1 = k.width - 1, v1 = k.height - 1;
    constexpr double kStep = 0.25;
    for (double u = 0; u <= u1 + 1e-9; u += kStep) {
        b.Add(k.Unproject({u, 0}));
        b.Add(k.Unproject({u, v1}));
    }
    for (double v = 0; v <= v1 + 1e-9; v += kStep) {
        b.Add(k.Unproject({0, v}));
        b.Add(k.Unproject({u1, v}));
    }
    b.Add(k.Unproject({u1, v1}));
    for (int v = 0; v < k.height; v += 8) {
        for (int u = 0; u < k.width; u += 8) b.Add(k.Unproject({double(u), double(v)}));
    }
    return b;
}

// Undistorts with Newton's method from a nearby solution: the neighbouring pixel's ray is an
// excellent start, so two or three steps reach what CameraIntrinsics::Unproject's cold start
// takes many for (it converges to the same point: the lens does not fold, see
// scene::IntrinsicsProblem). Falls back to Unproject when a step fails to converge.
Eigen::Vector2d UndistortNear(const scene::CameraIntrinsics& k, const Eigen::Vector2d& target,
                              const Eigen::Vector2d& guess) {
    Eigen::Vector2d p = guess;
    for (int i = 0; i < 8; ++i) {
        const Eigen::Vector2d f = scene::Distort(k, p);
        const Eigen::Vector2d r = f - target;
        if (r.norm() < 1e-13) return p;
        const double h = 1e-7;
        Eigen::Matrix2d j;
        j.col(0) = (scene::Distort(k, p + Eigen::Vector2d(h, 0)) - f) / h;
        j.col(1) = (scene::Distort(k, p + Eigen::Vector2d(0, h)) - f) / h;
        p -= j.inverse() * r;
    }
    return scene::Undistort(k, target);
}

bool SameCamera(const scene::CameraIntrinsics& a, const scene::CameraIntrinsics& b) {
    return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
           a.cx == b.cx && a.cy == b.cy;
}

// Nearest pinhole pixel of a position; pixel centres lie at integer coordinates.
int NearestIndex(const cv::Point2f& p, int width, int height) {
    const int x = static_cast<int>(std::floor(p.x + 0.5f));
    const int y = static_cast<int>(std::floor(p.y + 0.5f));
    BERRYSYNTH_CHECK(x >= 0 && y >= 0 && x < width && y < height);
    return y * width + x;
}

template <typename T>
cv::Mat SampleNearest(const cv::Mat& in, const cv::Mat& nearest, int type) {
    BERRYSYNTH_CHECK(in.type() == type && in.isContinuous());
    cv::Mat out(nearest.size(), type);
    const T* src = in.ptr<T>();
    for (int y = 0; y < nearest.rows; ++y) {
        const int* idx = nearest.ptr<int>(y);
        T* o = out.ptr<T>(y);
        for (int x = 0; x < nearest.cols; ++x) o[x] = src[idx[x]];
    }
    return out;
}

// Of 8-bit sRGB (Pixel cv::Vec3b) or of linear light (cv::Vec3f, for the colour sensor).
template <typename Pixel>
cv::Mat SampleBilinear(const cv::Mat& in, const cv::Mat& map) {
    cv::Mat out(map.size(), in.type());
    for (int y = 0; y < map.rows; ++y) {
        const cv::Point2f* m = map.ptr<cv::Point2f>(y);
        Pixel* o = out.ptr<Pixel>(y);
        for (int x = 0; x < map.cols; ++x) {
            // The covering camera keeps every position at least a pixel inside, so x0 + 1 and
            // y0 + 1 exist; the clamps only guard the last ulp.
            const int x0 = std::clamp(static_cast<int>(std::floor(m[x].x)), 0, in.cols - 2);
            const int y0 = std::clamp(static_cast<int>(std::floor(m[x].y)), 0, in.rows - 2);
            const float ax = std::clamp(m[x].x - x0, 0.0f, 1.0f);
            const float ay = std::clamp(m[x].y - y0, 0.0f, 1.0f);
            const Pixel* r0 = in.ptr<Pixel>(y0);
            const Pixel* r1 = in.ptr<Pixel>(y0 + 1);
            for (int c = 0; c < 3; ++c) {
                const float top = r0[x0][c] + ax * (r0[x0 + 1][c] - r0[x0][c]);
                const float bottom = r1[x0][c] + ax * (r1[x0 + 1][c] - r1[x0][c]);
                o[x][c] = cv::saturate_cast<typename Pixel::value_type>(top + ay * (bottom - top));
            }
        }
    }
    return out;
}

cv::Mat SampleBilinearBgr(const cv::Mat& in, const cv::Mat& map) {
    BERRYSYNTH_CHECK(in.type() == CV_8UC3 || in.type() == CV_32FC3);
    return in.type() == CV_8UC3 ? SampleBilinear<cv::Vec3b>(in, map) : SampleBilinear<cv::Vec3f>(in, map);
}

}  // namespace

scene::CameraIntrinsics CoveringPinhole(const scene::CameraIntrinsics& distorted, int oversample) {
    BERRYSYNTH_CHECK(oversample >= 1);
    scene::CameraIntrinsics k = distorted;
    k.distortion = scene::DistortionModel::kNone;
    k.coeffs = {0, 0, 0, 0, 0};
    if (!distorted.HasDistortion()) return k;
    k.name = distorted.name + "_covering_pinhole";
    k.fx = oversample * distorted.fx;
    k.fy = oversample * distorted.fy;
    const RayBounds b = BoundsOfRays(distorted);
    // Pinhole pixel position of a ray: p = fx * x + cx. cx keeps the fractional part of
    // oversample * distorted.cx, so that where the lens is weak (the centre) output pixel centres
    // land on pinhole pixel centres and the nearest lookup is exact; a pinhole cx on the other
    // half-pixel would shift every id there by half a pixel. One pixel of margin on each side
    // for the bilinear neighbour.
    constexpr double kMarginPx = 1.0;
    k.cx = oversample * distorted.cx +
           std::ceil(kMarginPx - k.fx * b.x_min - oversample * distorted.cx);
    k.cy = oversample * distorted.cy +
           std::ceil(kMarginPx - k.fy * b.y_min - oversample * distorted.cy);
    k.width = static_cast<int>(std::ceil(k.fx * b.x_max + k.cx + kMarginPx)) + 1;
    k.height = static_cast<int>(std::ceil(k.fy * b.y_max + k.cy + kMarginPx)) + 1;
    return k;
}

DistortionResampler::DistortionResampler(const scene::CameraIntrinsics& distorted, int oversample)
    : distorted_(distorted), pinhole_(CoveringPinhole(distorted, oversample)) {
    BERRYSYNTH_CHECK(distorted.width > 0 && distorted.height > 0);
    map_.create(distorted.height, distorted.width, CV_32FC2);
    nearest_.create(distorted.height, distorted.width, CV_32S);
    const bool identity = !distorted.HasDistortion();
    Eigen::Vector2d row_start = Eigen::Vector2d::Zero();
    for (int v = 0; v < distorted.height; ++v) {
        cv::Point2f* m = map_.ptr<cv::Point2f>(v);
        int* n = nearest_.ptr<int>(v);
        Eigen::Vector2d xy = row_start;
        for (int u = 0; u < distorted.width; ++u) {
            if (identity) {
                m[u] = cv::Point2f(static_cast<float>(u), static_cast<float>(v));
            } else {
                const Eigen::Vector2d target((u - distorted.cx) / distorted.fx,
                                             (v - distorted.cy) / distorted.fy);
                xy = UndistortNear(distorted, target, u == 0 && v == 0 ? target : xy);
                if (u == 0) row_start = xy;
                const Eigen::Vector2d p = pinhole_.PinholeProject(xy);
                m[u] = cv::Point2f(static_cast<float>(p.x()), static_cast<float>(p.y()));
            }
            n[u] = NearestIndex(m[u], pinhole_.width, pinhole_.height);
        }
    }
}

RenderedFrame DistortionResampler::Apply(const RenderedFrame& in) const {
    BERRYSYNTH_CHECK(in.instance_ids.rows == pinhole_.height &&
                     in.instance_ids.cols == pinhole_.width);
    RenderedFrame out;
    if (!distorted_.HasDistortion() && SameCamera(pinhole_, distorted_)) {
        out.color_bgr = in.color_bgr.clone();
        out.depth_m = in.depth_m.clone();
        out.instance_ids = in.instance_ids.clone();
        out.raster_depth_m = in.raster_depth_m.clone();
        return out;
    }
    out.color_bgr = SampleBilinearBgr(in.color_bgr, map_);
    out.depth_m = SampleNearest<float>(in.depth_m, nearest_, CV_32F);
    out.instance_ids = SampleNearest<uint16_t>(in.instance_ids, nearest_, CV_16U);
    if (!in.raster_depth_m.empty()) {
        out.raster_depth_m = SampleNearest<float>(in.raster_depth_m, nearest_, CV_32F);
    }
    return out;
}

std::vector<Silhouette> DistortionResampler::Silhouettes(
    RayCaster& caster, const scene::FrameDescription& pinhole_frame) const {
    BERRYSYNTH_CHECK(SameCamera(pinhole_frame.camera, pinhole_));
    const Eigen::Isometry3d camera_from_world = pinhole_frame.world_from_camera.inverse();
    std::vector<Silhouette> out;
    for (const scene::Instance& inst : pinhole_frame.instances) {
        if (!scene::Annotated(inst.category)) continue;
        // Cast the instance alone through the part of the pinhole image its bounding box covers.
        cv::Rect crop(0, 0, pinhole_.width, pinhole_.height);
        const scene::Bounds b = scene::ComputeBounds(inst.asset->mesh);
        const Eigen::Isometry3d camera_from_object = camera_from_world * inst.world_from_object;
        double u0 = 1e30, v0 = 1e30, u1 = -1e30, v1 = -1e30;
        bool behind = false;
        for (int c = 0; c < 8 && !behind; ++c) {
            const Eigen::Vector3d corner((c & 1 ? b.max : b.min).x(), (c & 2 ? b.max : b.min).y(),
                                         (c & 4 ? b.max : b.min).z());
            const Eigen::Vector3d p = camera_from_object * corner.cast<double>();
            behind = p.z() <= 1e-6;
            const Eigen::Vector2d uv = pinhole_.PinholeProject(p.head<2>() / p.z());
            u0 = std::min(u0, uv.x()), u1 = std::max(u1, uv.x());
            v0 = std::min(v0, uv.y()), v1 = std::max(v1, uv.y());
        }
        if (!behind) {
            const int x0 = std::max(0, static_cast<int>(std::floor(u0)) - 1);
            const int y0 = std::max(0, static_cast<int>(std::floor(v0)) - 1);
            const int x1 = std::min(pinhole_.width - 1, static_cast<int>(std::ceil(u1)) + 1);
            const int y1 = std::min(pinhole_.height - 1, static_cast<int>(std::ceil(v1)) + 1);
            crop = x1 >= x0 && y1 >= y0 ? cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1) : cv::Rect();
        }
        Silhouette s;
        s.instance_id = inst.instance_id;
        if (crop.area() > 0) {
            scene::FrameDescription alone = pinhole_frame;
            alone.instances = {inst};
            alone.camera.width = crop.width;
            alone.camera.height = crop.height;
            alone.camera.cx -= crop.x;
            alone.camera.cy -= crop.y;
            cv::Mat ids, depth;
            caster.Cast(alone, ids, depth, /*threads=*/1);  // on the renderer's worker, beside the lighting pass
            int bx0 = distorted_.width, by0 = distorted_.height, bx1 = -1, by1 = -1;
            cv::Mat full = cv::Mat::zeros(distorted_.height, distorted_.width, CV_8U);
            for (int v = 0; v < distorted_.height; ++v) {
                const int* n = nearest_.ptr<int>(v);
                for (int u = 0; u < distorted_.width; ++u) {
                    const int px = n[u] % pinhole_.width - crop.x,
                              py = n[u] / pinhole_.width - crop.y;
                    if (px < 0 || py < 0 || px >= crop.width || py >= crop.height) continue;
                    if (ids.at<uint16_t>(py, px) == 0) continue;
                    ++s.pixel_count;
                    full.at<uint8_t>(v, u) = 1;
                    bx0 = std::min(bx0, u), bx1 = std::max(bx1, u);
                    by0 = std::min(by0, v), by1 = std::max(by1, v);
                }
            }
            if (s.pixel_count > 0) {
                s.bbox = cv::Rect(bx0, by0, bx1 - bx0 + 1, by1 - by0 + 1);
                s.mask = full(s.bbox).clone();
            }
        }
        out.push_back(s);
    }
    return out;
}

}  // namespace berrysynth::renderer

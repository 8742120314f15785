#include "renderer/depth_align.h"

#include <algorithm>
#include <cmath>

#include "scene/error.h"

namespace berrysynth::renderer {

cv::Mat AlignDepthToColor(const cv::Mat& depth_m, const scene::CameraIntrinsics& depth_camera,
                          const scene::CameraIntrinsics& color_camera,
                          const Eigen::Isometry3d& color_from_depth) {
    BERRYSYNTH_CHECK(depth_m.type() == CV_32F && depth_m.cols == depth_camera.width &&
                     depth_m.rows == depth_camera.height);
    cv::Mat out = cv::Mat::zeros(color_camera.height, color_camera.width, CV_32F);
    for (int v = 0; v < depth_m.rows; ++v) {
        const float* row = depth_m.ptr<float>(v);
        for (int u = 0; u < depth_m.cols; ++u) {
            const double z = row[u];
            if (z <= 0) continue;
            const Eigen::Vector3d centre = color_from_depth * (z * depth_camera.Unproject({double(u), double(v)}));
            if (centre.z() <= 0) continue;
            double u0 = 1e30, v0 = 1e30, u1 = -1e30, v1 = -1e30;
            bool projects = true;
            for (const double du : {-0.5, 0.5}) {
                for (const double dv : {-0.5, 0.5}) {
                    const auto uv = color_camera.Project(color_from_depth * (z * depth_camera.Unproject({u + du, v + dv})));
                    if (!uv) {
                        projects = false;
                        continue;
                    }
                    u0 = std::min(u0, uv->x()), u1 = std::max(u1, uv->x());
                    v0 = std::min(v0, uv->y()), v1 = std::max(v1, uv->y());
                }
            }
            if (!projects) continue;
            // Pixel centres (integers) within the margin of [u0, u1] x [v0, v1], clipped.
            const int x0 = std::max(0, static_cast<int>(std::ceil(u0 - kAlignMarginPx)));
            const int x1 = std::min(color_camera.width - 1, static_cast<int>(std::floor(u1 + kAlignMarginPx)));
            const int y0 = std::max(0, static_cast<int>(std::ceil(v0 - kAlignMarginPx)));
            const int y1 = std::min(color_camera.height - 1, static_cast<int>(std::floor(v1 + kAlignMarginPx)));
            const float zc = static_cast<float>(centre.z());
            for (int y = y0; y <= y1; ++y) {
                float* o = out.ptr<float>(y);
                for (int x = x0; x <= x1; ++x) {
                    if (o[x] == 0 || zc < o[x]) o[x] = zc;
                }
            }
        }
    }
    return out;
}

}  // namespace berrysynth::renderer

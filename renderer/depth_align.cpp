#include "renderer/depth_align.h"

#include <algorithm>
#include <cmath>

#include "scene/color.h"
#include "scene/error.h"

namespace berrysynth::renderer {
namespace {

// The colour camera to project with: the same, its model set to none where all its coefficients
// are zero (the D435 preset's), so that Project's distortion test stops at the model rather than
// reading the coefficients for each of the millions of points below.
scene::CameraIntrinsics ProjectingCamera(const scene::CameraIntrinsics& camera) {
    scene::CameraIntrinsics k = camera;
    if (!k.HasDistortion()) k.distortion = scene::DistortionModel::kNone;
    return k;
}

}  // namespace

cv::Mat AlignDepthToColor(const cv::Mat& depth_m, const scene::CameraIntrinsics& depth_camera,
                          const scene::CameraIntrinsics& color_camera,
                          const Eigen::Isometry3d& color_from_depth) {
    BERRYSYNTH_CHECK(depth_m.type() == CV_32F && depth_m.cols == depth_camera.width &&
                     depth_m.rows == depth_camera.height);
    cv::Mat out = cv::Mat::zeros(color_camera.height, color_camera.width, CV_32F);
    const scene::CameraIntrinsics colour = ProjectingCamera(color_camera);
    // The depth stream is a pinhole (rectified): its rays need no undistortion's iterations.
    const auto ray = [&](double u, double v) {
        return Eigen::Vector3d((u - depth_camera.cx) / depth_camera.fx, (v - depth_camera.cy) / depth_camera.fy, 1);
    };
    for (int v = 0; v < depth_m.rows; ++v) {
        const float* row = depth_m.ptr<float>(v);
        for (int u = 0; u < depth_m.cols; ++u) {
            const double z = row[u];
            if (z <= 0) continue;
            const Eigen::Vector3d centre = color_from_depth * (z * ray(u, v));
            if (centre.z() <= 0) continue;
            double u0 = 1e30, v0 = 1e30, u1 = -1e30, v1 = -1e30;
            bool projects = true;
            for (const double du : {-0.5, 0.5}) {
                for (const double dv : {-0.5, 0.5}) {
                    const auto uv = colour.Project(color_from_depth * (z * ray(u + du, v + dv)));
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

cv::Mat ColorAtDepth(const cv::Mat& depth_m, const scene::CameraIntrinsics& depth_camera,
                     const cv::Mat& color_bgr, const scene::CameraIntrinsics& color_camera,
                     const Eigen::Isometry3d& color_from_depth, const Eigen::Vector3f& gain_rgb) {
    BERRYSYNTH_CHECK(depth_m.type() == CV_32F && depth_m.cols == depth_camera.width &&
                     depth_m.rows == depth_camera.height);
    BERRYSYNTH_CHECK((color_bgr.type() == CV_8UC3 || color_bgr.type() == CV_32FC3) &&
                     color_bgr.cols == color_camera.width && color_bgr.rows == color_camera.height);
    // Per channel (B, G, R) and code value: the code with the gain divided out in linear light.
    uint8_t ungain[3][256];
    for (int c = 0; c < 3; ++c) {
        const float g = gain_rgb[2 - c];
        BERRYSYNTH_CHECK(g > 0);
        for (int v = 0; v < 256; ++v) {
            ungain[c][v] = v == 255 ? 255 : scene::LinearToSrgb8(std::min(1.0f, scene::Srgb8ToLinear()[v] / g));
        }
    }
    const Eigen::Matrix3d rotation = color_from_depth.linear();
    const Eigen::Vector3d translation = color_from_depth.translation();
    cv::Mat out(depth_m.size(), CV_8UC3, cv::Scalar(128, 128, 128));
    const scene::CameraIntrinsics colour = ProjectingCamera(color_camera);
    for (int v = 0; v < depth_m.rows; ++v) {
        const float* row = depth_m.ptr<float>(v);
        cv::Vec3b* o = out.ptr<cv::Vec3b>(v);
        for (int u = 0; u < depth_m.cols; ++u) {
            const double z = row[u];
            if (z <= 0) continue;
            // The depth stream is a pinhole (rectified): its rays need no undistortion.
            const Eigen::Vector3d ray((u - depth_camera.cx) / depth_camera.fx, (v - depth_camera.cy) / depth_camera.fy, 1);
            const auto uv = colour.Project(rotation * (z * ray) + translation);
            if (!uv || !color_camera.InImage(*uv)) continue;
            const int x = std::clamp(static_cast<int>(std::lround(uv->x())), 0, color_camera.width - 1);
            const int y = std::clamp(static_cast<int>(std::lround(uv->y())), 0, color_camera.height - 1);
            if (color_bgr.type() == CV_8UC3) {
                const cv::Vec3b c = color_bgr.at<cv::Vec3b>(y, x);
                o[u] = {ungain[0][c[0]], ungain[1][c[1]], ungain[2][c[2]]};
                continue;
            }
            const cv::Vec3f c = color_bgr.at<cv::Vec3f>(y, x);  // linear, gain applied, unclipped
            for (int k = 0; k < 3; ++k) {
                const float linear = c[k] >= 1 ? 1.0f : std::max(0.0f, c[k]) / gain_rgb[2 - k];  // clipped stays clipped
                o[u][k] = scene::LinearToSrgb8(std::min(1.0f, linear));
            }
        }
    }
    return out;
}

}  // namespace berrysynth::renderer

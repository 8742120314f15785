// The camera model, in one place for the raster pass, the ray cast and the labels.
//
// Conventions (DATASET.md): OpenCV camera frame (x right, y down, z forward), pixel (u, v) with
// the centre of the top-left pixel at (0, 0), metres.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace berrysynth::scene {

enum class DistortionModel {
    kNone,
    kBrownConrady,         // librealsense RS2_DISTORTION_BROWN_CONRADY (OpenCV's model)
    kInverseBrownConrady,  // librealsense RS2_DISTORTION_INVERSE_BROWN_CONRADY (colour streams)
};
std::string DistortionModelName(DistortionModel model);
std::optional<DistortionModel> ParseDistortionModel(const std::string& name);

// The largest image side: Mesa's OSMesa (llvmpipe) renders no larger framebuffer, so the limit
// cannot be raised.
inline constexpr int kMaxImageSide = 16384;
// The message for an image side `value` above kMaxImageSide, `what` naming the key.
std::string ImageSideLimitMessage(const std::string& what, int64_t value);

struct CameraIntrinsics {
    std::string name = "pinhole";
    int width = 640;
    int height = 480;
    double fx = 616.0;
    double fy = 616.0;
    double cx = 319.5;
    double cy = 239.5;
    DistortionModel distortion = DistortionModel::kNone;
    std::array<double, 5> coeffs{};  // k1, k2, p1, p2, k3

    // True when the model changes any pixel (a model with all-zero coefficients does not).
    bool HasDistortion() const {
        return distortion != DistortionModel::kNone && std::any_of(coeffs.begin(), coeffs.end(), [](double c) { return c != 0; });
    }
    // Projects a camera-frame point with the distortion applied; nullopt when z <= 0. Inline:
    // the depth alignment projects four corners of every depth pixel.
    std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_cam) const;
    // The ray direction (z = 1) through pixel (u, v), undoing the distortion.
    Eigen::Vector3d Unproject(const Eigen::Vector2d& uv) const;
    // Pinhole only: normalised image coordinates to pixels, and back.
    Eigen::Vector2d PinholeProject(const Eigen::Vector2d& xy) const { return {fx * xy.x() + cx, fy * xy.y() + cy}; }
    // A point is in the image when it falls inside a pixel: [-0.5, W - 0.5) x [-0.5, H - 0.5).
    bool InImage(const Eigen::Vector2d& uv) const {
        return uv.x() >= -0.5 && uv.y() >= -0.5 && uv.x() < width - 0.5 && uv.y() < height - 0.5;
    }
    double HorizontalFovDeg() const;
    double VerticalFovDeg() const;
};

// Distortion in normalised image coordinates (x = X/Z, y = Y/Z), as librealsense's
// rs2_project_point_to_pixel applies it, and its iterative inverse.
Eigen::Vector2d Distort(const CameraIntrinsics& k, const Eigen::Vector2d& xy);
Eigen::Vector2d Undistort(const CameraIntrinsics& k, const Eigen::Vector2d& xy_distorted);

inline std::optional<Eigen::Vector2d> CameraIntrinsics::Project(const Eigen::Vector3d& p_cam) const {
    if (p_cam.z() <= 0) return std::nullopt;
    const Eigen::Vector2d xy = p_cam.head<2>() / p_cam.z();
    return PinholeProject(HasDistortion() ? Distort(*this, xy) : xy);
}

}  // namespace berrysynth::scene

#include "scene/camera.h"

#include <Eigen/LU>
#include <cmath>
#include <numbers>

namespace berrysynth::scene {

std::string DistortionModelName(DistortionModel model) {
    switch (model) {
        case DistortionModel::kNone:
            return "none";
        case DistortionModel::kBrownConrady:
            return "brown_conrady";
        case DistortionModel::kInverseBrownConrady:
            return "inverse_brown_conrady";
    }
    return "none";
}

std::optional<DistortionModel> ParseDistortionModel(const std::string& name) {
    for (DistortionModel m : {DistortionModel::kNone, DistortionModel::kBrownConrady,
                              DistortionModel::kInverseBrownConrady}) {
        if (DistortionModelName(m) == name) return m;
    }
    return std::nullopt;
}

Eigen::Vector2d Distort(const CameraIntrinsics& k, const Eigen::Vector2d& xy) {
    if (k.distortion == DistortionModel::kNone) return xy;
    const auto& c = k.coeffs;
    const double x = xy.x(), y = xy.y();
    const double r2 = x * x + y * y;
    const double f = 1 + c[0] * r2 + c[1] * r2 * r2 + c[4] * r2 * r2 * r2;
    // librealsense: the inverse model evaluates the tangential term on the radially scaled
    // point, plain Brown-Conrady on the undistorted one (rs.cpp, rs2_project_point_to_pixel).
    const double tx = k.distortion == DistortionModel::kInverseBrownConrady ? x * f : x;
    const double ty = k.distortion == DistortionModel::kInverseBrownConrady ? y * f : y;
    return {x * f + 2 * c[2] * tx * ty + c[3] * (r2 + 2 * tx * tx),
            y * f + 2 * c[3] * tx * ty + c[2] * (r2 + 2 * ty * ty)};
}

Eigen::Vector2d Undistort(const CameraIntrinsics& k, const Eigen::Vector2d& xy_distorted) {
    if (k.distortion == DistortionModel::kNone) return xy_distorted;
    // Newton iterations on Distort(p) = target with a numeric Jacobian: converges in a few steps
    // for the small coefficients of real lenses and is exact to ~1e-12.
    Eigen::Vector2d p = xy_distorted;
    for (int i = 0; i < 20; ++i) {
        const Eigen::Vector2d r = Distort(k, p) - xy_distorted;
        if (r.norm() < 1e-13) break;
        const double h = 1e-7;
        Eigen::Matrix2d j;
        j.col(0) = (Distort(k, p + Eigen::Vector2d(h, 0)) - Distort(k, p)) / h;
        j.col(1) = (Distort(k, p + Eigen::Vector2d(0, h)) - Distort(k, p)) / h;
        p -= j.inverse() * r;
    }
    return p;
}

Eigen::Vector3d CameraIntrinsics::Unproject(const Eigen::Vector2d& uv) const {
    const Eigen::Vector2d xy = Undistort(*this, {(uv.x() - cx) / fx, (uv.y() - cy) / fy});
    return {xy.x(), xy.y(), 1.0};
}

double CameraIntrinsics::HorizontalFovDeg() const {
    // As librealsense's rs2_fov: the image edges lie half a pixel outside the outer centres.
    return (std::atan2(cx + 0.5, fx) + std::atan2(width - (cx + 0.5), fx)) * 180 / std::numbers::pi;
}

double CameraIntrinsics::VerticalFovDeg() const {
    return (std::atan2(cy + 0.5, fy) + std::atan2(height - (cy + 0.5), fy)) * 180 / std::numbers::pi;
}

std::string ImageSideLimitMessage(const std::string& what, int64_t value) {
    return what + " " + std::to_string(value) + " is above the limit of " + std::to_string(kMaxImageSide) +
           " pixels, which cannot be raised: it is the largest image Mesa's OSMesa renders";
}

}  // namespace berrysynth::scene

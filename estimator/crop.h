// One berry's network input: a square crop around its box, resized, as float channels.
//
// Geometry (DATASET.md pixel convention, pixel centres at integers): a box [x, y, w, h] covers
// the continuous interval [x - 0.5, x + w - 0.5] in u. Its crop window is the square of side
// s = max(w, h) * (1 + 2 * margin) centred on the box centre (x + (w - 1) / 2, y + (h - 1) / 2).
// Output pixel j has its centre at source u = left + (j + 0.5) * s / N, N = input_size_px; parts
// of the window outside the image are zero (after normalisation).
//
// Channels, in this order, HWC float (CV_32FC3 or CV_32FC4):
//   B, G, R: (sRGB / 255 - 0.5) / 0.25
//   D (rgbd): (depth_m - reference_m) / depth_scale_m clamped to +-depth_clamp, 0 where the
//             depth is invalid (0 in the PNG) or no reference exists. The reference is a
//             median depth of the fruit (MedianReferenceDepthM; sample_set.h CropBox says which).
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>

#include "estimator/model_config.h"
#include "scene/camera.h"

namespace berrysynth::estimator {

struct CropWindow {
    double left_u = 0, top_v = 0;  // continuous coordinates of the window's top-left corner
    double side_px = 1;            // source pixels

    Eigen::Vector2d Centre() const { return {left_u + side_px / 2, top_v + side_px / 2}; }
    // Source pixel (u, v) to output pixel coordinates of an input_size_px crop, and back.
    Eigen::Vector2d SourceToCrop(const Eigen::Vector2d& uv, int input_size_px) const;
    Eigen::Vector2d CropToSource(const Eigen::Vector2d& ij, int input_size_px) const;
};

// bbox = [x, y, w, h] with w, h >= 1; margin >= 0. A detector's float box [x, y, w, h] in COCO's
// convention (pixel i spans [i, i + 1]) describes the same extent with the same numbers.
CropWindow SquareCropWindow(const std::array<double, 4>& bbox, double margin);
CropWindow SquareCropWindow(const std::array<int, 4>& bbox, double margin);

// uint16 depth PNG to metres (CV_32F); 0 stays 0 (invalid).
cv::Mat DepthToMetres(const cv::Mat& depth_u16, double depth_unit_m);

// The fruit's median visible depth: the median of valid depth_m over the pixels of `instances`
// equal to `instance_id` inside the box (training). Without an instance image (a box alone, as
// predict and eval have it) it is the median of the valid depth in the box's central half, which
// is the berry for an unoccluded convex fruit. nullopt when no pixel qualifies.
std::optional<double> MedianReferenceDepthM(const cv::Mat& depth_m, const cv::Mat* instances,
                                            int instance_id, const std::array<int, 4>& bbox);

// The depth channel's value for one pixel (see the file comment).
float NormaliseDepth(float depth_m, std::optional<double> reference_m, const CropConfig& config);

// The crop of one berry. `bgr8` is CV_8UC3; `depth_m` is CV_32F of the same size, needed for rgbd
// and ignored for rgb.
cv::Mat MakeCrop(const cv::Mat& bgr8, const cv::Mat& depth_m, std::optional<double> reference_m,
                 const CropWindow& window, const ModelConfig& config);

// The fruit's own pixels (instances == instance_id) in the crop, CV_8UC1 0 or 1, nearest sampling:
// what augmentation may not repaint.
cv::Mat MakeMaskCrop(const cv::Mat& instances, int instance_id, const CropWindow& window,
                     int input_size_px);

// Inverse of MakeCrop's colour normalisation, for figures: CV_8UC3 BGR of the crop's colour.
cv::Mat CropToBgr8(const cv::Mat& crop);

// The rotation ray_from_camera that takes the ray through pixel `uv` to +z by the smallest turn.
// Orientations are learnt in that frame when ModelConfig::ray_frame is set.
Eigen::Matrix3d RayFromCamera(const scene::CameraIntrinsics& camera, const Eigen::Vector2d& uv);

}  // namespace berrysynth::estimator

// Depth reprojected from the depth imager into the colour stream's pixel grid, as librealsense's
// rs2::align to colour does it (src/proc/align.cpp, align_images): every valid depth pixel's
// footprint, its corners (u ± 0.5, v ± 0.5) at its depth, is projected into the colour image
// (distortion included) and the colour pixels it covers take its depth, the nearest depth where
// footprints overlap. Colour pixels that no footprint covers stay 0: what the colour imager sees
// but the depth imager does not (beside foreground edges, on the colour camera's side), and the
// image border that lies outside the depth view.
//
// Two differences from librealsense, both so that equal grids map one to one: a colour pixel is
// covered when its centre lies within kAlignMarginPx of the footprint (librealsense rounds both
// corners outward and fills inclusively, which fattens every footprint by a pixel to the right
// and bottom), and a footprint that leaves the image is clipped, not dropped.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "scene/camera.h"

namespace berrysynth::renderer {

// Closes the hairline gaps that depth noise leaves between neighbouring footprints (a 1 mm step
// at 0.3 m moves a D435 colour footprint edge by ~0.03 px) at the cost of growing a foreground
// edge by at most that much (our choice).
inline constexpr double kAlignMarginPx = 0.25;

// `depth_m`: CV_32F z-depth of the depth stream `depth_camera` (a pinhole: its distortion is
// not read), 0 = none.
// Returns CV_32F z-depth along the colour camera's axis on `color_camera`'s grid, 0 = none.
cv::Mat AlignDepthToColor(const cv::Mat& depth_m, const scene::CameraIntrinsics& depth_camera,
                          const scene::CameraIntrinsics& color_camera,
                          const Eigen::Isometry3d& color_from_depth);

// The other way: what the colour camera saw at each depth pixel's surface point, for the stereo
// model's brightness test. Each depth pixel's point (z-depth `depth_m` on `depth_camera`'s
// grid) is projected into `color_bgr` (CV_8UC3 sRGB, or CV_32FC3 linear as the shading hands it
// to the colour sensor's noise; on `color_camera`'s grid, distortion included)
// and takes its nearest pixel, with the linear per-channel `gain_rgb` that the raster applied
// before values clip divided out (a clipped highlight stays clipped). Pixels without depth or
// whose point the colour camera does not see are mid grey (neither dark nor saturated).
// Occlusion is not tested: a point hidden from the colour camera takes its occluder's colour,
// a few pixels beside foreground edges (the two imagers are 15 mm apart on the D4xx).
cv::Mat ColorAtDepth(const cv::Mat& depth_m, const scene::CameraIntrinsics& depth_camera,
                     const cv::Mat& color_bgr, const scene::CameraIntrinsics& color_camera,
                     const Eigen::Isometry3d& color_from_depth, const Eigen::Vector3f& gain_rgb);

}  // namespace berrysynth::renderer

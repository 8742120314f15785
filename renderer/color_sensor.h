// The colour camera's sensor after the optics: vignetting, then shot and read noise, on the
// finished (distorted, if the lens distorts) image in linear light, before it is clipped and
// quantised to 8-bit sRGB, as a camera's ADC reads the charge after the noise is in it.
// Exposure and white balance are gains the raster pass applies first
// (scene::ColorSensor::gain_rgb), so they are not repeated here.
#pragma once

#include <opencv2/core.hpp>
#include <cstdint>

#include "scene/camera.h"
#include "scene/frame.h"

namespace berrysynth::renderer {

// Whether the camera acts on the light (defocus, vignetting or noise): then the raster pass hands
// it the colour as linear floats (Rasterizer::Shade), else as 8-bit sRGB it leaves as it is.
bool ActsOnLight(const scene::ColorSensor& sensor);

// The largest circle of confusion's radius that ApplyDefocus spreads a pixel over.
inline constexpr float kMaxDefocusRadiusPx = 12;

// Thin-lens defocus of color_bgr (CV_32FC3 linear light) by depth_m (CV_32F z-depth on the same
// grid, 0 = nothing hit: at infinity), with sensor.aperture_m > 0: a point at depth z spreads
// over a disc of radius fx * aperture_m * |1/focus_distance_m - 1/z| / 2 pixels (at most
// kMaxDefocusRadiusPx), each pixel gathering the discs that cover it, weighted by 1 / their
// area; a disc from farther away than the pixel counts only inside the pixel's own disc, so a
// sharp foreground edge is not washed over by the blurred background behind it.
void ApplyDefocus(const scene::ColorSensor& sensor, const scene::CameraIntrinsics& camera, const cv::Mat& depth_m,
                  cv::Mat& color_bgr);

// color_bgr: CV_32FC3 linear light, unclipped (ActsOnLight), replaced by its CV_8UC3 sRGB
// image; or CV_8UC3, left as it is. Each linear value is dimmed by
// 1 - vignetting * (r / r_corner)^2 with r its distance from the principal point (r_corner: the
// farthest image corner's), turned into full_well_e * value electrons, given Gaussian noise of
// variance electrons + read_noise_e^2 (shot noise, Poisson's large-count limit, plus read
// noise), clipped to [0, 1] (the full well) and encoded. Every draw comes from `seed` (the
// frame's), per row, so the result does not depend on threads.
void ApplyColorSensor(const scene::ColorSensor& sensor, const scene::CameraIntrinsics& camera,
                      uint64_t seed, cv::Mat& color_bgr);

}  // namespace berrysynth::renderer

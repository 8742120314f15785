// The colour camera's sensor after the optics: vignetting, then shot and read noise, on the
// finished (distorted, if the lens distorts) sRGB image. Exposure and white balance are gains
// the raster pass applies before values clip (scene::ColorSensor::gain_rgb), so they are not
// repeated here.
#pragma once

#include <opencv2/core.hpp>
#include <cstdint>

#include "scene/camera.h"
#include "scene/frame.h"

namespace berrysynth::renderer {

// color_bgr: CV_8UC3 sRGB, changed in place. Each pixel value is taken to linear light, dimmed
// by 1 - vignetting * (r / r_corner)^2 with r its distance from the principal point (r_corner:
// the farthest image corner's), turned into full_well_e * value electrons, given Gaussian noise
// of variance electrons + read_noise_e^2 (shot noise, Poisson's large-count limit, plus read
// noise), and encoded back. Every draw comes from `seed` (the frame's), per row, so the result
// does not depend on threads.
void ApplyColorSensor(const scene::ColorSensor& sensor, const scene::CameraIntrinsics& camera,
                      uint64_t seed, cv::Mat& color_bgr);

}  // namespace berrysynth::renderer

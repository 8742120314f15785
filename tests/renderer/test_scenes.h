// Frames built in code for the renderer tests, with analytic answers.
#pragma once

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>

#include "scene/frame.h"

namespace berrysynth::testing {

// A UV sphere of `radius` (metres) whose -Z pole is a vertex, `rings` x `segments` quads.
std::shared_ptr<const scene::Asset> SphereAsset(double radius, int rings, int segments, uint32_t id);

// A square of 2 * half_size_m facing the camera (normal -Z) at z = 0 in its own frame, two
// triangles of one grey.
std::shared_ptr<const scene::Asset> SquareAsset(double half_size_m, uint32_t id, float grey = 0.5f);

// A camera at the world origin looking along +Z (world = camera frame), odd image size so
// that the optical axis runs through the centre of pixel (cx, cy).
scene::FrameDescription AxisFrame(int width = 321, int height = 241, double f = 300);

// Writes a CV_8UC3 BGR image as binary PPM (the picture tests: no codec needed to look).
void WritePpm(const std::filesystem::path& file, const cv::Mat& bgr);

}  // namespace berrysynth::testing

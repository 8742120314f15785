// sRGB <-> linear RGB (IEC 61966-2-1). Files and specs hold sRGB; shading is linear.
#pragma once

#include <Eigen/Core>

namespace berrysynth::scene {

float SrgbToLinear(float c);  // c in [0, 1], clamped
float LinearToSrgb(float c);  // c clamped to [0, 1]
Eigen::Vector3f SrgbToLinear(const Eigen::Vector3f& c);

}  // namespace berrysynth::scene

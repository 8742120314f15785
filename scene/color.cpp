#include "scene/color.h"

#include <algorithm>
#include <cmath>

namespace berrysynth::scene {

float SrgbToLinear(float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float LinearToSrgb(float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f;
}

Eigen::Vector3f SrgbToLinear(const Eigen::Vector3f& c) {
    return {SrgbToLinear(c.x()), SrgbToLinear(c.y()), SrgbToLinear(c.z())};
}

}  // namespace berrysynth::scene

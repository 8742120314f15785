// sRGB <-> linear RGB (IEC 61966-2-1). Files and specs hold sRGB; shading is linear.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>

namespace berrysynth::scene {

// c is clamped to [0, 1]. The float and double versions are one formula in two precisions (they
// differ in the last bits); each caller keeps the precision its assets were made with.
float SrgbToLinear(float c);
double SrgbToLinear(double c);
float LinearToSrgb(float c);
double LinearToSrgb(double c);
Eigen::Vector3f SrgbToLinear(const Eigen::Vector3f& c);
// 8-bit sRGB code values: the code of linear c (LinearToSrgb(c) * 255, rounded), and the linear
// value of each code (SrgbToLinear(v / 255), indexed by v).
uint8_t LinearToSrgb8(float c);
const std::array<float, 256>& Srgb8ToLinear();

// A jitter of an sRGB colour in HSV (the hexcone model on the sRGB values, as image tools do):
// the hue turned by hue_deg, wrapping around; saturation and value multiplied by their factors,
// then clamped to [0, 1]. The defaults change nothing.
struct HsvJitter {
    double hue_deg = 0, saturation = 1, value = 1;
};
Eigen::Vector3d JitterHsv(const Eigen::Vector3d& srgb, const HsvJitter& jitter);
// A spec's colour: sRGB in [0, 1], jittered first when `jitter` is given, to linear RGB in float
// (as specs' colours always were converted).
Eigen::Vector3f SpecColorToLinear(const Eigen::Vector3d& srgb,
                                  const std::optional<HsvJitter>& jitter);

// The linear-RGB colour of a black body at `kelvin` (2000-15000 K), luminance 1: the Planckian
// locus fit of Kim et al. (2002, US patent 7,024,034; the "Planckian locus" approximation),
// xyY -> XYZ -> linear sRGB (IEC 61966-2-1 matrix).
Eigen::Vector3f BlackBodyRgb(double kelvin);

// The channel gains of a camera whose white balance corrects for a black body at `kelvin`:
// BlackBodyRgb(6500) / BlackBodyRgb(kelvin), luminance 1 (so 6500 K gives exactly 1, 1, 1; a
// lower setting turns a daylight scene blue, as on a real camera).
Eigen::Vector3f WhiteBalanceGains(double kelvin);

}  // namespace berrysynth::scene

#include "scene/color.h"

#include <algorithm>
#include <cmath>

namespace berrysynth::scene {

namespace {

// T(constant) rounds each constant to the float literal that the float path had (0.04045f, ...).
template <typename T>
T Decode(T c) {
    c = std::clamp(c, T(0), T(1));
    return c <= T(0.04045) ? c / T(12.92) : std::pow((c + T(0.055)) / T(1.055), T(2.4));
}

template <typename T>
T Encode(T c) {
    c = std::clamp(c, T(0), T(1));
    return c <= T(0.0031308) ? T(12.92) * c : T(1.055) * std::pow(c, T(1) / T(2.4)) - T(0.055);
}

}  // namespace

float SrgbToLinear(float c) { return Decode(c); }
double SrgbToLinear(double c) { return Decode(c); }
float LinearToSrgb(float c) { return Encode(c); }
double LinearToSrgb(double c) { return Encode(c); }

uint8_t LinearToSrgb8(float c) { return static_cast<uint8_t>(std::lround(255 * LinearToSrgb(c))); }

const std::array<float, 256>& Srgb8ToLinear() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t;
        for (int v = 0; v < 256; ++v) t[v] = SrgbToLinear(v / 255.0f);
        return t;
    }();
    return table;
}

Eigen::Vector3f SrgbToLinear(const Eigen::Vector3f& c) {
    return {SrgbToLinear(c.x()), SrgbToLinear(c.y()), SrgbToLinear(c.z())};
}

Eigen::Vector3d JitterHsv(const Eigen::Vector3d& srgb, const HsvJitter& jitter) {
    const Eigen::Vector3d c = srgb.cwiseMax(0).cwiseMin(1);
    const double max = c.maxCoeff(), chroma = max - c.minCoeff();
    double hue = 0;  // degrees; a grey has none, and no shift changes it
    if (chroma > 0) {
        hue = max == c.x()   ? 60 * std::fmod((c.y() - c.z()) / chroma + 6, 6)
              : max == c.y() ? 60 * ((c.z() - c.x()) / chroma + 2)
                             : 60 * ((c.x() - c.y()) / chroma + 4);
    }
    hue = std::fmod(hue + jitter.hue_deg, 360);
    if (hue < 0) hue += 360;
    const double s = std::clamp((max > 0 ? chroma / max : 0) * jitter.saturation, 0.0, 1.0);
    const double v = std::clamp(max * jitter.value, 0.0, 1.0);
    const double top = v * s, h = hue / 60;
    const double mid = top * (1 - std::abs(std::fmod(h, 2) - 1));
    Eigen::Vector3d rgb;
    switch (static_cast<int>(h)) {
        case 0: rgb = {top, mid, 0}; break;
        case 1: rgb = {mid, top, 0}; break;
        case 2: rgb = {0, top, mid}; break;
        case 3: rgb = {0, mid, top}; break;
        case 4: rgb = {mid, 0, top}; break;
        default: rgb = {top, 0, mid}; break;  // 5, and 6 where hue rounds to 360
    }
    return rgb + Eigen::Vector3d::Constant(v - top);
}

Eigen::Vector3f SpecColorToLinear(const Eigen::Vector3d& srgb,
                                  const std::optional<HsvJitter>& jitter) {
    return SrgbToLinear(Eigen::Vector3f((jitter ? JitterHsv(srgb, *jitter) : srgb).cast<float>()));
}

Eigen::Vector3f BlackBodyRgb(double kelvin) {
    const double t = kelvin, t2 = t * t, t3 = t2 * t;
    const double x = t < 4000 ? -0.2661239e9 / t3 - 0.2343589e6 / t2 + 0.8776956e3 / t + 0.179910
                              : -3.0258469e9 / t3 + 2.1070379e6 / t2 + 0.2226347e3 / t + 0.240390;
    const double x2 = x * x, x3 = x2 * x;
    const double y = t < 2222   ? -1.1063814 * x3 - 1.34811020 * x2 + 2.18555832 * x - 0.20219683
                     : t < 4000 ? -0.9549476 * x3 - 1.37418593 * x2 + 2.09137015 * x - 0.16748867
                                : 3.0817580 * x3 - 5.87338670 * x2 + 3.75112997 * x - 0.37001483;
    const double cx = x / y, cz = (1 - x - y) / y;  // XYZ with Y = 1
    const Eigen::Vector3d rgb(3.2404542 * cx - 1.5371385 - 0.4985314 * cz,
                              -0.9692660 * cx + 1.8760108 + 0.0415560 * cz,
                              0.0556434 * cx - 0.2040259 + 1.0572252 * cz);
    return rgb.cwiseMax(1e-4).cast<float>();
}

Eigen::Vector3f WhiteBalanceGains(double kelvin) {
    const Eigen::Vector3f g = BlackBodyRgb(6500).cwiseQuotient(BlackBodyRgb(kelvin));
    return g / (0.2126f * g.x() + 0.7152f * g.y() + 0.0722f * g.z());
}

}  // namespace berrysynth::scene

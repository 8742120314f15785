#include "scene/rng.h"

#include <cmath>
#include <numbers>

#include "scene/error.h"

namespace berrysynth::scene {
namespace {

constexpr uint64_t kGoldenGamma = 0x9e3779b97f4a7c15ULL;  // splitmix64's increment

}  // namespace

uint64_t SplitMix64(uint64_t x) {
    x += kGoldenGamma;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

uint64_t FrameSeed(uint64_t spec_seed, int64_t frame_index) {
    return SplitMix64(SplitMix64(spec_seed) ^ static_cast<uint64_t>(frame_index));
}

// NextU64 adds the gamma before SplitMix64 adds it again: starting one gamma lower undoes the
// first of the two.
Rng Rng::SplitMix64Reference(uint64_t seed) { return Rng(seed - kGoldenGamma); }

uint64_t Rng::NextU64() {
    state_ += kGoldenGamma;
    return SplitMix64(state_);
}

double Rng::Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

double Rng::Uniform(double a, double b) { return a + (b - a) * Uniform(); }

float Rng::UniformFloat(float a, float b) { return a + static_cast<float>(Uniform()) * (b - a); }

namespace {
// Box-Muller's radius and angle of two uniforms in [0, 1); 1 - u1 is in (0, 1]: log is finite.
double BoxMullerRadius(double u1) { return std::sqrt(-2.0 * std::log(1.0 - u1)); }
double BoxMullerAngle(double u2) { return 2.0 * std::numbers::pi * u2; }
}  // namespace

double Rng::Normal() {
    const double r = BoxMullerRadius(Uniform());
    return r * std::cos(BoxMullerAngle(Uniform()));
}

std::pair<double, double> Rng::NormalPair() {
    const double r = BoxMullerRadius(Uniform());
    const double angle = BoxMullerAngle(Uniform());
    return {r * std::cos(angle), r * std::sin(angle)};
}

int Rng::UniformInt(int n) {
    BERRYSYNTH_CHECK(n > 0);
    return static_cast<int>(Uniform() * n);
}

}  // namespace berrysynth::scene

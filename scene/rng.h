// The one random number generator of berrysynth: small, fast and the same on every platform
// (std:: distributions are implementation-defined, which would break bitwise reproducibility).
#pragma once

#include <cstdint>
#include <utility>

namespace berrysynth::scene {

// splitmix64 (Steele, Lea, Flood 2014): a good 64-bit mixer, used to derive independent seeds.
uint64_t SplitMix64(uint64_t x);

// The seed of frame `frame_index` depends on (spec seed, index) alone, so a frame re-renders by
// itself, in any order, on any shard.
uint64_t FrameSeed(uint64_t spec_seed, int64_t frame_index);

class Rng {
public:
    explicit Rng(uint64_t seed) : state_(seed) {}
    // The sequence of the reference splitmix64 (Vigna, prng.di.unimi.it/splitmix64.c) seeded with
    // `seed`: its first draw is SplitMix64(seed). Rng(seed) is that sequence one draw later. The
    // procedural plants draw from this one, so that a leaf's seed keeps making the same leaf.
    static Rng SplitMix64Reference(uint64_t seed);

    uint64_t NextU64();
    double Uniform();                    // [0, 1)
    double Uniform(double a, double b);  // [a, b)
    double Normal();                     // standard normal (Box-Muller, no cached pair)
    // Two independent standard normals, both halves of one Box-Muller pair (Normal()'s first, then
    // its sine partner): half the logs and roots per draw.
    std::pair<double, double> NormalPair();
    int UniformInt(int n);               // [0, n)
    // a + float(Uniform()) * (b - a) in float arithmetic, which can round up to b.
    float UniformFloat(float a, float b);

private:
    uint64_t state_;
};

}  // namespace berrysynth::scene

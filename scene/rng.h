// The one random number generator of berrysynth: small, fast and the same on every platform
// (std:: distributions are implementation-defined, which would break bitwise reproducibility).
#pragma once

#include <cstdint>

namespace berrysynth::scene {

// splitmix64 (Steele, Lea, Flood 2014): a good 64-bit mixer, used to derive independent seeds.
uint64_t SplitMix64(uint64_t x);

// The seed of frame `frame_index` depends on (spec seed, index) alone, so a frame re-renders by
// itself, in any order, on any shard.
uint64_t FrameSeed(uint64_t spec_seed, int64_t frame_index);

class Rng {
public:
    explicit Rng(uint64_t seed) : state_(seed) {}
    uint64_t NextU64();
    double Uniform();                    // [0, 1)
    double Uniform(double a, double b);  // [a, b)
    double Normal();                     // standard normal (Box-Muller, no cached pair)
    int UniformInt(int n);               // [0, n)

private:
    uint64_t state_;
};

}  // namespace berrysynth::scene

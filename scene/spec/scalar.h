// A number in a scene spec: a constant or a distribution that the sampler draws from.
#pragma once

#include <vector>

#include "scene/error.h"
#include "scene/rng.h"

namespace berrysynth::scene {

struct Scalar {
    enum class Kind { kConstant, kUniform, kNormal, kLogUniform, kChoice };
    Kind kind = Kind::kConstant;
    double a = 0;  // constant value; uniform/log_uniform low; normal mean
    double b = 0;  // uniform/log_uniform high; normal std
    double min = -1e300, max = 1e300;  // normal: truncation bounds (rejection)
    std::vector<double> choices;
    std::vector<double> weights;  // choice: empty means equal weights
    FileLoc loc;

    static Scalar Constant(double value, FileLoc loc = {});
    double Sample(Rng& rng) const;
    // The smallest and largest value Sample can return (for range checks at load time).
    double Lowest() const;
    double Highest() const;
};

}  // namespace berrysynth::scene

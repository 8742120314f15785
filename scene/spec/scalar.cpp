#include "scene/spec/scalar.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace berrysynth::scene {

Scalar Scalar::Constant(double value, FileLoc loc) {
    Scalar s;
    s.a = value;
    s.loc = std::move(loc);
    return s;
}

double Scalar::Sample(Rng& rng) const {
    switch (kind) {
        case Kind::kConstant:
            return a;
        case Kind::kUniform:
            return rng.Uniform(a, b);
        case Kind::kLogUniform:
            return std::exp(rng.Uniform(std::log(a), std::log(b)));
        case Kind::kNormal:
            // The loader guarantees that [min, max] holds a reasonable share of the mass.
            for (int i = 0; i < 1000; ++i) {
                const double x = a + b * rng.Normal();
                if (x >= min && x <= max) return x;
            }
            return std::clamp(a, min, max);
        case Kind::kChoice: {
            if (weights.empty()) return choices[rng.UniformInt(static_cast<int>(choices.size()))];
            const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
            double r = rng.Uniform() * total;
            for (size_t i = 0; i < choices.size(); ++i) {
                if (r < weights[i]) return choices[i];
                r -= weights[i];
            }
            return choices.back();
        }
    }
    return a;
}

double Scalar::Lowest() const {
    switch (kind) {
        case Kind::kConstant:
        case Kind::kUniform:
        case Kind::kLogUniform:
            return a;
        case Kind::kNormal:
            return min;
        case Kind::kChoice:
            return *std::min_element(choices.begin(), choices.end());
    }
    return a;
}

double Scalar::Highest() const {
    switch (kind) {
        case Kind::kConstant:
            return a;
        case Kind::kUniform:
        case Kind::kLogUniform:
            return b;
        case Kind::kNormal:
            return max;
        case Kind::kChoice:
            return *std::max_element(choices.begin(), choices.end());
    }
    return a;
}

}  // namespace berrysynth::scene

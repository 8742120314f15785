#include "scene/procedural/ground.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "scene/color.h"
#include "scene/rng.h"

namespace berrysynth::scene {
namespace {

constexpr int kTilePx = 1024;  // 1 mm texels: finer than a pixel's footprint at working distances

// Value noise on a lattice of cells_x x cells_y cells that wraps around the tile (so that the
// tile repeats without seams), smoothly interpolated; values in [0, 1].
class PeriodicNoise {
public:
    PeriodicNoise(int cells_x, int cells_y, Rng& rng)
        : cells_x_(cells_x), cells_y_(cells_y), values_(static_cast<size_t>(cells_x) * cells_y) {
        for (float& v : values_) v = static_cast<float>(rng.Uniform());
    }
    // (x, y) in tile units [0, 1).
    float At(float x, float y) const {
        const float fx = x * cells_x_, fy = y * cells_y_;
        const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
        const float tx = Smooth(fx - x0), ty = Smooth(fy - y0);
        const auto v = [&](int i, int j) { return values_[static_cast<size_t>(j % cells_y_) * cells_x_ + i % cells_x_]; };
        const float top = v(x0, y0) + (v(x0 + 1, y0) - v(x0, y0)) * tx;
        const float bottom = v(x0, y0 + 1) + (v(x0 + 1, y0 + 1) - v(x0, y0 + 1)) * tx;
        return top + (bottom - top) * ty;
    }

private:
    static float Smooth(float t) { return t * t * (3 - 2 * t); }
    int cells_x_, cells_y_;
    std::vector<float> values_;
};

// Octaves from cells_x x cells_y lattice cells per tile upwards, each twice as fine and half as
// strong; values in [0, 1].
class Fbm {
public:
    Fbm(int cells_x, int cells_y, int octaves, Rng& rng) {
        for (int o = 0; o < octaves; ++o) layers_.emplace_back(cells_x << o, cells_y << o, rng);
    }
    float At(float x, float y) const {
        float sum = 0, weight = 1, total = 0;
        for (const PeriodicNoise& n : layers_) {
            sum += weight * n.At(x, y);
            total += weight;
            weight *= 0.5f;
        }
        return sum / total;
    }

private:
    std::vector<PeriodicNoise> layers_;
};

}  // namespace

GroundTile MakeGroundTile(GroundKind kind, uint64_t seed) {
    Rng rng(seed);
    GroundTile tile;
    Texture& t = tile.texture;
    t.width = t.height = kTilePx;
    t.rgba.resize(static_cast<size_t>(4) * kTilePx * kTilePx);
    // Soil: lumps of 1-6 cm (fBm), darker moist patches, bright grit. Mulch: a nearly uniform
    // film with faint streaks along the roll (noise stretched along x). Table: laminate grain,
    // fine stripes along x with a slow waviness.
    const Fbm coarse = kind == GroundKind::kSoil ? Fbm(16, 16, 5, rng) : kind == GroundKind::kPlasticMulch ? Fbm(2, 32, 3, rng) : Fbm(4, 4, 3, rng);
    const Fbm fine = kind == GroundKind::kSoil ? Fbm(8, 8, 2, rng) : Fbm(64, 64, 2, rng);
    double sum = 0;
    for (int y = 0; y < kTilePx; ++y) {
        for (int x = 0; x < kTilePx; ++x) {
            const float u = (x + 0.5f) / kTilePx, v = (y + 0.5f) / kTilePx;
            float f = 1;
            switch (kind) {
                case GroundKind::kSoil: {
                    const float lumps = coarse.At(u, v);
                    const float moist = std::clamp((fine.At(u, v) - 0.55f) * 4, 0.0f, 1.0f);
                    f = (0.45f + 0.55f * lumps) * (1 - 0.35f * moist);
                    if (rng.Uniform() < 0.015) f = std::min(1.0f, f * 1.8f);  // grit
                    break;
                }
                case GroundKind::kPlasticMulch:
                    f = 0.85f + 0.1f * coarse.At(u, v) + 0.05f * fine.At(u, v);
                    break;
                case GroundKind::kTable: {
                    const float wave = coarse.At(u, v);
                    const float grain = 0.5f + 0.5f * std::sin(2 * 3.14159265f * (v * 180 + 6 * wave));
                    f = 0.82f + 0.1f * grain + 0.08f * fine.At(u, v);
                    break;
                }
            }
            sum += f;
            const uint8_t code = LinearToSrgb8(f);
            uint8_t* p = &t.rgba[4 * (static_cast<size_t>(y) * kTilePx + x)];
            p[0] = p[1] = p[2] = code;
            p[3] = 255;
        }
    }
    tile.mean_factor = static_cast<float>(sum / (static_cast<double>(kTilePx) * kTilePx));
    return tile;
}

}  // namespace berrysynth::scene

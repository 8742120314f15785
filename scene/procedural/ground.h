// Procedural ground textures: the fine variation of soil, plastic mulch and a laminate bench top
// that a plain colour lacks (clods, grit, film streaks, wood grain). Plain C++, deterministic for
// a seed.
#pragma once

#include <cstdint>

#include "scene/mesh.h"

namespace berrysynth::scene {

enum class GroundKind { kSoil, kPlasticMulch, kTable };

// One seamless square tile of kGroundTileM metres: the albedo factor per texel (grey, sRGB-coded
// like every texture, opaque), to multiply the ground's colour, and the factor's linear mean, by
// which that colour is divided so that the material keeps its mean albedo.
inline constexpr double kGroundTileM = 1.0;
struct GroundTile {
    Texture texture;
    float mean_factor = 1;
};
GroundTile MakeGroundTile(GroundKind kind, uint64_t seed);

}  // namespace berrysynth::scene

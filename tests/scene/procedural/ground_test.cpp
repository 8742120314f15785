#include "scene/procedural/ground.h"

#include <gtest/gtest.h>

#include <cmath>

#include "scene/color.h"

namespace berrysynth::scene {
namespace {

// The linear factor of texel (x, y).
float Factor(const Texture& t, int x, int y) { return SrgbToLinear(t.rgba[4 * (static_cast<size_t>(y) * t.width + x)] / 255.0f); }

class GroundTileTest : public ::testing::TestWithParam<GroundKind> {};

TEST_P(GroundTileTest, IsAnOpaqueSeamlessVariationWithTheMeanItReports) {
    const GroundTile tile = MakeGroundTile(GetParam(), 7);
    const Texture& t = tile.texture;
    ASSERT_EQ(t.width, 1024);
    ASSERT_EQ(t.height, 1024);
    EXPECT_FALSE(t.HasHoles());
    double sum = 0, sum2 = 0;
    for (int y = 0; y < t.height; ++y) {
        for (int x = 0; x < t.width; ++x) {
            const double f = Factor(t, x, y);
            sum += f, sum2 += f * f;
        }
    }
    const double n = static_cast<double>(t.width) * t.height, mean = sum / n;
    EXPECT_NEAR(tile.mean_factor, mean, 2e-3);  // up to the texels' 8-bit rounding
    EXPECT_GT(std::sqrt(sum2 / n - mean * mean), 0.01) << "no visible variation";
    // Seamless: across the tile's edge neighbours differ no more than inside it.
    double inside = 0, across_x = 0, across_y = 0;
    for (int i = 0; i < t.width; ++i) {
        inside += std::abs(Factor(t, 1, i) - Factor(t, 0, i)) + std::abs(Factor(t, i, 1) - Factor(t, i, 0));
        across_x += std::abs(Factor(t, 0, i) - Factor(t, t.width - 1, i));
        across_y += std::abs(Factor(t, i, 0) - Factor(t, i, t.height - 1));
    }
    EXPECT_LT(across_x + across_y, 1.5 * inside + 1.0);
}

TEST_P(GroundTileTest, IsDeterministicForASeed) {
    EXPECT_EQ(MakeGroundTile(GetParam(), 3).texture.rgba, MakeGroundTile(GetParam(), 3).texture.rgba);
    EXPECT_NE(MakeGroundTile(GetParam(), 3).texture.rgba, MakeGroundTile(GetParam(), 4).texture.rgba);
}

INSTANTIATE_TEST_SUITE_P(Kinds, GroundTileTest, ::testing::Values(GroundKind::kSoil, GroundKind::kPlasticMulch, GroundKind::kTable));

}  // namespace
}  // namespace berrysynth::scene

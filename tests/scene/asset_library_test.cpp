#include "scene/asset_library.h"

#include <gtest/gtest.h>

#include "scene/occupancy_grid.h"

namespace berrysynth::scene {
namespace {

// Bent berries have an axis a little off -Z in the generator frame; their model frame must still
// put stem-to-tip on +Z to float precision (it once missed by 0.2 degrees).
TEST(AssetLibraryTest, ModelFrameTakesTheAxisOfBentBerriesToPlusZ) {
    for (double bend : {-0.3, -0.1, 0.0, 0.05, 0.3}) {
        StrawberryParams p = DefaultStrawberry(StrawberryShape::kConical);
        p.bend = bend;
        p.lod = 0;
        const Strawberry berry = GenerateStrawberry(p);
        const Asset a = MakeFruitAsset(berry.fruit, berry.stem, berry.tip, "test");
        const Eigen::Vector3f axis = (a.axis->tip - a.axis->stem).normalized();
        SCOPED_TRACE(bend);
        EXPECT_NEAR(axis.x(), 0, 1e-6);
        EXPECT_NEAR(axis.y(), 0, 1e-6);
        EXPECT_NEAR(axis.z(), 1, 1e-6);
        // The origin is the centre of the model's bounding box (DATASET.md).
        const Bounds b = ComputeBounds(a.mesh);
        EXPECT_LT(b.Centre().norm(), 1e-6);
    }
}

TEST(OccupancyGridTest, SpheresTouchingTheSurfaceIntersectAndOthersDoNot) {
    Mesh quad;  // 10 cm square at z = 0
    quad.positions = {{0, 0, 0}, {0.1f, 0, 0}, {0.1f, 0.1f, 0}, {0, 0.1f, 0}};
    for (int i = 0; i <= 20; ++i) {  // small triangles, as leaves have
        for (int j = 0; j <= 20; ++j) quad.positions.emplace_back(0.005f * i, 0.005f * j, 0);
    }
    for (int i = 0; i < 20; ++i) {
        for (int j = 0; j < 20; ++j) {
            const int v = 4 + i * 21 + j;
            quad.triangles.emplace_back(v, v + 21, v + 22);
            quad.triangles.emplace_back(v, v + 22, v + 1);
        }
    }
    const OccupancyGrid grid(quad, 0.005f);
    EXPECT_TRUE(grid.IntersectsSphere({0.05f, 0.05f, 0.01f}, 0.012f));
    EXPECT_FALSE(grid.IntersectsSphere({0.05f, 0.05f, 0.03f}, 0.012f));   // above it
    EXPECT_FALSE(grid.IntersectsSphere({0.2f, 0.05f, 0.0f}, 0.012f));     // beside it
    EXPECT_TRUE(grid.IntersectsSphere({0.115f, 0.05f, 0.0f}, 0.02f));     // reaching over the edge
}

}  // namespace
}  // namespace berrysynth::scene

#include "scene/asset_library.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>

#include "scene/occupancy_grid.h"
#include "scene/procedural/foliage.h"
#include "scene/rng.h"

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

// Against a brute force over the cells that hold a vertex, an edge midpoint or a centroid: a
// generated plant (negative coordinates included) and random spheres near it and around it.
TEST(OccupancyGridTest, AgreesWithEveryOccupiedCellTestedOneByOne) {
    PlantParams params = DefaultPlant();
    params.leaf_count = 6;
    params.lod = 0.35f;
    const Mesh leaves = GeneratePlant(params).leaves;
    constexpr float kCell = 0.005f;
    const OccupancyGrid grid(leaves, kCell);
    std::set<std::array<int, 3>> cells;
    for (const Eigen::Vector3i& t : leaves.triangles) {
        const Eigen::Vector3f& a = leaves.positions[t[0]];
        const Eigen::Vector3f& b = leaves.positions[t[1]];
        const Eigen::Vector3f& c = leaves.positions[t[2]];
        for (const Eigen::Vector3f& p : {a, b, c, Eigen::Vector3f(0.5f * (a + b)), Eigen::Vector3f(0.5f * (b + c)),
                                         Eigen::Vector3f(0.5f * (c + a)), Eigen::Vector3f((a + b + c) / 3)}) {
            cells.insert({static_cast<int>(std::floor(p.x() / kCell)), static_cast<int>(std::floor(p.y() / kCell)),
                          static_cast<int>(std::floor(p.z() / kCell))});
        }
    }
    const Bounds bounds = ComputeBounds(leaves);
    Rng rng(5);
    int hits = 0;
    for (int n = 0; n < 300; ++n) {
        // Half near a vertex, half anywhere in and around the plant's box.
        Eigen::Vector3f centre;
        const Eigen::Vector3f& vertex = leaves.positions[rng.UniformInt(static_cast<int>(leaves.positions.size()))];
        for (int i = 0; i < 3; ++i) {
            centre[i] = static_cast<float>(n % 2 ? vertex[i] + rng.Uniform(-0.02, 0.02)
                                                 : rng.Uniform(bounds.min[i] - 0.05, bounds.max[i] + 0.05));
        }
        const float radius = static_cast<float>(rng.Uniform(0.001, 0.03));
        bool expected = false;
        for (const auto& [x, y, z] : cells) {
            const Eigen::Vector3f lo = Eigen::Vector3f(x, y, z) * kCell;
            const Eigen::Vector3f nearest = centre.cwiseMax(lo).cwiseMin(lo + Eigen::Vector3f::Constant(kCell));
            expected = expected || (nearest - centre).squaredNorm() <= radius * radius;
        }
        hits += expected;
        EXPECT_EQ(grid.IntersectsSphere(centre, radius), expected) << centre.transpose() << " r " << radius;
    }
    EXPECT_GT(hits, 30);  // both answers are tested
    EXPECT_LT(hits, 270);
    EXPECT_FALSE(OccupancyGrid(Mesh{}, kCell).IntersectsSphere(Eigen::Vector3f::Zero(), 1.0f));
}

}  // namespace
}  // namespace berrysynth::scene

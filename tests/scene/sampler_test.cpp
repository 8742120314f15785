#include "scene/sampler.h"

#include <gtest/gtest.h>

#include "tests/test_paths.h"

namespace berrysynth::scene {
namespace {

// scenes/foliage.yaml hangs procedural berries on stalks from three plants: every berry's body
// (the sphere of its width the sampler keeps free) holds no leaf vertex, and every stalk rises
// from its berry to a point among the plant's leaves.
TEST(SamplerTest, BerriesOnPlantsHangOnRisingStalksClearOfTheLeaves) {
    const SceneSpec spec = LoadSceneSpec(testing::SourceDir() / "scenes/foliage.yaml");
    const AssetLibrary assets(spec);
    for (int64_t frame_index = 0; frame_index < 3; ++frame_index) {
        const FrameDescription f = SampleFrame(spec, assets, frame_index);
        std::vector<const Instance*> fruit, stalks, plants;
        for (const Instance& inst : f.instances) {
            if (inst.category == Category::kFruit) fruit.push_back(&inst);
            if (inst.category == Category::kPeduncle) stalks.push_back(&inst);
            if (inst.category == Category::kLeaf) plants.push_back(&inst);
        }
        ASSERT_EQ(plants.size(), 3u);
        ASSERT_GE(fruit.size(), 6u);
        ASSERT_EQ(stalks.size(), fruit.size());
        for (size_t k = 0; k < fruit.size(); ++k) {
            const Instance& berry = *fruit[k];
            const Eigen::Vector3f size = ComputeBounds(berry.asset->mesh).Size();
            const double radius = 0.5 * std::max(size.x(), size.y());
            const Eigen::Vector3d centre = berry.world_from_object.translation();
            for (const Instance* p : plants) {
                for (const Eigen::Vector3f& v : p->asset->mesh.positions) {
                    ASSERT_GE((p->world_from_object * v.cast<double>() - centre).norm(), radius) << "frame " << frame_index << " fruit " << k;
                }
            }
            const Eigen::Vector3d stem = berry.world_from_object * berry.asset->axis->stem.cast<double>();
            double highest = stem.z();
            for (const Eigen::Vector3f& v : stalks[k]->asset->mesh.positions) highest = std::max(highest, (stalks[k]->world_from_object * v.cast<double>()).z());
            EXPECT_GT(highest, stem.z() + 0.01) << "frame " << frame_index << " fruit " << k;
        }
    }
}

}  // namespace
}  // namespace berrysynth::scene

// Overrides (SpecOverride) and sweep files: where overrides land, that the result is an
// ordinary spec, and that their errors point at the sweep file.
#include <gtest/gtest.h>

#include "scene/spec/scene_spec.h"
#include "scene/spec/sweep_spec.h"
#include "tests/test_paths.h"

namespace berrysynth::scene {
namespace {

const FileLoc kAt{"sweep.yaml", 7, 9};

std::filesystem::path Scenes() { return testing::SourceDir() / "scenes"; }

TEST(SpecOverrideTest, OverridesReachOwnAndIncludedSectionsAndAddMissingKeys) {
    const SceneSpec s = LoadSceneSpec(Scenes() / "realsense.yaml",
                                      {{"sensor.depth_noise", "none", kAt},      // realsense.yaml's own section
                                       {"lights.0.intensity", "7", kAt},         // inherited from demo.yaml
                                       {"fruit.1.count", "{choice: [0, 2]}", kAt}});  // not in demo.yaml
    EXPECT_FALSE(s.sensor.stereo_depth);
    EXPECT_EQ(s.lights.at(0).intensity.kind, Scalar::Kind::kConstant);
    EXPECT_EQ(s.lights.at(0).intensity.a, 7);
    EXPECT_EQ(s.fruit.at(1).count.choices, (std::vector<double>{0, 2}));
    EXPECT_EQ(s.fruit.at(1).count.loc.ToString(), "sweep.yaml:7:9");
    EXPECT_TRUE(s.camera.realsense) << "the rest of realsense.yaml still holds";

    // The resolved spec is an ordinary spec with the overrides written in.
    const SceneSpec again = ParseSceneSpec(ResolvedSpecYaml(s), Scenes() / "resolved.yaml");
    EXPECT_FALSE(again.sensor.stereo_depth);
    EXPECT_EQ(again.lights.at(0).intensity.a, 7);
    EXPECT_EQ(again.fruit.at(1).count.choices, (std::vector<double>{0, 2}));
    EXPECT_EQ(ResolvedSpecYaml(again).substr(ResolvedSpecYaml(again).find('\n')),
              ResolvedSpecYaml(s).substr(ResolvedSpecYaml(s).find('\n')));
}

std::string ErrorOf(const SpecOverride& o) {
    try {
        LoadSceneSpec(Scenes() / "demo.yaml", {o});
    } catch (const Error& e) {
        return e.what();
    }
    ADD_FAILURE() << "no error for " << o.path << ": " << o.value_yaml;
    return "";
}

TEST(SpecOverrideTest, ErrorsInsideTheValueOrThePathPointAtTheOverride) {
    EXPECT_EQ(ErrorOf({"lights.0.intensity", "{uniform: [3, 1]}", kAt}),
              "sweep.yaml:7:9: lights[].intensity: uniform low 3 is above high 1; swap them");
    EXPECT_EQ(ErrorOf({"fruit.0.cont", "1", kAt}), "sweep.yaml:7:9: unknown key 'cont' in fruit[] (did you mean 'count'?)");
    EXPECT_EQ(ErrorOf({"fruit.6.count", "1", kAt}),
              "sweep.yaml:7:9: override 'fruit.6.count': fruit is a list of 6; '6' is not one of its indices (0 to 5)");
    EXPECT_EQ(ErrorOf({"sensor.depth_noise", "realsense", kAt}),
              "sweep.yaml:7:9: sensor.depth_noise: realsense needs camera.preset (the stereo baseline comes from the camera model)");
}

TEST(SweepSpecTest, GridIsEveryCombinationLastKeyFastest) {
    const SweepSpec sweep = LoadSweepSpec(Scenes() / "sweep_light_noise.yaml");
    EXPECT_EQ(sweep.base, Scenes() / "realsense.yaml");
    ASSERT_EQ(sweep.points.size(), 8u);
    EXPECT_EQ(sweep.points[0].name, "lights.0.intensity=1.5,fruit.0.count=0,sensor.depth_noise=none");
    EXPECT_EQ(sweep.points[1].name, "lights.0.intensity=1.5,fruit.0.count=0,sensor.depth_noise=realsense");
    EXPECT_EQ(sweep.points[7].name, "lights.0.intensity=3.0,fruit.0.count=1,sensor.depth_noise=realsense");
    EXPECT_EQ(sweep.points[2].overrides.at(1).value_yaml, "1");
    EXPECT_EQ(sweep.points[2].overrides.at(1).loc.ToString(), (Scenes() / "sweep_light_noise.yaml").string() + ":8:3");
    for (const SweepPoint& p : sweep.points) EXPECT_NO_THROW(LoadSceneSpec(sweep.base, p.overrides)) << p.name;
}

}  // namespace
}  // namespace berrysynth::scene

#include <gtest/gtest.h>

#include "scene/spec/scene_spec.h"
#include "tests/test_paths.h"

namespace berrysynth::scene {
namespace {

// A valid spec whose mesh path resolves against the source tree's tests/ folder.
std::string Spec(const std::string& fruit_extra = "", const std::string& camera_extra = "") {
    return "seed: 3\nframes: 2\ncamera:\n  intrinsics: {width: 64, height: 48, fx: 50, fy: 50" + camera_extra +
           "}\n  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}\nfruit:\n  - {mesh: fixtures/tetra.obj, stem: [0, 0, 1], tip: [0, 0, 0], position: [0, 0, 0.1]" +
           fruit_extra + "}\n";
}

std::filesystem::path Name() { return testing::SourceDir() / "tests" / "spec.yaml"; }

std::string ErrorOf(const std::string& yaml) {
    try {
        ParseSceneSpec(yaml, Name());
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), Error::Kind::kBadInput);
        const std::string m = e.what();
        const std::string prefix = Name().string() + ":";
        EXPECT_EQ(m.rfind(prefix, 0), 0u) << m;
        return m.substr(prefix.size());
    }
    ADD_FAILURE() << "no error for:\n" << yaml;
    return "";
}

TEST(SpecLoaderTest, ParsesAValidSpec) {
    const SceneSpec s = ParseSceneSpec(Spec(", spin_deg: {uniform: [0, 90]}"), Name());
    EXPECT_EQ(s.seed, 3u);
    EXPECT_EQ(s.frames, 2);
    EXPECT_EQ(s.camera.intrinsics.width, 64);
    EXPECT_DOUBLE_EQ(s.camera.intrinsics.cx, 31.5);  // centred by default: (width - 1) / 2
    ASSERT_EQ(s.fruit.size(), 1u);
    EXPECT_EQ(s.fruit[0].spin_deg.kind, Scalar::Kind::kUniform);
    EXPECT_DOUBLE_EQ(s.fruit[0].spin_deg.b, 90);
}

TEST(SpecLoaderTest, UnknownKeySuggestsTheClosest) {
    EXPECT_EQ(ErrorOf(Spec(", postion: [0, 0, 0]")), "7:88: unknown key 'postion' in fruit[] (did you mean 'position'?)");
}

TEST(SpecLoaderTest, MissingMeshNamesThePath) {
    std::string yaml = Spec();
    yaml.replace(yaml.find("fixtures/tetra.obj"), 18, "nope.obj");
    EXPECT_EQ(ErrorOf(yaml), "7:12: mesh file 'nope.obj' not found (looked for " + (testing::SourceDir() / "tests" / "nope.obj").string() +
                                 "; paths are relative to the spec's folder)");
}

TEST(SpecLoaderTest, NegativeFocalLength) {
    std::string yaml = Spec();
    yaml.replace(yaml.find("fx: 50"), 6, "fx: -5");
    EXPECT_EQ(ErrorOf(yaml), "4:43: camera.intrinsics.fx must be a positive focal length in pixels");
}

TEST(SpecLoaderTest, PrincipalPointOutsideTheImage) {
    EXPECT_EQ(ErrorOf(Spec("", ", cx: 90")), "4:59: camera.intrinsics.cx lies outside the image [-0.5, 64 - 0.5]; a centred principal point is (width - 1) / 2");
}

TEST(SpecLoaderTest, YamlSyntaxError) {
    EXPECT_EQ(ErrorOf("camera: [1, 2\nfruit: x\n"), "2:6: YAML syntax error: end of sequence flow not found");
}

TEST(SpecLoaderTest, DistributionWithLowAboveHigh) {
    EXPECT_EQ(ErrorOf(Spec(", spin_deg: {uniform: [90, 0]}")), "7:108: fruit[].spin_deg: uniform low 90 is above high 0; swap them");
}

TEST(SpecLoaderTest, EmptyFruitList) {
    std::string yaml = Spec();
    yaml = yaml.substr(0, yaml.find("fruit:")) + "fruit: []\n";
    EXPECT_EQ(ErrorOf(yaml), "6:8: fruit is empty: a dataset needs at least one fruit to annotate");
}

TEST(SpecLoaderTest, WrongType) {
    std::string yaml = Spec();
    yaml.replace(yaml.find("frames: 2"), 9, "frames: many");
    EXPECT_EQ(ErrorOf(yaml), "2:9: frames must be a number, not 'many'");
}

}  // namespace
}  // namespace berrysynth::scene

namespace berrysynth::scene {
namespace {

TEST(SpecLoaderTest, IncludeReplacesTheSectionsTheIncludingFileGives) {
    const SceneSpec s = LoadSceneSpec(testing::SourceDir() / "scenes" / "realsense.yaml");
    EXPECT_EQ(s.camera.intrinsics.name.rfind("realsense_d435", 0), 0u) << s.camera.intrinsics.name;
    EXPECT_TRUE(s.sensor.realsense_depth);
    EXPECT_EQ(s.fruit.size(), 6u);  // inherited from demo.yaml
    EXPECT_EQ(s.seed, 2026u);
    EXPECT_NE(ResolvedSpecYaml(s).find("preset"), std::string::npos);
}

}  // namespace
}  // namespace berrysynth::scene

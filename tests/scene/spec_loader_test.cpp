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

// Every section given but empty: each key takes its default from the key table
// (scene/spec/spec_keys.cpp). The values are the defaults from before the table, so the table
// changed none.
TEST(SpecLoaderTest, LeftOutKeysTakeTheirDefaults) {
    const SceneSpec s = ParseSceneSpec(R"(camera:
  intrinsics: {width: 64, height: 48, fx: 50, fy: 50}
  orbit: {target: [0, 0, 0], distance_m: 0.3, azimuth_deg: 0, elevation_deg: 10}
background: {ground: {}}
lights: [{type: point, position: [0, 0, 1]}]
fruit:
  - {procedural: {}, position: [0, 0, 0.1], orientation: {hanging: }}
  - {procedural: {}, position: [0, 0, 0.1], orientation: {uniform: {exclude: [{}]}}}
foliage: [{position: [0, 0, 0]}]
sensor: {color: {}}
output: {}
)",
                                       Name());
    const auto constant = [](const Scalar& x, double value) {
        return x.kind == Scalar::Kind::kConstant && x.a == value;
    };
    EXPECT_EQ(s.seed, 0u);
    EXPECT_EQ(s.frames, 1);
    EXPECT_EQ(s.camera.intrinsics.distortion, DistortionModel::kNone);
    EXPECT_TRUE(constant(s.camera.orbit->roll_deg, 0));
    ASSERT_EQ(s.background.grounds.size(), 1u);
    EXPECT_EQ(s.background.grounds[0].kind, GroundKind::kSoil);
    EXPECT_TRUE(constant(s.background.ground, 0));
    EXPECT_TRUE(s.background.ground_texture);
    EXPECT_EQ(s.background.ground_height_m, 0);
    EXPECT_EQ(s.background.ground_size_m, 4);
    EXPECT_TRUE(constant(s.ambient.intensity, 1));
    const LightSpec& light = s.lights.at(0);
    EXPECT_EQ(light.color.constant, Eigen::Vector3f(1, 1, 1));
    EXPECT_TRUE(constant(light.intensity, 1));
    EXPECT_EQ(light.intensity.loc.ToString(), light.loc.ToString()) << "a default is at its map";
    EXPECT_TRUE(light.shadows);
    const FruitSpec& hanging = s.fruit.at(0);
    EXPECT_TRUE(constant(hanging.count, 1));
    EXPECT_TRUE(hanging.meshes.empty());  // procedural
    EXPECT_TRUE(constant(hanging.spin_deg, 0));
    EXPECT_TRUE(constant(hanging.orientation.direction[2], -1));
    EXPECT_TRUE(constant(hanging.orientation.spread_deg, 20));
    const ProceduralBerrySpec& berry = *hanging.procedural;
    EXPECT_EQ(berry.shape.names, std::vector<std::string>{"conical"});
    EXPECT_TRUE(constant(berry.width_m, 0.03));
    EXPECT_FALSE(berry.length_to_width);
    EXPECT_TRUE(constant(berry.ripeness, 0.85));
    EXPECT_TRUE(constant(berry.bend, 0));
    EXPECT_TRUE(constant(berry.achene_count, 220));
    EXPECT_TRUE(constant(berry.lod, 0.3));
    EXPECT_TRUE(berry.peduncle);
    EXPECT_EQ(berry.variants, 0);
    const OrientationRegion& region = s.fruit.at(1).orientation.exclude.at(0);
    EXPECT_EQ(region.azimuth_min_deg, -180);
    EXPECT_EQ(region.azimuth_max_deg, 180);
    EXPECT_EQ(region.elevation_min_deg, -90);
    EXPECT_EQ(region.elevation_max_deg, 90);
    const FoliageSpec& plants = s.foliage.at(0);
    EXPECT_TRUE(constant(plants.count, 1));
    EXPECT_EQ(plants.yaw_deg.kind, Scalar::Kind::kUniform);
    EXPECT_EQ(plants.yaw_deg.a, 0);
    EXPECT_EQ(plants.yaw_deg.b, 360);
    EXPECT_TRUE(constant(plants.leaf_count, 20));
    EXPECT_TRUE(constant(plants.leaflet_length_m, 0.065));
    EXPECT_TRUE(constant(plants.lod, 0.5));
    EXPECT_EQ(plants.variants, 8);
    EXPECT_FALSE(plants.leaf_cards);
    EXPECT_FALSE(s.sensor.stereo_depth);
    EXPECT_EQ(s.sensor.depth_alignment, DepthAlignment::kAlignedToColor);
    const ColorSensorSpec& color = *s.sensor.color;
    EXPECT_TRUE(constant(color.exposure_ev, 0));
    EXPECT_TRUE(constant(color.white_balance_k, 6500));
    EXPECT_TRUE(constant(color.vignetting, 0));
    EXPECT_TRUE(constant(color.full_well_e, 0));
    EXPECT_TRUE(constant(color.read_noise_e, 0));
    EXPECT_EQ(s.output.image_format, "png");
    EXPECT_EQ(s.output.jpeg_quality, 95);
}

// A spec with the camera of Spec() and `fruit` as its fruit section.
std::string WithFruit(const std::string& fruit) {
    const std::string yaml = Spec();
    return yaml.substr(0, yaml.find("fruit:")) + "fruit:\n" + fruit;
}

// shape_weights was accepted and ignored; a berry's shape weights are shape: {choice, weights}.
TEST(SpecLoaderTest, AKeyTheLoaderDoesNotReadIsUnknown) {
    EXPECT_EQ(ErrorOf(WithFruit("  - {procedural: {shape_weights: [1]}, position: [0, 0, 0]}\n")),
              "7:19: unknown key 'shape_weights' in fruit[].procedural (valid keys: shape, "
              "width_m, length_to_width, widest_point, tip_exponent, shoulder_exponent, "
              "shoulder_plateau, calyx_cavity, neck_band, ellipticity, lobe_amplitude, "
              "noise_amplitude, ripeness, bend, achene_count, achene_insertion, sepal_count, "
              "sepal_attitude, calyx_ratio, calyx, lod, peduncle, peduncle_length_m, peduncle_radius_m, picking_offset_m, "
              "roughness, specular, translucency, notch, shoulder_tilt, tip_offset, hue_deg, saturation, value, "
              "achene_darkening, variants)");
}

// What an including file's section leaves out takes its default, not the base's value, as in
// the resolved spec that a dataset's scene.yaml holds.
TEST(SpecLoaderTest, AnIncludingFilesSectionReplacesTheBasesWhole) {
    const std::filesystem::path dir = testing::ScratchDir();
    testing::Spit(dir / "base.yaml",
                  WithFruit("  - {procedural: {}, position: [0, 0, 0.1]}\n") +
                      "sensor: {color: {exposure_ev: 1}}\noutput: {image_format: jpg}\n");
    const SceneSpec s = ParseSceneSpec(
        "include: base.yaml\nsensor: {depth_noise: none}\noutput: {jpeg_quality: 80}\n",
        dir / "spec.yaml");
    EXPECT_FALSE(s.sensor.color);
    EXPECT_EQ(s.output.image_format, "png");
    EXPECT_EQ(s.output.jpeg_quality, 80);
    const SceneSpec resolved = ParseSceneSpec(ResolvedSpecYaml(s), dir / "resolved.yaml");
    EXPECT_FALSE(resolved.sensor.color);
    EXPECT_EQ(resolved.output.image_format, "png");
}

}  // namespace
}  // namespace berrysynth::scene

namespace berrysynth::scene {
namespace {

TEST(SpecLoaderTest, IncludeReplacesTheSectionsTheIncludingFileGives) {
    const SceneSpec s = LoadSceneSpec(testing::SourceDir() / "scenes" / "realsense.yaml");
    EXPECT_EQ(s.camera.intrinsics.name.rfind("realsense_d435", 0), 0u) << s.camera.intrinsics.name;
    EXPECT_TRUE(s.sensor.stereo_depth);
    EXPECT_EQ(s.fruit.size(), 6u);  // inherited from demo.yaml
    EXPECT_EQ(s.seed, 2026u);
    EXPECT_NE(ResolvedSpecYaml(s).find("preset"), std::string::npos);
}

}  // namespace
}  // namespace berrysynth::scene

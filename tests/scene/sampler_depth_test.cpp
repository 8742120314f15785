// SampleFrame's depth model: sensor.depth_noise (a name or a choice per frame) and every
// sensor.stereo key reach FrameDescription::StereoDepth, drawn and recorded per frame.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scene/sampler.h"
#include "tests/test_paths.h"

namespace berrysynth::scene {
namespace {

SceneSpec Spec(const std::string& sensor) {
    return ParseSceneSpec(R"(
seed: 9
camera:
  preset: {camera: d435, width: 640, height: 480}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - {mesh: ../assets/strawberry/conical_01.ply, stem: [0, 0, 0], tip: [0, 0, -0.0319],
     position: [0, 0, 0.1]}
sensor: )" + sensor + "\n",
                          testing::SourceDir() / "scenes/depth.yaml");
}

// The value of `path` among the frame's recorded draws; NaN when it was not drawn.
double Drawn(const FrameDescription& f, const std::string& path) {
    for (const auto& [name, value] : f.draws) {
        if (name == path) return value;
    }
    return std::nan("");
}

TEST(SamplerDepthTest, LeftOutStereoKeysKeepTheModelsDefaults) {
    const SceneSpec spec = Spec("{depth_noise: realsense}");
    const FrameDescription f = SampleFrame(spec, AssetLibrary(spec), 0);
    ASSERT_TRUE(f.stereo_depth);
    const StereoModel defaults;
    for (const StereoSetting& s : StereoSettings()) {
        const double expected = std::string(s.key) == "max_range_m"
                                    ? spec.camera.realsense->camera.max_range_m
                                    : defaults.*s.field;
        EXPECT_EQ(f.stereo_depth->model.*s.field, expected) << s.key;
    }
    EXPECT_TRUE(f.stereo_depth->model.invalid_band);
    EXPECT_TRUE(f.stereo_depth->model.occlusion);
    EXPECT_TRUE(f.draws.empty()) << "constants draw nothing";
}

// Each key reaches the model that reads it, and only that one: 0.125 (3 for the two keys whose
// range starts at 1, 0.0625 for the emitter offsets, within ±0.1 m) lies in every key's range
// and is no key's default.
TEST(SamplerDepthTest, EveryStereoKeyReachesTheModelsThatReadIt) {
    for (const StereoSetting& s : StereoSettings()) {
        const std::string key = s.key;
        const double value = key == "block_size_px" || key == "lr_agree_threshold" ? 3
                             : key.starts_with("emitter_offset")                    ? 0.0625
                                                                                    : 0.125;
        for (const auto& [model, bit] : {std::pair{"realsense", kAnalyticStereo}, std::pair{"active_stereo", kActiveStereo}}) {
            const SceneSpec spec = Spec(std::string("{depth_noise: ") + model + ", stereo: {" + key + ": " +
                                        std::to_string(value) + "}}");
            const FrameDescription f = SampleFrame(spec, AssetLibrary(spec), 0);
            ASSERT_TRUE(f.stereo_depth);
            EXPECT_EQ(f.stereo_depth->active, bit == kActiveStereo);
            if (s.models & bit) {
                EXPECT_EQ(f.stereo_depth->model.*s.field, value) << key << " " << model;
            } else {
                EXPECT_NE(f.stereo_depth->model.*s.field, value) << key << " " << model;
                EXPECT_TRUE(f.draws.empty()) << key << " " << model;
            }
        }
    }
    const SceneSpec spec =
        Spec("{depth_noise: realsense, stereo: {invalid_band: false, occlusion: false}}");
    const FrameDescription f = SampleFrame(spec, AssetLibrary(spec), 0);
    EXPECT_FALSE(f.stereo_depth->model.invalid_band);
    EXPECT_FALSE(f.stereo_depth->model.occlusion);
}

TEST(SamplerDepthTest, StereoSettingsAreDrawnPerFrameAndRecorded) {
    const SceneSpec spec = Spec(
        "{depth_noise: realsense, stereo: {subpixel_px: {uniform: [0.05, 0.2]}, "
        "dark_luma: {choice: [10, 30]}}}");
    const SceneSpec without = Spec("{depth_noise: realsense}");
    const AssetLibrary assets(spec), assets_without(without);
    const int frames = 400;
    double sum = 0, dark_10 = 0;
    for (int i = 0; i < frames; ++i) {
        const FrameDescription f = SampleFrame(spec, assets, i);
        const double subpixel = Drawn(f, "sensor.stereo.subpixel_px");
        ASSERT_EQ(f.stereo_depth->model.subpixel_px, subpixel);
        ASSERT_GE(subpixel, 0.05);
        ASSERT_LT(subpixel, 0.2);
        ASSERT_EQ(f.stereo_depth->model.dark_luma, Drawn(f, "sensor.stereo.dark_luma"));
        sum += subpixel;
        dark_10 += f.stereo_depth->model.dark_luma == 10;
        // From a stream of their own: the fruit stay where a spec without them puts them.
        const FrameDescription g = SampleFrame(without, assets_without, i);
        ASSERT_TRUE(f.instances[0].world_from_object.isApprox(g.instances[0].world_from_object));
    }
    // Uniform [0.05, 0.2): mean 0.125, std 0.043, so the mean of 400 has std 0.0022.
    EXPECT_NEAR(sum / frames, 0.125, 0.007);
    EXPECT_NEAR(dark_10 / frames, 0.5, 0.075);  // 3 std of a fair coin's share of 400
}

TEST(SamplerDepthTest, DepthNoiseChoiceFollowsItsWeights) {
    const SceneSpec spec = Spec("{depth_noise: {choice: [none, realsense], weights: [1, 3]}}");
    EXPECT_TRUE(spec.sensor.stereo_depth);
    const AssetLibrary assets(spec);
    const int frames = 2000;
    int realsense = 0;
    for (int i = 0; i < frames; ++i) {
        const FrameDescription f = SampleFrame(spec, assets, i);
        const double model = Drawn(f, "sensor.depth_noise");
        ASSERT_EQ(model, f.stereo_depth ? 1 : 0) << "frame " << i;
        realsense += f.stereo_depth.has_value();
    }
    // p = 0.75: the share of 2000 has std 0.0097.
    EXPECT_NEAR(static_cast<double>(realsense) / frames, 0.75, 0.03);
}

TEST(SamplerDepthTest, ANamedDepthModelDrawsNothing) {
    for (const char* model : {"none", "realsense", "active_stereo"}) {
        const SceneSpec spec = Spec(std::string("{depth_noise: ") + model + "}");
        const FrameDescription f = SampleFrame(spec, AssetLibrary(spec), 0);
        EXPECT_EQ(f.stereo_depth.has_value(), std::string(model) != "none");
        EXPECT_TRUE(f.draws.empty()) << model;
    }
}

}  // namespace
}  // namespace berrysynth::scene

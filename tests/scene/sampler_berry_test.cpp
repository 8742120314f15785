// SampleFrame's procedural berries: every fruit[].procedural key reaches the generated berry.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "scene/sampler.h"

namespace berrysynth::scene {
namespace {

// The fruit and stalk meshes (positions, and the fruit's material) of the one berry of frame 0
// of a spec whose berry is `{lod: 0.1, <keys>}`.
struct Berry {
    std::vector<Eigen::Vector3f> fruit, stalk, colors;
    float roughness = 0, specular = 0;
    bool operator==(const Berry&) const = default;
};

Berry SampleOneBerry(const std::string& keys) {
    const SceneSpec spec = ParseSceneSpec(R"(
seed: 5
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {lod: 0.1, )" + keys + R"(}
    position: [0, 0, 0.1]
)",
                                          "berry.yaml");
    const AssetLibrary assets(spec);
    const FrameDescription f = SampleFrame(spec, assets, 0);
    Berry berry;
    for (const Instance& inst : f.instances) {
        if (inst.category == Category::kFruit) {
            berry.fruit = inst.asset->mesh.positions;
            berry.colors = inst.asset->mesh.colors;
            berry.roughness = inst.asset->mesh.material.roughness;
            berry.specular = inst.asset->mesh.material.specular;
        }
        if (inst.category == Category::kPeduncle) berry.stalk = inst.asset->mesh.positions;
    }
    EXPECT_FALSE(berry.fruit.empty()) << keys;
    return berry;
}

// Each key as a value other than the class default and as that default: a key the sampler
// ignored would give equal berries. A left-out key draws nothing, so a number given as its
// default gives the berry of the spec without it; a name is drawn as a choice (as `shape` is),
// which takes a draw from the stream even when it is one name.
TEST(SamplerBerryTest, EveryProceduralKeyShapesTheBerryAndItsDefaultIsTheShapes) {
    struct Case {
        const char* changed;
        const char* same;  // the class default of a conical berry
        bool name = false;
    };
    const Case kCases[] = {
        {"widest_point: 0.4", "widest_point: 0.7"},
        {"tip_exponent: 3", "tip_exponent: 1.45"},
        {"shoulder_exponent: 6", "shoulder_exponent: 2.5"},
        {"shoulder_plateau: 0.4", "shoulder_plateau: 0.1"},
        {"calyx_cavity: 0.1", "calyx_cavity: 0.04"},
        {"neck_band: 0.25", "neck_band: 0.08"},
        {"ellipticity: 0.25", "ellipticity: 0.05"},
        {"lobe_amplitude: 0.12", "lobe_amplitude: 0.02"},
        {"noise_amplitude: 0.07", "noise_amplitude: 0.015"},
        {"achene_insertion: raised", "achene_insertion: sunken", true},
        {"achene_insertion: {choice: [level, sunken], weights: [1, 0]}",
         "achene_insertion: {choice: [level, sunken], weights: [0, 1]}", true},
        {"sepal_count: 6", "sepal_count: 10"},
        {"sepal_attitude: reflexed", "sepal_attitude: spreading", true},
        {"sepal_attitude: {choice: [clasping, spreading], weights: [1, 0]}",
         "sepal_attitude: {choice: [clasping, spreading], weights: [0, 1]}", true},
        {"calyx_ratio: 1.5", "calyx_ratio: 1"},
        {"peduncle_length_m: 0.1", "peduncle_length_m: 0.04"},
        {"peduncle_radius_m: 0.004", "peduncle_radius_m: 0.0012"},
        {"roughness: 0.6", "roughness: 0.3"},
        {"specular: 0.02", "specular: 0.05"},
        {"notch: 0.08", "notch: 0"},
        {"shoulder_tilt: 0.08", "shoulder_tilt: 0"},
        {"tip_offset: 0.08", "tip_offset: 0"},
        {"hue_deg: -10", "hue_deg: 0"},
        {"saturation: 0.7", "saturation: 1"},
        {"value: 0.7", "value: 1"},
        {"achene_darkening: 0.2", "achene_darkening: 0.7"},
    };
    const Berry baseline = SampleOneBerry("shape: conical");
    for (const Case& c : kCases) {
        const Berry same = SampleOneBerry(c.same);
        EXPECT_FALSE(SampleOneBerry(c.changed) == same) << c.changed << " is ignored";
        if (!c.name) EXPECT_TRUE(same == baseline) << c.same << " is not the default";
    }
}

// The numbers of every fruit's annotation over 20 frames of 20 berries: a uniform key's draws
// lie in its range with its mean, a weighted name is drawn as often as its weight says, and a
// left-out key records the class default.
TEST(SamplerBerryTest, DrawnParametersFollowTheirDistributionsAndAreRecorded) {
    const SceneSpec spec = ParseSceneSpec(R"(
seed: 3
frames: 20
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -2, 0.5], target: [0, 0, 0]}
fruit:
  - count: 20
    procedural:
      lod: 0
      peduncle: false
      widest_point: {uniform: [0.4, 0.8]}
      sepal_count: {choice: [5, 12], weights: [1, 3]}
      tip_offset: {uniform: [0, 0.1]}
    position: [{uniform: [-0.6, 0.6]}, {uniform: [-0.6, 0.6]}, {uniform: [0, 0.6]}]
)",
                                          "many_berries.yaml");
    const AssetLibrary assets(spec);
    const auto number = [](const Asset& a, const std::string& name) {
        for (const auto& [key, value] : a.fruit.numbers) {
            if (key == name) return value;
        }
        ADD_FAILURE() << "no " << name << " in the fruit's numbers";
        return 0.0;
    };
    double widest_sum = 0, offset_sum = 0;
    int n = 0, twelve = 0;
    for (int64_t frame_index = 0; frame_index < spec.frames; ++frame_index) {
        for (const Instance& inst : SampleFrame(spec, assets, frame_index).instances) {
            if (inst.category != Category::kFruit) continue;
            const double widest = number(*inst.asset, "widest_point");
            ASSERT_GE(widest, 0.4);
            ASSERT_LE(widest, 0.8);
            widest_sum += widest;
            const double sepals = number(*inst.asset, "sepal_count");
            ASSERT_TRUE(sepals == 5 || sepals == 12) << sepals;
            twelve += sepals == 12;
            EXPECT_EQ(number(*inst.asset, "tip_exponent"), 1.45);
            EXPECT_EQ(number(*inst.asset, "notch"), 0);
            offset_sum += number(*inst.asset, "tip_offset");
            ++n;
        }
    }
    ASSERT_EQ(n, 400);
    // Standard errors: 0.4 / sqrt(12 n) = 0.006 (the mean), sqrt(3 / 16 / n) = 0.022 (the share).
    EXPECT_NEAR(widest_sum / n, 0.6, 0.02);
    EXPECT_NEAR(offset_sum / n, 0.05, 0.005);  // standard error 0.1 / sqrt(12 n) = 0.0014
    EXPECT_NEAR(static_cast<double>(twelve) / n, 0.75, 0.07);
}

// picking_offset_m: drawn per stalk from a stream of its own (no fruit moves), its keypoint that
// far along the stalk's centreline from the calyx, the centreline as long as peduncle_length_m.
TEST(SamplerBerryTest, PickingOffsetIsDrawnPerStalkAndPlacesThePickingPoint) {
    const auto spec_with = [](const std::string& offset) {
        return ParseSceneSpec(R"(
seed: 3
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.6, 0.1], target: [0, 0, 0.1]}
fruit:
  - count: 8
    procedural: {lod: 0.1, peduncle_length_m: 0.03)" + offset + R"(}
    position: [{uniform: [-0.2, 0.2]}, {uniform: [-0.2, 0.2]}, 0.1]
)",
                              "picking.yaml");
    };
    const SceneSpec drawn = spec_with(", picking_offset_m: {uniform: [0.005, 0.025]}");
    const SceneSpec fixed = spec_with("");
    const AssetLibrary drawn_assets(drawn), fixed_assets(fixed);
    double sum = 0;
    int stalks = 0;
    for (int64_t i = 0; i < 20; ++i) {
        const FrameDescription a = SampleFrame(drawn, drawn_assets, i);
        const FrameDescription b = SampleFrame(fixed, fixed_assets, i);
        ASSERT_EQ(a.instances.size(), b.instances.size());
        for (size_t k = 0; k < a.instances.size(); ++k) {
            EXPECT_TRUE(a.instances[k].world_from_object.isApprox(b.instances[k].world_from_object, 0));
            if (a.instances[k].category != Category::kPeduncle) continue;
            const Instance& stalk = a.instances[k];
            EXPECT_EQ(b.instances[k].picking_offset_m, 0.01);  // the default
            EXPECT_GE(stalk.picking_offset_m, 0.005);
            EXPECT_LT(stalk.picking_offset_m, 0.025);
            sum += stalk.picking_offset_m;
            ++stalks;
            // The keypoints: calyx, picking point, end, along a centreline 3 cm long.
            const std::vector<Eigen::Vector3f>& c = stalk.asset->centreline;
            double length = 0, to_picking = -1;
            const std::vector<Eigen::Vector3f> points = ModelKeypoints(stalk);
            ASSERT_EQ(points.size(), 3u);
            for (size_t j = 1; j < c.size(); ++j) {
                const Eigen::Vector3f d = c[j] - c[j - 1];
                const float t = d.dot(points[1] - c[j - 1]) / d.squaredNorm();
                if (to_picking < 0 && t >= 0 && t <= 1 && (c[j - 1] + t * d - points[1]).norm() < 1e-6) {
                    to_picking = length + t * d.norm();
                }
                length += d.norm();
            }
            EXPECT_NEAR(length, 0.03, 1e-4);
            EXPECT_NEAR(to_picking, stalk.picking_offset_m, 1e-6);
            EXPECT_EQ(points[0], c.front());
            EXPECT_EQ(points[2], c.back());
        }
    }
    ASSERT_EQ(stalks, 160);
    EXPECT_NEAR(sum / stalks, 0.015, 0.0015);  // uniform's mean; sd of the mean 0.00046
}

}  // namespace
}  // namespace berrysynth::scene

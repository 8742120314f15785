#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/test_paths.h"
#include "tests/tools/cli.h"

namespace berrysynth::testing {
namespace {

namespace fs = std::filesystem;

// Berries hanging among leaves, asked to be 30-70 % hidden: every annotation's visib_fract,
// computed by the annotator from the written instance map, lies in [0.3, 0.7].
constexpr const char* kSpec = R"(seed: 7
frames: 3
camera:
  intrinsics: {width: 160, height: 120, fx: 150, fy: 150}
  orbit: {target: [0, 0, 0.1], distance_m: 0.5, azimuth_deg: {uniform: [-110, -70]}, elevation_deg: 15}
foliage:
  - count: 2
    position: [{uniform: [-0.08, 0.08]}, {uniform: [0.0, 0.06]}, 0]
    leaf_count: 18
    lod: 0.35
    variants: 2
fruit:
  - count: 4
    procedural: {shape: conical, lod: 0, variants: 3}
    position: on_plants
    orientation: {hanging: {spread_deg: 25}}
    occlusion: [0.3, 0.7]
)";

TEST(OcclusionCliTest, EveryFruitIsHiddenWithinTheRange) {
    const fs::path dir = ScratchDir();
    Spit(dir / "occluded.yaml", kSpec);
    const fs::path out = dir / "out";
    const CommandResult r = RunBerrysynth("render '" + (dir / "occluded.yaml").string() + "' -o '" + out.string() + "' -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json coco = nlohmann::json::parse(Slurp(out / "annotations.json"));
    int fruit = 0;
    for (const nlohmann::json& a : coco["annotations"]) {
        if (a["category_id"] != 1) continue;
        ++fruit;
        EXPECT_GE(a["visib_fract"].get<double>(), 0.3) << a["id"];
        EXPECT_LE(a["visib_fract"].get<double>(), 0.7) << a["id"];
    }
    EXPECT_EQ(fruit, 12);  // none is fully hidden: the range keeps 30 % in view
    const CommandResult validate = RunBerrysynth("validate '" + out.string() + "'");
    EXPECT_EQ(validate.exit_code, 0) << validate.output;
    // The frame re-renders alone, bitwise, re-placements included.
    const fs::path one = dir / "one";
    ASSERT_EQ(RunBerrysynth("render '" + (dir / "occluded.yaml").string() + "' -o '" + one.string() + "' --frame 2 -q").exit_code, 0);
    EXPECT_EQ(Slurp(one / "instances/000002.png"), Slurp(out / "instances/000002.png"));
    EXPECT_EQ(Slurp(one / "rgb/000002.png"), Slurp(out / "rgb/000002.png"));
}

}  // namespace
}  // namespace berrysynth::testing

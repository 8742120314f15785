#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/test_paths.h"
#include "tests/tools/cli.h"

namespace berrysynth::testing {
namespace {

namespace fs = std::filesystem;

// Renders the demo spec with a pinned date, so that two runs can compare byte for byte.
void Render(const fs::path& out, const std::string& extra) {
    const CommandResult r = RunBerrysynth("render scenes/demo.yaml -o '" + out.string() + "' -n 4 -q " + extra);
    ASSERT_EQ(r.exit_code, 0) << r.output;
}

void ExpectSameDataset(const fs::path& a, const fs::path& b) {
    EXPECT_EQ(Slurp(a / "annotations.json"), Slurp(b / "annotations.json"));
    for (int i = 0; i < 4; ++i) {
        for (const char* kind : {"rgb", "depth", "instances"}) {
            const std::string name = std::string(kind) + "/00000" + std::to_string(i) + ".png";
            EXPECT_EQ(Slurp(a / name), Slurp(b / name)) << name;
        }
    }
}

class ScaleCliTest : public ::testing::Test {
protected:
    void SetUp() override { setenv("SOURCE_DATE_EPOCH", "0", 1); }
    void TearDown() override { unsetenv("SOURCE_DATE_EPOCH"); }
};

TEST_F(ScaleCliTest, SameSeedIsByteIdenticalForAnyThreadCountAndAnotherSeedDiffers) {
    const fs::path dir = ScratchDir();
    Render(dir / "t1", "--threads 1");
    Render(dir / "t2", "--threads 2");
    ExpectSameDataset(dir / "t1", dir / "t2");
    Render(dir / "other", "--seed 99");
    EXPECT_NE(Slurp(dir / "t1" / "annotations.json"), Slurp(dir / "other" / "annotations.json"));
}

TEST_F(ScaleCliTest, TwoShardsMergedEqualOneRun) {
    const fs::path dir = ScratchDir();
    Render(dir / "whole", "");
    Render(dir / "s0", "--shard 0/2");
    Render(dir / "s1", "--shard 1/2");
    const CommandResult merge = RunBerrysynth("merge '" + (dir / "s0").string() + "' '" + (dir / "s1").string() + "' -o '" + (dir / "merged").string() + "'");
    ASSERT_EQ(merge.exit_code, 0) << merge.output;
    ExpectSameDataset(dir / "whole", dir / "merged");
    const CommandResult overlap = RunBerrysynth("merge '" + (dir / "s0").string() + "' '" + (dir / "s0").string() + "' -o '" + (dir / "bad").string() + "'");
    EXPECT_EQ(overlap.exit_code, 2);
    EXPECT_NE(overlap.output.find("shards must not overlap"), std::string::npos) << overlap.output;
}

// Active stereo's IR pair (output.ir_images) travels with its frames: merged shards hold the
// whole run's IR images, and --force over the folder with a spec that writes none removes them.
TEST_F(ScaleCliTest, IrImagesMergeWithTheirShardsAndForceClearsThem) {
    const fs::path dir = ScratchDir();
    Spit(dir / "ir.yaml", "include: " + (SourceDir() / "scenes/realsense.yaml").string() +
                              "\nsensor: {depth_noise: active_stereo}\noutput: {ir_images: true}\n");
    const auto render = [&](const fs::path& out, const std::string& extra) {
        const CommandResult r = RunBerrysynth("render '" + (dir / "ir.yaml").string() + "' -o '" + out.string() + "' -n 2 -q " + extra);
        ASSERT_EQ(r.exit_code, 0) << r.output;
    };
    render(dir / "whole", "");
    render(dir / "s0", "--shard 0/2");
    render(dir / "s1", "--shard 1/2");
    const CommandResult merge = RunBerrysynth("merge '" + (dir / "s0").string() + "' '" + (dir / "s1").string() + "' -o '" + (dir / "merged").string() + "'");
    ASSERT_EQ(merge.exit_code, 0) << merge.output;
    for (const char* kind : {"ir_left", "ir_right", "depth"}) {
        for (const char* stem : {"000000", "000001"}) {
            const std::string name = std::string(kind) + "/" + stem + ".png";
            ASSERT_TRUE(fs::exists(dir / "whole" / name)) << name;
            EXPECT_EQ(Slurp(dir / "whole" / name), Slurp(dir / "merged" / name)) << name;
        }
    }
    const CommandResult forced = RunBerrysynth("render scenes/demo.yaml -o '" + (dir / "whole").string() + "' -n 1 -q --force");
    ASSERT_EQ(forced.exit_code, 0) << forced.output;
    EXPECT_FALSE(fs::exists(dir / "whole" / "ir_left"));
    EXPECT_FALSE(fs::exists(dir / "whole" / "ir_right"));
    EXPECT_TRUE(fs::exists(dir / "whole" / "rgb" / "000000.png"));
}

TEST_F(ScaleCliTest, OneFrameRendersAloneAsInTheFullRun) {
    const fs::path dir = ScratchDir();
    Render(dir / "whole", "");
    Render(dir / "one", "--frame 2");
    for (const char* kind : {"rgb", "depth", "instances"}) {
        const std::string name = std::string(kind) + "/000002.png";
        EXPECT_EQ(Slurp(dir / "whole" / name), Slurp(dir / "one" / name)) << name;
    }
}

}  // namespace
}  // namespace berrysynth::testing

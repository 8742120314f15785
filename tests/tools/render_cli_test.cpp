#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <vector>

#include "tests/test_paths.h"
#include "tests/tools/cli.h"

namespace berrysynth::testing {
namespace {

namespace fs = std::filesystem;

TEST(RenderCliTest, DemoRendersAndEveryLabelValidates) {
    const fs::path out = ScratchDir() / "demo";
    const CommandResult render = RunBerrysynth("render scenes/demo.yaml -o '" + out.string() + "' -n 3 -q");
    ASSERT_EQ(render.exit_code, 0) << render.output;
    for (const char* f : {"annotations.json", "scene.yaml", "rgb/000000.png", "depth/000002.png", "instances/000001.png"}) {
        EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
    }
    const CommandResult validate = RunBerrysynth("validate '" + out.string() + "'");
    EXPECT_EQ(validate.exit_code, 0) << validate.output;
    EXPECT_NE(validate.output.find("3 images"), std::string::npos) << validate.output;
    EXPECT_NE(validate.output.find(" 0 problems"), std::string::npos) << validate.output;
}

TEST(RenderCliTest, ValidateCatchesABrokenBox) {
    const fs::path out = ScratchDir() / "demo";
    ASSERT_EQ(RunBerrysynth("render scenes/demo.yaml -o '" + out.string() + "' -n 1 -q").exit_code, 0);
    std::string json = Slurp(out / "annotations.json");
    const size_t at = json.find("\"bbox\": [");
    ASSERT_NE(at, std::string::npos);
    const size_t digit = json.find_first_of("0123456789", at);
    json.insert(digit, "1");  // x -> 1x: the box no longer matches the mask
    Spit(out / "annotations.json", json);
    const CommandResult validate = RunBerrysynth("validate '" + out.string() + "'");
    EXPECT_EQ(validate.exit_code, 4) << validate.output;
    EXPECT_NE(validate.output.find("annotations.json: id 1: bbox: expected ["), std::string::npos) << validate.output;
}

TEST(RenderCliTest, RefusesANonEmptyOutputFolder) {
    const fs::path out = ScratchDir() / "taken";
    fs::create_directories(out);
    Spit(out / "notes.txt", "mine");
    const CommandResult r = RunBerrysynth("render scenes/demo.yaml -o '" + out.string() + "' -n 1 -q");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("already holds files; pass --resume"), std::string::npos) << r.output;
    const CommandResult forced = RunBerrysynth("render scenes/demo.yaml -o '" + out.string() + "' -n 1 -q --force");
    EXPECT_EQ(forced.exit_code, 0) << forced.output;
    EXPECT_EQ(Slurp(out / "notes.txt"), "mine");  // --force replaces only berrysynth's own files
}

TEST(RenderCliTest, BadSpecExitsTwoAndWritesNothing) {
    const fs::path dir = ScratchDir();
    Spit(dir / "bad.yaml", Slurp(SourceDir() / "scenes/demo.yaml") + "\nfovv: 3\n");
    const fs::path out = dir / "out";
    const CommandResult r = RunBerrysynth("render '" + (dir / "bad.yaml").string() + "' -o '" + out.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(r.output.rfind((dir / "bad.yaml").string() + ":", 0), 0u) << r.output;
    EXPECT_NE(r.output.find("unknown key 'fovv' in the spec"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
}

TEST(RenderCliTest, WritesNothingOutsideItsOutputFolder) {
    const fs::path dir = ScratchDir();
    const fs::path out = dir / "out", tmp = dir / "tmp";
    fs::create_directories(tmp);
    const CommandResult r = RunBerrysynth("render scenes/demo.yaml -o '" + out.string() + "' -n 2 -q --format coco,bop");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // The same with TMPDIR pointing into the scratch folder: it is left as empty as it was found.
    const CommandResult again = RunShell("cd '" + SourceDir().string() + "' && TMPDIR='" + tmp.string() + "' '" + BerrysynthBinary().string() +
                                         "' render scenes/demo.yaml -o '" + out.string() + "' -n 2 -q --format coco,bop --force");
    ASSERT_EQ(again.exit_code, 0) << again.output;
    std::vector<std::string> beside_out;
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) beside_out.push_back(e.path().filename().string());
    std::sort(beside_out.begin(), beside_out.end());
    EXPECT_EQ(beside_out, (std::vector<std::string>{"out", "tmp"}));
    EXPECT_TRUE(fs::is_empty(tmp));
}

TEST(RenderCliTest, UsageErrorsExitOne) {
    EXPECT_EQ(RunBerrysynth("render").exit_code, 1);
    EXPECT_EQ(RunBerrysynth("frobnicate").exit_code, 1);
    const CommandResult help = RunBerrysynth("render --help");
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_NE(help.output.find("--threads"), std::string::npos);
}

}  // namespace
}  // namespace berrysynth::testing

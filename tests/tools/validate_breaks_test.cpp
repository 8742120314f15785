// The validator against broken copies of a real dataset: each case breaks one thing and must
// give exit 4 and a line naming it; the untouched dataset validates.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/test_paths.h"
#include "tests/tools/cli.h"

namespace berrysynth::testing {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

Json ReadJson(const fs::path& p) {
    std::ifstream in(p);
    return Json::parse(in);
}

void WriteJson(const fs::path& p, const Json& j) { std::ofstream(p) << j.dump(1); }

struct Break {
    const char* name;
    std::function<void(const fs::path& dataset, Json& annotations)> apply;
    const char* expected;  // a substring of the validator's output
};

void PrintTo(const Break& b, std::ostream* os) { *os << b.name; }

// The first fruit annotation of the first image.
Json& FirstFruit(Json& a) { return a["annotations"][0]; }

const Break kBreaks[] = {
    {"bbox", [](const fs::path&, Json& a) { FirstFruit(a)["bbox"][0] = FirstFruit(a)["bbox"][0].get<int>() + 3; }, "id 1: bbox: expected ["},
    {"area", [](const fs::path&, Json& a) { FirstFruit(a)["area"] = FirstFruit(a)["area"].get<int>() + 1; }, "id 1: area"},
    {"mask", [](const fs::path&, Json& a) { FirstFruit(a)["segmentation"] = a["annotations"][1]["segmentation"]; }, "id 1: segmentation"},
    {"vector", [](const fs::path&, Json& a) { FirstFruit(a)["stem_to_tip"][2] = -FirstFruit(a)["stem_to_tip"][2].get<double>(); }, "id 1: stem_to_tip vs normalize(tip_cam - stem_cam)"},
    {"keypoint", [](const fs::path&, Json& a) { FirstFruit(a)["keypoints"][0] = FirstFruit(a)["keypoints"][0].get<double>() + 4; }, "id 1: stem keypoint (u, v)"},
    {"duplicate id", [](const fs::path&, Json& a) { a["annotations"][1]["id"] = FirstFruit(a)["id"]; }, "duplicate"},
    {"missing file", [](const fs::path& d, Json&) { fs::remove(d / "depth/000000.png"); }, "depth/000000.png"},
    {"wrong bit depth", [](const fs::path& d, Json&) { fs::copy_file(d / "rgb/000000.png", d / "instances/000000.png", fs::copy_options::overwrite_existing); }, "instances/000000.png"},
};

class ValidateBreaksTest : public ::testing::TestWithParam<Break> {};

TEST_P(ValidateBreaksTest, EachBrokenFieldGivesExitFourAndItsLine) {
    const Break& b = GetParam();
    const fs::path out = ScratchDir() / "demo";
    ASSERT_EQ(RunBerrysynth("render scenes/demo.yaml -o '" + out.string() + "' -n 1 -q").exit_code, 0);
    ASSERT_EQ(RunBerrysynth("validate '" + out.string() + "'").exit_code, 0);
    Json a = ReadJson(out / "annotations.json");
    b.apply(out, a);
    WriteJson(out / "annotations.json", a);
    const CommandResult validate = RunBerrysynth("validate '" + out.string() + "'");
    EXPECT_EQ(validate.exit_code, 4) << validate.output;
    EXPECT_NE(validate.output.find(b.expected), std::string::npos) << validate.output;
}

INSTANTIATE_TEST_SUITE_P(OneFieldAtATime, ValidateBreaksTest, ::testing::ValuesIn(kBreaks), [](const auto& info) {
    std::string name = info.param.name;
    for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    return name;
});

}  // namespace
}  // namespace berrysynth::testing

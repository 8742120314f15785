// The validator against broken copies of a real dataset (the demo's; the foliage spec's for
// peduncles and plants): each case breaks one thing and must give exit 4 and a line naming it;
// the untouched dataset validates.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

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
    const char* spec;
    const char* name;
    std::function<void(const fs::path& dataset, Json& annotations)> apply;
    const char* expected;  // a substring of the validator's output
};

void PrintTo(const Break& b, std::ostream* os) { *os << b.name; }

// The first fruit annotation of the first image.
Json& FirstFruit(Json& a) { return a["annotations"][0]; }

// The first annotation of category `category` in the first image.
Json& First(Json& a, int category) {
    for (Json& x : a["annotations"]) {
        if (x["category_id"] == category && x["image_id"] == 1) return x;
    }
    throw std::runtime_error("no annotation of category " + std::to_string(category));
}

// Flags 2 a keypoint flagged 1 whose pixel and its neighbours show neither the instance nor its
// fruit or peduncle: the validator must refuse it.
void FlagHiddenKeypointVisible(const fs::path& d, Json& a) {
    const cv::Mat ids = cv::imread((d / "instances/000000.png").string(), cv::IMREAD_UNCHANGED);
    std::map<int, int> fruit_of;  // peduncle instance -> fruit instance
    for (const Json& e : a["images"][0]["instances"]) {
        if (e.contains("fruit_instance_id")) fruit_of[e["instance_id"]] = e["fruit_instance_id"];
    }
    for (Json& x : a["annotations"]) {
        if (x["image_id"] != 1) continue;
        const int id = x["instance_id"];
        for (size_t k = 0; k + 2 < x["keypoints"].size(); k += 3) {
            if (x["keypoints"][k + 2] != 1) continue;
            const int u = static_cast<int>(std::lround(x["keypoints"][k].get<double>()));
            const int v = static_cast<int>(std::lround(x["keypoints"][k + 1].get<double>()));
            bool own = false;
            for (int y = std::max(0, v - 1); y <= std::min(ids.rows - 1, v + 1); ++y) {
                for (int xx = std::max(0, u - 1); xx <= std::min(ids.cols - 1, u + 1); ++xx) {
                    const int at = ids.at<uint16_t>(y, xx);
                    own = own || at == id || (fruit_of.count(id) && fruit_of[id] == at) ||
                          (fruit_of.count(at) && fruit_of[at] == id);
                }
            }
            if (own) continue;
            x["keypoints"][k + 2] = 2;
            return;
        }
    }
    throw std::runtime_error("no hidden keypoint to flag");
}

constexpr const char* kDemo = "scenes/demo.yaml";
constexpr const char* kFoliage = "scenes/foliage.yaml";  // plants and peduncles

const Break kBreaks[] = {
    {kDemo, "bbox", [](const fs::path&, Json& a) { FirstFruit(a)["bbox"][0] = FirstFruit(a)["bbox"][0].get<int>() + 3; }, "id 1: bbox: expected ["},
    {kDemo, "area", [](const fs::path&, Json& a) { FirstFruit(a)["area"] = FirstFruit(a)["area"].get<int>() + 1; }, "id 1: area"},
    {kDemo, "mask", [](const fs::path&, Json& a) { FirstFruit(a)["segmentation"] = a["annotations"][1]["segmentation"]; }, "id 1: segmentation"},
    {kDemo, "vector", [](const fs::path&, Json& a) { FirstFruit(a)["stem_to_tip"][2] = -FirstFruit(a)["stem_to_tip"][2].get<double>(); }, "id 1: stem_to_tip vs normalize(tip_cam - stem_cam)"},
    {kDemo, "keypoint", [](const fs::path&, Json& a) { FirstFruit(a)["keypoints"][0] = FirstFruit(a)["keypoints"][0].get<double>() + 4; }, "id 1: stem keypoint (u, v)"},
    {kDemo, "duplicate id", [](const fs::path&, Json& a) { a["annotations"][1]["id"] = FirstFruit(a)["id"]; }, "duplicate"},
    {kDemo, "missing file", [](const fs::path& d, Json&) { fs::remove(d / "depth/000000.png"); }, "depth/000000.png"},
    {kDemo, "wrong bit depth", [](const fs::path& d, Json&) { fs::copy_file(d / "rgb/000000.png", d / "instances/000000.png", fs::copy_options::overwrite_existing); }, "instances/000000.png"},
    // Format version 2.
    {kFoliage, "instances list", [](const fs::path&, Json& a) { a["images"][0]["instances"].erase(0); }, "instances: expected the ids of instances/000000.png"},
    {kFoliage, "instance category", [](const fs::path&, Json& a) { a["images"][0]["instances"][0]["category_id"] = 2; }, "category_id: expected 2 (its instance's"},
    {kFoliage, "peduncle fruit", [](const fs::path&, Json& a) { First(a, 3)["fruit_annotation_id"] = First(a, 3)["id"]; }, "fruit_annotation_id: expected"},
    {kFoliage, "picking point", [](const fs::path&, Json& a) { First(a, 3)["picking_point_cam"][2] = First(a, 3)["picking_point_cam"][2].get<double>() + 0.02; }, "picking_point_cam: expected at most"},
    {kFoliage, "peduncle axis", [](const fs::path&, Json& a) { First(a, 3)["peduncle_axis"][0] = 2; }, "|peduncle_axis|"},
    {kFoliage, "calyx keypoint", [](const fs::path&, Json& a) { First(a, 3)["keypoints"][1] = First(a, 3)["keypoints"][1].get<double>() + 2; }, "calyx keypoint (u, v)"},
    {kFoliage, "hidden keypoint flagged visible", FlagHiddenKeypointVisible, "keypoint flagged visible: expected its own instance or parts"},
};

class ValidateBreaksTest : public ::testing::TestWithParam<Break> {};

TEST_P(ValidateBreaksTest, EachBrokenFieldGivesExitFourAndItsLine) {
    const Break& b = GetParam();
    const fs::path out = ScratchDir() / "dataset";
    ASSERT_EQ(RunBerrysynth(std::string("render ") + b.spec + " -o '" + out.string() + "' -n 1 -q").exit_code, 0);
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

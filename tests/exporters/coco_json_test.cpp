// The dataset reader on broken annotations.json text: every failure is berrysynth::Error naming
// the file, never a library exception (regressions found by tools/fuzz, dataset target).
#include "exporters/coco_json.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "scene/error.h"
#include "tests/test_paths.h"

namespace berrysynth::exporters {
namespace {

std::string ErrorOf(const std::string& text) {
    try {
        DatasetFromJson(text, "unit.json");
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), Error::Kind::kBadInput);
        return e.what();
    }
    ADD_FAILURE() << "no error for " << text;
    return "";
}

TEST(CocoJsonTest, NumberTooLargeForADoubleIsBadInput) {
    // nlohmann reports this as out_of_range, not parse_error.
    const std::string message = ErrorOf(R"({"info": {"seed": 0.89E72399311}})");
    EXPECT_EQ(message.rfind("unit.json: not valid JSON: ", 0), 0u) << message;
    EXPECT_NE(message.find("number overflow"), std::string::npos) << message;
}

TEST(CocoJsonTest, SyntaxErrorIsBadInput) {
    EXPECT_EQ(ErrorOf("{\"info\": ").rfind("unit.json: not valid JSON: ", 0), 0u);
}

// A bbox of 8.9e44 was converted to int, which is undefined behaviour.
TEST(CocoJsonTest, BboxOutsideIntIsBadInput) {
    std::ifstream in(testing::SourceDir() / "tools/fuzzers/corpus/dataset/frame.json");
    std::stringstream s;
    s << in.rdbuf();
    std::string text = s.str();
    const size_t at = text.find("\"bbox\":[");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, text.find(']', at) - at + 1, "\"bbox\":[0,0,8.9e44,1]");
    try {
        FrameRecordFromJson(text, "unit.json");
        ADD_FAILURE() << "a bbox of 8.9e44 was accepted";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "unit.json.annotations[0].bbox must be a list of 4 integers");
    }
}

}  // namespace
}  // namespace berrysynth::exporters

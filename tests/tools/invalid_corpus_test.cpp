// Pins the exact message of every broken spec in scenes/invalid/ (DESIGN.md, "Errors"): each one
// must exit 2, print one line that starts with the spec's location, and leave -o uncreated.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "tests/test_paths.h"
#include "tests/tools/cli.h"

namespace berrysynth::testing {
namespace {

namespace fs = std::filesystem;

constexpr size_t kMinimumCases = 25;

std::string Slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

fs::path CorpusDir() { return SourceDir() / "scenes" / "invalid"; }

// expected.txt: one `NAME.yaml<TAB>MESSAGE` line per case, in any order.
std::map<std::string, std::string> ExpectedMessages() {
    std::map<std::string, std::string> expected;
    std::istringstream lines(Slurp(CorpusDir() / "expected.txt"));
    std::string line;
    int number = 0;
    while (std::getline(lines, line)) {
        ++number;
        if (line.empty()) continue;
        const size_t tab = line.find('\t');
        EXPECT_NE(tab, std::string::npos)
            << "expected.txt:" << number << ": no tab in '" << line << "'";
        if (tab == std::string::npos) continue;
        const std::string name = line.substr(0, tab);
        EXPECT_TRUE(expected.emplace(name, line.substr(tab + 1)).second)
            << "expected.txt:" << number << ": " << name << " is listed twice";
    }
    return expected;
}

std::set<std::string> CorpusSpecs() {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(CorpusDir())) {
        if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
            names.insert(entry.path().filename().string());
        }
    }
    return names;
}

TEST(InvalidCorpusTest, EverySpecIsPinnedAndSaysWhatIsBroken) {
    const std::map<std::string, std::string> expected = ExpectedMessages();
    const std::set<std::string> specs = CorpusSpecs();
    EXPECT_GE(specs.size(), kMinimumCases);
    for (const std::string& name : specs) {
        EXPECT_EQ(expected.count(name), 1u)
            << name << " has no line in scenes/invalid/expected.txt";
        EXPECT_EQ(Slurp(CorpusDir() / name).rfind("# ", 0), 0u)
            << name << " must start with a one-line comment saying what is broken";
    }
    for (const auto& [name, message] : expected) {
        EXPECT_EQ(specs.count(name), 1u)
            << "expected.txt names " << name << ", which does not exist";
    }
}

TEST(InvalidCorpusTest, EveryCaseExitsTwoWithItsPinnedMessageAndWritesNothing) {
    const std::map<std::string, std::string> expected = ExpectedMessages();
    ASSERT_GE(expected.size(), kMinimumCases);
    const fs::path scratch = ScratchDir();
    const std::vector<std::string> names = [&] {
        std::vector<std::string> v;
        for (const auto& entry : expected) v.push_back(entry.first);
        return v;
    }();
    auto out_of = [&](const std::string& name) {
        return scratch / (fs::path(name).stem().string() + "_out");
    };

    // Each run is mostly process start-up; a few at a time keep the test short.
    std::vector<CommandResult> results(names.size());
    std::atomic<size_t> next{0};
    std::vector<std::thread> pool;
    for (int t = 0; t < 4; ++t) {
        pool.emplace_back([&] {
            for (size_t i; (i = next++) < names.size();) {
                results[i] = RunBerrysynth("render 'scenes/invalid/" + names[i] + "' -o '" +
                                           out_of(names[i]).string() + "'");
            }
        });
    }
    for (std::thread& t : pool) t.join();

    const std::regex located(R"(^scenes/invalid/([a-z0-9_]+\.yaml):[0-9]+:[0-9]+: \S.*$)");
    for (size_t i = 0; i < names.size(); ++i) {
        const std::string& name = names[i];
        const std::string& message = expected.at(name);
        const CommandResult& r = results[i];
        SCOPED_TRACE(name);
        EXPECT_EQ(r.exit_code, 2) << r.output;
        EXPECT_EQ(r.output, message + "\n");
        EXPECT_FALSE(fs::exists(out_of(name)))
            << "a refused spec must not create the output folder";
        // The location is the case's own file, or the file it includes where the error lies there.
        std::smatch m;
        if (!std::regex_match(message, m, located)) {
            ADD_FAILURE() << "not one line starting with scenes/invalid/NAME.yaml:LINE:COL: "
                          << message;
            continue;
        }
        if (m[1] != name) {
            EXPECT_NE(Slurp(CorpusDir() / name).find("include: " + m[1].str()), std::string::npos)
                << message << " points at a file that " << name << " does not include";
        }
    }
}

}  // namespace
}  // namespace berrysynth::testing

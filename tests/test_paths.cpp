#include "tests/test_paths.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

namespace berrysynth::testing {

std::filesystem::path SourceDir() { return BERRYSYNTH_SOURCE_DIR; }

std::filesystem::path BerrysynthBinary() {
    return std::filesystem::path(BERRYSYNTH_BINARY_DIR) / "bin" / "berrysynth";
}

std::filesystem::path ScratchDir() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::filesystem::path dir = std::filesystem::path(BERRYSYNTH_BINARY_DIR) / "test_scratch" /
                                (std::string(info->test_suite_name()) + "." + info->name());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

std::string Slurp(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

void Spit(const std::filesystem::path& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

namespace {

// Every regular file under `dir` by its relative path, with its bytes.
std::map<std::string, std::string> Tree(const std::filesystem::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
        if (entry.is_regular_file()) files[std::filesystem::relative(entry.path(), dir).string()] = Slurp(entry.path());
    }
    return files;
}

}  // namespace

std::string TreeDifference(const std::filesystem::path& expected_dir, const std::filesystem::path& actual_dir) {
    const auto expected = Tree(expected_dir), actual = Tree(actual_dir);
    std::string out;
    int shown = 0;
    for (const auto& [name, bytes] : expected) {
        const auto it = actual.find(name);
        if (it != actual.end() && it->second == bytes) continue;
        out += (it == actual.end() ? "  missing " : "  differs ") + name + "\n";
        if (++shown == 10) return out + "  ...\n";
    }
    for (const auto& [name, bytes] : actual) {
        if (expected.count(name) != 0) continue;
        out += "  extra " + name + "\n";
        if (++shown == 10) return out + "  ...\n";
    }
    return out;
}

}  // namespace berrysynth::testing

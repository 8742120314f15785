// Paths the tests need: the source tree (fixtures) and a fresh scratch folder per test.
#pragma once

#include <filesystem>
#include <string>

namespace berrysynth::testing {

std::filesystem::path SourceDir();
std::filesystem::path BerrysynthBinary();
// An empty folder unique to the running test, under the build tree; removed and recreated.
std::filesystem::path ScratchDir();

// A file's bytes ("" if it cannot be read), and writing them.
std::string Slurp(const std::filesystem::path& path);
void Spit(const std::filesystem::path& path, const std::string& bytes);
// "" when both folders hold the same files with the same bytes, else the first differences
// ("  missing x", "  differs y", "  extra z"), one per line.
std::string TreeDifference(const std::filesystem::path& expected_dir, const std::filesystem::path& actual_dir);

}  // namespace berrysynth::testing

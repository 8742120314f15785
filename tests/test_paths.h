// Paths the tests need: the source tree (fixtures) and a fresh scratch folder per test.
#pragma once

#include <filesystem>
#include <string>

namespace berrysynth::testing {

std::filesystem::path SourceDir();
std::filesystem::path BerrysynthBinary();
// An empty folder unique to the running test, under the build tree; removed and recreated.
std::filesystem::path ScratchDir();

}  // namespace berrysynth::testing

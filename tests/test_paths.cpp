#include "tests/test_paths.h"

#include <gtest/gtest.h>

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

}  // namespace berrysynth::testing

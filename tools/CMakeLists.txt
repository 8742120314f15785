# Every subcommand lives in its own tools/*_command.cpp, registered in main.cpp.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(berrysynth ${sources})
target_link_libraries(berrysynth PRIVATE berrysynth_exporters berrysynth_estimator CLI11::CLI11 nlohmann_json::nlohmann_json)

# Google Benchmark micro-benchmarks (not tests: they print numbers, nothing asserts a time).
find_package(benchmark REQUIRED)
add_executable(berrysynth_micro_bench bench/micro_bench.cpp)
target_link_libraries(berrysynth_micro_bench PRIVATE berrysynth_exporters opencv_imgcodecs benchmark::benchmark)

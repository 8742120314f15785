add_subdirectory(pipeline)
# Every subcommand lives in its own tools/*_command.cpp, registered in main.cpp. The estimator's
# commands go into berrysynth-estimator, so that only they load libtorch (main.cpp says why).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(estimator_sources ${CMAKE_CURRENT_SOURCE_DIR}/train_command.cpp ${CMAKE_CURRENT_SOURCE_DIR}/eval_command.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/predict_command.cpp)
list(REMOVE_ITEM sources ${estimator_sources})
add_executable(berrysynth ${sources})
target_link_libraries(berrysynth PRIVATE berrysynth_pipeline berrysynth_analysis CLI11::CLI11 nlohmann_json::nlohmann_json)
add_executable(berrysynth-estimator ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${estimator_sources})
# predict's default models (issue 23): the shipped ones in the source tree.
target_compile_definitions(berrysynth-estimator PRIVATE BERRYSYNTH_ESTIMATOR
                           BERRYSYNTH_MODEL_DIR="${PROJECT_SOURCE_DIR}/assets/models")
target_link_libraries(berrysynth-estimator PRIVATE berrysynth_estimator berrysynth_exporters CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(berrysynth berrysynth-estimator)

# Google Benchmark micro-benchmarks (not tests: they print numbers, nothing asserts a time).
find_package(benchmark REQUIRED)
add_executable(berrysynth_micro_bench bench/micro_bench.cpp)
target_link_libraries(berrysynth_micro_bench PRIVATE berrysynth_exporters opencv_imgcodecs benchmark::benchmark)

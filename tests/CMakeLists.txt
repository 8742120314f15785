find_package(GTest REQUIRED)
include(GoogleTest)

# One gtest binary per layer; the tree under tests/ mirrors the source tree (a layer nested in
# another's folder, like exporters/analysis/, has its own binary).
function(berrysynth_layer_tests name folder label)
    file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
    foreach(nested exporters/analysis tools/pipeline)
        if(NOT folder STREQUAL nested)
            list(FILTER sources EXCLUDE REGEX "/tests/${nested}/")
        endif()
    endforeach()
    add_executable(${name}_tests ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/test_paths.cpp)
    target_link_libraries(${name}_tests PRIVATE ${ARGN} GTest::gtest_main)
    target_compile_definitions(${name}_tests PRIVATE
        BERRYSYNTH_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BERRYSYNTH_BINARY_DIR="${CMAKE_BINARY_DIR}")
    gtest_discover_tests(${name}_tests PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

berrysynth_layer_tests(scene scene unit berrysynth_scene)
target_link_libraries(scene_tests PRIVATE opencv_imgcodecs)  # the loader tests write textures
berrysynth_layer_tests(renderer renderer render berrysynth_renderer)
target_sources(renderer_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/renderer/test_scenes.cpp)
target_link_libraries(renderer_tests PRIVATE opencv_imgcodecs opencv_imgproc)  # the backdrop and picture tests write PNGs
# Active stereo against published D4xx figures (renderer/active_stereo_validation.cpp, not a
# *_test.cpp so that renderer_tests leaves it out): about 20 s of renders and matching, label slow.
add_executable(active_stereo_tests ${CMAKE_CURRENT_SOURCE_DIR}/renderer/active_stereo_validation.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/renderer/test_scenes.cpp ${CMAKE_CURRENT_SOURCE_DIR}/test_paths.cpp)
target_link_libraries(active_stereo_tests PRIVATE berrysynth_renderer GTest::gtest_main)
target_compile_definitions(active_stereo_tests PRIVATE
    BERRYSYNTH_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BERRYSYNTH_BINARY_DIR="${CMAKE_BINARY_DIR}")
gtest_discover_tests(active_stereo_tests PROPERTIES LABELS slow DISCOVERY_TIMEOUT 60)
# The BOP writer's test renders a dataset through the pipeline.
berrysynth_layer_tests(exporters exporters render berrysynth_exporters berrysynth_pipeline opencv_imgproc)
target_sources(exporters_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/renderer/test_scenes.cpp)
berrysynth_layer_tests(analysis exporters/analysis unit berrysynth_analysis)
berrysynth_layer_tests(pipeline tools/pipeline render berrysynth_pipeline berrysynth_analysis)
berrysynth_layer_tests(tools tools integration berrysynth_scene)
target_link_libraries(tools_tests PRIVATE opencv_imgcodecs)  # validate_breaks_test reads an instance map
target_sources(tools_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli.cpp)
add_dependencies(tools_tests berrysynth)
berrysynth_layer_tests(estimator estimator unit berrysynth_estimator ${TORCH_LIBRARIES})
# The estimator's smoke test renders, trains, evaluates and predicts through the real CLI; so do
# the deployment-path tests (eval as predict, jittered boxes, drops, train --resume).
add_executable(estimator_smoke_tests ${CMAKE_CURRENT_SOURCE_DIR}/estimator/train_smoke.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/estimator/deploy_cli.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_paths.cpp ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli.cpp)
target_link_libraries(estimator_smoke_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(estimator_smoke_tests PRIVATE
    BERRYSYNTH_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BERRYSYNTH_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(estimator_smoke_tests berrysynth)
gtest_discover_tests(estimator_smoke_tests PROPERTIES LABELS integration DISCOVERY_TIMEOUT 60)
# The Slurm recipe on a real local Slurm: label `slurm`, run by .ci/run after tools/test.
add_test(NAME slurm_array_render COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/slurm_test.sh $<TARGET_FILE:berrysynth>)
set_tests_properties(slurm_array_render PROPERTIES LABELS slurm TIMEOUT 300 SKIP_RETURN_CODE 77)
# Memory over a long run (label `slow`, not in tools/test): see the script.
add_test(NAME soak_rss_10000_frames COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/soak_test.sh $<TARGET_FILE:berrysynth>)
set_tests_properties(soak_rss_10000_frames PROPERTIES LABELS slow TIMEOUT 3600)
# The golden test: the bytes of every file that `render` writes for each example spec (the script).
add_test(NAME golden_datasets COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden_test.sh $<TARGET_FILE:berrysynth>)
set_tests_properties(golden_datasets PROPERTIES LABELS integration TIMEOUT 600)
# The paper's format (--format wagner) read as its training code reads it (the script).
add_test(NAME wagner_format COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/wagner_format_test.py $<TARGET_FILE:berrysynth>)
set_tests_properties(wagner_format PROPERTIES LABELS integration TIMEOUT 300)
# The dataset contract (DATASET.md, format version 2) read by an independent checker (Debian's
# python3 with numpy and OpenCV, tools/setup-deps), and that its checks can fail (--self-test).
add_test(NAME dataset_v2_reader COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/dataset_v2_reader.py $<TARGET_FILE:berrysynth>)
set_tests_properties(dataset_v2_reader PROPERTIES LABELS integration TIMEOUT 300)
add_test(NAME dataset_v2_reader_self_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/dataset_v2_reader.py --self-test)
set_tests_properties(dataset_v2_reader_self_test PROPERTIES LABELS unit TIMEOUT 60)
# The layer order (cmake/layers.cmake, docs/architecture.md) and that its checks can fail.
add_test(NAME layer_order COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/layers_test.sh)
set_tests_properties(layer_order PROPERTIES LABELS unit TIMEOUT 120)

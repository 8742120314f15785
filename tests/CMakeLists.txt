find_package(GTest REQUIRED)
include(GoogleTest)

# One gtest binary per layer; the tree under tests/ mirrors the source tree.
function(berrysynth_layer_tests layer label)
    file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
    if(BERRYSYNTH_WIP_EXCLUDE)
        list(FILTER sources EXCLUDE REGEX "procedural|mesh_writer")
    endif()
    add_executable(${layer}_tests ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/test_paths.cpp)
    target_link_libraries(${layer}_tests PRIVATE ${ARGN} GTest::gtest_main)
    target_compile_definitions(${layer}_tests PRIVATE
        BERRYSYNTH_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BERRYSYNTH_BINARY_DIR="${CMAKE_BINARY_DIR}")
    gtest_discover_tests(${layer}_tests PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

berrysynth_layer_tests(scene unit berrysynth_scene)
berrysynth_layer_tests(renderer render berrysynth_renderer)
target_sources(renderer_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/renderer/test_scenes.cpp)
berrysynth_layer_tests(exporters render berrysynth_exporters opencv_imgproc)
target_sources(exporters_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/renderer/test_scenes.cpp)
berrysynth_layer_tests(tools integration berrysynth_scene)
target_sources(tools_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli.cpp)
add_dependencies(tools_tests berrysynth)

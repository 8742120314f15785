cmake_minimum_required(VERSION 3.25)
project(berrysynth VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(BERRYSYNTH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
add_compile_options(-Wall -Wextra)
if(BERRYSYNTH_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()
# The libFuzzer targets of tools/fuzzers/, in their own build dir (the script tools/fuzz builds
# build-fuzz/ with clang). Only the libraries they test are built, with coverage, ASan and UBSan.
option(BERRYSYNTH_FUZZ "Build only the libFuzzer targets of tools/fuzzers/ (needs clang)" OFF)
if(BERRYSYNTH_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(assimp REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)  # Embree's and OpenCV's task scheduler: renderer/ray_caster.cpp's BVH builds
# Debian ships OpenCVConfig.cmake only in the libopencv-dev metapackage (all modules); the four
# modules berrysynth uses are found directly instead (calib3d: StereoSGBM, active stereo).
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc imgcodecs calib3d)
    find_library(OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
    add_library(opencv_${module} INTERFACE IMPORTED)
    set_target_properties(opencv_${module} PROPERTIES
        INTERFACE_LINK_LIBRARIES ${OPENCV_${module}_LIBRARY}
        INTERFACE_INCLUDE_DIRECTORIES ${OPENCV_INCLUDE_DIR})
endforeach()
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Threads REQUIRED)
if(NOT BERRYSYNTH_FUZZ)
    find_package(Torch REQUIRED)
endif()

include_directories(${CMAKE_SOURCE_DIR})
include(cmake/layers.cmake)
berrysynth_check_includes(${CMAKE_SOURCE_DIR})
add_compile_definitions(BERRYSYNTH_VERSION="${PROJECT_VERSION}")

add_subdirectory(scene)
add_subdirectory(renderer)
add_subdirectory(exporters)
if(BERRYSYNTH_FUZZ)
    add_subdirectory(tools/fuzzers)
    return()
endif()
add_subdirectory(estimator)
add_subdirectory(tools)

enable_testing()
add_subdirectory(tests)
berrysynth_check_links()

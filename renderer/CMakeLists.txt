file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(berrysynth_renderer STATIC ${sources})
target_link_libraries(berrysynth_renderer PUBLIC berrysynth_scene opencv_core
    PRIVATE PkgConfig::OSMESA embree TBB::tbb opencv_imgproc opencv_imgcodecs opencv_calib3d Threads::Threads)

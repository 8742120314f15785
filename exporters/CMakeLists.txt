file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
find_package(ZLIB REQUIRED)
add_library(berrysynth_exporters STATIC ${sources})
target_link_libraries(berrysynth_exporters PUBLIC berrysynth_scene berrysynth_renderer opencv_core
    PRIVATE nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc Threads::Threads ZLIB::ZLIB)

# Every subcommand lives in its own tools/*_command.cpp, registered in main.cpp.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(berrysynth ${sources})
target_link_libraries(berrysynth PRIVATE berrysynth_exporters berrysynth_estimator CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(berrysynth main.cpp)
target_link_libraries(berrysynth PRIVATE berrysynth_exporters CLI11::CLI11)

add_executable(rockgen rockgen.cpp)
target_link_libraries(rockgen PRIVATE rock_core rock_render CLI11::CLI11)

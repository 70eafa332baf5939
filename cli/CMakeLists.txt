# rockgen: the command-line generator. Without the renderer it has no --preview.
add_executable(rockgen rockgen.cpp one_shot_heap.cpp)
target_link_libraries(rockgen PRIVATE rock_core CLI11::CLI11)
if(ROCK_BUILD_RENDER)
  target_link_libraries(rockgen PRIVATE rock_render)
  target_compile_definitions(rockgen PRIVATE ROCKGEN_WITH_RENDER=1)
endif()

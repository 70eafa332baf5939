add_executable(rock_bench rock_bench.cpp)
target_link_libraries(rock_bench PRIVATE rock_core rock_render benchmark::benchmark meshoptimizer::meshoptimizer)

add_executable(rock_bench rock_bench.cpp)
target_link_libraries(rock_bench PRIVATE rock_core rock_render benchmark::benchmark meshoptimizer::meshoptimizer)

# The relief measure over every preset (rock/relief.hpp): bench/RESULTS.md's relief table.
add_executable(rock_relief relief.cpp)
target_link_libraries(rock_relief PRIVATE rock_core)

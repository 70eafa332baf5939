add_executable(rock_bench rock_bench.cpp)
target_link_libraries(rock_bench PRIVATE rock_core rock_render benchmark::benchmark meshoptimizer::meshoptimizer)

# The relief measure over every preset (rock/relief.hpp): bench/RESULTS.md's relief table.
add_executable(rock_relief relief.cpp)
target_link_libraries(rock_relief PRIVATE rock_core)

# Levels of detail over 100 seeds × both methods × four resolutions: the ½ⁿ ratios' distribution.
add_executable(rock_lod_ratios lod_ratios.cpp)
target_link_libraries(rock_lod_ratios PRIVATE rock_core)

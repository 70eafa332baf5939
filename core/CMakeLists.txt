# rock_core: pure generation and export. No I/O, no logging, no GL, no HTTP. Installed with its
# headers and a CMake package: find_package(rock) gives rock::core (examples/embed).
add_library(rock_core STATIC
  src/schema.cpp
  src/params.cpp
  src/canonical_key.cpp
  src/base_solid.cpp
  src/inflate.cpp
  src/noise.cpp
  src/octave_noise.cpp
  src/ray_batches.cpp
  src/normals.cpp
  src/topology.cpp
  src/vertex_buffer.cpp
  src/mesh_stats.cpp
  src/shape.cpp
  src/material.cpp
  src/occlusion.cpp
  src/physics.cpp
  src/lod.cpp
  src/hierarchy_lod.cpp
  src/collider.cpp
  src/chip.cpp
  src/polygon_mesh.cpp
  src/detail.cpp
  src/relief.cpp
  src/generate.cpp
  src/export.cpp
  src/export_gltf.cpp
  src/export_obj.cpp
  src/export_collider.cpp
  src/uv_atlas.cpp
  src/normal_transfer.cpp
)
add_library(rock::core ALIAS rock_core)
# GCC notes that its wide vectors would pass differently without AVX; they never pass: the helpers
# are inlined into the batches compiled for each instruction set (src/simd_lanes.hpp).
set_source_files_properties(src/detail.cpp src/octave_noise.cpp src/ray_batches.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)
set_target_properties(rock_core PROPERTIES EXPORT_NAME core OUTPUT_NAME rock_core)
target_include_directories(rock_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# All are private to the .cpp files; a static library still hands them to the final link.
# meshoptimizer (vertex cache and fetch order) is a shared library: the package finds it again.
target_link_libraries(rock_core PRIVATE $<BUILD_INTERFACE:PkgConfig::XXHASH> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
                                        meshoptimizer::meshoptimizer $<BUILD_INTERFACE:PkgConfig::QHULL>
                                INTERFACE $<INSTALL_INTERFACE:xxhash> $<INSTALL_INTERFACE:qhull_r>)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS rock_core EXPORT rockTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/rock DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT rockTargets NAMESPACE rock:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rock)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rockConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/rockConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rock)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rockConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rockConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/rockConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rock)

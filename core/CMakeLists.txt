# rock_core: pure generation and export. No I/O, no logging, no GL, no HTTP.
add_library(rock_core STATIC
  src/schema.cpp
  src/params.cpp
  src/canonical_key.cpp
  src/base_solid.cpp
  src/inflate.cpp
  src/noise.cpp
  src/normals.cpp
  src/mesh_stats.cpp
  src/chip.cpp
  src/polygon_mesh.cpp
  src/generate.cpp
  src/export_gltf.cpp
  src/export_obj.cpp
)
target_include_directories(rock_core PUBLIC include)
target_link_libraries(rock_core PRIVATE PkgConfig::XXHASH nlohmann_json::nlohmann_json)

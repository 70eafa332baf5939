# The tests of each part are built with it: -DROCK_BUILD_TESTS=ON alone (no renderer, CLI or
# server) builds and runs the core's (rock_tests) and the checks of the tree itself.
include(GoogleTest)

# The core: generation, export, levels, colliders, physics, the atlas, the goldens.
add_executable(rock_tests
  params_test.cpp
  uv_atlas_test.cpp
  inflate_test.cpp
  chip_test.cpp
  export_test.cpp
  golden_test.cpp
  shape_test.cpp
  physics_test.cpp
  lod_test.cpp
  collider_test.cpp
  schema_test.cpp
  detail_test.cpp
  normal_transfer_test.cpp
)
target_link_libraries(rock_tests PRIVATE rock_core GTest::gtest_main TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json PkgConfig::XXHASH)
gtest_discover_tests(rock_tests DISCOVERY_TIMEOUT 60)

# docs/architecture.md names every source file.
add_test(NAME architecture_doc COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/architecture_test.sh ${PROJECT_SOURCE_DIR})
# Every C++ source follows .clang-format.
add_test(NAME clang_format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/format_test.sh ${PROJECT_SOURCE_DIR})
# libFuzzer over the query parser, parameter parsing, small generations and the HTTP head, for a
# short fixed time (scripts/fuzz SECONDS runs longer; it builds build-fuzz with clang first).
add_test(NAME fuzz_smoke COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz 20)
# The same bytes at -O0: the core and rock_tests built Debug beside this build, the goldens run.
add_test(NAME debug_goldens COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/debug_goldens_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(debug_goldens PROPERTIES TIMEOUT 900)

if(ROCK_BUILD_RENDER AND ROCK_BUILD_CLI)
  add_executable(render_tests render_test.cpp preview_schema_test.cpp cli_schema_test.cpp)
  target_link_libraries(render_tests PRIVATE rock_render GTest::gtest_main PkgConfig::SPNG PkgConfig::XXHASH)
  target_compile_definitions(render_tests PRIVATE ROCK_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden" ROCKGEN_PATH="$<TARGET_FILE:rockgen>")
  add_dependencies(render_tests rockgen)
  gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60)
endif()

if(ROCK_BUILD_CLI)
  # The command-line tool as a user runs it: exit codes, determinism across processes, stdout.
  add_test(NAME rockgen_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:rockgen>)
  # The Khronos glTF Validator over a sample of outputs: 0 errors, 0 warnings.
  add_test(NAME gltf_validator COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gltf_validator_test.sh $<TARGET_FILE:rockgen>)
  # Real importers (Babylon.js, three.js, glTF-Transform, assimp) read the game package right or
  # refuse it loudly (issue 25; scripts/engines adds Blender and Godot 3).
  add_test(NAME importers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/importers_test.sh $<TARGET_FILE:rockgen>)
  # The installed core, found by a standalone project (examples/embed), makes rockgen's bytes.
  add_test(NAME embed_example COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/embed_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} $<TARGET_FILE:rockgen>)
endif()

if(ROCK_BUILD_SERVER)
  add_executable(rockd_tests server_test.cpp gate_test.cpp http_head_test.cpp memory_budget_test.cpp preview_server_test.cpp handler_fuzz_test.cpp)
  target_link_libraries(rockd_tests PRIVATE rockd_service GTest::gtest_main nlohmann_json::nlohmann_json ZLIB::ZLIB)
  target_compile_definitions(rockd_tests PRIVATE ROCKD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(rockd_tests DISCOVERY_TIMEOUT 60)

  # The rockd binary itself: environment flags, byte equality with rockgen, SIGTERM drain.
  if(ROCK_BUILD_CLI)
    add_test(NAME rockd_e2e COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rockd_e2e_test.sh $<TARGET_FILE:rockd> $<TARGET_FILE:rockgen>)
  endif()
  # HTTP/1.1 framing over raw sockets (issue 21): one request, one answer, closes where RFC 9112
  # says, nothing smuggled; a slow reader gets the whole answer and the access log the bytes sent.
  add_test(NAME http_framing COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/http_framing_test.sh $<TARGET_FILE:rockd>)
  # The memory budget holds under a flood of distinct work (docs/operations.md: One memory budget).
  add_test(NAME rockd_memory_budget COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/memory_flood_test.sh $<TARGET_FILE:rockd>)
  set_tests_properties(rockd_memory_budget PROPERTIES RUN_SERIAL TRUE)
  # Replicas behind nginx on loopback: scripts/cluster with deploy/nginx.conf.template.
  add_test(NAME rockd_cluster COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster_test.sh $<TARGET_FILE:rockd>)
  # The gallery in Debian's chromium through playwright-core, against the rockd binary.
  add_test(NAME gallery_browser COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh $<TARGET_FILE:rockd> ${CMAKE_BINARY_DIR}/gallery.png)
  # three.js renders the textured GLB beside rockd's preview of the same rock (textures issue).
  add_test(NAME textures_browser COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh $<TARGET_FILE:rockd>
                                         ${CMAKE_BINARY_DIR}/side-by-side textures_test.mjs)

  # docs/parameters.md and api/openapi.yaml carry the parameter tables generated from the schema itself.
  add_test(NAME schema_docs COMMAND ${PROJECT_SOURCE_DIR}/scripts/schema-docs --check $<TARGET_FILE:rockd>)
endif()

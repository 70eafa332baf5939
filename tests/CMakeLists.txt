add_executable(rock_tests
  params_test.cpp
  inflate_test.cpp
  export_test.cpp
)
target_link_libraries(rock_tests PRIVATE rock_core GTest::gtest_main TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json PkgConfig::XXHASH)
add_executable(rockd_tests server_test.cpp)
target_link_libraries(rockd_tests PRIVATE rockd_service GTest::gtest_main nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_compile_definitions(rockd_tests PRIVATE ROCKD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

include(GoogleTest)
gtest_discover_tests(rockd_tests DISCOVERY_TIMEOUT 60)
gtest_discover_tests(rock_tests DISCOVERY_TIMEOUT 60)

# The command-line tool as a user runs it: exit codes, determinism across processes, stdout.
add_test(NAME rockgen_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:rockgen>)

# The Khronos glTF Validator over a sample of outputs: 0 errors, 0 warnings.
add_test(NAME gltf_validator COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gltf_validator_test.sh $<TARGET_FILE:rockgen>)

# The rockd binary itself: environment flags, byte equality with rockgen, SIGTERM drain.
add_test(NAME rockd_e2e COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rockd_e2e_test.sh $<TARGET_FILE:rockd> $<TARGET_FILE:rockgen>)

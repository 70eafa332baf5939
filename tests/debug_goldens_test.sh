#!/usr/bin/env bash
# The same bytes in every build type: builds the core and rock_tests at -O0 (Debug, no renderer,
# server or CLI) beside the main build and runs the tests that pin output bits, the goldens and
# every SIMD width's noise and ray tests. An -O0 build is where a batch body's helper that is not
# inlined becomes a call across instruction sets (AVX-512 lanes passed from default-target code).
# Usage: debug_goldens_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source=$1 build=$2/debug-goldens
cmake -S "$source" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DROCK_BUILD_RENDER=OFF -DROCK_BUILD_SERVER=OFF \
  -DROCK_BUILD_CLI=OFF -DROCK_BUILD_BENCH=OFF > "$build.configure.log" 2>&1 ||
  { cat "$build.configure.log"; echo "FAIL: the Debug build does not configure"; exit 1; }
cmake --build "$build" --target rock_tests -j2 > "$build.build.log" 2>&1 ||
  { tail -30 "$build.build.log"; echo "FAIL: the Debug build does not build"; exit 1; }
"$build/bin/rock_tests" --gtest_brief=1 --gtest_filter='Golden.*:OctaveNoise.*:RayBatches.*'
echo "debug build: the goldens' bits and every width's batches at -O0"

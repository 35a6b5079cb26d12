#!/usr/bin/env bash
# Build without OpenMP (SANDFISH_OPENMP=OFF: every kernel serial, `omp simd`
# loops still vectorised) and run every test: the library must not depend on
# OpenMP to compile or to be right. CI runs it after scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-serial -DCMAKE_BUILD_TYPE=Release -DSANDFISH_BUILD_TESTS=ON -DSANDFISH_OPENMP=OFF
cmake --build build-serial -j"$(nproc)"
ctest --test-dir build-serial --output-on-failure

#!/usr/bin/env bash
# Build without OpenMP (SANDFISH_OPENMP=OFF: every kernel serial, `omp simd`
# loops still vectorised) and run the library's tests: it must not
# depend on OpenMP to compile or to be right. The command-line tests (every
# `cli.*`: exit codes, hostile inputs, H5MD conformance, ParaView, studies with
# Slurm, the LAMMPS round trip, target-packing beds) drive the executable one
# thread a run or test its I/O; they run in scripts/test.sh only, as do the
# swimmer-in-vacuum tests (`Bodies/Vacuum.*`: no grains, so no OpenMP code).
# CI runs this after scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-serial -DCMAKE_BUILD_TYPE=Release -DSANDFISH_BUILD_TESTS=ON -DSANDFISH_OPENMP=OFF
cmake --build build-serial -j"$(nproc)"
ctest --test-dir build-serial --output-on-failure -E "^(cli\.|Bodies/Vacuum\.)"

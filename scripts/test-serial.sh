#!/usr/bin/env bash
# Build without OpenMP (SANDFISH_OPENMP=OFF: every kernel serial, `omp simd`
# loops still vectorised) and run every test of the library: it must not
# depend on OpenMP to compile or to be right. The command-line tests (exit
# codes, hostile inputs, H5MD conformance, ParaView, studies with Slurm, the
# LAMMPS round trip) exercise the executable's I/O, not its threads, and run
# in scripts/test.sh only. CI runs this after scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-serial -DCMAKE_BUILD_TYPE=Release -DSANDFISH_BUILD_TESTS=ON -DSANDFISH_OPENMP=OFF
cmake --build build-serial -j"$(nproc)"
ctest --test-dir build-serial --output-on-failure -E "^cli\.(hostile_inputs|paraview|study|h5md_conformance|exit_codes|lammps_roundtrip)$"

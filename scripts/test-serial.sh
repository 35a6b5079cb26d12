#!/usr/bin/env bash
# Build without OpenMP (SANDFISH_OPENMP=OFF: every kernel serial, `omp simd`
# loops still vectorised) and run the library's tests: it must not
# depend on OpenMP to compile or to be right. The command-line tests (every
# `cli.*`: exit codes, hostile inputs, H5MD conformance, ParaView, studies with
# Slurm, the LAMMPS round trip, target-packing beds) drive the executable one
# thread a run or test its I/O; they run in scripts/test.sh only, as do the
# swimmer-in-vacuum tests (`Bodies/Vacuum.*`: no grains, so no OpenMP code).
# The serial build has no threads, so its tests run two at a time.
#
#   bash scripts/test-serial.sh            the whole serial pass (about 8 min on
#                                          a 2-core Zen 3 host: build 3.4, tests 4.4)
#   bash scripts/test-serial.sh --compile  only compile, without OpenMP, the
#                                          sources that use it (what CI runs:
#                                          docs/architecture.md, 'CI')
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-serial -DCMAKE_BUILD_TYPE=Release -DSANDFISH_BUILD_TESTS=ON -DSANDFISH_OPENMP=OFF
if [[ "${1:-}" == "--compile" ]]; then
  # Every source with an OpenMP pragma or call, or the thread helpers.
  mapfile -t files < <(grep -rlE "pragma omp|parallel\.hpp|omp_" src/sandfish --include=*.cpp | sort)
  targets=()
  for f in "${files[@]}"; do targets+=("${f#src/}.o"); done
  echo "compiling without OpenMP: ${files[*]}"
  cmake --build build-serial --target sandfish_version  # the generated version.hpp
  make -C build-serial/src -j"$(nproc)" "${targets[@]}"
  exit 0
fi
cmake --build build-serial -j"$(nproc)"
ctest --test-dir build-serial --output-on-failure -j"$(nproc)" -E "^(cli\.|Bodies/Vacuum\.)"

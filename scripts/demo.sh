#!/usr/bin/env bash
# Build sandfish and run the default scene: the README's main command.
# 1. prepare the small bed (scenes/bed_swim_small.yaml, ~1.5 min; skipped when
#    runs/bed_swim_small/bed.h5 exists), 2. swim one cycle in it
#    (scenes/default.yaml, ~2.5 min), 3. draw the paper's figures for the run.
# With an argument, runs that scene instead.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target sandfish
if [ $# -gt 0 ]; then
  exec ./build/sandfish run "$1" --overwrite
fi
if [ ! -f runs/bed_swim_small/bed.h5 ]; then
  ./build/sandfish run scenes/bed_swim_small.yaml --overwrite
fi
./build/sandfish run scenes/default.yaml --overwrite
/usr/bin/python3 scripts/plot_swim.py runs/default

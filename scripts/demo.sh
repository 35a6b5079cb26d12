#!/usr/bin/env bash
# Build sandfish and run the default scene. This is the README's main command.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target sandfish
./build/sandfish run "${1:-scenes/default.yaml}"

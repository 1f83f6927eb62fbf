#!/usr/bin/env bash
# The README's first command: installs the Debian packages, builds, and runs the main job on a
# generated default input, writing its outputs to ./out/demo (and a JSON report ./out/demo.json).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target manifold_splines
build/bin/manifold_splines demo --degree 3 --output out/demo --json out/demo.json

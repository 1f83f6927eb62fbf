#!/usr/bin/env bash
# The README's first command: installs the Debian packages, builds, and runs the main job -- a cubic
# manifold spline of CGAL's genus-2 example mesh `eight.off` (Debian libcgal-demo) -- writing its
# outputs to ./out/eight/ (spline.msp, surface.ply, control_net.ply, singular_points.ply) and the
# report ./out/eight.json; then the planar DMS demo into ./out/planar_demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target manifold_splines
mesh=build/cgal_data/data/meshes/eight.off
build/bin/manifold_splines build "$mesh" --degree 3 --output out/eight --json out/eight.json
build/bin/manifold_splines demo --degree 3 --output out/planar_demo --json out/planar_demo.json

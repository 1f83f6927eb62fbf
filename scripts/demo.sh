#!/usr/bin/env bash
# The README's first command: installs the Debian packages, builds, and runs the main job -- `fit` of
# a cubic manifold spline surface to CGAL's genus-1 example mesh knot1.off (Debian libcgal-demo; a
# generated torus without it) -- writing its outputs to ./out/demo/ (spline.msp, surface.ply,
# control_net.ply, singular_points.ply, hole_patches.ply) and the report ./out/demo.json; then the
# spline of the genus-2 eight.off fitted to its domain into ./out/eight/ and the planar DMS demo
# into ./out/planar_demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target manifold_splines
build/bin/manifold_splines demo --output out/demo --json out/demo.json
mesh=build/cgal_data/data/meshes/eight.off
build/bin/manifold_splines build "$mesh" --degree 3 --output out/eight --json out/eight.json
build/bin/manifold_splines planar-demo --degree 3 --output out/planar_demo --json out/planar_demo.json

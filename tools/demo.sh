#!/usr/bin/env bash
# The README's first command: install what is missing, build in ./build, and run the main job
# on bundled data (the union of spheres of a real MRI slice, written as VTK, with its figures).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-dependencies.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
mkdir -p out
./build/bin/uos spheres test/Input/BrainProtonDensitySliceBorder20.png out/brain-spheres.vtk
echo "wrote out/brain-spheres.vtk (open in ParaView: Glyph, sphere, scale by 'radius')"

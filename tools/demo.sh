#!/usr/bin/env bash
# The README's first command: install what is missing, build in ./build, and run the main job
# on bundled data: a T1 MRI volume upsampled three times along z, and a sagittal view of linear and
# UoS upsampling side by side.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-dependencies.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
mkdir -p out
./build/bin/uos slices test/Input/KmeansTest_T1UCharRaw.nii.gz out/T1-upsampled.nii.gz --factor 3 \
  --sagittal out/T1-sagittal.png
echo "wrote out/T1-upsampled.nii.gz and out/T1-sagittal.png (left: linear, right: UoS)"

#!/usr/bin/env bash
# Installs the dependencies, builds cablefit (Release) and runs the main job: until the
# fit and report commands land, that is simulating the four bundled experiments into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCABLEFIT_BUILD_TESTS=OFF
cmake --build build -j"$jobs" --target cablefit
mkdir -p out
for case_file in data/cases/*.toml; do
  name=$(basename "$case_file" .toml)
  ./build/apps/cablefit simulate "$case_file" --out "out/$name.h5" --csv "out/$name.csv"
done

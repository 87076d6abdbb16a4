#!/usr/bin/env bash
# Installs the dependencies, builds cablefit (Release) and runs the main job on the bundled
# data: simulates the four experiments of the method paper into out/, then fits every
# bundled experiment one by one and each reference set jointly and writes the validation
# report to reports/out/ (index.html, report.md, metrics.json; the fits in reports/out/fits/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
bash scripts/cmake-tree.sh build -DCMAKE_BUILD_TYPE=Release -DCABLEFIT_BUILD_TESTS=OFF -DCABLEFIT_BUILD_BENCH=OFF
bash scripts/build-tree.sh build -j"$jobs" --target cablefit
mkdir -p out
for case_file in data/cases/ward_rubber_payout.toml data/cases/ward_nylon_reelin.toml \
                 data/cases/meggitt_rubber_anchor_last.toml data/cases/meggitt_nylon_buoy_relaxation.toml; do
  name=$(basename "$case_file" .toml)
  ./build/apps/cablefit simulate "$case_file" --out "out/$name.h5" --csv "out/$name.csv"
done
./build/apps/cablefit validate --out reports/out --quiet
echo "run.sh: open reports/out/index.html"

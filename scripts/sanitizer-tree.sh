#!/usr/bin/env bash
# Configures the one sanitizer tree, build-asan/ (clang, -O1 -g1 for the kernel and the
# readers, -O0 for the cold sources and the tests, docs/reliability.md; AddressSanitizer and
# UndefinedBehaviorSanitizer everywhere, libFuzzer coverage on the input readers): it
# serves both the fast tests (scripts/test.sh, stage 2) and the fuzz targets
# (scripts/fuzz.sh), so neither compiles the sources a second time. The slow fits, the
# browser test and the benchmarks are left out (CABLEFIT_SLOW_TESTS, CABLEFIT_BUILD_BENCH).
#   bash scripts/sanitizer-tree.sh        configure only (the caller builds what it needs)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CC=clang CXX=clang++ bash "$root/scripts/cmake-tree.sh" "$root/build-asan" -DCMAKE_BUILD_TYPE=Debug \
  -DCABLEFIT_FUZZ=ON -DCABLEFIT_BUILD_BENCH=OFF -DCABLEFIT_SLOW_TESTS=OFF

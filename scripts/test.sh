#!/usr/bin/env bash
# Installs the dependencies, builds cablefit and runs every test, in three stages
# (docs/reliability.md):
#   1. Release build in build/, the whole test suite (the campaign test on a single-node
#      Slurm, tests/campaign_slurm_test.sh, runs beside the sanitizer build);
#   2. the library, command line and fast tests again under AddressSanitizer and
#      UndefinedBehaviorSanitizer in build-asan/ (clang, -O1 and -O0, scripts/sanitizer-tree.sh; the
#      slow fits and the browser test are left out there, CABLEFIT_SLOW_TESTS=OFF, and so
#      are the NUMERIC test groups; the kernel's sources leave out five UBSan checks that
#      ASan covers, CMakeLists.txt says which and why; each test group runs as a few gtest
#      shards there, not a process per case, tests/CMakeLists.txt);
#   3. each libFuzzer target for 30 s, the three at once (scripts/fuzz.sh), built in that
#      same tree, so that a reader regression that crashes shows here.
# Any failure stops it with a non-zero exit. ~7 minutes on this 2-core machine with
# the packages installed (docs/performance.md), builds included.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc 2>/dev/null || echo 2)

echo "== 1/3 Release build and the whole test suite"
bash scripts/cmake-tree.sh build -DCMAKE_BUILD_TYPE=Release -DCABLEFIT_BUILD_TESTS=ON -DCABLEFIT_BUILD_BENCH=ON
bash scripts/build-tree.sh build -j"$jobs"
# All but the campaign on a real Slurm, which mostly waits for the scheduler: it runs
# beside the sanitizer build below instead of holding one of ctest's two slots.
ctest --test-dir build --output-on-failure -j"$jobs" -LE '^campaign_slurm_slow$'
slurm_log=build/campaign_slurm.log
bash tests/campaign_slurm_test.sh build/apps/cablefit "$PWD" build/campaign_slurm_out >"$slurm_log" 2>&1 &
slurm_test=$!

echo "== 2/3 AddressSanitizer + UndefinedBehaviorSanitizer build (clang) and the fast tests"
bash scripts/sanitizer-tree.sh
bash scripts/build-tree.sh build-asan -j"$jobs"
if ! wait "$slurm_test"; then
  cat "$slurm_log"
  echo "test.sh: the campaign test on Slurm (tests/campaign_slurm_test.sh) failed" >&2
  exit 1
fi
cat "$slurm_log"
# Leaks are reported too (LeakSanitizer is part of ASan); any report fails its test. Exit
# code 99 for a report, so that it cannot pass for one of cablefit's own (1 is usage).
ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:halt_on_error=1:exitcode=99 \
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:exitcode=99 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"

echo "== 3/3 fuzzing each input reader for 30 s"
# Three targets on two cores: each gets two thirds of a core for the 30 s (the stage takes
# 30 s instead of 65 s two at a time; the corpora carry over between runs).
JOBS="$jobs" FUZZ_JOBS=3 bash scripts/fuzz.sh 30

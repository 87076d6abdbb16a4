#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, -DCABLEFIT_FUZZ=ON, Clang, ASan+UBSan) in the
# sanitizer tree build-asan/ (scripts/sanitizer-tree.sh, shared with the sanitized tests)
# and runs each for SECONDS (default 30) on a working copy of its seed corpus
# (docs/reliability.md, "Fuzzing"):
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]     TARGET: case_file experiment_file history_csv
# Working corpora grow in build-asan/fuzzing/corpus/NAME (the seeds in fuzz/corpus/NAME are only
# read; CABLEFIT_FUZZ_FRESH=1 starts again from the seeds), findings go to
# build-asan/fuzzing/artifacts/NAME/, libFuzzer's output to build-asan/fuzzing/logs/NAME.log. Prints one
# summary per target; exits 1 if any target found a crash, sanitizer report, uncaught
# exception, broken invariant, leak, timeout or out-of-memory. JOBS (default 1) sets the
# build's parallelism and how many targets fuzz at once (FUZZ_JOBS overrides the latter).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-asan"
work="$build/fuzzing"  # working corpora, findings, logs
seconds="${1:-30}"
[[ $# -gt 0 ]] && shift
targets=("$@")
((${#targets[@]} == 0)) && targets=(case_file experiment_file history_csv)
for t in "${targets[@]}"; do
  [[ -d "$root/fuzz/corpus/$t" ]] || { echo "fuzz: unknown target '$t'" >&2; exit 2; }
done
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "fuzz: SECONDS must be a whole number, not '$seconds'" >&2; exit 2; }

echo "fuzz: building ${targets[*]} in build-asan (clang, ASan+UBSan+libFuzzer; scripts/sanitizer-tree.sh)"
mkdir -p "$work"
bash "$root/scripts/sanitizer-tree.sh" >"$work/configure.log" 2>&1 ||
  { tail -n 30 "$work/configure.log"; exit 2; }
bash "$root/scripts/build-tree.sh" "$build" -j"${JOBS:-1}" --target "${targets[@]/#/fuzz_}" >"$work/build.log" 2>&1 ||
  { tail -n 30 "$work/build.log"; exit 2; }

# One target: fuzz it, then print its summary line (and the log's end on a finding);
# returns 1 on a finding. The targets run FUZZ_JOBS at a time (default JOBS, then 1), each
# single-threaded, their summaries printed in the targets' order.
fuzz_one() {
  local t="$1"
  local corpus="$work/corpus/$t" artifacts="$work/artifacts/$t" log="$work/logs/$t.log"
  # Called as `fuzz_one ... || code=$?`, where set -e does not act: each setup step says
  # itself that it failed (2, like a finding, fails the stage).
  if [[ "${CABLEFIT_FUZZ_FRESH:-0}" == 1 ]]; then rm -rf "$corpus" || return 2; fi
  mkdir -p "$corpus" "$artifacts" "$work/logs" "$work/tmp/$t" || return 2
  cp "$root/fuzz/corpus/$t/"* "$corpus/" || { echo "fuzz_$t: cannot copy the seed corpus"; return 2; }
  # Artifacts of earlier runs stay; only new ones count as this run's findings.
  local before status=0 start=$SECONDS
  before="$(ls "$artifacts")" || return 2
  TMPDIR="$work/tmp/$t" "$build/fuzz/fuzz_$t" "$corpus" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -dict="$root/fuzz/$t.dict" -artifact_prefix="$artifacts/" -print_final_stats=1 \
    >"$log" 2>&1 || status=$?
  local elapsed=$((SECONDS - start))
  local new
  new="$(comm -13 <(echo "$before") <(ls "$artifacts") | grep -v '^slow-unit-' |
    sed "s|^|$artifacts/|" || true)"
  stat() { sed -n "s/^stat::$1: *//p" "$log" | tail -n 1; }
  local final cov ft
  final="$(grep -E '^#[0-9]+[[:space:]]+(DONE|pulse|NEW|REDUCE|INITED)' "$log" | tail -n 1 || true)"
  cov="$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$final")"
  ft="$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$final")"
  printf 'fuzz_%-16s %ss: %s execs (%s/s), cov %s, ft %s, corpus %s files, peak RSS %s MB: ' \
    "$t" "$elapsed" "$(stat number_of_executed_units)" "$(stat average_exec_per_sec)" \
    "${cov:-?}" "${ft:-?}" "$(ls "$corpus" | wc -l)" "$(stat peak_rss_mb)"
  if [[ $status -eq 0 && -z "$new" ]]; then
    echo "no findings"
    return 0
  fi
  echo "FOUND (exit $status): ${new:-no artifact written}" | tr '\n' ' '
  echo
  echo "---- end of $log (reproduce: $build/fuzz/fuzz_$t ARTIFACT)"
  grep -v -E '^#[0-9]+[[:space:]]|NEW_FUNC|^[[:space:]]+#[0-9]+ 0x' "$log" | tail -n 25
  echo "----"
  return 1
}

parallel="${FUZZ_JOBS:-${JOBS:-1}}"
[[ "$parallel" =~ ^[1-9][0-9]*$ ]] || parallel=1
mkdir -p "$work/logs"
failed=0
# An interrupted stage takes its fuzzers with it.
trap 'kill $(jobs -p) 2>/dev/null || true' INT TERM EXIT
for t in "${targets[@]}"; do
  rm -f "$work/logs/$t.status"
  ( code=0; fuzz_one "$t" >"$work/logs/$t.summary" 2>&1 || code=$?; echo "$code" >"$work/logs/$t.status" ) &
  # At most `parallel` at once: wait for one to end before starting the next.
  while (($(jobs -rp | wc -l) >= parallel)); do wait -n || true; done
done
wait
for t in "${targets[@]}"; do
  cat "$work/logs/$t.summary"
  [[ "$(cat "$work/logs/$t.status" 2>/dev/null)" == 0 ]] || failed=1
done
exit $failed

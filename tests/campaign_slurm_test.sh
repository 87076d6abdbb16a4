#!/usr/bin/env bash
# Campaigns on a real scheduler (issue 14): the bundled campaign data/campaigns/ward_rubber.toml
# (8 tasks: two fits, two bootstrap replicates, a prediction, a 3-point sweep) run
#   1. as a loop of `cablefit campaign run DIR --task I`,
#   2. in one process (`cablefit campaign run DIR --all`),
#   3. with GNU parallel, 2 jobs (DIR/parallel.sh),
#   4. as a Slurm job array (sbatch DIR/slurm.sh) on a single-node Slurm this script starts
#      (scripts/slurm-single-node.sh: munged, slurmctld, slurmd as root);
# and the four merges must be the same bytes (campaign.json, .csv, .h5, index.html). Then
# a task killed with SIGKILL part-way (a sweep point of tests/data/campaign_kill.toml) leaves nothing
# that looks finished, `status --unfinished` names it, and the array resubmitted for it
# completes the campaign with the merge of an uninterrupted loop. If Slurm cannot start
# here the test fails with the daemons' reason; it never skips.
# Usage: campaign_slurm_test.sh CABLEFIT SOURCE_DIR WORK_DIR
set -euo pipefail
cablefit=$1
source_dir=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "campaign_slurm_test: FAIL: $*" >&2; exit 1; }

slurm_state=$work/slurm-daemons
cleanup() { bash "$source_dir/scripts/slurm-single-node.sh" stop "$slurm_state" || true; }
trap cleanup EXIT

plan() { "$cablefit" campaign plan "$1" --out "$work/$2" >/dev/null; }
task_count() { python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['tasks']))" "$work/$1/manifest.json"; }
run_loop() {
  local n
  n=$(task_count "$1")
  for i in $(seq 1 "$n"); do "$cablefit" campaign run "$work/$1" --task "$i" --quiet; done
}
merge() { "$cablefit" campaign merge "$work/$1" --quiet || fail "merge of $1 exited $? (status: $("$cablefit" campaign status "$work/$1" | tail -n 1))"; }
same_merge() {
  for f in campaign.json campaign.csv campaign.h5 index.html; do
    cmp -s "$work/$1/merged/$f" "$work/$2/merged/$f" || fail "merged $f of $1 and $2 differ"
  done
}
# Submits DIR/slurm.sh (extra sbatch arguments after DIR) and waits for the array to leave the queue.
run_slurm() {
  local dir=$1
  shift
  local job
  job=$(sbatch --parsable "$@" "$work/$dir/slurm.sh") || fail "sbatch refused $dir/slurm.sh"
  for _ in $(seq 1 600); do
    squeue -h -j "${job%%;*}" 2>/dev/null | grep -q . || return 0
    sleep 0.2
  done
  fail "the array $job of $dir did not finish within 120 s: $(squeue 2>&1 | tr '\n' ' ')"
}

bundled=$source_dir/data/campaigns/ward_rubber.toml
start=$(date +%s.%N)
plan "$bundled" loop
run_loop loop
merge loop
after_loop=$(date +%s.%N)

plan "$bundled" one_process
"$cablefit" campaign run "$work/one_process" --all --quiet
merge one_process
same_merge loop one_process

plan "$bundled" parallel
JOBS=2 bash "$work/parallel/parallel.sh" >/dev/null || fail "parallel.sh exited $?"
merge parallel
same_merge loop parallel
after_parallel=$(date +%s.%N)

eval "$(bash "$source_dir/scripts/slurm-single-node.sh" start "$slurm_state")" || fail "Slurm did not start (above)"
plan "$bundled" slurm
run_slurm slurm
merge slurm
same_merge loop slurm
after_slurm=$(date +%s.%N)

# SIGKILL part-way through the fit, then the array resubmitted for what is unfinished.
kill_campaign=$source_dir/tests/data/campaign_kill.toml
plan "$kill_campaign" reference
run_loop reference
merge reference
plan "$kill_campaign" killed
victim=$(python3 -c "import json,sys; print([t['id'] for t in json.load(open(sys.argv[1]))['tasks'] if t['name'] == 'sweep.buoy_cn.1'][0])" "$work/killed/manifest.json")
victim_dir=$(printf '%04d-sweep.buoy_cn.1' "$victim")
"$cablefit" campaign run "$work/killed" --task "$victim" --quiet >/dev/null 2>&1 &
runner=$!
for _ in $(seq 1 2000); do
  compgen -G "$work/killed/tasks/.$victim_dir.tmp.*" >/dev/null && break
  sleep 0.005
done
sleep 0.1
kill -9 "$runner" 2>/dev/null || fail "the sweep task finished before it could be killed"
wait "$runner" 2>/dev/null || true
[[ -e $work/killed/tasks/$victim_dir ]] && fail "a killed task left a finished-looking directory"
compgen -G "$work/killed/tasks/.$victim_dir.tmp.*" >/dev/null || fail "the killed task left no temporary directory (was it killed part-way?)"
for i in $(seq 1 "$(task_count killed)"); do
  [[ $i == "$victim" ]] || "$cablefit" campaign run "$work/killed" --task "$i" --quiet
done
state=$({ "$cablefit" campaign status "$work/killed" || true; } | awk -F'\t' -v id="$victim" '$1 == id {print $2}')
[[ $state == missing ]] || fail "the killed task's state is '$state', not missing"
unfinished=$("$cablefit" campaign status "$work/killed" --unfinished || true)
[[ $unfinished == "$victim" ]] || fail "status --unfinished says '$unfinished', not $victim"
run_slurm killed --array="$unfinished"
merge killed
same_merge reference killed
compgen -G "$work/killed/tasks/.$victim_dir.tmp.*" >/dev/null && fail "the resubmitted task left the killed run's temporary directory"

printf 'campaign_slurm_test: passed (loop %.1f s, GNU parallel -j2 %.1f s, Slurm array with start-up %.1f s)\n' \
  "$(echo "$after_loop - $start" | bc)" "$(echo "$after_parallel - $after_loop" | bc)" \
  "$(echo "$after_slurm - $after_parallel" | bc)"

#!/usr/bin/python3
"""Campaign overheads (issue 14): whole `cablefit campaign` processes on this machine.

1. A bundled campaign (default data/campaigns/paper_tests.toml): `campaign plan`, every
   task's `campaign run` (its own process, in task order, 1 at a time), every task again (a
   no-op: an array element that finds its task done), and `campaign merge`. Overhead per
   task = (plan + merge) / tasks + what a no-op run costs beyond starting the executable
   (`cablefit-analysis --version`: the start-up that `cablefit fit` pays as well), against
   the median task's time (target: under 5%); also with the whole no-op run counted.
2. The same campaign run with GNU parallel on 1 and on 2 jobs (DIR/parallel.sh): the speed-up.
3. Merge of 1,000 task outputs (target: under 10 s): a campaign with a 1,000-point sweep,
   planned, its first point run, and the other 999 results written from it with their own
   grid values (merge reads and combines results; it does not care how they were made).

Prints Markdown tables (docs/performance.md records them). Not part of ctest.
Usage: bench/campaign_bench.py [--cablefit build/apps/cablefit] [--runs 3]
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def timed(args, env=None, check=True):
    start = time.perf_counter()
    subprocess.run(args, check=check, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cablefit", default=os.path.join(ROOT, "build/apps/cablefit"))
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--campaign", default=os.path.join(ROOT, "data/campaigns/paper_tests.toml"))
    args = parser.parse_args()
    cablefit = os.path.abspath(args.cablefit)
    campaign = os.path.abspath(args.campaign)
    analysis = os.path.join(os.path.dirname(cablefit), "cablefit-analysis")
    work = tempfile.mkdtemp(prefix="cablefit-campaign-bench-")
    try:
        plans, merges, noops, tasks_times, par1, par2, starts = [], [], [], [], [], [], []
        for run in range(args.runs):
            d = os.path.join(work, f"c{run}")
            plans.append(timed([cablefit, "campaign", "plan", campaign, "--out", d]))
            n = len(json.load(open(os.path.join(d, "manifest.json")))["tasks"])
            for i in range(1, n + 1):
                tasks_times.append(timed([cablefit, "campaign", "run", d, "--task", str(i), "--quiet"]))
            for i in range(1, n + 1):
                noops.append(timed([cablefit, "campaign", "run", d, "--task", str(i), "--quiet"]))
            merges.append(timed([cablefit, "campaign", "merge", d, "--quiet"]))
            starts += [timed([analysis, "--version"]) for _ in range(n)]
            for jobs, out in ((1, par1), (2, par2)):
                p = os.path.join(work, f"p{jobs}_{run}")
                timed([cablefit, "campaign", "plan", campaign, "--out", p])
                env = dict(os.environ, JOBS=str(jobs))
                out.append(timed(["bash", os.path.join(p, "parallel.sh")], env=env))
        median_task = statistics.median(tasks_times)
        amortized = (statistics.median(plans) + statistics.median(merges)) / n
        bookkeeping = max(0.0, statistics.median(noops) - statistics.median(starts))
        per_task = amortized + bookkeeping
        whole = amortized + statistics.median(noops)
        print(f"campaign: {os.path.relpath(campaign, ROOT)}, medians of {args.runs} runs")
        print()
        print("| tasks | plan | median task (whole process) | no-op run | executable start | merge | "
              "overhead per task | of the median task | with the whole no-op run |")
        print("|---|---|---|---|---|---|---|---|---|")
        print(f"| {n} | {statistics.median(plans) * 1e3:.0f} ms | {median_task * 1e3:.0f} ms | "
              f"{statistics.median(noops) * 1e3:.1f} ms | {statistics.median(starts) * 1e3:.1f} ms | "
              f"{statistics.median(merges) * 1e3:.0f} ms | {per_task * 1e3:.1f} ms | "
              f"{100 * per_task / median_task:.1f}% | {100 * whole / median_task:.1f}% |")
        print()
        print("| GNU parallel, 1 job | 2 jobs | speed-up |")
        print("|---|---|---|")
        print(f"| {statistics.median(par1):.2f} s | {statistics.median(par2):.2f} s | "
              f"{statistics.median(par1) / statistics.median(par2):.2f}x |")

        # 1,000 task outputs.
        big = os.path.join(work, "big.toml")
        values = ", ".join(f"{0.3 + 0.0004 * k:.4f}" for k in range(1000))
        with open(big, "w") as f:
            f.write('[campaign]\nname = "merge_bench"\n[[sweep]]\nname = "cd"\n'
                    f'case = "{ROOT}/data/cases/ward_rubber_payout.toml"\nkey = "sphere.CD"\nvalues = [{values}]\n')
        d = os.path.join(work, "big")
        plan_big = timed([cablefit, "campaign", "plan", big, "--out", d])
        subprocess.run([cablefit, "campaign", "run", d, "--task", "1", "--quiet"], check=True,
                       stdout=subprocess.DEVNULL)
        manifest = json.load(open(os.path.join(d, "manifest.json")))
        first = os.path.join(d, "tasks", "0001-" + manifest["tasks"][0]["name"])
        template = json.load(open(os.path.join(first, "result.json")))
        for t in manifest["tasks"][1:]:
            r = json.loads(json.dumps(template))
            r.update({"task": t["name"], "id": t["id"], "index": t["index"]})
            r["result"]["value"] = 0.3 + 0.0004 * (t["index"] - 1)
            out = os.path.join(d, "tasks", f"{t['id']:04d}-{t['name']}")
            os.makedirs(out)
            with open(os.path.join(out, "result.json"), "w") as f:
                json.dump(r, f)
        merge_big = [timed([cablefit, "campaign", "merge", d, "--quiet"]) for _ in range(args.runs)]
        print()
        print("| task outputs | plan (checks every grid value) | merge |")
        print("|---|---|---|")
        print(f"| {len(manifest['tasks'])} | {plan_big:.2f} s | {statistics.median(merge_big):.2f} s |")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Whole-process benchmark of the multi-start (`cablefit fit --starts N`, fit/multi_start.h).

For each bundled synthetic experiment (data/experiments/*_synthetic.toml), runs
`cablefit fit EXPERIMENT --quiet --out TMPDIR` as the default (one start, the case files'
values with the time-shift scan), and with `--starts N` on one thread and on two, the three
alternating, --runs times each; prints a Markdown table of the medians, the speed-up of two
threads over one, and from fit.json how many distinct minima the starts reached and whether
the best differs from the default's. docs/performance.md records its output. Not part of
ctest.

Usage: bench/multi_start_bench.py [--cablefit build/apps/cablefit] [--starts 16] [--runs 3]
"""
import argparse
import glob
import json
import os
import shutil
import statistics
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cablefit, experiment, extra):
    """One fit process: (wall seconds, fit.json)."""
    out = tempfile.mkdtemp(prefix="cablefit-multi-start-bench-")
    try:
        start = time.perf_counter()
        subprocess.run([cablefit, "fit", experiment, "--quiet", "--out", out] + extra, check=False,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        seconds = time.perf_counter() - start
        with open(os.path.join(out, "fit.json")) as f:
            return seconds, json.load(f)
    finally:
        shutil.rmtree(out, ignore_errors=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cablefit", default=os.path.join(ROOT, "build/apps/cablefit"))
    parser.add_argument("--starts", type=int, default=16)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--only", default="", help="only the experiments whose file name contains this")
    args = parser.parse_args()
    variants = [("default", []),
                ("1 thread", ["--starts", str(args.starts), "--threads", "1"]),
                ("2 threads", ["--starts", str(args.starts), "--threads", "2"])]
    print(f"| experiment | default (1 start) | --starts {args.starts}, 1 thread | 2 threads | speed-up "
          "| distinct minima | best cost vs default |")
    print("|---|---|---|---|---|---|---|")
    for experiment in sorted(glob.glob(os.path.join(ROOT, "data/experiments/*_synthetic.toml"))):
        if args.only not in os.path.basename(experiment):
            continue
        times = {name: [] for name, _ in variants}
        docs = {}
        for _ in range(args.runs):
            for name, extra in variants:
                seconds, doc = run(args.cablefit, experiment, extra)
                times[name].append(seconds)
                docs[name] = doc
        median = {name: statistics.median(t) for name, t in times.items()}
        minima = len(docs["2 threads"]["multi_start"]["minima"])
        default_cost = docs["default"]["solver"]["final_cost"]
        best_cost = docs["2 threads"]["solver"]["final_cost"]
        print(f"| {os.path.basename(experiment)[:-5]} | {median['default']:.2f} s | {median['1 thread']:.2f} s "
              f"| {median['2 threads']:.2f} s | {median['1 thread'] / median['2 threads']:.2f}x | {minima} "
              f"| {best_cost:.6g} vs {default_cost:.6g} |")


if __name__ == "__main__":
    main()

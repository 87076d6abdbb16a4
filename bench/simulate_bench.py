#!/usr/bin/python3
"""Whole-process benchmark of `cablefit simulate` (issue 2's performance table).

For each bundled case, nodes N and integrator: the best-of-R wall time of the whole
process (start-up, case file, statics, integration, HDF5 output), the RHS evaluations and
steps, and the max error of the top (prescribed-end) tension against a converged run
(N = 40, BS3 at rtol 1e-10, whose own error is checked against N = 32), relative to the
reference's peak tension (not the static one: the anchor-last line starts nearly slack). Prints a Markdown table; docs/performance.md records its output.

Usage: bench/simulate_bench.py [--cablefit build/apps/cablefit] [--cases NAME ...]
       [--nodes 8 10 16 25] [--integrators rk4 bs3 sdirk3] [--repeat 3]
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASES = ["ward_rubber_payout", "ward_nylon_reelin", "meggitt_rubber_anchor_last",
         "meggitt_nylon_buoy_relaxation"]


def run(cablefit, case, out, args, repeat):
    cmd = [cablefit, "simulate", os.path.join(ROOT, "data", "cases", case + ".toml"),
           "--out", out, "--quiet"] + args
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True)
        elapsed = time.perf_counter() - start
        if proc.returncode != 0:
            return None, proc.stderr.strip().splitlines()[-1] if proc.stderr else "failed"
        best = min(best, elapsed)
    with h5py.File(out, "r") as f:
        return {
            "time": f["time_s"][:],
            "tension": f["top/tension_N"][:],
            "static": float(f.attrs["initial_top_tension_N"]),
            "rhs": int(f["integrator"].attrs["rhs_evaluations"]),
            "steps": int(f["integrator"].attrs["steps"]),
            "wall": best,
        }, None


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cablefit", default=os.path.join(ROOT, "build", "apps", "cablefit"))
    p.add_argument("--cases", nargs="+", default=CASES)
    p.add_argument("--nodes", nargs="+", type=int, default=[8, 10, 16, 25])
    p.add_argument("--integrators", nargs="+", default=["rk4", "bs3", "sdirk3"])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--reference-nodes", type=int, default=40)
    a = p.parse_args()
    tmp = tempfile.mkdtemp(prefix="cablefit-bench-")
    print("| case | N | integrator | wall time (s) | RHS evaluations | steps | max top-tension error / peak tension |")
    print("|---|---|---|---|---|---|---|")
    for case in a.cases:
        ref, err = run(a.cablefit, case, os.path.join(tmp, case + "_ref.h5"),
                       ["--nodes", str(a.reference_nodes), "--integrator", "bs3", "--rtol", "1e-10"], 1)
        if ref is None:
            print(f"| {case} | reference failed: {err} |||||")
            continue
        check, _ = run(a.cablefit, case, os.path.join(tmp, case + "_check.h5"),
                       ["--nodes", str(a.reference_nodes - 8), "--integrator", "bs3", "--rtol", "1e-10"], 1)
        ref_err = np.max(np.abs(check["tension"] - ref["tension"])) / np.max(np.abs(ref["tension"])) if check else float("nan")
        print(f"| {case} | {a.reference_nodes} (reference) | bs3 1e-10 | {ref['wall']:.3f} | {ref['rhs']} | "
              f"{ref['steps']} | vs N = {a.reference_nodes - 8}: {ref_err:.2e} |")
        for nodes in a.nodes:
            for integrator in a.integrators:
                out = os.path.join(tmp, f"{case}_{nodes}_{integrator}.h5")
                res, err = run(a.cablefit, case, out, ["--nodes", str(nodes), "--integrator", integrator], a.repeat)
                if res is None:
                    print(f"| {case} | {nodes} | {integrator} | failed: {err} ||||")
                    continue
                e = np.max(np.abs(res["tension"] - ref["tension"])) / np.max(np.abs(ref["tension"]))
                print(f"| {case} | {nodes} | {integrator} | {res['wall']:.4f} | {res['rhs']} | {res['steps']} | {e:.2e} |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""p- and K-convergence of the spectral-element mesh (issue 11, mooring.md §1, §7(b)).

Two tables, each from whole `cablefit simulate` runs with --elements K --degree p:
1. Statics: the elastic catenary between two fixed points (tests/data/verification/
   two_fixed_points.toml, an anchored end): the error of the top and anchor tensions
   against mooring.md §7(e)'s closed form (given to 7 digits: errors below ~5e-7 N are
   the reference's rounding).
2. Dynamics: the Ward rubber payout's top tension over the run, with BS3 at rtol 1e-10
   (time error ~1e-9), against one element of degree 32; and the wall time of the same
   mesh with the case's own numerics (RK4 at its stability cap).
Prints Markdown; docs/performance.md records the output.

Usage: bench/mesh_convergence.py [--cablefit build/apps/cablefit]
"""
import argparse
import os
import subprocess
import tempfile
import time

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CATENARY = os.path.join(ROOT, "tests", "data", "verification", "two_fixed_points.toml")
PAYOUT = os.path.join(ROOT, "data", "cases", "ward_rubber_payout.toml")


def simulate(cablefit, case, out, elements, degree, extra=()):
    cmd = [cablefit, "simulate", case, "--out", out, "--quiet",
           "--elements", str(elements), "--degree", str(degree)] + list(extra)
    start = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        return None, wall, proc.stderr.strip()
    with h5py.File(out, "r") as f:
        return {"top": f["top/tension_N"][:], "end0": f["anchor/tension_N"][:] if "anchor" in f else None,
                "steps": int(f["integrator"].attrs["steps"])}, wall, ""


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cablefit", default=os.path.join(ROOT, "build", "apps", "cablefit"))
    a = p.parse_args()
    tmp = tempfile.mkdtemp(prefix="cablefit-mesh-")
    out = os.path.join(tmp, "run.h5")

    print("### Statics: two fixed points, errors against the closed form (N)\n")
    print("| K | p | nodes | top tension error | anchor tension error |")
    print("|---|---|---|---|---|")
    for k, deg in [(1, 4), (1, 8), (1, 16), (1, 24), (2, 4), (2, 8), (2, 12), (2, 16),
                   (4, 4), (4, 8), (4, 12), (8, 4), (16, 4), (32, 4), (8, 8)]:
        r, _, err = simulate(a.cablefit, CATENARY, out, k, deg)
        if r is None:
            print(f"| {k} | {deg} | {k * deg + 1} | failed: {err} | |")
            continue
        print(f"| {k} | {deg} | {k * deg + 1} | {abs(r['top'][0] - 5.678509):.2e} | {abs(r['end0'][0] - 4.979881):.2e} |")

    print("\n### Dynamics: rubber payout, top tension against K = 1, p = 32 (BS3, rtol 1e-10)\n")
    precise = ["--integrator", "bs3", "--rtol", "1e-10"]
    ref, _, err = simulate(a.cablefit, PAYOUT, out, 1, 32, precise)
    if ref is None:
        raise SystemExit("reference run failed: " + err)
    peak = np.max(np.abs(ref["top"]))
    print("| K | p | nodes | max error / peak | RK4 wall time (s), best of 3 | RK4 steps |")
    print("|---|---|---|---|---|---|")
    for k, deg in [(1, 3), (2, 3), (4, 3), (8, 3), (1, 9), (2, 5), (2, 7), (2, 9), (4, 6), (3, 8)]:
        r, _, err = simulate(a.cablefit, PAYOUT, out, k, deg, precise)
        if r is None:
            print(f"| {k} | {deg} | {k * deg + 1} | failed: {err} | | |")
            continue
        error = np.max(np.abs(r["top"] - ref["top"])) / peak
        best, steps = float("inf"), 0
        for _ in range(3):
            rk, wall, _ = simulate(a.cablefit, PAYOUT, out, k, deg)
            best = min(best, wall)
            steps = rk["steps"] if rk else 0
        print(f"| {k} | {deg} | {k * deg + 1} | {error:.2e} | {best:.4f} | {steps} |")


if __name__ == "__main__":
    main()

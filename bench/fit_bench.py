#!/usr/bin/python3
"""Whole-process benchmark of `cablefit fit` with exact and with numeric Jacobians.

For each synthetic experiment (data/experiments/*_synthetic.toml), then all of them jointly,
and optionally the same for the MoorDyn sets (*_moordyn.toml), runs
`cablefit fit EXPERIMENT... --quiet --out TMPDIR` with the default free parameters (EA, Cn,
Ct, Cm, CD) twice: with the exact Jacobians (Jets through the simulation) and with
`--numeric-jacobian` (central differences of the residuals, fit/numeric_experiment_cost.h;
a flag for cross-checks and this benchmark, hidden from --help). Times the whole process
(start-up, reading, the fit, its covariance, writing fit.json and fit.h5, whose final
simulations are included) and reads fit.json for the solver's own wall time, iterations,
convergence, final cost and fitted values. A run that takes longer than --timeout seconds
is stopped and reported as given up. Prints a Markdown table; docs/performance.md records
its output. Not part of ctest.

Usage: bench/fit_bench.py [--cablefit build/apps/cablefit] [--sets synthetic moordyn]
       [--timeout 300] [--no-joint] [--threads 2]
"""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COEFFICIENTS = ["EA", "Cn", "Ct", "Cm", "CD"]


def run_fit(cablefit, paths, numeric, timeout, threads):
    """One `cablefit fit` process; returns (whole-process seconds, fit.json or None, note)."""
    out = tempfile.mkdtemp(prefix="cablefit-fit-bench-")
    cmd = [cablefit, "fit"] + paths + ["--quiet", "--out", out, "--threads", str(threads)]
    if numeric:
        cmd.append("--numeric-jacobian")
    start = time.perf_counter()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        shutil.rmtree(out, ignore_errors=True)
        return time.perf_counter() - start, None, f"gave up after {timeout:.0f} s"
    elapsed = time.perf_counter() - start
    doc, note = None, ""
    json_path = os.path.join(out, "fit.json")
    if os.path.exists(json_path):  # also written when the fit did not converge (exit 3)
        with open(json_path) as f:
            doc = json.load(f)
    if proc.returncode not in (0, 3) or doc is None:
        lines = proc.stderr.strip().splitlines()
        note = f"failed (exit {proc.returncode}): " + (lines[-1] if lines else "no message")
        doc = None
    shutil.rmtree(out, ignore_errors=True)
    return elapsed, doc, note


def values_of(doc, coefficient):
    """The fitted values of one coefficient, one per sharing group, ' / '-separated."""
    out = []
    for p in doc["parameters"]:
        if p["coefficient"] == coefficient:
            v = f"{p['value']:.5g}"
            if not p["free"]:
                v += " (fixed)"
            elif not p["identifiable"]:
                v += " (n.i.)"
            out.append(v)
    return " / ".join(out)


def groups_of(doc):
    seen = []
    for p in doc["parameters"]:
        if p["coefficient"] in COEFFICIENTS and p["group"] not in seen:
            seen.append(p["group"])
    return seen


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cablefit", default=os.path.join(ROOT, "build", "apps", "cablefit"))
    p.add_argument("--sets", nargs="+", default=["synthetic", "moordyn"], choices=["synthetic", "moordyn"])
    p.add_argument("--timeout", type=float, default=300.0, help="seconds before a run is given up")
    p.add_argument("--no-joint", action="store_true", help="skip the joint fit of each set")
    p.add_argument("--threads", type=int, default=2)
    a = p.parse_args()

    print("| experiment(s) | Jacobian | process wall (s) | solver wall (s) | iterations | converged | "
          "final cost | EA | Cn | Ct | Cm | CD |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    notes = []
    for kind in a.sets:
        paths = sorted(glob.glob(os.path.join(ROOT, "data", "experiments", f"*_{kind}.toml")))
        runs = [[path] for path in paths]
        if not a.no_joint and len(paths) > 1:
            runs.append(paths)
        gave_up = set()  # experiments whose own fit was given up: their joint fit would be too
        for run in runs:
            names = [os.path.splitext(os.path.basename(path))[0] for path in run]
            label = names[0] if len(run) == 1 else f"all {len(run)} {kind} jointly"
            for numeric in (False, True):
                jacobian = "numeric" if numeric else "exact"
                skipped = [n for n in names if (n, numeric) in gave_up] if len(run) > 1 else []
                if skipped:
                    print(f"| {label} | {jacobian} | - | skipped: {', '.join(skipped)} alone gave up |||||||||")
                    continue
                elapsed, doc, note = run_fit(a.cablefit, run, numeric, a.timeout, a.threads)
                if doc is None:
                    print(f"| {label} | {jacobian} | {elapsed:.1f} | {note} |||||||||")
                    if note.startswith("gave up") and len(run) == 1:
                        gave_up.add((names[0], numeric))
                else:
                    s = doc["solver"]
                    cells = [label, jacobian, f"{elapsed:.2f}", f"{s['wall_time_s']:.2f}", str(s["iterations"]),
                             "yes" if s["converged"] else "no", f"{s['final_cost']:.6g}"]
                    cells += [values_of(doc, c) for c in COEFFICIENTS]
                    print("| " + " | ".join(cells) + " |")
                    if len(run) > 1 and not numeric:
                        notes.append(f"{label}: values per group, in order: " + "; ".join(groups_of(doc)))
                sys.stdout.flush()
    print()
    print("Process wall: the whole `cablefit fit` process (reading, fit, covariance, fit.json and "
          "fit.h5 with their final simulations); solver wall: fit.json's solver.wall_time_s "
          f"(Fit() alone). {a.threads} threads. n.i.: reported not identifiable. Final cost: in units of "
          "sigma^2 (for sigma = \"estimate\", the second pass's sigma).")
    for n in notes:
        print(f"\n{n}")


if __name__ == "__main__":
    main()

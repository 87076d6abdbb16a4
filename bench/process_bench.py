#!/usr/bin/python3
"""Whole-process benchmark of every bundled case, as a user runs it (issue 16).

For `cablefit --version` (the start-up row) and each case file in data/cases/ with its own
numerics: the median wall time of R whole processes, the cases run in alternation (one run
of each in turn, R rounds, so that a slow minute of this machine falls on all of them; the
short commands, under 0.1 s, alternate among themselves and the long ones apart, because
on this VM a process that starts after a busy spell runs ~2.4 ms slower,
docs/performance.md), and the max error of the top tension against a finer run of the same case, relative to
the reference's peak. The reference refines what the case uses: one-element cases N = 40
nodes with BS3 at rtol 1e-10; spectral-element cases twice the elements with the case's
own integrator (an adaptive scheme at rtol 1e-10 is impractical under the seabed's contact
stiffness). Then the issue's target settings (VARIANTS): a case with other numerics, its
error counted from a given time on (the buoy's: after 0.5 s, the release transient's first
half-second left out). The output row (OUTPUT_ON_TMPFS): the nylon reel-in writing its
HDF5 file to a tmpfs (/dev/shm), where fsync returns at once and no block is written;
its difference from the plain row is what the durable write to disk costs (issue 16).
The 4 KiB rows (FOUR_KIB_PAGES): --version and the reel-in with CABLEFIT_HUGE_PAGES=0, the
heap on ordinary pages (apps/huge_page_heap.h): their difference from the plain rows is
what the heap's page faults cost.
Prints a Markdown table; docs/performance.md records its output.

Usage: bench/process_bench.py [--cablefit build/apps/cablefit] [--runs 11] [--cases NAME ...] [--cpu N]
"""
import argparse
import glob
import os
import shutil
import statistics
import subprocess
import tempfile
import time

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Issue 16's target rows: label -> (case, extra simulate flags, error counted from t >= this, s).
VARIANTS = {
    "meggitt_nylon_buoy_relaxation, SDIRK3 at 4 ms, N = 10": (
        "meggitt_nylon_buoy_relaxation", ["--integrator", "sdirk3", "--step-s", "0.004", "--nodes", "10"], 0.5),
    # The reel-in at fewer nodes: what a coarser mesh buys against the 12 ms target, with
    # its error still far below MoorDyn's ~1e-3.
    "ward_nylon_reelin, N = 6": ("ward_nylon_reelin", ["--nodes", "6"], 0.0),
}
# The rows run again with the heap on 4 KiB pages: label -> the plain row's name.
FOUR_KIB_PAGES = {"--version, heap on 4 KiB pages (CABLEFIT_HUGE_PAGES=0)": "--version",
                  "ward_nylon_reelin, heap on 4 KiB pages (CABLEFIT_HUGE_PAGES=0)": "ward_nylon_reelin"}
# Commands whose first run took less than this alternate among themselves (see main).
SHORT_S = 0.1
# The case whose output is also written to a tmpfs, and the row's label.
OUTPUT_ON_TMPFS = ("ward_nylon_reelin", "ward_nylon_reelin, output on tmpfs (/dev/shm: no disk write, fsync free)")


def tmpfs_directory():
    """/dev/shm if it is a tmpfs on this machine, else None (the row is then left out)."""
    try:
        with open("/proc/mounts") as f:
            if any(line.split()[1:3] == ["/dev/shm", "tmpfs"] for line in f):
                return "/dev/shm"
    except OSError:
        pass
    return None


def case_path(name):
    return os.path.join(ROOT, "data", "cases", name + ".toml")


def elements_of(name):
    """The case file's numerics.elements (1 if absent): its mesh kind."""
    with open(case_path(name)) as f:
        for line in f:
            key = line.split("#")[0].strip().replace(" ", "")
            if key.startswith("elements="):
                return int(key.split("=")[1])
    return 1


def top_tension(path):
    with h5py.File(path, "r") as f:
        return f["time_s"][:], f["top/tension_N"][:]


def timed(cmd, env=None):
    start = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
    return time.perf_counter() - start, proc


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cablefit", default=os.path.join(ROOT, "build", "apps", "cablefit"))
    p.add_argument("--runs", type=int, default=11)
    p.add_argument("--cases", nargs="+",
                   default=sorted(os.path.basename(c)[:-5] for c in glob.glob(os.path.join(ROOT, "data", "cases", "*.toml"))))
    p.add_argument("--cpu", type=int, default=None,
                   help="run every process on this CPU only (on this VM one vCPU at times runs 1.5x slower "
                        "than the other: unpinned medians then mix the two; docs/performance.md)")
    a = p.parse_args()
    if a.cpu is not None:
        try:
            os.sched_setaffinity(0, {a.cpu})  # inherited by every process this script starts
        except OSError as e:
            raise SystemExit(f"--cpu {a.cpu}: {e.strerror} (this machine's CPUs: {sorted(os.sched_getaffinity(0))})")
    tmp = tempfile.mkdtemp(prefix="cablefit-process-bench-")

    rows = {case: (case, [], 0.0) for case in a.cases}
    rows.update({label: v for label, v in VARIANTS.items() if v[0] in a.cases})
    errors = {}
    for name, (case, flags, from_s) in rows.items():
        out, ref = os.path.join(tmp, name + ".h5"), os.path.join(tmp, case + "_ref.h5")
        elements = elements_of(case)
        finer = (["--nodes", "40", "--integrator", "bs3", "--rtol", "1e-10"] if elements == 1
                 else ["--elements", str(2 * elements)])
        for path, extra in ((out, flags), (ref, finer)):
            if path == ref and os.path.exists(ref):
                continue
            _, proc = timed([a.cablefit, "simulate", case_path(case), "--out", path, "--quiet"] + extra)
            if proc.returncode != 0:
                raise SystemExit(f"{case} {' '.join(extra)}: {proc.stderr.strip()}")
        (t, v), (tr, vr) = top_tension(out), top_tension(ref)
        # On the reference's samples where the grids differ (other numerics, one output grid).
        keep = t >= from_s
        vi = np.interp(t[keep], tr, vr)
        reference = " ".join(finer) + (f"; from t = {from_s} s" if from_s > 0 else "")
        errors[name] = (np.max(np.abs(v[keep] - vi)) / np.max(np.abs(vr)), reference)

    commands = {"--version": [a.cablefit, "--version"]}
    for name, (case, flags, _) in rows.items():
        commands[name] = [a.cablefit, "simulate", case_path(case), "--out", os.path.join(tmp, name + ".h5"), "--quiet"] + flags
    shm = tmpfs_directory()
    shm_tmp = tempfile.mkdtemp(prefix="cablefit-process-bench-", dir=shm) if shm else None
    if shm_tmp and OUTPUT_ON_TMPFS[0] in a.cases:
        case, label = OUTPUT_ON_TMPFS
        commands[label] = [a.cablefit, "simulate", case_path(case), "--out", os.path.join(shm_tmp, case + ".h5"), "--quiet"]
    environments = {}
    for label, plain in FOUR_KIB_PAGES.items():
        if plain in commands:
            commands[label] = commands[plain]
            environments[label] = dict(os.environ, CABLEFIT_HUGE_PAGES="0")
    # Short and long commands alternate in separate groups: on this VM a process started
    # after ~0.3 s of full load runs ~2.4 ms slower, whatever the load was
    # (docs/performance.md, "Session thirteen"), which a short run after a long one would
    # carry. One untimed run of each sorts them.
    first = {}
    for name, cmd in commands.items():
        seconds, proc = timed(cmd, environments.get(name))
        if proc.returncode != 0:
            raise SystemExit(f"{name}: {proc.stderr.strip()}")
        first[name] = seconds
    groups = ([n for n in commands if first[n] < SHORT_S], [n for n in commands if first[n] >= SHORT_S])
    times = {name: [] for name in commands}
    for group in groups:
        for _ in range(a.runs):
            for name in group:
                seconds, proc = timed(commands[name], environments.get(name))
                if proc.returncode != 0:
                    raise SystemExit(f"{name}: {proc.stderr.strip()}")
                times[name].append(seconds)

    print(f"| command | median wall time of {a.runs} (ms) | min (ms) | max top-tension error / peak | reference |")
    print("|---|---|---|---|---|")
    for name in commands:
        median, fastest = 1e3 * statistics.median(times[name]), 1e3 * min(times[name])
        error, reference = errors.get(name, (None, ""))
        shown = f"{error:.2e}" if error is not None else "-"
        print(f"| {name} | {median:.1f} | {fastest:.1f} | {shown} | {reference} |")
    if shm_tmp:
        shutil.rmtree(shm_tmp, ignore_errors=True)
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Writes the example records of `cablefit init`'s templates (data/templates/KIND/*.csv).

Each is the template's own case.toml simulated with other coefficients than its start
values (the "truth" below), sampled every 0.02 s, plus Gaussian noise of the sigma its
experiment.toml states (seeded: the same files every run), so that a fit of the template
as it stands finds the truth within its intervals. Run from the repository root after
changing a template: scripts/make-template-data.py [--cablefit build/apps/cablefit]
"""
import argparse
import csv
import os
import random
import re
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# kind: (truth as {"table.key": value}, [(history file, simulate CSV column, header, sigma)], seed)
TEMPLATES = {
    "payout": ({"cable.EA_N": 9.5, "sphere.CD": 0.56},
               [("top_tension.csv", "top_tension_N", "top_tension_N", 0.02)], 11),
    "reelin": ({"cable.EA_N": 1050.0, "cable.Ct": 0.012, "sphere.CD": 0.45},
               [("top_tension.csv", "top_tension_N", "top_tension_N", 0.02)], 12),
    "tow": ({"cable.Cn": 1.5, "sphere.CD": 0.45},
            [("top_tension.csv", "top_tension_N", "top_tension_N", 0.01),
             ("sphere_y.csv", "sphere_y_m", "sphere_y_m", 0.005)], 13),
    "release": ({"cable.Cn": 1.5, "cable.Cm": 1.2, "sphere.CD": 0.45},
                [("sphere_x.csv", "sphere_x_m", "sphere_x_m", 0.002)], 14),
    "mooring": ({"cable.Cn": 2.0, "cable.Cm": 3.0},
                [("top_tension.csv", "top_tension_N", "top_tension_N", 0.03)], 18),
}


def with_truth(text, truth):
    table = None
    out = []
    for line in text.splitlines():
        m = re.match(r"\[(\w+)\]", line)
        if m:
            table = m.group(1)
        k = re.match(r"(\w+)\s*=", line)
        if k and f"{table}.{k.group(1)}" in truth:
            line = f"{k.group(1)} = {truth[f'{table}.{k.group(1)}']!r}"
        out.append(line)
    return "\n".join(out) + "\n"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cablefit", default=os.path.join(ROOT, "build/apps/cablefit"))
    args = parser.parse_args()
    for kind, (truth, histories, seed) in TEMPLATES.items():
        directory = os.path.join(ROOT, "data/templates", kind)
        with open(os.path.join(directory, "case.toml")) as f:
            text = with_truth(f.read(), truth)
        with tempfile.TemporaryDirectory() as work:
            case = os.path.join(work, "case.toml")
            with open(case, "w") as f:
                f.write(text)
            csv_path = os.path.join(work, "out.csv")
            subprocess.run([args.cablefit, "simulate", case, "--out", os.path.join(work, "out.h5"), "--csv", csv_path,
                            "--quiet"], check=True)
            with open(csv_path) as f:
                rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
        rng = random.Random(seed)
        for name, column, header, sigma in histories:
            with open(os.path.join(directory, name), "w") as f:
                f.write(f"time_s,{header}\n")
                for i, row in enumerate(rows):
                    if i % 2:
                        continue  # every 0.02 s
                    value = float(row[column]) + rng.gauss(0.0, sigma)
                    f.write(f"{float(row['time_s']):.3f},{value:.6g}\n")
        print(f"{kind}: {', '.join(h[0] for h in histories)}")


if __name__ == "__main__":
    main()

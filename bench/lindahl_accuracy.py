#!/usr/bin/python3
"""How close a periodic model of Lindahl's chain can come to the measured record (issue 12).

The issue's accuracy targets on the T = 3.5 s record are an RMS error under 2% of the
record's range and a correlation of at least 0.999. This prints, for each model, those two
figures and the RMS error over the taut samples (tension >= 15 N, what the fit uses):
  * the record's own cycle average (its 15 s folded on T = 3.5 s and averaged in 5 ms
    bins, then compared with the record): the best any periodic model can do, the bound
    that the record's cycle-to-cycle variation sets;
  * cablefit with the case's hand coefficients at the case's mesh (K = 16, p = 4) and
    refined (K = 32, K = 64, K = 32 at p = 6);
  * MoorDyn v2.7.1 at N = 320 with the same coefficients (data/moordyn/, no internal
    damping and at zeta 0.5), an independent code;
  * with --fit DIR: cablefit with that fit's coefficients (`simulate --coefficients`: its
    free and identifiable values, the case's for the rest) at K = 16 and K = 64;
  * sensitivities outside the fitted set (the chain's weight in water 4% and 6% lower;
    the fairlead 1 and 2 cm nearer the anchor): what else would have to change.
Every model is compared over one period of its periodic state ([10.5, 14) s of a 14 s run,
the record's steady_state_from_s; MoorDyn's [24.5, 28) s): each record sample at time t
against the model at t - shift folded into that period, with the shift that minimises the
RMS error (a 1 ms scan, then 20 us). This is the experiment's own comparison
(data/experiments/lindahl_T3.5s.toml, fit/experiment.h ModelTime) over all 15 000 samples;
the report's prediction section compares the 28 s run with 0-14 s of the record and gives
figures ~0.1% apart.

Usage: bench/lindahl_accuracy.py [--cablefit build/apps/cablefit] [--fit FIT_DIR]
"""
import argparse
import os
import re
import subprocess
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(ROOT, "data", "cases", "lindahl_T3.5s.toml")
RECORD = os.path.join(ROOT, "data", "lindahl", "top_tension_T3.5s_R0.2m.csv")
PERIOD, FROM = 3.5, 10.5
TAUT_N = 15.0


def read_csv(path, time_column, value_column):
    """The two columns of a CSV file with '#' comment lines before its header."""
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    header = lines[0].strip().split(",")
    data = np.array([[float(x) for x in line.split(",")] for line in lines[1:] if line.strip()])
    return data[:, header.index(time_column)], data[:, header.index(value_column)]


def folded(t_model, y_model, t0, t_data, shift):
    tau = t0 + np.mod(t_data - shift - t0, PERIOD)
    return np.interp(tau, t_model, y_model)


def compare(t_model, y_model, t0, t_data, y_data):
    """RMS error (% of the record's range), Pearson r, taut RMS (N), shift, model mean (N)."""
    keep = (t_model >= t0 - 1e-9) & (t_model <= t0 + PERIOD + 1e-9)
    tm, ym = t_model[keep], y_model[keep]
    rms = lambda s: np.sqrt(np.mean((y_data - folded(tm, ym, t0, t_data, s)) ** 2))
    shifts = np.arange(0.0, PERIOD, 0.001)
    best = shifts[np.argmin([rms(s) for s in shifts])]
    fine = np.arange(best - 0.001, best + 0.001, 0.00002)
    best = fine[np.argmin([rms(s) for s in fine])]
    model = folded(tm, ym, t0, t_data, best)
    taut = y_data >= TAUT_N
    span = y_data.max() - y_data.min()
    return (100 * rms(best) / span, np.corrcoef(y_data, model)[0, 1],
            np.sqrt(np.mean((y_data[taut] - model[taut]) ** 2)), best, ym.mean())


def cycle_average(t_data, y_data):
    """The record's cycle average at each sample, and its mean over a period."""
    bins = int(round(PERIOD / 0.005))
    index = np.minimum((np.mod(t_data, PERIOD) / PERIOD * bins).astype(int), bins - 1)
    average = np.bincount(index, y_data, bins) / np.bincount(index, None, bins)
    return average[index], average.mean()


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cablefit", default=os.path.join(ROOT, "build", "apps", "cablefit"))
    p.add_argument("--fit", help="a fit directory of the Lindahl experiment: adds its predictions")
    a = p.parse_args()
    t_data, y_data = read_csv(RECORD, "time_s", "top_tension_N")
    span = y_data.max() - y_data.min()
    tmp = tempfile.mkdtemp(prefix="cablefit-lindahl-accuracy-")
    case_text = open(CASE).read().replace("duration_s = 28.0", "duration_s = 14.0")

    def cablefit(label, flags=(), edit=None):
        text = edit(case_text) if edit else case_text
        case = os.path.join(tmp, "case.toml")
        with open(case, "w") as f:
            f.write(text)
        csv = os.path.join(tmp, "run.csv")
        cmd = [a.cablefit, "simulate", case, "--out", os.path.join(tmp, "run.h5"), "--csv", csv, "--quiet", *flags]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise SystemExit(f"{label}: {proc.stderr.strip()}")
        return (label, *compare(*read_csv(csv, "time_s", "top_tension_N"), FROM, t_data, y_data))

    def replace(key, value):
        return lambda text: re.sub(rf"^{key} = .*$", f"{key} = {value}", text, flags=re.M)

    rows = []
    average, average_mean = cycle_average(t_data, y_data)
    taut = y_data >= TAUT_N
    rows.append(("the record's own cycle average (a periodic model's bound)",
                 100 * np.sqrt(np.mean((y_data - average) ** 2)) / span, np.corrcoef(y_data, average)[0, 1],
                 np.sqrt(np.mean((y_data[taut] - average[taut]) ** 2)), None, average_mean))
    rows.append(cablefit("cablefit, hand coefficients, K = 16, p = 4 (the case)"))
    rows.append(cablefit("cablefit, hand coefficients, K = 32", ["--elements", "32"]))
    rows.append(cablefit("cablefit, hand coefficients, K = 64", ["--elements", "64"]))
    rows.append(cablefit("cablefit, hand coefficients, K = 32, p = 6", ["--elements", "32", "--degree", "6"]))
    for name, label in (("lindahl_T3.5s_N320_dt5e-5.csv", "MoorDyn N = 320, hand coefficients, no internal damping"),
                        ("lindahl_T3.5s_N320_dt5e-5_zeta0.5.csv", "MoorDyn N = 320, hand coefficients, zeta 0.5")):
        t, y = read_csv(os.path.join(ROOT, "data", "moordyn", name), "t_s", "fairlead_tension_N")
        rows.append((label, *compare(t, y, 28.0 - PERIOD, t_data, y_data)))
    if a.fit:
        rows.append(cablefit(f"cablefit, {a.fit}'s coefficients, K = 16", ["--coefficients", a.fit]))
        rows.append(cablefit(f"cablefit, {a.fit}'s coefficients, K = 64", ["--coefficients", a.fit, "--elements", "64"]))
    rows.append(cablefit("sensitivity: weight in water 0.671 N/m (-4%), K = 32", ["--elements", "32"],
                         replace("weight_in_water_N_m", 0.671)))
    rows.append(cablefit("sensitivity: weight in water 0.657 N/m (-6%), K = 32", ["--elements", "32"],
                         replace("weight_in_water_N_m", 0.657)))
    for dx in (0.01, 0.02):
        rows.append(cablefit(f"sensitivity: fairlead {100 * dx:.0f} cm nearer the anchor, K = 16", [],
                             lambda text, dx=dx: text.replace("position_m = [32.554, 3.3]",
                                                              f"position_m = [{32.554 - dx:.3f}, 3.3]")))

    whole = t_data < 4 * PERIOD
    cycles = ", ".join(f"{y_data[(t_data >= k * PERIOD) & (t_data < (k + 1) * PERIOD)].mean():.2f}" for k in range(4))
    print(f"Record: {len(t_data)} samples, range {span:.2f} N, mean {y_data.mean():.3f} N over its 15 s (4.3 periods), "
          f"{y_data[whole].mean():.3f} N over its first four whole periods ({cycles} N).")
    print()
    print("| model | RMS error (% of range) | correlation | RMS error, taut samples (N) | shift (s) | model's mean over a period (N) |")
    print("|---|---|---|---|---|---|")
    for label, rms, r, taut_rms, shift, mean in rows:
        shown = "-" if shift is None else f"{shift:.4f}"
        print(f"| {label} | {rms:.2f} | {r:.5f} | {taut_rms:.3f} | {shown} | {mean:.3f} |")
    print()
    print("Targets (issue 12): RMS error under 2% of the range, correlation at least 0.999.")


if __name__ == "__main__":
    main()

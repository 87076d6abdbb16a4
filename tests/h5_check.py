#!/usr/bin/python3
"""Checks a cablefit result file with plain h5py, as any user would open it.

Usage: h5_check.py RESULT.h5

Verifies the layout written by src/result_writer.cc: every dataset present, float64, of
shape (samples,), (nodes,) or (samples, nodes), with a `units` attribute that reads as
str and matches the unit in the dataset's name; the root attributes and the /integrator
group. On success prints one JSON object with every dataset's shape, units and values
(nested lists, C order as h5py returns them; NaN and infinities as null) and every
attribute, and exits 0. On any failure prints the reason to stderr and exits 1.
Run by tests/result_files_test.cc and tests/cli_test.cc.
"""

import json
import math
import sys

import h5py
import numpy as np

SERIES = {
    "time_s": "s",
    "top/tension_N": "N",
    "top/wall_tension_N": "N",
    "top/x_m": "m",
    "top/y_m": "m",
    "top/vx_m_s": "m/s",
    "top/vy_m_s": "m/s",
    "sphere/tension_N": "N",
    "sphere/wall_tension_N": "N",
    "sphere/x_m": "m",
    "sphere/y_m": "m",
    "sphere/vx_m_s": "m/s",
    "sphere/vy_m_s": "m/s",
    "winch/unstretched_length_m": "m",
    "winch/payout_rate_m_s": "m/s",
    "cable/stretched_length_m": "m",
    "cable/min_tension_N": "N",
}
NODE_MATRICES = {
    "nodes/x_m": "m",
    "nodes/y_m": "m",
    "nodes/vx_m_s": "m/s",
    "nodes/vy_m_s": "m/s",
    "nodes/tension_N": "N",
}
STRING_ATTRS = ["format", "case_name", "case_description", "case_path", "case_text",
                "cablefit_version", "git_commit", "command_line", "created_utc"]
NUMBER_ATTRS = ["format_version", "wall_time_s", "initial_top_tension_N", "slack_time_s",
                "first_slack_time_s", "max_node_y_m"]
INTEGRATOR_INT_ATTRS = ["steps", "rejected_steps", "rhs_evaluations", "jacobian_evaluations",
                        "lu_factorizations", "newton_iterations"]
INTEGRATOR_FLOAT_ATTRS = ["min_step_s", "max_step_s"]


class CheckError(Exception):
    pass


def require(condition, message):
    if not condition:
        raise CheckError(message)


def clean(x):
    """Python floats for JSON, non-finite as None, recursively."""
    if isinstance(x, list):
        return [clean(v) for v in x]
    x = float(x)
    return x if math.isfinite(x) else None


def check_dataset(f, name, unit, shape):
    require(name in f, f"missing dataset /{name}")
    d = f[name]
    require(isinstance(d, h5py.Dataset), f"/{name} is not a dataset")
    require(d.dtype == np.float64, f"/{name} has dtype {d.dtype}, expected float64")
    require(d.shape == shape, f"/{name} has shape {d.shape}, expected {shape}")
    require("units" in d.attrs, f"/{name} has no units attribute")
    units = d.attrs["units"]
    require(isinstance(units, str), f"/{name} units is {type(units).__name__}, not str")
    require(units == unit, f"/{name} units is {units!r}, expected {unit!r}")
    return {"shape": list(d.shape), "units": units, "data": clean(d[()].tolist())}


def check(path):
    out = {"datasets": {}, "attrs": {}, "integrator": {}}
    with h5py.File(path, "r") as f:
        require("time_s" in f and "nodes/sigma" in f, "missing /time_s or /nodes/sigma")
        samples = f["time_s"].shape[0]
        nodes = f["nodes/sigma"].shape[0]
        out["samples"], out["nodes"] = samples, nodes
        for name, unit in SERIES.items():
            out["datasets"][name] = check_dataset(f, name, unit, (samples,))
        out["datasets"]["nodes/sigma"] = check_dataset(f, "nodes/sigma", "1", (nodes,))
        for name, unit in NODE_MATRICES.items():
            out["datasets"][name] = check_dataset(f, name, unit, (samples, nodes))

        for name in STRING_ATTRS:
            require(name in f.attrs, f"missing root attribute {name}")
            value = f.attrs[name]
            require(isinstance(value, str), f"attribute {name} is {type(value).__name__}")
            out["attrs"][name] = value
        for name in NUMBER_ATTRS:
            require(name in f.attrs, f"missing root attribute {name}")
            value = f.attrs[name]
            require(np.isscalar(value) and np.issubdtype(np.asarray(value).dtype, np.number),
                    f"attribute {name} is not a number: {value!r}")
            out["attrs"][name] = clean(value)
        require("warnings" in f.attrs, "missing root attribute warnings")
        warnings = f.attrs["warnings"]
        require(isinstance(warnings, np.ndarray) and warnings.ndim == 1,
                f"warnings is not a 1-D array: {warnings!r}")
        require(all(isinstance(w, str) for w in warnings), "warnings are not all str")
        out["attrs"]["warnings"] = [str(w) for w in warnings]

        require("integrator" in f and isinstance(f["integrator"], h5py.Group),
                "missing group /integrator")
        g = f["integrator"]
        require(isinstance(g.attrs.get("name"), str), "/integrator has no str attribute name")
        out["integrator"]["name"] = g.attrs["name"]
        for name in INTEGRATOR_INT_ATTRS:
            require(name in g.attrs, f"/integrator has no attribute {name}")
            value = g.attrs[name]
            require(np.issubdtype(np.asarray(value).dtype, np.integer),
                    f"/integrator {name} is not an integer: {value!r}")
            out["integrator"][name] = int(value)
        for name in INTEGRATOR_FLOAT_ATTRS:
            require(name in g.attrs, f"/integrator has no attribute {name}")
            out["integrator"][name] = clean(g.attrs[name])
    return out


def main():
    if len(sys.argv) != 2:
        print("usage: h5_check.py RESULT.h5", file=sys.stderr)
        return 2
    try:
        result = check(sys.argv[1])
    except (CheckError, OSError, KeyError) as e:
        print(f"h5_check: {sys.argv[1]}: {e}", file=sys.stderr)
        return 1
    json.dump(result, sys.stdout, allow_nan=False)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())

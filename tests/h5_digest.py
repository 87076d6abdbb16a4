#!/usr/bin/python3
"""Prints what an HDF5 file holds, as one JSON object, for bit-for-bit comparisons.

Usage: h5_digest.py FILE.h5

For every dataset: its shape, dtype and the SHA-256 of its raw bytes (C order); for every
attribute of every group and dataset: its value. Attributes that differ between two
correct runs of the same inputs are left out: created_utc, wall_time_s and command_line
(the output name differs). Two files with equal digests hold bit-identical numbers.
Run by tests/provenance_test.cc.
"""

import hashlib
import json
import sys

import h5py
import numpy as np

VOLATILE = {"created_utc", "wall_time_s", "command_line"}


def plain(value):
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray):
        return [plain(v) for v in value.tolist()]
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and value != value:
        return "nan"
    return value


def main():
    out = {}
    with h5py.File(sys.argv[1], "r") as f:
        def visit(name, obj):
            entry = {"attrs": {k: plain(v) for k, v in obj.attrs.items() if k not in VOLATILE}}
            if isinstance(obj, h5py.Dataset):
                data = np.ascontiguousarray(obj[()])
                entry.update(shape=list(data.shape), dtype=str(data.dtype),
                             sha256=hashlib.sha256(data.tobytes()).hexdigest())
            out[name] = entry
        out["/"] = {"attrs": {k: plain(v) for k, v in f.attrs.items() if k not in VOLATILE}}
        f.visititems(visit)
    print(json.dumps(out, sort_keys=True))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Normalised error of a gearc CSV against a reference CSV (tests/data/REFERENCE.md):
per state column, max |x - ref| over the reference times divided by max |ref|;
the largest of the eight is the figure.

  gearc --batch tests/data/seed.params | tools/compare_csv.py - tests/data/seed.csv
"""
import argparse
import sys

import numpy as np

STATES = ["theta1", "theta2", "theta3", "theta4", "omega1", "omega2", "omega3", "omega4"]


def load(path):
    f = sys.stdin if path == "-" else open(path)
    header = f.readline().strip().split(",")
    data = np.loadtxt(f, delimiter=",", ndmin=2)
    return header, data


def normalised_error(run, ref):
    (hr, r), (hf, f) = run, ref
    if r.shape[0] != f.shape[0] or np.max(np.abs(r[:, 0] - f[:, 0])) > 1e-12:
        raise SystemExit("compare_csv: the two files have different time grids")
    out = {}
    for name in STATES:
        x, y = r[:, hr.index(name)], f[:, hf.index(name)]
        out[name] = np.max(np.abs(x - y)) / np.max(np.abs(y))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run", help="gearc CSV, or - for stdin")
    ap.add_argument("reference")
    ap.add_argument("--max", type=float, help="exit 1 when the error is above this")
    a = ap.parse_args(argv)
    err = normalised_error(load(a.run), load(a.reference))
    for name, e in err.items():
        print(f"{name:8s} {e:.3g}")
    worst = max(err.values())
    print(f"normalised error {worst:.3g}")
    return 1 if a.max is not None and worst > a.max else 0


if __name__ == "__main__":
    sys.exit(main())

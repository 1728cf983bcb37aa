#!/usr/bin/env python3
"""Sweep one parameter of a gearc case and tabulate the peak dynamic mesh force.

    tools/sweep.py PARAMS --key KEY (--values V1,V2,... | --range START STOP N)
                   [--set KEY=VALUE]... [--gearc PATH] [--t-from S]
                   [--csv OUT.csv] [--png OUT.png] [--jobs N]

For each value, runs `gearc --batch PARAMS --set KEY=VALUE` and reads the
mesh force column over t >= t_from (default: the second half of the run):

  peak_dynamic_N  max |F - mean F|: the dynamic mesh force
  max_N, min_N    extremes of the mesh force (preload fc separate)
  rms_dynamic_N   RMS of F - mean F

Sweeping omega0 of a constant-speed case (start = steady, balanced torques,
e.g. examples/backlash_ks.params) traces the frequency-response curve of
the mesh: the mesh frequency is z_p omega0 / (2 pi), and with backlash the
curve bends and jumps where the teeth start to separate. Each run starts
from the same initial state, so the sweep follows one branch only where the
response is unique; near a jump the branch depends on the start.

Output: a table on stdout, optionally a CSV and a PNG (matplotlib, Agg).
Talks to gearc only through its command line and files.
"""
import argparse
import concurrent.futures
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def default_gearc():
    env = os.environ.get("GEARC_EXE")
    if env:
        return env
    for b in ("build", "build-fid"):
        p = os.path.join(ROOT, b, "gearc")
        if os.path.exists(p):
            return p
    return "gearc"


def sweep_values(a):
    if a.values:
        return [float(v) for v in a.values.split(",") if v.strip()]
    start, stop, n = a.range
    n = int(n)
    if n < 1:
        raise ValueError("--range needs N >= 1")
    return list(np.linspace(float(start), float(stop), n)) if n > 1 else [float(start)]


def figures(t, force, t_from):
    mask = t >= t_from
    if not mask.any():
        raise ValueError(f"no rows at t >= {t_from}")
    f = force[mask]
    dyn = f - f.mean()
    return {"peak_dynamic_N": float(np.abs(dyn).max()), "max_N": float(f.max()),
            "min_N": float(f.min()), "rms_dynamic_N": float(math.sqrt(np.mean(dyn ** 2)))}


def run_one(gearc, params, key, value, sets, t_from):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run.csv")
        args = [gearc, "--batch", params, "-o", out, "--set", f"{key}={float(value)!r}"]
        for s in sets:
            args += ["--set", s]
        p = subprocess.run(args, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"{key}={value}: gearc exit {p.returncode}: {p.stderr.strip()}")
        data = np.loadtxt(out, delimiter=",", skiprows=1, ndmin=2)
    t, force = data[:, 0], data[:, 10]
    tf = t_from if t_from is not None else 0.5 * t[-1]
    row = {key: float(value)}
    row.update(figures(t, force, tf))
    return row


def sweep(gearc, params, key, values, sets=(), t_from=None, jobs=1):
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs)) as ex:
        futs = [ex.submit(run_one, gearc, params, key, v, list(sets), t_from) for v in values]
        return [f.result() for f in futs]


COLUMNS = ["peak_dynamic_N", "max_N", "min_N", "rms_dynamic_N"]


def write_table(rows, key, fh):
    fh.write(f"{key:>14} " + " ".join(f"{c:>15}" for c in COLUMNS) + "\n")
    for r in rows:
        fh.write(f"{r[key]:>14.6g} " + " ".join(f"{r[c]:>15.6g}" for c in COLUMNS) + "\n")


def write_csv(rows, key, path):
    with open(path, "w", encoding="ascii") as fh:
        fh.write(",".join([key] + COLUMNS) + "\n")
        for r in rows:
            fh.write(",".join(repr(float(r[c])) for c in [key] + COLUMNS) + "\n")


def plot(rows, key, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    x = [r[key] for r in rows]
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.plot(x, [r["peak_dynamic_N"] for r in rows], "o-", label="peak dynamic mesh force")
    ax.plot(x, [r["rms_dynamic_N"] for r in rows], "s--", ms=3, label="RMS dynamic mesh force")
    ax.set_xlabel(key)
    ax.set_ylabel("mesh force (N)")
    ax.set_title(title, fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("params")
    ap.add_argument("--key", required=True, help="parameter-file key to sweep")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--values", help="comma-separated values")
    g.add_argument("--range", nargs=3, metavar=("START", "STOP", "N"))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--gearc", default=default_gearc())
    ap.add_argument("--t-from", type=float, help="evaluate t >= this (default: second half)")
    ap.add_argument("--csv", help="write the table as CSV")
    ap.add_argument("--png", help="plot peak dynamic mesh force against the value")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a = ap.parse_args(argv)
    rows = sweep(a.gearc, a.params, a.key, sweep_values(a), a.set, a.t_from, a.jobs)
    write_table(rows, a.key, sys.stdout)
    if a.csv:
        write_csv(rows, a.key, a.csv)
    if a.png:
        plot(rows, a.key, a.png, f"{os.path.basename(a.params)}: sweep of {a.key}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

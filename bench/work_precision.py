#!/usr/bin/env python3
"""Work-precision benchmark (issue 3): Table 1 over 0.05 s.

Normalised error against the exact solution (tests/data/seed.csv; per state
column theta1..4, omega1..4: max |x - ref| / max |ref|, the largest of the
eight) versus whole-process wall time, all measured in one run:

  gearc rk4              at several steps dt = output_dt / N
  gearc arkode           at several rtol (ERK Verner 6(5))
  gearc arkode-implicit  at several rtol (DIRK 5(4), dense LU)
  SciPy solve_ivp        RK45, DOP853, LSODA at several rtol, on the same
                         equations (1)-(4) written the way a user would,
                         each solve in its own Python process (interpreter
                         start-up and imports included); the solve alone is
                         reported beside it.

Wall times are the best of several runs (the machine may be shared).
Prints a table and writes bench/work_precision.png (matplotlib).
A benchmark, never a test: nothing is asserted.

usage: .venv/bin/python bench/work_precision.py [--gearc build/gearc]
           [--repeat 5] [--png bench/work_precision.png] [--quick]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PARAMS = os.path.join(ROOT, "examples", "table1.params")
REF = os.path.join(ROOT, "tests", "data", "seed.csv")
STATE = ["theta1", "theta2", "theta3", "theta4",
         "omega1", "omega2", "omega3", "omega4"]


def read_params(path):
    """key = value lines, # comments (the gearc format, numbers only)."""
    p = {}
    with open(path, encoding="utf-8-sig") as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if "=" in line:
                k, v = (s.strip() for s in line.split("=", 1))
                try:
                    p[k] = float(v)
                except ValueError:
                    p[k] = v
    return p


def load_csv(path):
    a = np.genfromtxt(path, delimiter=",", names=True)
    return a["t"], np.column_stack([a[c] for c in STATE])


def nerr(x, ref):
    if x.shape != ref.shape:
        return float("inf")
    return float(np.max(np.max(np.abs(x - ref), axis=0) /
                        np.max(np.abs(ref), axis=0)))


# --------------------------------------------------------------- SciPy side

def scipy_one(method, rtol, out_path):
    """One solve_ivp run (called in a child process): equations (1)-(4) in
    absolute angles and rates, the way a user would write them."""
    from scipy.integrate import solve_ivp
    p = read_params(PARAMS)
    Im, Ip, Ig, IL = p["Im"], p["Ip"], p["Ig"], p["IL"]
    kc, qc, kmb, qmb = p["kc"], p["qc"], p["kmb"], p["qmb"]
    rp, rg, fc = p["rp"], p["rg"], p["fc"]
    Tin, Tout = p["Tin"], p.get("Tout", 0.0)
    t_end, out_dt = p["t_end"], p.get("output_dt", 1e-4)

    def f(t, y):
        th1, th2, th3, th4, w1, w2, w3, w4 = y
        d = rp * th2 - rg * th3
        dd = rp * w2 - rg * w3
        a1 = (Tin - qc * (w1 - w2) - kc * (th1 - th2)) / Im
        a2 = (-kc * (th2 - th1) - rp * kmb * d - qc * (w2 - w1)
              - rp * qmb * dd - fc * rp) / Ip
        a3 = (-kc * (th3 - th4) + rg * kmb * d - qc * (w3 - w4)
              + rg * qmb * dd + fc * rg) / Ig
        a4 = (-qc * (w4 - w3) - kc * (th4 - th3) - Tout) / IL
        return [w1, w2, w3, w4, a1, a2, a3, a4]

    n = int(round(t_end / out_dt)) + 1
    t_eval = np.arange(n) / round(1.0 / out_dt)
    t0 = time.perf_counter()
    sol = solve_ivp(f, (0.0, t_eval[-1]), np.zeros(8), method=method,
                    t_eval=t_eval, rtol=rtol, atol=rtol * 1e-3)
    solve_s = time.perf_counter() - t0
    np.save(out_path, sol.y.T)
    print(json.dumps({"solve_s": solve_s, "nfev": int(sol.nfev),
                      "ok": bool(sol.success)}))


def run_scipy(method, rtol, repeat, tmp):
    out = os.path.join(tmp, "scipy.npy")
    walls, info = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = subprocess.run([sys.executable, os.path.abspath(__file__),
                            "--scipy-one", method, repr(rtol), out],
                           capture_output=True, text=True, check=True)
        walls.append(time.perf_counter() - t0)
        info = json.loads(r.stdout.strip().splitlines()[-1])
    return float(np.min(walls)), np.load(out), info


# --------------------------------------------------------------- gearc side

def run_gearc(gearc, args, repeat, tmp):
    """Whole gearc process, CSV on stdout into a file (-o would add an
    fsync, which measures the disk rather than the solver)."""
    out = os.path.join(tmp, "gearc.csv")
    cmd = [gearc, "--batch", PARAMS] + args
    walls = []
    for _ in range(repeat):
        with open(out, "w") as f:
            t0 = time.perf_counter()
            r = subprocess.run(cmd, stdout=f, stderr=subprocess.PIPE, text=True)
            walls.append(time.perf_counter() - t0)
        if r.returncode != 0:
            raise RuntimeError(" ".join(cmd) + ": " + r.stderr.strip())
    # counters from one more, untimed run (--summary adds analysis work)
    err = subprocess.run(cmd + ["--summary"], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True).stderr
    m = re.search(r"rhs evaluations: (\d+)", err)
    return float(np.min(walls)), load_csv(out)[1], int(m.group(1)) if m else -1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--gearc", default=os.path.join(ROOT, "build", "gearc"))
    ap.add_argument("--repeat", type=int, default=7,
                    help="runs per gearc point (best of); SciPy: max(1, repeat // 2)")
    ap.add_argument("--png", default=os.path.join(HERE, "work_precision.png"))
    ap.add_argument("--quick", action="store_true", help="fewer points")
    ap.add_argument("--scipy-one", nargs=3, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.scipy_one:
        scipy_one(a.scipy_one[0], float(a.scipy_one[1]), a.scipy_one[2])
        return 0

    _, ref = load_csv(REF)
    out_dt = read_params(PARAMS).get("output_dt", 1e-4)
    steps = [2, 5, 10, 20, 59, 200] if a.quick else [2, 5, 10, 20, 40, 59, 100, 200]
    rtols = [1e-6, 1e-8, 1e-10] if a.quick else [1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11]
    sp_rtols = {"RK45": [1e-6, 1e-8, 1e-10] if a.quick else [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10],
                "DOP853": [1e-6, 1e-9, 1e-12] if a.quick else [1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12],
                "LSODA": [1e-6, 1e-8, 1e-10] if a.quick else [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11]}
    rows = []  # (family, setting, wall_s, solve_s or None, err, nfev)
    with tempfile.TemporaryDirectory() as tmp:
        for n in steps:
            dt = out_dt / n
            w, x, nf = run_gearc(a.gearc, ["--dt", repr(dt)], a.repeat, tmp)
            rows.append(("gearc rk4", "dt=%.3g" % dt, w, None, nerr(x, ref), nf))
        for solver in ("arkode", "arkode-implicit"):
            for rt in rtols:
                try:
                    w, x, nf = run_gearc(a.gearc, ["--solver", solver, "--rtol", repr(rt)],
                                         a.repeat, tmp)
                except RuntimeError as e:
                    print("skipped:", e, file=sys.stderr)
                    break
                rows.append(("gearc " + solver, "rtol=%.0e" % rt, w, None,
                             nerr(x, ref), nf))
        for method, rts in sp_rtols.items():
            for rt in rts:
                w, x, info = run_scipy(method, rt, max(1, a.repeat // 2), tmp)
                rows.append(("scipy " + method, "rtol=%.0e" % rt, w, info["solve_s"],
                             nerr(x, ref), info["nfev"]))

    print("Work-precision, Table 1 (35 N m from rest, 0.05 s, 501 rows), "
          "error vs tests/data/seed.csv; wall = best of %d (SciPy %d) whole-process "
          "runs" % (a.repeat, max(1, a.repeat // 2)))
    print("%-22s %-12s %12s %12s %12s %10s" % ("solver", "setting", "wall ms",
                                              "solve ms", "error", "RHS evals"))
    for fam, setting, w, s, e, nf in rows:
        print("%-22s %-12s %12.2f %12s %12.3e %10s" % (
            fam, setting, 1e3 * w, "%.2f" % (1e3 * s) if s is not None else "-", e,
            str(nf) if nf > 0 else "-"))

    def fastest(pred, limit):
        ok = [r for r in rows if pred(r[0]) and r[4] <= limit]
        return min(ok, key=lambda r: r[2]) if ok else None
    g = fastest(lambda f: f.startswith("gearc"), 1e-9)
    s = fastest(lambda f: f.startswith("scipy"), 1e-8)
    if g:
        print("gearc fastest to <= 1e-9: %s %s, %.2f ms whole process (error %.2e)"
              % (g[0], g[1], 1e3 * g[2], g[4]))
    if s:
        print("SciPy fastest to <= 1e-8: %s %s, %.2f ms whole process, %.2f ms "
              "solve only (error %.2e)" % (s[0], s[1], 1e3 * s[2], 1e3 * s[3], s[4]))
    if g and s:
        print("ratio: %.0fx (whole process), %.0fx (SciPy solve only); target 100x"
              % (s[2] / g[2], s[3] / g[2]))

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no plot", file=sys.stderr)
        return 0
    fig, ax = plt.subplots(figsize=(8, 5.5))
    marks = {"gearc rk4": "o-", "gearc arkode": "s-", "gearc arkode-implicit": "D-",
             "scipy RK45": "^--", "scipy DOP853": "v--", "scipy LSODA": "x--"}
    for fam in dict.fromkeys(r[0] for r in rows):
        pts = [r for r in rows if r[0] == fam]  # in sweep order
        line = ax.loglog([1e3 * r[2] for r in pts], [max(r[4], 1e-16) for r in pts],
                         marks.get(fam, ".-"), label=fam)[0]
        if pts[0][3] is not None:  # SciPy: the solve alone, for reference
            ax.loglog([1e3 * r[3] for r in pts], [max(r[4], 1e-16) for r in pts],
                      ":", marker=marks.get(fam, ".")[0], mfc="none",
                      color=line.get_color(), alpha=0.6, label=fam + " (solve only)")
    ax.axhline(1e-9, color="grey", lw=0.6, ls=":")
    ax.axhline(1e-8, color="grey", lw=0.6, ls=":")
    ax.set_xlabel("whole-process wall time, ms")
    ax.set_ylabel("normalised error against the exact solution")
    ax.set_title("Work-precision: Table 1, 35 N m from rest, 0.05 s")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(a.png, dpi=120)
    print("plot:", os.path.relpath(a.png, ROOT))
    return 0


if __name__ == "__main__":
    sys.exit(main())

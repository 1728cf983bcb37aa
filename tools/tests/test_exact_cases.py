"""gearc's default RK4 step on parameter sets and torque scenarios beyond the
shared references, against an exact solution computed here independently:
the model in absolute coordinates (eqs. 1-4 as mass, damping and stiffness
matrices), piecewise-linear torques, scipy.linalg.expm of the augmented
system on each piece. The foundation's bar: normalised error <= 1e-9."""
import io
import os
import subprocess
import sys

import numpy as np
import pytest
import scipy.linalg as sl

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import plot  # noqa: E402

GEARC = os.environ.get("GEARC_EXE") or plot.default_gearc()
KEYS = "Im Ip Ig IL kc qc kmb qmb rp rg fc".split()
TABLE1 = dict(Im=0.0012, Ip=0.0012, Ig=0.002, IL=0.0016, kc=163.33, qc=0.06,
              kmb=485303730.0, qmb=9429.55, rp=0.015, rg=0.03, fc=2333.33)


def system(p):
    """x' = A x + B u, x = (theta1..4, omega1..4), u = (Tin, Tout, 1)."""
    rp, rg, kc, qc, kmb, qmb = (p[k] for k in ("rp", "rg", "kc", "qc", "kmb", "qmb"))
    m = np.diag([p["Im"], p["Ip"], p["Ig"], p["IL"]])
    shaft = np.array([[1, -1, 0, 0], [-1, 1, 0, 0], [0, 0, 1, -1], [0, 0, -1, 1]], float)
    mesh = np.outer([0, rp, -rg, 0], [0, rp, -rg, 0])
    k, c = kc * shaft + kmb * mesh, qc * shaft + qmb * mesh
    mi = np.linalg.inv(m)
    a = np.zeros((8, 8))
    a[:4, 4:] = np.eye(4)
    a[4:, :4], a[4:, 4:] = -mi @ k, -mi @ c
    b = np.zeros((8, 3))
    b[4:, :] = mi @ np.array([[1, 0, 0], [0, 0, -p["fc"] * rp], [0, 0, p["fc"] * rg], [0, -1, 0]])
    return a, b


def piece(pts, t):
    """(value at t, slope) of the pwl piece containing t (held outside)."""
    ts, vs = pts
    if t < ts[0] or t >= ts[-1]:
        return (vs[0] if t < ts[0] else vs[-1]), 0.0
    i = max(j for j in range(len(ts)) if ts[j] <= t)
    s = (vs[i + 1] - vs[i]) / (ts[i + 1] - ts[i])
    return vs[i] + s * (t - ts[i]), s


def exact(p, tin, tout, x0, grid):
    a, b = system(p)
    z = np.zeros((14, 14))
    z[:8, :8], z[:8, 8:11], z[8:11, 11:14] = a, b, np.eye(3)
    corners = {c for c in tin[0] + tout[0] if 0 < c < grid[-1]}
    x, t, out = x0.copy(), 0.0, {0.0: x0.copy()}
    for te in sorted(set(grid) | corners):
        if te <= t:
            continue
        mid = 0.5 * (t + te)
        (u1, s1), (u2, s2) = piece(tin, mid), piece(tout, mid)
        u1, u2 = u1 + s1 * (t - mid), u2 + s2 * (t - mid)
        y = np.concatenate([x, [u1, u2, 1.0], [s1, s2, 0.0]])
        x, t = (sl.expm(z * (te - t)) @ y)[:8], te
        out[te] = x.copy()
    return np.array([out[g] for g in grid])


def params_text(p, tin, tout, extra):
    lines = [f"{k} = {p[k]!r}" for k in KEYS]
    lines.append("Tin_profile = pwl " + " ".join(f"{t!r} {v!r}" for t, v in zip(*tin)))
    lines.append("Tout_profile = pwl " + " ".join(f"{t!r} {v!r}" for t, v in zip(*tout)))
    return "\n".join(lines + extra) + "\n"


STEEL = dict(Im=0.0005, Ip=0.0003, Ig=0.0009, IL=0.0007, kc=800.0, qc=0.02,
             kmb=1.2e9, qmb=6000.0, rp=0.02, rg=0.05, fc=1000.0)
SMALL = dict(Im=1e-4, Ip=5e-5, Ig=2e-4, IL=1e-4, kc=500.0, qc=0.01,
             kmb=2e9, qmb=3000.0, rp=0.01, rg=0.04, fc=500.0)
LIGHT = dict(TABLE1, qmb=100.0, qc=0.0)
CASES = {
    "corners off the grid": (TABLE1, ([0, 0.00123, 0.0071, 0.00711], [0, 20, -15, 30]),
                             ([0, 0.0033, 0.0034], [0, 5, -3]), ["t_end = 0.02"], None),
    "steel, load torque": (STEEL, ([0], [20]), ([0], [3]), ["t_end = 0.03"], None),
    "small and stiff, reversal": (SMALL, ([0, 0.0005, 0.004, 0.00401], [0, 5, 5, -5]),
                                  ([0], [0]), ["t_end = 0.01"], None),
    "spinning at 100 rad/s": (TABLE1, ([0], [35]), ([0], [70]),
                              ["t_end = 0.02", "omega0 = 100"], [100, 100, 50, 50]),
    "lightly damped mesh": (LIGHT, ([0], [35]), ([0], [0]), ["t_end = 0.02"], None),
    "coarse output": (TABLE1, ([0], [35]), ([0], [0]), ["t_end = 0.05", "output_dt = 0.001"], None),
}


@pytest.mark.parametrize("name", list(CASES))
def test_default_step_matches_exact_solution(name, tmp_path):
    p, tin, tout, extra, w0 = CASES[name]
    path = tmp_path / "case.params"
    path.write_text(params_text(p, tin, tout, extra))
    run = subprocess.run([GEARC, "--batch", str(path)], capture_output=True, text=True, check=True)
    data = np.loadtxt(io.StringIO(run.stdout), delimiter=",", skiprows=1)
    x0 = np.zeros(8)
    if w0:
        x0[4:] = w0
    ref = exact(p, tin, tout, x0, list(data[:, 0]))
    err = np.max(np.abs(data[:, 1:9] - ref), axis=0) / np.max(np.abs(ref), axis=0)
    assert err.max() <= 1e-9, f"{name}: normalised error {err.max():.3g}"

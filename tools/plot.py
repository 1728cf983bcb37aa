#!/usr/bin/env python3
"""Plots of a gearc run: the seed paper's Figure 2 (steady state) and Figure 3
(transient, t < 0.005 s), and the spectrum of the mesh force.

    tools/plot.py [PARAMS] [--gearc PATH] [--csv RUN.csv] [--out DIR]
                  [--set KEY=VALUE]... [--t-split S]

Runs `gearc --batch PARAMS` (or reads a CSV it wrote) and writes PNG files
(matplotlib, Agg backend: no display needed):

  fig2_steady.png     positions and velocities of the four bodies, mesh
                      deflection and mesh force for t >= t_split
  fig3_transient.png  the same for t < t_split (0.005 s, the paper's split)
  mesh_spectrum.png   amplitude spectrum of the mesh force over the steady
                      part, with the natural frequencies (gearc --modes), the
                      gear mesh frequency z_p f_pinion and its harmonics and
                      the sidebands +/- k f_pinion marked (when zp is given)

The CSV columns are gearc's: t, theta1..4, omega1..4, mesh_deflection,
mesh_force. Talks to gearc only through its command line and files.
"""
import argparse
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BODIES = ["motor shaft (1)", "pinion (2)", "gear (3)", "load shaft (4)"]


def default_gearc():
    env = os.environ.get("GEARC_EXE")
    if env:
        return env
    for b in ("build", "build-fid"):
        p = os.path.join(ROOT, b, "gearc")
        if os.path.exists(p):
            return p
    return "gearc"


def run_gearc(gearc, args, check=True):
    p = subprocess.run([gearc] + args, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise RuntimeError(f"gearc {' '.join(args)}: exit {p.returncode}: {p.stderr.strip()}")
    return p


def load_csv(path):
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.shape[1] < 11:
        raise ValueError(f"{path}: expected 11 columns, got {data.shape[1]}")
    return data


def case_info(gearc, params, sets):
    """zp, the natural frequencies (Hz) and fc from gearc --check/--modes."""
    extra = sum((["--set", s] for s in sets), [])
    info = {"zp": None, "modes": [], "fc": 0.0, "ratio": 1.0}
    chk = run_gearc(gearc, ["--check", params] + extra).stdout
    m = re.search(r"^\s*zp\s*=\s*(\d+)", chk, re.M)
    if m:
        info["zp"] = int(m.group(1))
    val = {}
    for key in ("fc", "rp", "rg"):
        m = re.search(r"^\s*%s\s*=\s*(\S+)" % key, chk, re.M)
        val[key] = float(m.group(1)) if m else None
    info["fc"] = val["fc"] or 0.0
    if val["rp"] and val["rg"]:
        info["ratio"] = val["rg"] / val["rp"]
    p = run_gearc(gearc, ["--modes", params] + extra, check=False)
    if p.returncode == 0:
        for line in p.stdout.splitlines():
            m = re.match(r"^\s+(\d)\s+(\S+)\s+(\S+)\s+(\S+)\s+", line)
            if m:
                info["modes"].append(float(m.group(2)))
    return info


def body_panels(data, mask, title, path, ratio):
    t = data[mask, 0]
    fig, ax = plt.subplots(3, 2, figsize=(11, 9), sharex=True)
    for i in range(4):
        ax[0, 0].plot(t, data[mask, 1 + i], label=BODIES[i])
        ax[0, 1].plot(t, data[mask, 5 + i], label=BODIES[i])
    ax[0, 0].set_ylabel("angle theta (rad)")
    ax[0, 1].set_ylabel("rate omega (rad/s)")
    ax[0, 0].legend(fontsize=8)
    # the vibration: each body against the rigid chain (theta1, scaled)
    scale = [1.0, 1.0, ratio, ratio]
    for i in range(1, 4):
        ax[1, 0].plot(t, data[mask, 1 + i] * scale[i] - data[mask, 1], label=BODIES[i],
                      color=f"C{i}")
        ax[1, 1].plot(t, data[mask, 5 + i] * scale[i] - data[mask, 5], label=BODIES[i],
                      color=f"C{i}")
    ax[1, 0].set_ylabel("theta_i (rg/rp for 3, 4) - theta1 (rad)")
    ax[1, 1].set_ylabel("omega_i (rg/rp for 3, 4) - omega1 (rad/s)")
    ax[2, 0].plot(t, data[mask, 9] * 1e6, color="C4")
    ax[2, 0].set_ylabel("mesh deflection d (um)")
    ax[2, 1].plot(t, data[mask, 10], color="C5")
    ax[2, 1].set_ylabel("mesh force (N, preload fc separate)")
    for a in ax[2]:
        a.set_xlabel("t (s)")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def spectrum(force, dt):
    """One-sided amplitude spectrum (N) of the detrended, Hann-windowed force."""
    n = len(force)
    x = np.arange(n)
    f = force - np.polyval(np.polyfit(x, force, 1), x)
    win = np.hanning(n)
    amp = np.abs(np.fft.rfft(f * win)) * 2.0 / win.sum()
    freq = np.fft.rfftfreq(n, dt)
    return freq, amp


def mesh_lines(info, pinion_hz, fmax, n_side=3):
    """(frequency, label, style) of the mesh harmonics and sidebands."""
    lines = []
    zp = info["zp"]
    if zp is None or pinion_hz <= 0:
        return lines
    fm = zp * pinion_hz
    k = 1
    while k * fm < fmax and k <= 6:
        lines.append((k * fm, f"{k} f_mesh" if k > 1 else "f_mesh", "mesh"))
        for s in range(1, n_side + 1):
            for sign in (-1, 1):
                f = k * fm + sign * s * pinion_hz
                if 0 < f < fmax:
                    lines.append((f, None, "side"))
        k += 1
    return lines


def spectrum_plot(data, info, t_split, path, fmax=None):
    mask = data[:, 0] >= t_split
    t = data[mask, 0]
    if len(t) < 16:
        raise ValueError("too few steady-state rows for a spectrum")
    dt = t[1] - t[0]
    freq, amp = spectrum(data[mask, 10], dt)
    pinion_hz = float(np.mean(data[mask, 6])) / (2 * math.pi)
    if fmax is None:
        # up to a few mesh harmonics and past the highest mode
        top = max(info["modes"] + [0.0]) * 1.5
        if info["zp"]:
            top = max(top, 4.5 * info["zp"] * abs(pinion_hz))
        fmax = top if top > 0 else freq[-1]
    keep = freq <= min(fmax, freq[-1])
    freq, amp = freq[keep], amp[keep]
    fig, ax = plt.subplots(figsize=(11, 5))
    ax.semilogy(freq[1:], np.maximum(amp[1:], 1e-12), color="k", lw=0.8)
    ymax = amp[1:].max() if len(amp) > 1 else 1.0
    for i, fn in enumerate(info["modes"]):
        ax.axvline(fn, color="C0", ls="--", lw=1)
        ax.text(fn, ymax / (4.0 ** i), f" mode {i + 1}\n {fn:.1f} Hz", color="C0",
                fontsize=8, va="top")
    for f, label, kind in mesh_lines(info, pinion_hz, freq[-1]):
        if kind == "mesh":
            ax.axvline(f, color="C3", lw=1.2)
            ax.text(f, ymax / 30, f" {label}\n {f:.0f} Hz", color="C3", fontsize=8, va="top")
        else:
            ax.axvline(f, color="C1", lw=0.6, ls=":")
    w = data[mask, 6] / (2 * math.pi)
    note = f"pinion {w.min():.1f}..{w.max():.1f} Hz over the window"
    if info["zp"]:
        note += f"; z_p = {info['zp']}: f_mesh = z_p f_pinion (mean {info['zp'] * pinion_hz:.0f} Hz)"
        if w.max() - w.min() > 0.05 * max(abs(w.mean()), 1e-9):
            lo, hi = info["zp"] * w.min(), info["zp"] * w.max()
            ax.axvspan(lo, hi, color="C3", alpha=0.08)
            note += f", swept {lo:.0f}..{hi:.0f} Hz (shaded)"
        note += "; sidebands +/- k f_pinion dotted"
    else:
        note += "; no zp: mesh frequency not marked"
    ax.set_title(f"mesh force spectrum, t >= {t_split:g} s ({note})", fontsize=9)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("amplitude (N)")
    ax.set_xlim(0, freq[-1])
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return freq, amp


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("params", nargs="?", default=os.path.join(ROOT, "examples", "table1.params"))
    ap.add_argument("--gearc", default=default_gearc())
    ap.add_argument("--csv", help="plot this CSV instead of running gearc")
    ap.add_argument("--out", default="plots", help="output directory (default plots/)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--t-split", type=float, default=0.005,
                    help="transient/steady split, s (the paper's 0.005)")
    ap.add_argument("--fine-dt", type=float, default=2e-6,
                    help="output interval of the transient figure, s (default 2e-6)")
    ap.add_argument("--fmax", type=float, help="spectrum up to this frequency, Hz")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    info = case_info(a.gearc, a.params, a.set)
    if a.csv:
        data = fine = load_csv(a.csv)
    else:
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "run.csv")
            extra = sum((["--set", s] for s in a.set), [])
            run_gearc(a.gearc, ["--batch", a.params, "-o", out] + extra)
            data = load_csv(out)
            # The transient on a grid that resolves the mesh mode (~2.8 kHz).
            run_gearc(a.gearc, ["--batch", a.params, "-o", out, "--t-end", repr(a.t_split),
                                "--output-dt", repr(a.fine_dt)] + extra)
            fine = load_csv(out)
    name = os.path.basename(a.params)
    steady = data[:, 0] >= a.t_split
    paths = []
    p = os.path.join(a.out, "fig2_steady.png")
    body_panels(data, steady, f"{name}: steady state, t >= {a.t_split:g} s (the paper's Figure 2)",
                p, info["ratio"])
    paths.append(p)
    p = os.path.join(a.out, "fig3_transient.png")
    body_panels(fine, fine[:, 0] < a.t_split,
                f"{name}: transient, t < {a.t_split:g} s (the paper's Figure 3)",
                p, info["ratio"])
    paths.append(p)
    p = os.path.join(a.out, "mesh_spectrum.png")
    spectrum_plot(data, info, a.t_split, p, a.fmax)
    paths.append(p)
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())

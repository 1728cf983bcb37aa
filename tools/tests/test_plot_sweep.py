"""tools/plot.py and tools/sweep.py against the real gearc ($GEARC_EXE, else
build/gearc): the paper's Figures 2 and 3 and the mesh-force spectrum for
examples/table1.params, the spectrum's amplitude and marks on synthetic
data, and a mesh-damping sweep (more damping, less dynamic mesh force)."""
import math
import os
import sys

import numpy as np
import pytest

TOOLS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROOT = os.path.dirname(TOOLS)
sys.path.insert(0, TOOLS)
import plot  # noqa: E402
import sweep  # noqa: E402

TABLE1 = os.path.join(ROOT, "examples", "table1.params")
GEARC = os.environ.get("GEARC_EXE") or plot.default_gearc()


@pytest.fixture(scope="module")
def gearc():
    if not os.path.exists(GEARC):
        pytest.fail(f"{GEARC} missing: build first (make build)")
    return GEARC


def test_plots_of_table1(gearc, tmp_path):
    assert plot.main([TABLE1, "--gearc", gearc, "--out", str(tmp_path)]) == 0
    for name in ("fig2_steady.png", "fig3_transient.png", "mesh_spectrum.png"):
        p = tmp_path / name
        assert p.exists() and p.stat().st_size > 20000, name
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_case_info_reads_modes_and_zp(gearc):
    info = plot.case_info(gearc, TABLE1, ["zp=20"])
    assert info["zp"] == 20
    assert info["ratio"] == pytest.approx(2.0)
    assert info["fc"] == pytest.approx(2333.33)
    modes = info["modes"]
    if not modes:
        pytest.skip("gearc built without LAPACK: no --modes")
    assert modes == pytest.approx([52.10, 79.35, 2758.2], rel=1e-3)


def test_spectrum_amplitude_and_frequency():
    dt, n = 1e-4, 4000
    t = np.arange(n) * dt
    f = 3.0 + 5.0 * np.sin(2 * math.pi * 1000.0 * t) + 20.0 * t  # offset, trend
    freq, amp = plot.spectrum(f, dt)
    k = int(np.argmax(amp))
    assert freq[k] == pytest.approx(1000.0, abs=1.0 / (n * dt))
    assert amp[k] == pytest.approx(5.0, rel=0.02)
    assert amp[:5].max() < 0.5  # offset and trend removed


def test_mesh_lines_and_sidebands():
    lines = plot.mesh_lines({"zp": 20}, 50.0, 2500.0, n_side=2)
    mesh = sorted(f for f, _, kind in lines if kind == "mesh")
    side = sorted(f for f, _, kind in lines if kind == "side")
    assert mesh == pytest.approx([1000.0, 2000.0])
    assert side == pytest.approx([900, 950, 1050, 1100, 1900, 1950, 2050, 2100])
    assert plot.mesh_lines({"zp": None}, 50.0, 2500.0) == []


def test_figures_by_hand():
    t = np.linspace(0, 1, 1001)
    force = np.where(t < 0.5, 100.0, 10.0 + np.sin(2 * math.pi * 10 * t))
    fig = sweep.figures(t, force, 0.5)
    assert fig["max_N"] == pytest.approx(11.0, abs=1e-3)
    assert fig["min_N"] == pytest.approx(9.0, abs=1e-3)
    assert fig["peak_dynamic_N"] == pytest.approx(1.0, abs=0.02)
    assert fig["rms_dynamic_N"] == pytest.approx(1 / math.sqrt(2), rel=0.05)


def test_sweep_mesh_damping(gearc, tmp_path):
    csv = tmp_path / "sweep.csv"
    png = tmp_path / "sweep.png"
    rc = sweep.main([TABLE1, "--gearc", gearc, "--key", "qmb",
                     "--values", "3000,9429.55,30000", "--set", "t_end=0.004",
                     "--t-from", "0", "--csv", str(csv), "--png", str(png), "--jobs", "2"])
    assert rc == 0
    rows = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert rows[:, 0] == pytest.approx([3000, 9429.55, 30000])
    peak = rows[:, 1]
    assert peak[0] > peak[1] > peak[2] > 0  # more damping, less dynamic force
    assert png.exists() and png.stat().st_size > 10000


def test_sweep_reports_gearc_errors(gearc):
    with pytest.raises(RuntimeError, match="kmb"):
        sweep.run_one(gearc, TABLE1, "kmb", -1.0, [], None)

"""gearc.run in-process: equal bit for bit to `gearc --batch` for every
solver (its CSV prints %.17g, which reads back exactly), and accurate
against exact solutions (the shared references; and cases built here,
solved independently with scipy's expm in absolute coordinates)."""
import os
import sys

import numpy as np
import pytest

import gearc
from conftest import ROOT, TEST_DATA, cli_csv, example

sys.path.insert(0, os.path.join(ROOT, "tools", "tests"))
import test_exact_cases as exact_cases  # noqa: E402  (the independent exact solver)


def assert_bit_equal(result, ref):
    got = result.to_numpy()
    assert got.shape == ref.shape
    bad = np.argwhere(got.view(np.int64) != ref.view(np.int64))
    assert bad.size == 0, f"{len(bad)} values differ, first at row/col {bad[0]}: " \
                          f"{got[tuple(bad[0])]!r} vs {ref[tuple(bad[0])]!r}"


@pytest.mark.parametrize("solver", gearc.SOLVERS)
def test_every_solver_bit_for_bit_with_the_cli(solver, table1):
    r = gearc.run(table1, solver=solver, t_end=0.01)
    assert_bit_equal(r, cli_csv(example("table1.params"), "--solver", solver, "--t-end", "0.01"))
    assert r.summary["solver"] == solver
    assert r.summary["rows"] == 101


def test_default_run_of_table1_equals_the_cli(table1):
    r = gearc.run(table1)
    assert_bit_equal(r, cli_csv(example("table1.params")))
    assert r.theta.shape == (501, 4) and r.omega.shape == (501, 4)
    assert r.t[-1] == 0.05 and r.t[1] == 1e-4
    s = r.summary
    assert s["steps"] == 500 * 59 and s["steps_per_output"] == 59
    assert s["desc"].startswith("rk4 (propagator matrix)")
    assert abs(s["theta2_theta3"] - 2.0) < 1e-4 and s["rg_rp"] == 2.0


@pytest.mark.parametrize("args", [
    ("backlash_ks.params", dict(t_end=0.002), ["--t-end", "0.002"]),
    ("backlash_ks.params", dict(t_end=0.001, output_dt=1e-5, backlash=2e-6),
     ["--t-end", "0.001", "--output-dt", "1e-5", "--set", "backlash=2e-6"]),
    ("aluminium_geometry.params", dict(t_end=0.01, solver="exact", Tin=20, fc=1333.3),
     ["--t-end", "0.01", "--solver", "exact", "--set", "Tin=20", "--set", "fc=1333.3"]),
])
def test_nonlinear_mesh_and_overrides_bit_for_bit(args):
    name, kw, cli_args = args
    overrides = {k: v for k, v in kw.items() if k not in ("t_end", "output_dt", "solver")}
    case = gearc.load(example(name), **overrides)
    r = gearc.run(case, solver=kw.get("solver"), t_end=kw.get("t_end"),
                  output_dt=kw.get("output_dt"))
    assert_bit_equal(r, cli_csv(example(name), *cli_args))


def test_a_case_from_a_dict_equals_the_file():
    keys = dict(Im=0.0012, Ip=0.0012, Ig=0.0020, IL=0.0016, kc=163.33, qc=0.06,
                kmb=485303730.0, qmb=9429.55, rp=0.015, rg=0.03, fc=2333.33, Tin=35.0,
                Tout=0.0, t_end=0.05, output_dt=0.0001)
    a = gearc.run(gearc.Case(keys))
    b = gearc.run(gearc.load(example("table1.params")))
    assert_bit_equal(a, b.to_numpy())
    # with_ on a dict case updates the dict; profiles from sequences
    c = gearc.Case.from_dict(keys).with_(Tin=20.0, Tout=None,
                                         Tout_profile=("pwl", 0, 0, 0.01, 5))
    assert c.path == "<dict>"
    assert "Tout_profile = pwl 0 0 0.01 5" in c.text


def rel_error(result, ref):
    x = np.column_stack([result.theta, result.omega])
    return (np.max(np.abs(x - ref[:, 1:9]), axis=0) / np.max(np.abs(ref[:, 1:9]), axis=0)).max()


# The shared references (40-digit exact solutions) where they are beside the
# checkout; else the copies in tests/data, an earlier edition chained in
# double precision (off by up to 1.2e-12, shared/reference/README.md).
SHARED = [d for d in (os.path.join(ROOT, "..", "shared", "reference"), "/work/shared/reference")
          if os.path.exists(os.path.join(d, "seed.csv"))]
REFERENCES, EXACT_BAR = (SHARED[0], 1e-14) if SHARED else (TEST_DATA, 2e-12)


@pytest.mark.parametrize("name", ["seed", "start_reverse"])
@pytest.mark.parametrize("solver", ["rk4", "exact"])
def test_the_shared_exact_references(name, solver):
    ref = np.loadtxt(os.path.join(REFERENCES, name + ".csv"), delimiter=",", skiprows=1)
    r = gearc.run(os.path.join(REFERENCES, name + ".params"), solver=solver)
    assert np.array_equal(r.t, ref[:, 0])
    # RK4 at the automatic step: the foundation's 1e-9; exact: round-off
    assert rel_error(r, ref) <= (1e-9 if solver == "rk4" else EXACT_BAR)


@pytest.mark.parametrize("name", list(exact_cases.CASES))
def test_exact_solutions_of_further_cases(name):
    p, tin, tout, extra, w0 = exact_cases.CASES[name]
    case = gearc.Case.from_text(exact_cases.params_text(p, tin, tout, extra), name=name)
    r = gearc.run(case)
    x0 = np.zeros(8)
    if w0:
        x0[4:] = w0
    ref = exact_cases.exact(p, tin, tout, x0, list(r.t))
    err = rel_error(r, np.column_stack([r.t, ref]))
    assert err <= 1e-9, f"{name}: normalised error {err:.3g}"


def test_to_pandas_has_the_csv_columns(table1):
    pytest.importorskip("pandas")
    df = gearc.run(table1, t_end=0.001).to_pandas()
    assert list(df.columns) == list(gearc.CSV_COLUMNS)
    assert len(df) == 11 and df["t"].iloc[-1] == 0.001


def test_energy_balance_in_the_summary(table1):
    e = gearc.run(table1, energy=True).summary["energy"]
    assert abs(e["residual"]) <= 1e-10 * e["input_work"]
    assert abs(e["work_Tin"] - 467.784481747) < 1e-6
    # integrated alongside the run (issue 18), as the CLI's --summary
    assert e["one_pass"] is True


def test_energy_one_pass_gives_the_cli_summary_terms(table1, tmp_path):
    # the module's terms are the CLI's --summary (the same one-pass code),
    # for rk4 and the exact solver, to the last digit of its print
    import re
    from conftest import cli
    for solver in ("rk4", "exact"):
        e = gearc.run(table1, energy=True, solver=solver).summary["energy"]
        _, _, err = cli("--batch", example("table1.params"), "--solver", solver, "--summary",
                        "-o", str(tmp_path / "o.csv"))
        m = re.search(r"mesh qmb ([-+0-9.e]+) J", err)
        assert e["one_pass"] is True
        assert e["dissipated_qmb"] == float(m.group(1)), (solver, e, err)


def test_modes_of_table1(table1):
    f = [m["f_damped_hz"] for m in gearc.modes(table1)]
    assert len(f) == 3
    assert abs(f[0] - 52.10) < 0.01 and abs(f[1] - 79.35) < 0.01 and abs(f[2] - 2758) < 1


def test_runs_in_threads_give_the_same_rows(table1):
    from concurrent.futures import ThreadPoolExecutor
    ref = gearc.run(table1, t_end=0.02).to_numpy()
    with ThreadPoolExecutor(2) as ex:
        outs = list(ex.map(lambda _: gearc.run(table1, t_end=0.02).to_numpy(), range(8)))
    assert all(np.array_equal(o, ref) for o in outs)


def test_a_runtime_failure_raises_solver_error():
    # exact needs the linear model: the CLI's exit 1
    with pytest.raises(gearc.SolverError, match="exact: needs the linear model"):
        gearc.run(example("backlash_ks.params"), solver="exact", t_end=0.001)

"""tools/compare_csv.py: the reference README's normalised error, on gearc's
own output for the shared reference cases (the foundation's 1e-9)."""
import os
import subprocess
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.dirname(HERE))

import compare_csv  # noqa: E402
import plot  # noqa: E402

GEARC = os.environ.get("GEARC_EXE") or plot.default_gearc()


@pytest.mark.parametrize("case", ["seed", "start_reverse"])
def test_default_step_within_1e9(case, tmp_path):
    out = tmp_path / "run.csv"
    subprocess.run([GEARC, "--batch", os.path.join(ROOT, "tests", "data", case + ".params"),
                    "-o", str(out)], check=True)
    err = compare_csv.normalised_error(compare_csv.load(str(out)),
                                       compare_csv.load(os.path.join(ROOT, "tests", "data", case + ".csv")))
    assert max(err.values()) <= 1e-9
    assert max(err.values()) > 0.0  # a real comparison, not a copy


def test_error_definition(tmp_path):
    ref = tmp_path / "ref.csv"
    run = tmp_path / "run.csv"
    header = "t," + ",".join(compare_csv.STATES)
    r = np.array([[0, 1, 2, 3, 4, 5, 6, 7, 8], [1, -2, 2, 3, 4, 5, 6, 7, 8]], float)
    x = r.copy()
    x[1, 1] += 0.5  # theta1: 0.5 / max|ref| = 0.5 / 2
    np.savetxt(ref, r, delimiter=",", header=header, comments="")
    np.savetxt(run, x, delimiter=",", header=header, comments="")
    err = compare_csv.normalised_error(compare_csv.load(str(run)), compare_csv.load(str(ref)))
    assert err["theta1"] == pytest.approx(0.25)
    assert err["omega4"] == 0.0

"""Unit tests of tools/gear_hil.py without gearc: torque profiles in the
parameter-file syntax, fault frames (each decodes to its kind), the
resolution bound of `compare`, and the parameter-file rewrite."""
import math
import os
import sys

import pytest

TOOLS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, TOOLS)
import gear_hil  # noqa: E402
import gearframes as gf  # noqa: E402


def test_profiles():
    assert gear_hil.Profile("35")(1.0) == 35.0
    assert gear_hil.Profile("const -2.5")(0.0) == -2.5
    p = gear_hil.Profile("pwl 0 0 0.001 35 0.015 35 0.016 -35")
    assert p(-1) == 0.0 and p(0.0005) == pytest.approx(17.5) and p(0.0155) == pytest.approx(0)
    assert p(1.0) == -35.0
    step = gear_hil.Profile("pwl 0 1 0.001 1 0.001 2 0.002 2")   # repeated time: a step
    assert step(0.000999) == 1.0 and step(0.001) == 2.0 and step(0.0015) == 2.0
    s = gear_hil.Profile("sine 1 2 50 0.5")
    assert s(0.01) == pytest.approx(1 + 2 * math.sin(2 * math.pi * 50 * 0.01 + 0.5))
    for bad in ("", "pwl 0", "pwl 1 0 0 1", "sine 1 2", "nope", "pwl 0 nan", "1 2"):
        with pytest.raises(gear_hil.UsageError):
            gear_hil.Profile(bad)


def test_file_profile(tmp_path):
    f = tmp_path / "p.csv"
    f.write_text("t,value\n0,0\n1,10\n")
    p = gear_hil.Profile(f"file {f.name}", str(tmp_path))
    assert p(0.5) == pytest.approx(5.0)


@pytest.mark.parametrize("kind", gear_hil.FAULT_KINDS)
def test_fault_frames_decode_to_their_kind(kind):
    rx = gf.CmdReceiver()
    assert rx.decode(0x100, gf.encode_cmd(1.0, 0.0, 4))[0] == "ok"
    cid, data, after = gear_hil.fault_frame(kind, 1.0, 0.0, 5, 0x100)
    assert rx.decode(cid, data)[0] == kind
    # the rig's sequence goes on from `after` without a further defect
    assert rx.decode(0x100, gf.encode_cmd(1.0, 0.0, after))[0] == "ok"


def test_resolution_bounds():
    assert gear_hil.resolution("theta1", 0.0) == pytest.approx(0.5 * gf.ANGLE_SCALE, rel=1e-4)
    # float32 half ulp: 1.0 -> 2^-24 (binade [1, 2)), just below 1 -> 2^-25
    assert gear_hil.resolution("omega1", 1.5) == pytest.approx(2.0 ** -24, rel=1e-4)
    assert gear_hil.resolution("omega1", 0.75) == pytest.approx(2.0 ** -25, rel=1e-4)


def test_rewrite_params(tmp_path):
    src = tmp_path / "a.params"
    src.write_text("Im = 1 # x\nTin = 35\nt_end = 0.05\n")
    dst = tmp_path / "b.params"
    gear_hil.rewrite_params(str(src), str(dst), {"Tin", "t_end"}, {"Tin_profile": "const 1"})
    got = gear_hil.read_params(str(dst))
    assert got == {"Im": "1", "Tin_profile": "const 1"}


def test_usage_errors_exit_2(capsys):
    assert gear_hil.main(["feed", "--interface", "socketcand", "--ticks", "1"]) == 2
    assert "--port" in capsys.readouterr().err
    assert gear_hil.main(["feed", "--inject", "bogus@1", "--port", "1"]) == 2

"""--summary's energy terms are integrated alongside the run (issue 18): they
agree with an independent quadrature of the run's own trajectory to 1e-9
relative, and the test's reference is shown to be good to 1e-11 first.

The run writes a row at every RK4 step (--dt = --output-dt); the test
integrates the terms from those rows alone (composite Boole, 6th order, on
Table 1; with a clearance, composite Gregory on the stretches between the
mesh's piece changes, and in a step with a change each side by the
polynomial through the nearest six rows of its own side, the change itself
located on the polynomial of the clearance variable through the rows before
it). The reference's error is measured, not assumed: Boole at h against
Boole at 2h (Table 1); degree 5 against degree 6 (backlash). A reference
that interpolates the clearance variable across the step instead (a cubic
Hermite with the rates at both ends) is off by 1.7e-8 for the contact-only
mesh damping: the damping force jumps at contact, so the clearance variable
has a kink in its second derivative there, which the cubic smears."""
import os
import re
import subprocess
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.dirname(HERE))

import plot  # noqa: E402

GEARC = os.environ.get("GEARC_EXE") or plot.default_gearc()
TOL = 1e-9       # issue 18's target
REF_TOL = 1e-11  # what the reference itself must be good to

def run_summary(params, extra, tmp_path):
    out = tmp_path / "steps.csv"
    p = subprocess.run([GEARC, "--batch", params, "--summary", "-o", str(out)] + extra,
                       capture_output=True, text=True, check=True)
    if "integrated alongside the run" not in p.stderr:
        pytest.skip("gearc without src/analysis's one-pass balance")
    (tmp_path / "stderr.txt").write_text(p.stderr)
    num = r"([-+0-9.e]+)"
    terms = {}
    m = re.search(r"work of Tin %s J, of Tout %s J" % (num, num), p.stderr)
    terms["w_tin"], terms["w_tout"] = float(m.group(1)), float(m.group(2))
    m = re.search(r"input shaft qc %s J, output shaft qc %s J, mesh qmb %s J" % (num, num, num),
                  p.stderr)
    terms["d_qc1"], terms["d_qc2"], terms["d_qmb"] = map(float, m.groups())
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    return terms, data


def assert_csv_as_without_summary(params, extra, tmp_path):
    # the CSV of the last run_summary, bit for bit that of the same run
    # without --summary
    plain = tmp_path / "plain.csv"
    subprocess.run([GEARC, "--batch", str(params), "-o", str(plain)] + extra, check=True)
    assert plain.read_bytes() == (tmp_path / "steps.csv").read_bytes()


def boole(f, h):
    """Composite Boole on len(f) - 1 intervals (a multiple of 4)."""
    n = len(f) - 1
    assert n % 4 == 0 and n > 0
    w = np.zeros(n + 1)
    w[0::4] = 14.0
    w[1::4] = 32.0
    w[2::4] = 12.0
    w[3::4] = 32.0
    w[0] = w[-1] = 7.0
    return 2.0 * h / 45.0 * np.dot(w, f)


# Gregory's end-correction coefficients (composite trapezoid + differences)
GREGORY = [1 / 12, 1 / 24, 19 / 720, 3 / 160, 863 / 60480, 275 / 24192]


def gregory(f, h):
    """Composite trapezoid on the samples f with Gregory's end corrections
    (differences up to the 6th, fewer on short stretches)."""
    n = len(f) - 1
    if n <= 0:
        return 0.0
    total = f.sum() - 0.5 * (f[0] + f[-1])
    for k in range(1, min(6, n // 2) + 1):
        fwd = np.diff(f[:k + 1], k)[0]
        bwd = np.diff(f[-(k + 1):], k)[0]
        total -= GREGORY[k - 1] * (bwd + (fwd if k % 2 == 0 else -fwd))
    return h * total


def param(path, key):
    for line in open(path):
        line = line.split("#")[0]
        if "=" in line and line.split("=")[0].strip() == key:
            return float(line.split("=")[1])
    raise KeyError(key)


def rel(a, b):
    return abs(a - b) / abs(b)


def check(terms, ref, case):
    for k, v in ref.items():
        print(case, k, terms[k], v, "%.3g" % rel(terms[k], v))
    for k, v in ref.items():
        assert rel(terms[k], v) < TOL, (case, k, terms[k], v, rel(terms[k], v))


def table1_reference(params, x, h):
    """Composite Boole on the rows of a run with a row a step (spacing h):
    each term, its own error |B(h) - B(2h)| / 63 asserted below REF_TOL."""
    qc, qmb, rp, rg = (param(params, k) for k in ("qc", "qmb", "rp", "rg"))
    tin = param(params, "Tin")
    w1, w2, w3, w4 = x[:, 5], x[:, 6], x[:, 7], x[:, 8]
    assert (len(x) - 1) % 8 == 0
    f = {"w_tin": tin * w1, "d_qc1": qc * (w1 - w2) ** 2, "d_qc2": qc * (w3 - w4) ** 2,
         "d_qmb": qmb * (rp * w2 - rg * w3) ** 2}
    return boole_reference(f, h)


def boole_reference(f, h):
    """Composite Boole of each integrand f[k] on rows spaced h, its own
    error |B(h) - B(2h)| / 63 asserted below REF_TOL."""
    ref = {}
    for k, v in f.items():
        b1, b2 = boole(v, h), boole(v[::2], 2 * h)
        # Boole's error at h is (b2 - b1) / 63 (6th order): the reference's own
        assert abs(b2 - b1) / 63.0 < REF_TOL * abs(b1), (k, b1, b2)
        ref[k] = b1
    return ref


def test_table1_terms_match_quadrature_of_the_run(tmp_path):
    params = os.path.join(ROOT, "examples", "table1.params")
    h = 1e-6
    terms, x = run_summary(params, ["--dt", str(h), "--output-dt", str(h)], tmp_path)
    check(terms, table1_reference(params, x, h), "table1")
    # the work of a constant torque is Tin times the angle turned
    tin = param(params, "Tin")
    assert rel(terms["w_tin"], tin * (x[-1, 1] - x[0, 1])) < 1e-14


def test_exact_solver_terms_in_one_pass(tmp_path):
    # --solver exact: the terms in closed form from the run's own points
    # (the Lyapunov equation of the vibration block), exact between them:
    # at a step of 1e-6 s against Boole on its rows, and at its default
    # step (output_dt = 1e-4 s, where the mesh mode turns 1.8 rad a step
    # and no point rule could hold) against the same reference: both runs
    # are samples of the one exact solution
    params = os.path.join(ROOT, "examples", "table1.params")
    h = 1e-6
    fine = ["--solver", "exact", "--dt", str(h), "--output-dt", str(h)]
    terms, x = run_summary(params, fine, tmp_path)
    ref = table1_reference(params, x, h)
    check(terms, ref, "exact, h = 1e-6")
    coarse, xc = run_summary(params, ["--solver", "exact"], tmp_path)
    check(coarse, ref, "exact, default step")
    tin = param(params, "Tin")
    assert rel(coarse["w_tin"], tin * (xc[-1, 1] - xc[0, 1])) < 1e-14
    # one pass: its own steps, and the CSV bit for bit that of the run
    # without --summary
    p = subprocess.run([GEARC, "--batch", params, "--solver", "exact", "--summary", "-o",
                        str(tmp_path / "a.csv")], capture_output=True, text=True, check=True)
    assert "exact, 500 steps: integrated alongside the run" in p.stderr, p.stderr
    subprocess.run([GEARC, "--batch", params, "--solver", "exact", "-o",
                    str(tmp_path / "b.csv")], check=True)
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()


def test_exact_solver_undamped_keeps_the_second_pass(tmp_path):
    # no damping at all: the Lyapunov equation has no solution (undamped
    # modes); the summary says it takes the second RK4 pass
    params = os.path.join(ROOT, "examples", "table1.params")
    p = subprocess.run([GEARC, "--batch", params, "--solver", "exact", "--summary",
                        "--set", "qc=0", "--set", "qmb=0", "-o", str(tmp_path / "u.csv")],
                       capture_output=True, text=True, check=True)
    assert "a second pass" in p.stderr, p.stderr


def test_table1_stagewise_core_gives_the_same_terms(tmp_path):
    # the propagator's terms and the stage-wise core's: the same rule on the
    # same trajectory (1e-15 apart), so the same numbers to rounding
    params = os.path.join(ROOT, "examples", "table1.params")
    fast, _ = run_summary(params, [], tmp_path)
    core, _ = run_summary(params, ["--solver", "rk4-stagewise"], tmp_path)
    for k in fast:
        assert fast[k] == core[k] or rel(fast[k], core[k]) < 1e-12, (k, fast[k], core[k])


def side_poly(f, k, side, deg):
    """The polynomial (in s = (t - t_k) / h) through deg + 1 rows of one
    side of the step k..k+1: rows k-deg..k (left) or k+1..k+1+deg (right)."""
    if side == "left":
        s = np.arange(-deg, 1.0)
        y = f[k - deg:k + 1]
    else:
        s = np.arange(1.0, deg + 2.0)
        y = f[k + 1:k + 2 + deg]
    return np.polynomial.polynomial.Polynomial.fit(s, y, deg, domain=[-1, 1],
                                                   window=[-1, 1])


def piecewise_integral(f, dl, b, h, contact_only, deg):
    """Integral of the samples f (one a step) over the run, split where the
    mesh changes piece (clearance variable dl = d - e(phi): drive dl >= 0,
    dead zone, back flank dl <= -b): stretches of one piece by composite
    Gregory; a step whose ends lie in different pieces: the changes located
    on the polynomial of degree deg through the rows before it (dl is smooth
    up to the change), each side's part from the polynomial through the
    rows of its own side, 10-point Gauss-Legendre. contact_only: the dead
    zone counts 0."""
    piece = np.where(dl >= 0.0, 1, np.where(dl <= -b, 2, 0))
    n = len(f)
    total = 0.0
    k = 0
    xg, wg = np.polynomial.legendre.leggauss(10)
    while k < n - 1:
        if piece[k + 1] == piece[k]:
            j = k
            while j < n - 1 and piece[j + 1] == piece[k]:
                j += 1
            if piece[k] != 0 or not contact_only:
                total += gregory(f[k:j + 1], h)
            k = j
            continue
        assert deg <= k and k + 1 + deg < n, "a piece change too near the ends"
        lval = side_poly(dl, k, "left", deg)
        pts = [0.0, 1.0]
        for level in (0.0, -b):
            for r in (lval - level).roots():
                if abs(r.imag) < 1e-9 and 0.0 < r.real < 1.0:
                    pts.append(r.real)
        pts.sort()
        left, right = side_poly(f, k, "left", deg), side_poly(f, k, "right", deg)
        for a, c in zip(pts[:-1], pts[1:]):
            mid = lval(0.5 * (a + c))
            p_mid = 1 if mid >= 0.0 else (2 if mid <= -b else 0)
            if contact_only and p_mid == 0:
                continue
            poly = left if p_mid == piece[k] else right
            sg = 0.5 * (c - a) * xg + 0.5 * (a + c)
            total += 0.5 * (c - a) * h * np.dot(wg, poly(sg))
        k += 1
    return total


@pytest.mark.parametrize("damping", ["contact", "always", "relative", "relative-contact",
                                     "contact-sine", "always-arkode", "contact-arkode"])
def test_backlash_terms_match_quadrature_of_the_run(tmp_path, damping):
    # examples/backlash_ks.params rattles: a transmission error 1.5 um
    # cos(zp theta2) against a 10 um clearance; the mesh damped in contact
    # only (backlash_damping = contact: the integrand jumps at each change)
    # or throughout (Kahraman & Singh); relative: the damping force on
    # d' - e' (mesh_damping = relative), whose dissipation term is still
    # qmb d'^2 (the force less the force at d' = 0; e' q_mb d' goes to the
    # elastic work)
    params = os.path.join(ROOT, "examples", "backlash_ks.params")
    h = 1e-6
    extra = ["--dt", str(h), "--output-dt", str(h), "--t-end", "0.01"]
    if damping.startswith("relative"):
        extra += ["--set", "mesh_damping=relative"]
    if damping.endswith("arkode"):
        # ARKode's stages, its steps those of the rows (each a stop). With
        # contact-only damping the integrand jumps at every contact change:
        # ARKode stops there (root finding on the mesh's indicators, the
        # piece frozen between, src/offline/gear_arkode_events.c), so no
        # step straddles one (measured: d_qmb 1.3e-13; 1.27e-8 before, when
        # ARKode stepped across the changes)
        if not have_arkode():
            pytest.skip("gearc without SUNDIALS")
        extra += ["--solver", "arkode"]
    if "contact" in damping:
        extra += ["--set", "backlash_damping=contact"]
    sine, run_params = None, params
    if damping.endswith("sine"):
        # a time-varying motor torque on the nonlinear mesh: the works as
        # Tin(t) w1 on the points
        sine = (param(params, "Tin"), 0.2 * param(params, "Tin"), 400.0)
        lines = [ln for ln in open(params) if not re.match(r"\s*Tin\s*=", ln)]
        p2 = tmp_path / "sine.params"
        p2.write_text("".join(lines) + "Tin_profile = sine %r %r %r\n" % sine)
        run_params = str(p2)
    terms, x = run_summary(run_params, extra, tmp_path)
    qc, qmb, rp, rg, b, zp = (param(params, k)
                              for k in ("qc", "qmb", "rp", "rg", "backlash", "zp"))
    c1 = 1.5e-6  # ste = 1.5e-6 0
    tin, tout = param(params, "Tin"), param(params, "Tout")
    th2, w1, w2, w3, w4, d = x[:, 2], x[:, 5], x[:, 6], x[:, 7], x[:, 8], x[:, 9]
    if sine is not None:
        tin = sine[0] + sine[1] * np.sin(2 * np.pi * sine[2] * x[:, 0])
    vd = rp * w2 - rg * w3
    dl = d - c1 * np.cos(zp * th2)
    contact = (dl >= 0.0) | (dl <= -b)
    assert 0.05 < contact.mean() < 0.95, "no rattling: not a test"
    assert np.count_nonzero(np.diff(contact)) >= 20
    f = {"w_tin": (tin * w1, False), "w_tout": (-tout * w4, False),
         "d_qc1": (qc * (w1 - w2) ** 2, False), "d_qc2": (qc * (w3 - w4) ** 2, False),
         "d_qmb": (qmb * vd ** 2, "contact" in damping)}
    ref = {}
    for k, (v, only) in f.items():
        r5 = piecewise_integral(v, dl, b, h, only, 5)
        r6 = piecewise_integral(v, dl, b, h, only, 6)
        assert rel(r5, r6) < REF_TOL, (k, r5, r6, rel(r5, r6))
        ref[k] = r6
    check(terms, ref, "backlash " + damping)


def pwl(points, t):
    ts, vs = points[0::2], points[1::2]
    return np.interp(t, ts, vs)


def boole_stretch(f, h):
    """Composite Boole on the first 4m intervals, the last r < 4 by the
    polynomial of degree 6 through the last seven samples (Gauss-Legendre):
    a rule independent of Gregory's."""
    n = len(f) - 1
    m = n - n % 4
    total = boole(f[:m + 1], h) if m > 0 else 0.0
    r = n - m
    if r > 0:
        s = np.arange(-6.0, 1.0)
        poly = np.polynomial.polynomial.Polynomial.fit(s, f[-7:], 6, domain=[-1, 1],
                                                       window=[-1, 1])
        xg, wg = np.polynomial.legendre.leggauss(10)
        sg = 0.5 * r * xg - 0.5 * r
        total += 0.5 * r * h * np.dot(wg, poly(sg))
    return total


def corner_integral(f, t, corners, h, deg, stretch=gregory):
    """Integral of the samples f (a row a step at times t) split at the
    profiles' corners: stretches between them by the rule stretch; a step
    with a corner inside, each side by the polynomial through deg + 1 rows
    of its own side (10-point Gauss-Legendre)."""
    cuts = []  # (row index, fraction of the step) of each corner
    for c in corners:
        k = int(np.floor(c / h + 1e-9))
        s = c / h - k
        cuts.append((k, 0.0 if abs(s) < 1e-6 else s))
    xg, wg = np.polynomial.legendre.leggauss(10)
    total, start = 0.0, 0
    for k, s in sorted(cuts):
        if s == 0.0:  # a corner on a row: the stretch ends there
            total += stretch(f[start:k + 1], h)
            start = k
            continue
        total += stretch(f[start:k + 1], h)
        left, right = side_poly(f, k, "left", deg), side_poly(f, k, "right", deg)
        for a, b, poly in ((0.0, s, left), (s, 1.0, right)):
            sg = 0.5 * (b - a) * xg + 0.5 * (a + b)
            total += 0.5 * (b - a) * h * np.dot(wg, poly(sg))
        start = k + 1
    return total + stretch(f[start:], h)


PROFILES = {
    # ramps with a corner on a step and one inside a step
    "pwl": ("pwl 0 0 0.003 35 0.0070005 20 0.0120003 20", "const 0"),
    # a sine motor torque against a ramped load (one corner inside a step)
    "sine": ("sine 20 10 300", "pwl 0 0 0.0060007 6"),
}


@pytest.mark.parametrize("solver", ["rk4", "rk4-stagewise", "exact"])
@pytest.mark.parametrize("case", sorted(PROFILES))
def test_profile_terms_match_quadrature_of_the_run(tmp_path, case, solver):
    # time-varying torques (issue 18): on the run's own points (the
    # propagator's, or the stage-wise core's; the CSV bit for bit that of
    # the run without --summary), the works by Gregory's rule on T(t) w,
    # the stretches broken at the profiles' corners, a step with a corner
    # inside by the stage quadrature
    tin_p, tout_p = PROFILES[case]
    base = os.path.join(ROOT, "examples", "table1.params")
    lines = [ln for ln in open(base) if not re.match(r"\s*(Tin|Tout)\s*=", ln)]
    params = tmp_path / "profile.params"
    params.write_text("".join(lines) + "Tin_profile = %s\nTout_profile = %s\n" % (tin_p, tout_p))
    h = 1e-6
    extra = ["--dt", str(h), "--output-dt", str(h), "--t-end", "0.02", "--solver", solver]
    terms, x = run_summary(str(params), extra, tmp_path)
    assert_csv_as_without_summary(params, extra, tmp_path)
    qc, qmb, rp, rg = (param(base, k) for k in ("qc", "qmb", "rp", "rg"))
    t, w1, w2, w3, w4 = x[:, 0], x[:, 5], x[:, 6], x[:, 7], x[:, 8]

    def torque(spec):
        kind, *v = spec.split()
        v = [float(a) for a in v]
        if kind == "const":
            return np.full_like(t, v[0]), []
        if kind == "sine":
            return v[0] + v[1] * np.sin(2 * np.pi * v[2] * t), []
        return pwl(v, t), [c for c in v[0::2] if 0.0 < c < t[-1]]

    tin, c_in = torque(tin_p)
    tout, c_out = torque(tout_p)
    corners = sorted(set(c_in + c_out))
    f = {"w_tin": tin * w1, "w_tout": -tout * w4, "d_qc1": qc * (w1 - w2) ** 2,
         "d_qc2": qc * (w3 - w4) ** 2, "d_qmb": qmb * (rp * w2 - rg * w3) ** 2}
    ref = {}
    for k, v in f.items():
        if not np.any(v):
            continue
        # the reference's error: degree 5 against 6 at the corner steps,
        # Gregory against Boole on the stretches
        r5 = corner_integral(v, t, corners, h, 5)
        r6 = corner_integral(v, t, corners, h, 6)
        rb = corner_integral(v, t, corners, h, 6, boole_stretch)
        assert rel(r5, r6) < REF_TOL, (k, r5, r6)
        assert rel(rb, r6) < REF_TOL, (k, rb, r6)
        ref[k] = rb
    check(terms, ref, "profile %s %s" % (case, solver))
    if solver == "exact":
        # the exact solver at its default step, the corners inside steps
        # (which it splits): pwl: output_dt = 1e-4 s, and with ramps its
        # points are samples of the one exact solution, so the same
        # reference holds; sine: the automatic step output_dt / 7, where
        # the quadratic through each step's three torque samples is within
        # 2e-11 of the sine (gear_discrete.h: 4.7e-8 normalised at 1e-4 s,
        # 4th order), so its trajectory is the fine run's to that, and the
        # reference holds again; the CSV again that of the plain run
        coarse = ["--t-end", "0.02", "--solver", "exact"]
        terms_c, _ = run_summary(str(params), coarse, tmp_path)
        err = open(tmp_path / "stderr.txt").read()
        assert "step by step in closed form" in err
        check(terms_c, ref, "profile %s exact, default step" % case)
        # and the balance of the run's own trajectory closes (the terms
        # and the energies at its end points: 2e-16 pwl, 5e-15 sine)
        resid = float(re.search(r"= ([-+0-9.e]+) of the input work", err).group(1))
        print("profile %s exact, default step: residual %.3g of the input work" % (case, resid))
        assert resid < 1e-12
        assert_csv_as_without_summary(params, coarse, tmp_path)


def have_arkode():
    p = subprocess.run([GEARC, "--help"], capture_output=True, text=True)
    return "arkode" in p.stdout + p.stderr and subprocess.run(
        [GEARC, "--batch", os.path.join(ROOT, "examples", "table1.params"), "--solver",
         "arkode", "--t-end", "1e-3", "--output-dt", "1e-3"], capture_output=True).returncode == 0


def test_arkode_terms_in_one_pass(tmp_path):
    # --solver arkode: the terms at ARKode's own stages of each accepted
    # step, with the method's weights (src/offline/gear_arkode_energy.c):
    # (1) rows every 1e-6 s (each an ARKode stop, so its steps are those
    # rows' intervals) against Boole on the rows, its own error asserted
    # first; (2) at the default rows (1e-4 s; ARKode's own long steps) and
    # --rtol 1e-12, where its trajectory is the exact solution's to 1e-12,
    # against the exact solver's closed form (shown above to be 5e-13 from
    # Boole on its rows); at the default rtol 1e-8 the terms move with the
    # run's own error (d_qmb 7.8e-9 from the exact solution; 2.2e-10 at
    # 1e-10), as its states do; (3) the CSV bit for bit that of the run
    # without --summary (the driver takes one step an Evolve call then)
    if not have_arkode():
        pytest.skip("gearc without SUNDIALS")
    params = os.path.join(ROOT, "examples", "table1.params")
    h = 1e-6
    fine = ["--solver", "arkode", "--dt", str(h), "--output-dt", str(h), "--t-end", "0.02"]
    terms, x = run_summary(params, fine, tmp_path)
    assert "arkode, " in open(tmp_path / "stderr.txt").read()
    check(terms, table1_reference(params, x, h), "arkode, rows at 1e-6 s")
    tight, _ = run_summary(params, ["--solver", "arkode", "--rtol", "1e-12"], tmp_path)
    exact, _ = run_summary(params, ["--solver", "exact"], tmp_path)
    exact = {k: v for k, v in exact.items() if v != 0.0}  # Tout = 0
    check(tight, exact, "arkode --rtol 1e-12, default rows, against exact")
    terms_d, _ = run_summary(params, ["--solver", "arkode"], tmp_path)
    for k in exact:
        print("arkode, default rtol, against exact", k, "%.3g" % rel(terms_d[k], exact[k]))
    assert_csv_as_without_summary(params, ["--solver", "arkode"], tmp_path)


@pytest.mark.parametrize("solver", ["arkode-implicit", "arkode-rk4"])
def test_other_arkode_solvers_keep_the_second_pass(tmp_path, solver):
    if not have_arkode():
        pytest.skip("gearc without SUNDIALS")
    params = os.path.join(ROOT, "examples", "table1.params")
    p = subprocess.run([GEARC, "--batch", params, "--solver", solver, "--summary", "--t-end",
                        "0.005", "-o", str(tmp_path / "o.csv")],
                       capture_output=True, text=True, check=True)
    assert "a second pass" in p.stderr, p.stderr


def test_exact_sine_above_the_modes(tmp_path):
    # a 3 kHz motor torque, above the model's modes (issue 18): --solver
    # exact's terms at a step of 1e-6 s against Boole on its rows (a row a
    # step), the reference's own error |B(h) - B(2h)| / 63 asserted first;
    # the CSV bit for bit that of the run without --summary
    base = os.path.join(ROOT, "examples", "table1.params")
    lines = [ln for ln in open(base) if not re.match(r"\s*Tin\s*=", ln)]
    params = tmp_path / "sine3k.params"
    sine = (20.0, 10.0, 3000.0)
    params.write_text("".join(lines) + "Tin_profile = sine %r %r %r\n" % sine)
    h = 1e-6
    extra = ["--dt", str(h), "--output-dt", str(h), "--t-end", "0.02", "--solver", "exact"]
    terms, x = run_summary(str(params), extra, tmp_path)
    assert_csv_as_without_summary(params, extra, tmp_path)
    qc, qmb, rp, rg = (param(base, k) for k in ("qc", "qmb", "rp", "rg"))
    t, w1, w2, w3, w4 = x[:, 0], x[:, 5], x[:, 6], x[:, 7], x[:, 8]
    assert (len(x) - 1) % 8 == 0
    tin = sine[0] + sine[1] * np.sin(2 * np.pi * sine[2] * t)
    f = {"w_tin": tin * w1, "d_qc1": qc * (w1 - w2) ** 2, "d_qc2": qc * (w3 - w4) ** 2,
         "d_qmb": qmb * (rp * w2 - rg * w3) ** 2}
    check(terms, boole_reference(f, h), "exact, sine 3 kHz, h = 1e-6")

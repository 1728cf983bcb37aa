/*
 * test_fast.c - the linear model's fast paths (gear_discrete.h), double core.
 *
 * x' = A x + B u (relative coordinates, u = Tin, Tout, 1). Checked against:
 *  - the stage-wise RK4 (gear_rk4): the propagator is the same method, so
 *    the two agree to round-off: normalised error <= 1e-13 (the reference
 *    README's measure: per state column theta1..4, omega1..4, max |x - ref|
 *    over max |ref|, the largest of 8) on the grids of tests/data;
 *  - the exact solutions tests/data/{seed,start_reverse}.csv: the exact
 *    stepper at dt = output_dt = 1e-4 s, <= 1e-11;
 *  - scipy.linalg.expm (tests/core/data, gen_discrete.py): Phi entrywise
 *    relative <= 1e-12, the Gammas against the 80-bit check values <= 1e-12;
 *  - invariants: the semigroup property e^{2hA} = (e^{hA})^2, stability of
 *    Phi at any step, RK4's limit, 4th order of the sine hold;
 *  - gearc end to end: --solver exact / rk4 / rk4-stagewise, --check,
 *    --export-discrete (the header compiles and holds the same numbers).
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "gear/gear.h"
#include "gear/gear_discrete.h"
#include "test_util.h"

typedef enum run_kind { RUN_STAGEWISE, RUN_PROPAGATOR, RUN_EXACT } run_kind;

static gear_params P;

static void setup(void)
{
    gear_params_table1(&P);
}

/* Rows of absolute angles and rates (theta1..4, omega1..4). */
typedef struct rows {
    size_t n;
    double x[REF_MAX_ROWS][8];
} rows;

/* Simulate from rest with the given profiles: `n` rows, per_row steps of
 * h between rows. */
static void simulate(run_kind kind, const gear_profile *tin,
                     const gear_profile *tout, double h, unsigned per_row,
                     size_t n, rows *out)
{
    static gear_model m;
    static gear_rk4 rk;
    static gear_discrete ds;
    gear_state s;
    size_t k;
    unsigned i;
    int j;
    ck_assert_int_eq(gear_model_init(&m, &P), GEAR_OK);
    ck_assert_int_eq(gear_model_set_profiles(&m, tin, tout), GEAR_OK);
    ck_assert_int_eq(gear_state_init(&s, &m, GEAR_START_REST, 0.0, 0.0, 0.0),
                     GEAR_OK);
    if (kind == RUN_STAGEWISE) {
        ck_assert_int_eq(gear_rk4_init(&rk, &m, &s, h, 0.0), GEAR_OK);
    } else {
        ck_assert_int_eq(gear_discrete_init(&ds, &m, &s, h, 0.0,
                                            kind == RUN_EXACT
                                                ? GEAR_DISCRETE_EXACT
                                                : GEAR_DISCRETE_RK4),
                         GEAR_OK);
    }
    out->n = n;
    for (k = 0; k < n; ++k) {
        double th[4], om[4];
        if (k > 0) {
            for (i = 0; i < per_row; ++i) {
                if (kind == RUN_STAGEWISE) {
                    gear_rk4_step(&rk);
                } else {
                    gear_discrete_step(&ds);
                }
            }
        }
        gear_state_absolute(kind == RUN_STAGEWISE ? &rk.s : &ds.s, &m, th, om);
        for (j = 0; j < 4; ++j) {
            out->x[k][j] = th[j];
            out->x[k][4 + j] = om[j];
        }
    }
    if (kind != RUN_STAGEWISE) {
        ck_assert_int_eq((int)ds.n, (int)((n - 1) * per_row));
    }
}

/* The reference README's normalised error of a against ref. */
static double norm_err(const double (*a)[8], const double (*ref)[8], size_t n)
{
    double err[8] = {0}, mx[8] = {0}, worst = 0.0;
    size_t k;
    int j;
    for (k = 0; k < n; ++k) {
        for (j = 0; j < 8; ++j) {
            err[j] = fmax(err[j], fabs(a[k][j] - ref[k][j]));
            mx[j] = fmax(mx[j], fabs(ref[k][j]));
        }
    }
    for (j = 0; j < 8; ++j) {
        worst = fmax(worst, err[j] / mx[j]);
    }
    return worst;
}

static void load_ref(const char *name, ref_table *r, gear_profile *tin,
                     gear_profile *tout)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s.csv", GEAR_TEST_DATA, name);
    ck_assert_int_eq(ref_load(r, path), 0);
    if (strcmp(name, "seed") == 0) {
        ref_profiles_seed(tin, tout);
    } else {
        ref_profiles_start_reverse(tin, tout);
    }
}

static unsigned auto_per_row(void)
{
    gear_model m;
    gear_model_init(&m, &P);
    return (unsigned)lround(1e-4 / gear_auto_step(&m, 1e-4));
}

/* Propagator against stage-wise RK4 on a reference grid. */
static double prop_vs_stagewise(const char *name, unsigned per_row)
{
    static ref_table r;
    static rows a, b;
    gear_profile tin, tout;
    load_ref(name, &r, &tin, &tout);
    simulate(RUN_STAGEWISE, &tin, &tout, 1e-4 / per_row, per_row, r.n, &a);
    simulate(RUN_PROPAGATOR, &tin, &tout, 1e-4 / per_row, per_row, r.n, &b);
    {
        const double e =
            norm_err((const double(*)[8])b.x, (const double(*)[8])a.x, r.n);
        fprintf(stderr, "%s, h = 1e-4/%u: propagator vs stage-wise %.3g\n",
                name, per_row, e);
        return e;
    }
}

START_TEST(propagator_matches_stagewise_seed)
{
    const double e = prop_vs_stagewise("seed", auto_per_row());
    ck_assert_msg(e <= 1e-13, "seed: propagator vs stage-wise %g", e);
}
END_TEST

START_TEST(propagator_matches_stagewise_start_reverse)
{
    /* The automatic step, then 1e-4/7: no corner on a step boundary, so
     * both forms split their steps at the corners. */
    double e = prop_vs_stagewise("start_reverse", auto_per_row());
    ck_assert_msg(e <= 1e-13, "start_reverse: propagator vs stage-wise %g", e);
    e = prop_vs_stagewise("start_reverse", 7);
    ck_assert_msg(e <= 1e-13, "start_reverse h=1e-4/7: %g", e);
}
END_TEST

static double exact_vs_reference(const char *name)
{
    static ref_table r;
    static rows a;
    gear_profile tin, tout;
    load_ref(name, &r, &tin, &tout);
    simulate(RUN_EXACT, &tin, &tout, 1e-4, 1, r.n, &a);
    {
        const double e =
            norm_err((const double(*)[8])a.x, (const double(*)[8])r.x, r.n);
        fprintf(stderr, "%s: exact at 1e-4 s vs reference %.3g\n", name, e);
        return e;
    }
}

START_TEST(exact_matches_seed_reference)
{
    const double e = exact_vs_reference("seed");
    ck_assert_msg(e <= 1e-11, "seed: exact at 1e-4 s: %g", e);
}
END_TEST

START_TEST(exact_matches_start_reverse_reference)
{
    const double e = exact_vs_reference("start_reverse");
    ck_assert_msg(e <= 1e-11, "start_reverse: exact at 1e-4 s: %g", e);
}
END_TEST

/* Corners off the step grid (1.23, 4.56, 16.1 ms): the steps that hold one
 * split there; the result matches the exact stepper at 1e-5 s, whose grid
 * holds every corner. */
START_TEST(exact_splits_at_corners)
{
    static const gear_time ti[] = {0.0, 0.00123, 0.0161, 0.0165};
    static const gear_real vi[] = {0.0, 35.0, 35.0, -20.0};
    static const gear_time to[] = {0.00456, 0.0051};
    static const gear_real vo[] = {0.0, 12.0};
    static gear_real si[4], so[2];
    static rows a, b;
    gear_profile tin, tout;
    double e;
    gear_profile_pwl(&tin, ti, vi, si, 4);
    gear_profile_pwl(&tout, to, vo, so, 2);
    simulate(RUN_EXACT, &tin, &tout, 1e-4, 1, 301, &a);
    simulate(RUN_EXACT, &tin, &tout, 1e-5, 10, 301, &b);
    e = norm_err((const double(*)[8])a.x, (const double(*)[8])b.x, 301);
    fprintf(stderr, "corners inside steps: exact 1e-4 (split) vs 1e-5 %.3g\n",
            e);
    ck_assert_msg(e <= 1e-11, "split corners: %g", e);
}
END_TEST

/* ------------------------------------------------------------ matrices */

typedef struct ref_entry {
    char name[16];
    double h;
    int i, j;
    double v;
} ref_entry;

static ref_entry REF[800];
static size_t N_REF;

static void load_matrix_data(void)
{
    char path[512], line[256];
    FILE *f;
    snprintf(path, sizeof path, "%s/discrete_table1.txt", GEAR_FAST_DATA);
    f = fopen(path, "r");
    ck_assert_ptr_nonnull(f);
    N_REF = 0;
    while (N_REF < sizeof REF / sizeof REF[0] && fgets(line, sizeof line, f)) {
        ref_entry *e = &REF[N_REF];
        if (line[0] != '#' && sscanf(line, "%15s %lf %d %d %lf", e->name, &e->h,
                                     &e->i, &e->j, &e->v) == 5) {
            ++N_REF;
        }
    }
    fclose(f);
    /* per step: Phi, R (64 each), 3 Gammas (24 each), and the 80-bit Phi
     * and Gammas */
    ck_assert_int_eq((int)N_REF, 2 * (64 + 72 + 64 + 64 + 72));
}

/* Largest entrywise relative error of one named matrix at step h over its
 * first used_cols columns (a zero reference entry must come out exactly
 * zero). */
static double entry_error_cols(const char *name, double h, const double *m,
                               int cols, double diag, int used_cols)
{
    double worst = 0.0;
    size_t k;
    int seen = 0;
    for (k = 0; k < N_REF; ++k) {
        const ref_entry *e = &REF[k];
        double v;
        if (strcmp(e->name, name) != 0 || fabs(e->h - h) > 1e-9 * h) {
            continue;
        }
        ++seen;
        if (e->j >= used_cols) {
            continue;
        }
        v = m[e->i * cols + e->j] + (e->i == e->j ? diag : 0.0);
        if (e->v == 0.0) {
            ck_assert_msg(v == 0.0, "%s[%d][%d] = %g, expected 0", name, e->i,
                          e->j, v);
        } else {
            worst = fmax(worst, fabs(v - e->v) / fabs(e->v));
        }
    }
    ck_assert_int_eq(seen, 8 * cols);
    return worst;
}

static double entry_error(const char *name, double h, const double *m, int cols,
                          double diag)
{
    return entry_error_cols(name, h, m, cols, diag, cols);
}

START_TEST(phi_matches_scipy)
{
    static const double steps[] = {1e-4, 1e-3};
    size_t k;
    load_matrix_data();
    for (k = 0; k < 2; ++k) {
        gear_discrete_matrices m, r;
        double e;
        ck_assert_int_eq(gear_discrete_matrices_compute(&m, &P, steps[k],
                                                        GEAR_DISCRETE_EXACT),
                         GEAR_OK);
        e = entry_error("Phi", steps[k], &m.Fm[0][0], 8, 1.0);
        fprintf(stderr, "h = %g: Phi vs scipy entrywise %.3g\n", steps[k], e);
        ck_assert_msg(e <= 1e-12, "h %g: Phi vs scipy %g", steps[k], e);
        /* The ramp and curvature terms of the constant input (column 3) are
         * never used (it has none); Gamma2's has a cancellation. */
        e = fmax(entry_error("Gamma0_ld", steps[k], &m.G0[0][0], 3, 0.0),
                 fmax(entry_error_cols("Gamma1_ld", steps[k], &m.G1[0][0], 3,
                                       0.0, 2),
                      entry_error_cols("Gamma2_ld", steps[k], &m.G2[0][0], 3,
                                       0.0, 2)));
        ck_assert_msg(e <= 1e-12, "h %g: Gammas vs 80-bit %g", steps[k], e);
        e = fmax(entry_error("Gamma0", steps[k], &m.G0[0][0], 3, 0.0),
                 fmax(entry_error("Gamma1", steps[k], &m.G1[0][0], 3, 0.0),
                      entry_error("Gamma2", steps[k], &m.G2[0][0], 3, 0.0)));
        ck_assert_msg(e <= 1e-11, "h %g: Gammas vs scipy %g", steps[k], e);
        ck_assert_int_eq(
            gear_discrete_matrices_compute(&r, &P, steps[k], GEAR_DISCRETE_RK4),
            GEAR_OK);
        e = entry_error("R", steps[k], &r.Fm[0][0], 8, 1.0);
        ck_assert_msg(e <= 1e-12, "h %g: R vs numpy %g", steps[k], e);
    }
}
END_TEST

/* Relative difference of two matrices, by the largest entry of b. */
static double mat_diff(const double *a, const double *b, int n)
{
    double d = 0.0, mx = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        d = fmax(d, fabs(a[i] - b[i]));
        mx = fmax(mx, fabs(b[i]));
    }
    return d / mx;
}

START_TEST(exact_semigroup_and_stability)
{
    gear_discrete_matrices m1, m2;
    double sq[8][8], phi[8][8], e;
    int i, j, k;
    ck_assert_int_eq(
        gear_discrete_matrices_compute(&m1, &P, 1e-4, GEAR_DISCRETE_EXACT),
        GEAR_OK);
    ck_assert_int_eq(
        gear_discrete_matrices_compute(&m2, &P, 2e-4, GEAR_DISCRETE_EXACT),
        GEAR_OK);
    for (i = 0; i < 8; ++i) {
        for (j = 0; j < 8; ++j) {
            phi[i][j] = m1.Fm[i][j] + (i == j);
        }
    }
    for (i = 0; i < 8; ++i) {
        for (j = 0; j < 8; ++j) {
            double s = 0.0;
            for (k = 0; k < 8; ++k) {
                s += phi[i][k] * phi[k][j];
            }
            sq[i][j] = s - (i == j);
        }
    }
    e = mat_diff(&sq[0][0], &m2.Fm[0][0], 64);
    ck_assert_msg(e <= 1e-13, "e^{2hA} vs (e^{hA})^2: %g", e);
    /* Phi is stable at any step; R only below h_max. */
    {
        static const double hs[] = {1e-6, 1e-4, 1e-2, 1.0, 100.0};
        gear_model mod;
        for (k = 0; k < 5; ++k) {
            ck_assert_int_eq(gear_discrete_matrices_compute(
                                 &m1, &P, hs[k], GEAR_DISCRETE_EXACT),
                             GEAR_OK);
            ck_assert_msg(gear_discrete_spectral_radius(&m1) < 1.0, "h %g: %g",
                          hs[k], gear_discrete_spectral_radius(&m1));
        }
        gear_model_init(&mod, &P);
        gear_discrete_matrices_compute(&m1, &P, 0.99 * mod.h_max,
                                       GEAR_DISCRETE_RK4);
        ck_assert(gear_discrete_spectral_radius(&m1) < 1.0);
        gear_discrete_matrices_compute(&m1, &P, 1.01 * mod.h_max,
                                       GEAR_DISCRETE_RK4);
        ck_assert(gear_discrete_spectral_radius(&m1) > 1.0);
        ck_assert_double_eq_tol(
            gear_discrete_spectral_radius(&m1),
            gear_rk4_amplification_radius(&P, 1.01 * mod.h_max), 1e-9);
    }
}
END_TEST

START_TEST(init_errors_and_large_steps)
{
    gear_model m;
    gear_state s;
    static gear_discrete ds;
    double s1, d, s2;
    int k;
    gear_model_init(&m, &P);
    ck_assert_int_eq(gear_model_is_linear(&m), 1);
    gear_model_set_torques(&m, 35.0, 70.0);
    gear_state_init(&s, &m, GEAR_START_REST, 0.0, 0.0, 0.0);
    ck_assert_int_eq(
        gear_discrete_init(&ds, &m, &s, 1.01 * m.h_max, 0.0, GEAR_DISCRETE_RK4),
        GEAR_ERR_UNSTABLE_STEP);
    ck_assert_int_eq(
        gear_discrete_init(&ds, &m, &s, 0.0, 0.0, GEAR_DISCRETE_EXACT),
        GEAR_ERR_STEP);
    ck_assert_int_eq(
        gear_discrete_init(&ds, &m, &s, 1e-3, 0.0, (gear_discrete_kind)7),
        GEAR_ERR_RANGE);
    ck_assert_int_eq(
        gear_discrete_init(NULL, &m, &s, 1e-3, 0.0, GEAR_DISCRETE_EXACT),
        GEAR_ERR_NULL);
    /* Exact steps of 0.5 s (4e4 times the mesh mode's period) from rest
     * under balancing torques: the vibration decays to the static state. */
    ck_assert_int_eq(
        gear_discrete_init(&ds, &m, &s, 0.5, 0.0, GEAR_DISCRETE_EXACT),
        GEAR_OK);
    for (k = 0; k < 20; ++k) {
        gear_discrete_step(&ds);
    }
    ck_assert(gear_state_finite(&ds.s));
    ck_assert_int_eq(gear_steady_deflections(&P, 35.0, 70.0, &s1, &d, &s2),
                     GEAR_OK);
    ck_assert_double_eq_tol(ds.s.x[GEAR_X_D], d, 1e-9 * fabs(d));
    ck_assert_double_eq_tol(ds.s.x[GEAR_X_S1], s1, 1e-9 * fabs(s1));
    ck_assert_double_eq_tol(gear_discrete_time(&ds), 10.0, 1e-12);
}
END_TEST

/* The held-torque tick equals the constant-profile step, and a stepper set
 * up from exported matrices equals one that computed them. */
START_TEST(tick_and_matrices_roundtrip)
{
    gear_model m;
    gear_state s;
    gear_discrete_matrices mats;
    static gear_discrete a, b, c;
    int k;
    gear_model_init(&m, &P);
    gear_model_set_torques(&m, 35.0, 4.0);
    gear_state_init(&s, &m, GEAR_START_REST, 50.0, 1.0, 0.0);
    gear_discrete_matrices_compute(&mats, &P, 1e-4, GEAR_DISCRETE_EXACT);
    ck_assert_int_eq(
        gear_discrete_init(&a, &m, &s, 1e-4, 0.0, GEAR_DISCRETE_EXACT),
        GEAR_OK);
    ck_assert_int_eq(gear_discrete_init_matrices(&b, &m, &s, &mats, 0.0),
                     GEAR_OK);
    ck_assert_int_eq(gear_discrete_init_matrices(&c, &m, &s, &mats, 0.0),
                     GEAR_OK);
    for (k = 0; k < 1000; ++k) {
        gear_discrete_step(&a);
        gear_discrete_step(&b);
        gear_discrete_step_torques(&c, 35.0, 4.0);
    }
    ck_assert(memcmp(&a.s, &b.s, sizeof a.s) == 0);
    ck_assert(memcmp(&a.s, &c.s, sizeof a.s) == 0);
    /* Changing the torques takes effect at the next tick. */
    gear_discrete_step_torques(&c, -10.0, 0.0);
    gear_model_set_torques(&m, -10.0, 0.0);
    gear_discrete_step(&a);
    ck_assert(memcmp(&a.s, &c.s, sizeof a.s) == 0);
}
END_TEST

/* Sine input: the quadratic hold through t, t + h/2, t + h is 4th order
 * (error ratio 16 per halving of h) and small at h = 1e-4 s. */
START_TEST(sine_hold_is_fourth_order)
{
    static rows r1, r2, ref;
    gear_profile tin, tout;
    double e1, e2;
    gear_profile_sine(&tin, 20.0, 15.0, 300.0, 0.3);
    gear_profile_const(&tout, 5.0);
    simulate(RUN_EXACT, &tin, &tout, 1e-4, 1, 201, &r1);
    simulate(RUN_EXACT, &tin, &tout, 5e-5, 2, 201, &r2);
    simulate(RUN_EXACT, &tin, &tout, 1e-4 / 32, 32, 201, &ref);
    e1 = norm_err((const double(*)[8])r1.x, (const double(*)[8])ref.x, 201);
    e2 = norm_err((const double(*)[8])r2.x, (const double(*)[8])ref.x, 201);
    ck_assert_msg(e1 / e2 > 12.0 && e1 / e2 < 20.0, "ratio %g (%g, %g)",
                  e1 / e2, e1, e2);
    ck_assert_msg(e1 <= 1e-7, "sine hold error at 1e-4 s: %g", e1);
    fprintf(stderr,
            "sine 300 Hz: hold error %.3g at h = 1e-4 s, %.3g at 5e-5 s "
            "(ratio %.2f)\n",
            e1, e2, e1 / e2);
}
END_TEST

/* u_end: the torques a step with profiles sampled at its end (what
 * --summary's works take on the propagator's points): bit for bit
 * gear_model_torques at t + h on the piece of the midpoint for a whole
 * step, and the value at the step's end for one split at a corner. */
START_TEST(end_sample_is_the_steps_own)
{
    static gear_model m;
    static gear_discrete ds;
    static const gear_time pt[3] = {0.0, 3.05e-4, 1.0};
    static const gear_real pv[3] = {0.0, 35.0, 20.0};
    static gear_real slope[3];
    gear_profile tin, tout;
    gear_state s;
    int k, kind, split = 0;
    for (kind = 0; kind < 2; ++kind) {
        gear_profile_pwl(&tin, pt, pv, slope, 3);
        gear_profile_sine(&tout, 5.0, 2.0, 300.0, 0.1);
        ck_assert_int_eq(gear_model_init(&m, &P), GEAR_OK);
        ck_assert_int_eq(gear_model_set_profiles(&m, &tin, &tout), GEAR_OK);
        gear_state_init(&s, &m, GEAR_START_REST, 0.0, 0.0, 0.0);
        ck_assert_int_eq(
            gear_discrete_init(&ds, &m, &s, 1e-5, 0.0,
                               kind ? GEAR_DISCRETE_EXACT : GEAR_DISCRETE_RK4),
            GEAR_OK);
        for (k = 0; k < 60; ++k) {
            const gear_time t = gear_discrete_time(&ds);
            const gear_time t_end = t + (gear_time)ds.c.h_r;
            const int whole = !(ds.next_corner > t && ds.next_corner < t_end);
            gear_real tin_w, tout_w;
            gear_discrete_step(&ds);
            if (whole) {
                gear_model_torques(&m, t_end, t + 0.5 * (gear_time)ds.c.h_r,
                                   &tin_w, &tout_w);
                ck_assert(ds.u_end[0] == tin_w && ds.u_end[1] == tout_w);
            } else {
                ++split;
                gear_model_torques(&m, t_end, t_end, &tin_w, &tout_w);
                ck_assert_double_eq_tol(ds.u_end[0], tin_w, 1e-12);
                ck_assert_double_eq_tol(ds.u_end[1], tout_w, 1e-12);
            }
        }
    }
    ck_assert_int_eq(split, 2); /* the corner at 3.05e-4 s, in each run */
}
END_TEST

/* ------------------------------------------------------------------ CLI */

static char DIR_[256];

static void cli_setup(void)
{
    setup();
    snprintf(DIR_, sizeof DIR_, "/tmp/gearc_fast_XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(DIR_));
}

static void cli_teardown(void)
{
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", DIR_);
    ck_assert_int_eq(system(cmd), 0);
}

/* gearc ARGS > out.txt 2> err.txt in the scratch dir; exit code. */
static int gearc(const char *args)
{
    char cmd[4096];
    int status;
    snprintf(cmd, sizeof cmd, "cd '%s' && %s %s >out.txt 2>err.txt", DIR_,
             GEARC_EXE, args);
    status = system(cmd);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static char *slurp(const char *name)
{
    static char buf[1 << 20];
    char path[512];
    FILE *f;
    size_t n;
    snprintf(path, sizeof path, "%s/%s", DIR_, name);
    f = fopen(path, "r");
    ck_assert_ptr_nonnull(f);
    n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

static void load_csv(const char *name, ref_table *r)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", DIR_, name);
    ck_assert_int_eq(ref_load(r, path), 0);
}

START_TEST(cli_exact_and_rk4)
{
    static ref_table ref, a, b;
    char args[1024];
    const char *cases[] = {"seed", "start_reverse"};
    int k;
    for (k = 0; k < 2; ++k) {
        double e;
        char path[512];
        snprintf(path, sizeof path, "%s/%s.csv", GEAR_TEST_DATA, cases[k]);
        ck_assert_int_eq(ref_load(&ref, path), 0);
        snprintf(args, sizeof args,
                 "--batch %s/%s.params --solver exact --dt 1e-4 -o exact.csv",
                 GEAR_TEST_DATA, cases[k]);
        ck_assert_int_eq(gearc(args), 0);
        load_csv("exact.csv", &a);
        ck_assert_int_eq((int)a.n, (int)ref.n);
        e = norm_err((const double(*)[8])a.x, (const double(*)[8])ref.x, ref.n);
        ck_assert_msg(e <= 1e-11, "%s: gearc exact %g", cases[k], e);
        snprintf(args, sizeof args,
                 "--batch %s/%s.params --solver rk4 -o rk4.csv", GEAR_TEST_DATA,
                 cases[k]);
        ck_assert_int_eq(gearc(args), 0);
        snprintf(
            args, sizeof args,
            "--batch %s/%s.params --solver rk4-stagewise -o sw.csv --summary",
            GEAR_TEST_DATA, cases[k]);
        ck_assert_int_eq(gearc(args), 0);
        ck_assert_ptr_nonnull(strstr(slurp("err.txt"), "stage-wise"));
        load_csv("rk4.csv", &a);
        load_csv("sw.csv", &b);
        e = norm_err((const double(*)[8])a.x, (const double(*)[8])b.x, b.n);
        ck_assert_msg(e <= 1e-13, "%s: gearc rk4 vs rk4-stagewise %g", cases[k],
                      e);
    }
    /* exact accepts a step above RK4's limit (it is stable at any step). */
    snprintf(args, sizeof args,
             "--batch %s/seed.params --solver exact --dt 1e-3 --output-dt 1e-3 "
             "--summary -o big.csv",
             GEAR_TEST_DATA);
    ck_assert_int_eq(gearc(args), 0);
    ck_assert_ptr_nonnull(strstr(slurp("err.txt"), "exact"));
    snprintf(args, sizeof args,
             "--batch %s/seed.params --dt 1e-3 --output-dt 1e-3",
             GEAR_TEST_DATA);
    ck_assert_int_eq(gearc(args), 2);
}
END_TEST

START_TEST(cli_check_prints_radii)
{
    char args[1024];
    const char *out;
    snprintf(args, sizeof args, "--check %s/seed.params", GEAR_TEST_DATA);
    ck_assert_int_eq(gearc(args), 0);
    out = slurp("out.txt");
    ck_assert_ptr_nonnull(strstr(out, "spectral radius of Phi = e^{hA}"));
    ck_assert_ptr_nonnull(
        strstr(out, "spectral radius of R (vibration block)"));
    ck_assert_ptr_nonnull(strstr(out, "linear model: yes"));
}
END_TEST

START_TEST(cli_export_discrete)
{
    char args[1024], cmd[4096];
    const char *h, *p;
    gear_discrete_matrices m;
    int i, j;
    snprintf(args, sizeof args,
             "--export-discrete %s/seed.params --tick-us 1000 -o tick.h",
             GEAR_TEST_DATA);
    ck_assert_int_eq(gearc(args), 0);
    h = slurp("tick.h");
    ck_assert_ptr_nonnull(strstr(h, "#define GEARC_DISCRETE_TICK_US 1000L"));
    /* The double Phi holds e^{hA} to the last digit. */
    gear_discrete_matrices_compute(&m, &P, 1e-3, GEAR_DISCRETE_EXACT);
    p = strstr(h, "static const double gearc_phi_d[8][8] = {");
    ck_assert_ptr_nonnull(p);
    p = strchr(p, '{') + 1;
    for (i = 0; i < 8; ++i) {
        for (j = 0; j < 8; ++j) {
            char *end;
            double v;
            while (*p && !(*p == '-' || (*p >= '0' && *p <= '9'))) {
                ++p;
            }
            v = strtod(p, &end);
            ck_assert_msg(v == m.Fm[i][j] + (i == j), "phi[%d][%d]", i, j);
            p = end;
        }
    }
    ck_assert_ptr_nonnull(strstr(h, "static const float gearc_gamma1_f[8][3]"));
    /* It compiles, with and without the core's header, warnings as errors. */
    snprintf(cmd, sizeof cmd,
             "cd '%s' && printf '#include \"gear/gear_discrete.h\"\\n#include "
             "\"tick.h\"\\nconst gear_discrete_matrices *get(void);\\n"
             "const gear_discrete_matrices *get(void) { return "
             "&gearc_discrete_mats; }\\n' > use.c && %s -std=c99 -Wall -Wextra "
             "-Wpedantic -Werror -I%s/include -c use.c -o use.o && printf "
             "'#include \"tick.h\"\\nfloat f(void);\\nfloat f(void) { return "
             "gearc_phi_f[0][0] + gearc_gamma0_f[4][0]; }\\n' > bare.c && %s "
             "-std=c99 -Wall -Wextra -Wpedantic -Werror -c bare.c -o bare.o",
             DIR_, GEAR_C_COMPILER, GEAR_SOURCE_DIR, GEAR_C_COMPILER);
    ck_assert_int_eq(system(cmd), 0);
    /* Bad tick values exit 2. */
    snprintf(args, sizeof args, "--export-discrete %s/seed.params --tick-us 0",
             GEAR_TEST_DATA);
    ck_assert_int_eq(gearc(args), 2);
    snprintf(args, sizeof args,
             "--export-discrete %s/seed.params --tick-us 1ms", GEAR_TEST_DATA);
    ck_assert_int_eq(gearc(args), 2);
    snprintf(args, sizeof args, "--export-discrete %s/seed.params",
             GEAR_TEST_DATA);
    ck_assert_int_eq(gearc(args), 2);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("fast");
    TCase *core = tcase_create("core");
    TCase *cli = tcase_create("cli");
    SRunner *sr;
    int failed;
    tcase_add_checked_fixture(core, setup, NULL);
    tcase_set_timeout(core, 300);
    tcase_add_test(core, propagator_matches_stagewise_seed);
    tcase_add_test(core, propagator_matches_stagewise_start_reverse);
    tcase_add_test(core, exact_matches_seed_reference);
    tcase_add_test(core, exact_matches_start_reverse_reference);
    tcase_add_test(core, exact_splits_at_corners);
    tcase_add_test(core, phi_matches_scipy);
    tcase_add_test(core, exact_semigroup_and_stability);
    tcase_add_test(core, init_errors_and_large_steps);
    tcase_add_test(core, tick_and_matrices_roundtrip);
    tcase_add_test(core, sine_hold_is_fourth_order);
    tcase_add_test(core, end_sample_is_the_steps_own);
    suite_add_tcase(s, core);
    tcase_add_checked_fixture(cli, cli_setup, cli_teardown);
    tcase_set_timeout(cli, 300);
    tcase_add_test(cli, cli_exact_and_rk4);
    tcase_add_test(cli, cli_check_prints_radii);
    tcase_add_test(cli, cli_export_discrete);
    suite_add_tcase(s, cli);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

/*
 * test_mesh.c - the nonlinear mesh (gear.h, gear_mesh; src/core/gear_mesh.c).
 *
 *  - With no clearance, zero stiffness variation, no transmission error and
 *    no crack the results equal the linear model bit for bit.
 *  - The force law against hand calculations: drive flank, dead zone (with
 *    and without damping), back flank, square-wave stiffness by contact
 *    ratio, Fourier stiffness, transmission error, the cracked tooth.
 *  - RK4 split at located discontinuities keeps 4th order on the square
 *    wave (error ratio >= 12 per halving of h) where a smeared step would
 *    be 1st order.
 *  - quad_frozen_only: the quadrature hook only on the event stepper's
 *    frozen substeps, the same states and integrals bit for bit, and the
 *    kept end of a plain step (end_piece, end_force) the mesh's own; the
 *    quadratures of a split step those of the substeps kept (the regula
 *    falsi's trials run without them): they tile the step.
 *  - examples/backlash_ks.params (single-sided impacts; and double-sided
 *    with b = 2 um) against a tight ARKode solution (rtol 1e-12): the
 *    contact-loss fraction equal, the peak mesh force to 1e-8, the
 *    normalised state error of RK4 at the default step below 1e-10
 *    (measured 6e-12; without the splitting, arkode-rk4: 7e-8).
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gear/gear.h"
#include "gear/gear_discrete.h"
#include "gear_case.h"
#include "gear_run.h"
#include "test_rows.h"
#include "test_util.h"
#ifdef GEARC_HAVE_SUNDIALS
#include "gear_arkode.h"
#endif

#define TWO_PI 6.283185307179586476925286766559

static gear_params P;

static void setup(void)
{
    gear_params_table1(&P);
}

/* A relative state with the pinion at theta2 (rad), deflection d, rate vd. */
static void state_at(gear_real *y, double theta2, double d, double vd)
{
    memset(y, 0, sizeof(gear_real) * GEAR_NX);
    y[GEAR_X_TH1] = theta2 + 0.01;
    y[GEAR_X_S1] = 0.01;
    y[GEAR_X_D] = d;
    y[GEAR_X_VD] = vd;
}

static void run_core(const gear_model *m, gear_state *s, double h, long n)
{
    gear_rk4 rk;
    long i;
    ck_assert_int_eq(gear_rk4_init(&rk, m, s, h, 0.0), GEAR_OK);
    for (i = 0; i < n; ++i) {
        gear_rk4_step(&rk);
    }
    *s = rk.s;
}

START_TEST(zero_features_are_the_linear_model_bit_for_bit)
{
    gear_model lin, nl;
    gear_mesh g;
    gear_state a, b;
    gear_profile tin, tout;
    static const gear_time pt[3] = {0.0, 0.002, 0.004};
    static const gear_real pv[3] = {0.0, 35.0, -10.0};
    static gear_real slope[3];
    memset(&g, 0, sizeof g);
    g.z_p = 20;
    g.contact_ratio = 1.6;
    g.k_single = g.k_double = P.kmb; /* amplitude 0 */
    g.n_kfourier = 2;                /* all coefficients 0 */
    g.n_ste = 3;
    g.crack_tooth = 4; /* depth 0: no crack */
    ck_assert_int_eq(gear_model_init(&lin, &P), GEAR_OK);
    ck_assert_int_eq(gear_model_init(&nl, &P), GEAR_OK);
    ck_assert_int_eq(gear_model_set_mesh(&nl, &g), GEAR_OK);
    ck_assert_int_eq(nl.mesh.on, 0);
    ck_assert_int_eq(gear_model_is_linear(&nl), 1);
    gear_profile_pwl(&tin, pt, pv, slope, 3);
    gear_profile_const(&tout, 2.0);
    ck_assert_int_eq(gear_model_set_profiles(&lin, &tin, &tout), GEAR_OK);
    ck_assert_int_eq(gear_model_set_profiles(&nl, &tin, &tout), GEAR_OK);
    ck_assert_int_eq(gear_state_init(&a, &lin, GEAR_START_REST, 10.0, 0.3, 0.0),
                     GEAR_OK);
    b = a;
    run_core(&lin, &a, 1.7e-6, 6000);
    run_core(&nl, &b, 1.7e-6, 6000);
    ck_assert_int_eq(memcmp(&a, &b, sizeof a), 0);
    ck_assert_double_eq(lin.h_max, nl.h_max);
    /* any feature on, then off again: linear */
    g.backlash_m = 1e-6;
    ck_assert_int_eq(gear_model_set_mesh(&nl, &g), GEAR_OK);
    ck_assert_int_eq(gear_model_is_linear(&nl), 0);
    memset(&g, 0, sizeof g);
    ck_assert_int_eq(gear_model_set_mesh(&nl, &g), GEAR_OK);
    ck_assert_int_eq(gear_model_is_linear(&nl), 1);
}
END_TEST

/* The same through the parameter file and gearc: identical CSV bytes
 * (written into a fresh directory of this test, mkdtemp). */
START_TEST(zero_feature_keys_give_identical_csv)
{
    char cmd[2400], dir[64];
    int i;
    static const char *const solvers[] = {"rk4", "rk4-stagewise"};
    snprintf(dir, sizeof dir, "/tmp/gearc_test_mesh_XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(dir));
    for (i = 0; i < 2; ++i) {
        snprintf(
            cmd, sizeof cmd,
            "cd %s && %s --batch examples/table1.params --solver %s -o "
            "'%s/a.csv' && %s --batch examples/table1.params "
            "--solver %s --set zp=20 --set backlash=0 --set contact_ratio=1.6 "
            "--set kmb_single=485303730.0 --set kmb_double=485303730.0 "
            "--set 'ste=0 0' --set crack_tooth=3 --set crack_depth=0 "
            "-o '%s/b.csv' && cmp '%s/a.csv' '%s/b.csv'",
            GEAR_SOURCE_DIR, GEARC_EXE, solvers[i], dir, GEARC_EXE, solvers[i],
            dir, dir, dir);
        ck_assert_msg(system(cmd) == 0, "%s", cmd);
    }
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ck_assert_int_eq(system(cmd), 0);
}
END_TEST

START_TEST(backlash_force_by_hand)
{
    /* b = 10 um, fc = 2333.33 N: d0 = fc/kmb = 4.808 um; delta = d + d0.
     * drive: F - fc = kmb d + qmb d'; dead zone (-b < delta < 0): -fc +
     * qmb d' (Kahraman & Singh) or -fc (contact only); back flank:
     * kmb (d + b) + qmb d'. */
    const double b = 1e-5, d0 = P.fc / P.kmb, vd = 0.01;
    gear_model m;
    gear_mesh g;
    gear_real y[GEAR_NX];
    memset(&g, 0, sizeof g);
    g.backlash_m = b;
    ck_assert_int_eq(gear_model_init(&m, &P), GEAR_OK);
    ck_assert_int_eq(gear_model_set_mesh(&m, &g), GEAR_OK);
    state_at(y, 0.0, 1e-6, vd);
    ck_assert_int_eq(gear_mesh_piece(&m, y), 0);
    ck_assert_double_eq_tol(gear_model_mesh_force(&m, y),
                            P.kmb * 1e-6 + P.qmb * vd, 1e-9);
    state_at(y, 0.0, -d0 - 0.5 * b, vd);
    ck_assert_int_eq(gear_mesh_piece(&m, y), GEAR_PIECE_DEAD);
    ck_assert_double_eq_tol(gear_model_mesh_force(&m, y), -P.fc + P.qmb * vd,
                            1e-9);
    state_at(y, 0.0, -d0 - b - 2e-6, vd);
    ck_assert_int_eq(gear_mesh_piece(&m, y), GEAR_PIECE_BACK);
    ck_assert_double_eq_tol(gear_model_mesh_force(&m, y) + P.fc,
                            -P.kmb * 2e-6 + P.qmb * vd, 1e-7);
    g.damping_contact_only = 1;
    ck_assert_int_eq(gear_model_set_mesh(&m, &g), GEAR_OK);
    state_at(y, 0.0, -d0 - 0.5 * b, vd);
    ck_assert_double_eq_tol(gear_model_mesh_force(&m, y), -P.fc, 1e-9);
    /* the relative acceleration in the dead zone: no mesh force (shafts
     * untwisted, no preload left) */
    {
        gear_real yd[GEAR_NX];
        y[GEAR_X_S1] = 0.0;
        gear_model_deriv(&m, y, 0.0, 0.0, yd);
        ck_assert_double_eq_tol(yd[GEAR_X_VD], 0.0, 1e-6); /* s1 = s2 = 0 */
    }
    g.backlash_m = -1.0;
    ck_assert_int_eq(gear_model_set_mesh(&m, &g), GEAR_ERR_RANGE);
}
END_TEST

START_TEST(time_varying_stiffness_by_hand)
{
    /* z_p = 20, eps = 1.6: two pairs for the first 0.6 of each mesh period
     * (2 pi / 20 rad), one pair for the rest. */
    const double per = TWO_PI / 20.0, d = 1e-6;
    gear_model m;
    gear_mesh g;
    gear_real y[GEAR_NX];
    memset(&g, 0, sizeof g);
    g.z_p = 20;
    g.contact_ratio = 1.6;
    g.k_single = 4e8;
    g.k_double = 6e8;
    ck_assert_int_eq(gear_model_init(&m, &P), GEAR_OK);
    ck_assert_int_eq(gear_model_set_mesh(&m, &g), GEAR_OK);
    state_at(y, 7.3 * per, d, 0.0); /* 0.3 of a period: two pairs */
    ck_assert_int_eq(gear_mesh_piece(&m, y), GEAR_PIECE_DOUBLE);
    ck_assert_double_eq_tol(gear_mesh_stiffness(&m, y), 6e8, 1e-6);
    /* F - fc = k (d + d0) - fc */
    ck_assert_double_eq_tol(gear_model_mesh_force(&m, y),
                            6e8 * (d + P.fc / P.kmb) - P.fc, 1e-7);
    state_at(y, 7.8 * per, d, 0.0); /* 0.8: one pair */
    ck_assert_int_eq(gear_mesh_piece(&m, y), 0);
    ck_assert_double_eq_tol(gear_mesh_stiffness(&m, y), 4e8, 1e-6);
    /* the stability limit follows the peak stiffness 6e8 */
    {
        gear_params q = P;
        double lmax, hmax;
        q.kmb = 6e8;
        gear_stability_figures(&q, &lmax, &hmax);
        ck_assert_double_eq_tol(m.h_max, hmax, 1e-15);
        ck_assert(m.h_max < 1.7e-4);
    }
    /* Fourier: k = kmb (1 + 0.1 cos phi + 0.05 sin 2 phi), phi = 20 theta2 */
    memset(&g, 0, sizeof g);
    g.z_p = 20;
    g.n_kfourier = 2;
    g.k_cos[0] = 0.1;
    g.k_sin[1] = 0.05;
    ck_assert_int_eq(gear_model_set_mesh(&m, &g), GEAR_OK);
    state_at(y, 0.3, d, 0.0);
    ck_assert_double_eq_tol(gear_mesh_stiffness(&m, y),
                            P.kmb * (1.0 + 0.1 * cos(6.0) + 0.05 * sin(12.0)),
                            1e-4);
    g.k_cos[0] = 0.99; /* |a| + |b| > 1: negative stiffness */
    ck_assert_int_eq(gear_model_set_mesh(&m, &g), GEAR_ERR_RANGE);
    g.k_cos[0] = 0.1;
    g.z_p = 0; /* phase features need z_p */
    ck_assert_int_eq(gear_model_set_mesh(&m, &g), GEAR_ERR_RANGE);
}
END_TEST

START_TEST(transmission_error_and_crack_by_hand)
{
    /* e = 2 um cos(phi) + 1 um sin(2 phi): F - fc = kmb (d - e) + qmb d' */
    const double th = 0.3, phi = 20.0 * th, d = 1e-6;
    const double e = 2e-6 * cos(phi) + 1e-6 * sin(2.0 * phi);
    gear_model m;
    gear_mesh g;
    gear_real y[GEAR_NX];
    memset(&g, 0, sizeof g);
    g.z_p = 20;
    g.n_ste = 2;
    g.ste_cos[0] = 2e-6;
    g.ste_sin[1] = 1e-6;
    ck_assert_int_eq(gear_model_init(&m, &P), GEAR_OK);
    ck_assert_int_eq(gear_model_set_mesh(&m, &g), GEAR_OK);
    state_at(y, th, d, 0.02);
    ck_assert_double_eq_tol(gear_model_mesh_force(&m, y),
                            P.kmb * (d - e) + P.qmb * 0.02, 1e-6);
    /* tooth 5 cracked, 30 % of the stiffness lost while it is in contact:
     * theta2 in 2 pi/20 [5, 5 + eps), eps = 1.4 */
    memset(&g, 0, sizeof g);
    g.z_p = 20;
    g.contact_ratio = 1.4;
    g.crack_tooth = 5;
    g.crack_depth = 0.3;
    ck_assert_int_eq(gear_model_set_mesh(&m, &g), GEAR_OK);
    state_at(y, TWO_PI / 20.0 * 6.3, d, 0.0);
    ck_assert_int_eq(gear_mesh_piece(&m, y), GEAR_PIECE_CRACK);
    ck_assert_double_eq_tol(gear_mesh_stiffness(&m, y), 0.7 * P.kmb, 1e-4);
    state_at(y, TWO_PI / 20.0 * 6.5, d, 0.0);
    ck_assert_int_eq(gear_mesh_piece(&m, y), 0);
    state_at(y, TWO_PI / 20.0 * 4.9 + TWO_PI, d, 0.0); /* next revolution */
    ck_assert_int_eq(gear_mesh_piece(&m, y), 0);
    state_at(y, TWO_PI / 20.0 * 5.1 - TWO_PI, d, 0.0);
    ck_assert_int_eq(gear_mesh_piece(&m, y), GEAR_PIECE_CRACK);
    g.crack_tooth = 20;
    ck_assert_int_eq(gear_model_set_mesh(&m, &g), GEAR_ERR_RANGE);
}
END_TEST

/* Table 1 from rest with the square wave (eps 1.6, 4e8 / 6e8 N/m) and a
 * cracked tooth: the pinion passes about 90 switch angles in 0.01 s. */
static void square_case(gear_model *m, gear_mesh *g)
{
    memset(g, 0, sizeof *g);
    g->z_p = 20;
    g->contact_ratio = 1.6;
    g->k_single = 4e8;
    g->k_double = 6e8;
    g->crack_tooth = 3;
    g->crack_depth = 0.3;
    ck_assert_int_eq(gear_model_init(m, &P), GEAR_OK);
    ck_assert_int_eq(gear_model_set_mesh(m, g), GEAR_OK);
    gear_model_set_torques(m, 35.0, 0.0);
}

START_TEST(split_steps_keep_fourth_order)
{
    gear_model m;
    gear_mesh g;
    gear_state s0, s[4];
    const double T = 0.01, h0 = 1e-4 / 67.0;
    double e1, e2;
    int k;
    square_case(&m, &g);
    ck_assert_int_eq(gear_state_init(&s0, &m, GEAR_START_REST, 0.0, 0.0, 0.0),
                     GEAR_OK);
    for (k = 0; k < 4; ++k) {
        const double h = h0 / (double)(1 << (2 * k == 6 ? 3 : k));
        s[k] = s0;
        run_core(&m, &s[k], h, lround(T / h));
    }
    /* s[0] h, s[1] h/2, s[2] h/4, s[3] h/8 (reference) */
    e1 = state_diff(&s[0], &s[3]);
    e2 = state_diff(&s[1], &s[3]);
    ck_assert_msg(e1 / e2 > 12.0, "error ratio %.3g (h: %.3g, h/2: %.3g)",
                  e1 / e2, e1, e2);
    ck_assert_msg(e1 < 1e-8, "error at the default step %.3g", e1);
    printf("square wave + crack, 0.01 s: error %.3g at h = 1.49e-6 s, %.3g at "
           "h/2 (ratio %.1f)\n",
           e1, e2, e1 / e2);
}
END_TEST

#if GEAR_NQ > 0
/* A quadrature hook that counts its calls: on a substep with a frozen
 * piece some smooth terms of the stage, on a plain stage 0 (what the
 * host's --summary hook did before quad_frozen_only). */
static long quad_frozen, quad_plain;

static void count_quad(const gear_model *m, const gear_real *y,
                       gear_real tin_Nm, gear_real tout_Nm, gear_real *f)
{
    const int frozen = m->mesh.piece >= 0;
    int i;
    (void)tin_Nm;
    (void)tout_Nm;
    quad_frozen += frozen;
    quad_plain += !frozen;
    for (i = 0; i < GEAR_NQ; ++i) {
        f[i] = frozen ? y[GEAR_X_VD] * (gear_real)(i + 1) : GEAR_R(0.0);
    }
}

/* The frozen substeps' quadratures are those of the substeps kept (the
 * regula falsi's trials run without them): with f = 1 on a frozen stage,
 * a split step integrates to its length h (its substeps tile it), or 0
 * when a grazing step keeps its plain trial. */
static void unit_quad(const gear_model *m, const gear_real *y, gear_real tin_Nm,
                      gear_real tout_Nm, gear_real *f)
{
    int i;
    (void)y;
    (void)tin_Nm;
    (void)tout_Nm;
    for (i = 0; i < GEAR_NQ; ++i) {
        f[i] = m->mesh.piece >= 0 ? GEAR_R(1.0) : GEAR_R(0.0);
    }
}

/* n steps of m with count_quad, quad_frozen_only off and on side by side:
 * the states and quadratures bit for bit the same, no call on a plain
 * stage, and each kept end (end_piece >= 0) the mesh's own evaluation of
 * the state after the step; splits = the steps without one. */
static void frozen_only_case(const gear_model *m, const gear_state *s0,
                             double h, long n, long *splits)
{
    gear_model ma = *m, mb = *m, mu = *m;
    gear_rk4 a, b, u;
    long i, frozen_a = 0, frozen_b = 0, whole = 0;
    ma.quad = mb.quad = count_quad;
    mb.quad_frozen_only = 1;
    mu.quad = unit_quad;
    ck_assert_int_eq(gear_rk4_init(&a, &ma, s0, h, 0.0), GEAR_OK);
    ck_assert_int_eq(gear_rk4_init(&b, &mb, s0, h, 0.0), GEAR_OK);
    ck_assert_int_eq(gear_rk4_init(&u, &mu, s0, h, 0.0), GEAR_OK);
    *splits = 0;
    for (i = 0; i < n; ++i) {
        const gear_time t = gear_rk4_time(&u), c = u.next_corner;
        long before;
        memset(u.s.q, 0, sizeof u.s.q);
        gear_rk4_step(&u);
        if (!(c > t && c < t + h)) { /* no corner inside: 0 or the step */
            ck_assert_msg(u.s.q[0] == GEAR_R(0.0) ||
                              fabs((double)u.s.q[0] - h) <= 1e-12 * h,
                          "frozen substeps integrate to %.9g of h",
                          (double)u.s.q[0] / h);
            whole += u.s.q[0] > GEAR_R(0.0);
        }
        quad_frozen = quad_plain = 0;
        gear_rk4_step(&a);
        frozen_a += quad_frozen;
        quad_frozen = quad_plain = 0;
        gear_rk4_step(&b);
        before = frozen_b;
        frozen_b += quad_frozen;
        ck_assert_int_eq(quad_plain, 0);
        ck_assert_int_eq(memcmp(&a.s, &b.s, sizeof a.s), 0);
        ck_assert_int_eq(a.end_piece, -1);
        if (b.end_piece >= 0) {
            int piece;
            const gear_real f = gear_mesh_force_piece(&mb, b.s.x, &piece);
            ck_assert_int_eq(b.end_piece, piece);
            ck_assert_int_eq(piece, gear_mesh_piece(&mb, b.s.x));
            ck_assert(b.end_force == f);
        } else {
            ck_assert_int_gt(frozen_b, before); /* a split step */
            ++*splits;
        }
    }
    ck_assert_int_eq(frozen_a, frozen_b);
    ck_assert_int_gt(whole, 0);
}

START_TEST(frozen_only_quadrature_and_kept_end)
{
    gear_model m;
    gear_mesh g;
    gear_state s0;
    gear_profile tin, tout;
    static const gear_time pt[3] = {0.0, 0.0031, 0.00310071};
    static const gear_real pv[3] = {5.0, 5.0, 7.0};
    static gear_real slope[3];
    long splits;
    /* the square wave and the crack: phase events */
    square_case(&m, &g);
    ck_assert_int_eq(gear_state_init(&s0, &m, GEAR_START_REST, 0.0, 0.0, 0.0),
                     GEAR_OK);
    frozen_only_case(&m, &s0, 1e-4 / 67.0, 6700, &splits);
    printf("frozen-only: square wave %ld split steps", splits);
    ck_assert_int_ge(splits, 3); /* 5 */
    ck_assert_int_lt(splits, 300);
    /* backlash_ks.params with contact damping and a Tin ramp whose
     * corners split steps: contact events and corners */
    memset(&g, 0, sizeof g);
    g.z_p = 20;
    g.backlash_m = 1e-5;
    g.damping_contact_only = 1;
    g.n_ste = 1;
    g.ste_cos[0] = 1.5e-6;
    P.qmb = 9429.55;
    P.fc = 0.0;
    ck_assert_int_eq(gear_model_init(&m, &P), GEAR_OK);
    ck_assert_int_eq(gear_model_set_mesh(&m, &g), GEAR_OK);
    gear_profile_pwl(&tin, pt, pv, slope, 3);
    gear_profile_const(&tout, 10.0);
    ck_assert_int_eq(gear_model_set_profiles(&m, &tin, &tout), GEAR_OK);
    ck_assert_int_eq(
        gear_state_init(&s0, &m, GEAR_START_STEADY, 800.0, 0.0, 0.0), GEAR_OK);
    frozen_only_case(&m, &s0, 1.5625e-6, 6400, &splits);
    printf(", backlash %ld\n", splits);
    ck_assert_int_ge(splits, 20); /* 50 */
    ck_assert_int_lt(splits, 640);
}
END_TEST
#endif

/* ------------------------------------- the Kahraman & Singh-like case */

/* Fraction of rows out of contact, peak mesh force (N). */
static void contact_figures(const gear_run *r, const rows *rs, double *loss,
                            double *back, double *peak)
{
    size_t i, n_dead = 0, n_back = 0;
    *peak = 0.0;
    for (i = 0; i < rs->n; ++i) {
        const gear_row *w = &rs->r[i];
        gear_real y[GEAR_NX];
        int piece;
        memset(y, 0, sizeof y);
        y[GEAR_X_TH1] = fmod(w->theta[0], TWO_PI);
        y[GEAR_X_S1] = w->theta[0] - w->theta[1];
        y[GEAR_X_D] = w->mesh_deflection_m;
        y[GEAR_X_VD] = w->mesh_rate_mps;
        piece = gear_mesh_piece(&r->model, y);
        n_dead += (piece & GEAR_PIECE_DEAD) != 0;
        n_back += (piece & GEAR_PIECE_BACK) != 0;
        *peak = fmax(*peak, w->mesh_force_N);
    }
    *loss = (double)n_dead / (double)rs->n;
    *back = (double)n_back / (double)rs->n;
}

static void ks_case(const char *backlash, double loss_lo, double loss_hi,
                    double back_lo)
{
    char path[512], msg[GEAR_CASE_MSG], set[64];
    const char *sets[1];
    gear_case c;
    gear_run r;
    gear_stats st;
    rows a = {0, 0, NULL};
    double loss, back, peak;
    snprintf(path, sizeof path, "%s/examples/backlash_ks.params",
             GEAR_SOURCE_DIR);
    snprintf(set, sizeof set, "backlash=%s", backlash);
    sets[0] = set;
    ck_assert_msg(gear_case_load(&c, path, sets, 1, msg) == 0, "%s", msg);
    ck_assert_msg(gear_run_prepare(&r, &c, msg) == 0, "%s", msg);
    memset(&st, 0, sizeof st);
    ck_assert_int_eq(gear_solve_rk4(&r, rows_collect, &a, &st, msg), 0);
    contact_figures(&r, &a, &loss, &back, &peak);
    ck_assert_msg(loss > loss_lo && loss < loss_hi, "contact loss %.4f", loss);
    ck_assert_msg(back >= back_lo, "back-flank contact %.4f", back);
#ifdef GEARC_HAVE_SUNDIALS
    {
        rows b = {0, 0, NULL};
        double loss_ref, back_ref, peak_ref, err = 0.0, ref_max[8] = {0};
        double dif_max[8] = {0};
        size_t i;
        int j;
        c.rtol = 1e-12;
        c.atol = 1e-16;
        ck_assert_int_eq(gear_solve_arkode(&r, rows_collect, &b, &st, msg), 0);
        ck_assert_uint_eq(a.n, b.n);
        contact_figures(&r, &b, &loss_ref, &back_ref, &peak_ref);
        /* the same rows out of contact (20001 rows: one row is 5e-5) */
        ck_assert_msg(fabs(loss - loss_ref) <= 1e-4 &&
                          fabs(back - back_ref) <= 1e-4,
                      "loss %.5f vs %.5f, back %.5f vs %.5f", loss, loss_ref,
                      back, back_ref);
        ck_assert_msg(fabs(peak - peak_ref) <= 1e-8 * peak_ref,
                      "peak %.12g vs %.12g", peak, peak_ref);
        for (i = 0; i < a.n; ++i) {
            for (j = 0; j < 4; ++j) {
                ref_max[j] = fmax(ref_max[j], fabs(b.r[i].theta[j]));
                ref_max[4 + j] = fmax(ref_max[4 + j], fabs(b.r[i].omega[j]));
                dif_max[j] =
                    fmax(dif_max[j], fabs(a.r[i].theta[j] - b.r[i].theta[j]));
                dif_max[4 + j] = fmax(dif_max[4 + j],
                                      fabs(a.r[i].omega[j] - b.r[i].omega[j]));
            }
        }
        for (j = 0; j < 8; ++j) {
            err = fmax(err, dif_max[j] / ref_max[j]);
        }
        ck_assert_msg(err < 1e-10, "normalised RK4 error %.3g", err);
        free(b.r);
    }
#else
    (void)peak;
#endif
    free(a.r);
    gear_case_free(&c);
}

START_TEST(kahraman_singh_single_sided)
{
    ks_case("1e-5", 0.5, 0.6, 0.0); /* 56 % out of contact, no back flank */
}
END_TEST

START_TEST(kahraman_singh_double_sided)
{
    ks_case("2e-6", 0.15, 0.25, 0.3); /* 19 % dead zone, 34 % back flank */
}
END_TEST

int main(void)
{
    Suite *s = suite_create("mesh");
    TCase *tc = tcase_create("mesh");
    SRunner *sr;
    int failed;
    tcase_add_checked_fixture(tc, setup, NULL);
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, zero_features_are_the_linear_model_bit_for_bit);
    tcase_add_test(tc, zero_feature_keys_give_identical_csv);
    tcase_add_test(tc, backlash_force_by_hand);
    tcase_add_test(tc, time_varying_stiffness_by_hand);
    tcase_add_test(tc, transmission_error_and_crack_by_hand);
    tcase_add_test(tc, split_steps_keep_fourth_order);
#if GEAR_NQ > 0
    tcase_add_test(tc, frozen_only_quadrature_and_kept_end);
#endif
    tcase_add_test(tc, kahraman_singh_single_sided);
    tcase_add_test(tc, kahraman_singh_double_sided);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

/*
 * test_tick.c - the tick runtime (gear_tick.h), built against the double and
 * the float core: the same results as the steppers it wraps (bit for bit),
 * bad inputs refused with the state kept, the exported table equal to the
 * one computed on the spot and checked against its parameters.
 */
#include <check.h>
#include <math.h>
#include <string.h>

#include "gear/gear_tick.h"
/* the exported Table 1 table for a 1 ms tick (gearc --export-discrete) */
#include "../../firmware_port/app/gear_table1_tick_1ms.h"

static gear_params P;

static void setup(void)
{
    gear_params_table1(&P);
}

static int same_state(const gear_state *a, const gear_state *b)
{
    return memcmp(a->x, b->x, sizeof a->x) == 0 &&
           memcmp(&a->th1_lo, &b->th1_lo, sizeof a->th1_lo) == 0 &&
           memcmp(&a->w1_lo, &b->w1_lo, sizeof a->w1_lo) == 0 &&
           a->rev == b->rev;
}

/* A tick's state as a gear_state (gear_tick_get_state). */
static gear_state tick_state(const gear_tick *t)
{
    gear_state s;
    gear_tick_get_state(t, &s);
    return s;
}

/* same_state of a tick's state and s. */
static int same_tick(const gear_tick *t, const gear_state *s)
{
    const gear_state a = tick_state(t);
    return same_state(&a, s);
}

/* same_state of two ticks' states. */
static int same_ticks(const gear_tick *t, const gear_tick *u)
{
    const gear_state b = tick_state(u);
    return same_tick(t, &b);
}

/* 300 ticks of tab beside gear_discrete_step_torques on the model of p
 * from rest (step h, s); returns the largest difference of a state
 * component normalised by the component's largest magnitude, or asserts
 * them equal bit for bit (bitwise = 1). */
static double run_beside_discrete(const gear_tick_table *tab,
                                  const gear_params *p, double h, int bitwise)
{
    gear_tick tk;
    gear_model m;
    gear_state s0;
    gear_discrete ds;
    double diff[GEAR_NX] = {0.0}, big[GEAR_NX] = {0.0}, worst = 0.0;
    int i, j;
    ck_assert_int_eq(gear_tick_init_table(&tk, tab, p), GEAR_OK);
    gear_model_init(&m, p);
    gear_state_init(&s0, &m, GEAR_START_REST, 0.0, 0.0, 0.0);
    gear_discrete_init(&ds, &m, &s0, h, 0.0, GEAR_DISCRETE_EXACT);
    for (i = 0; i < 300; ++i) {
        const gear_real tin = (gear_real)(i < 100 ? 35.0 : -20.0 + 0.1 * i);
        const gear_real tout = (gear_real)(i < 150 ? 0.0 : 10.0);
        ck_assert_int_eq(gear_tick_set_inputs(&tk, tin, tout), GEAR_OK);
        ck_assert_int_eq(gear_tick_step(&tk), GEAR_OK);
        gear_discrete_step_torques(&ds, tin, tout);
        if (bitwise) {
            ck_assert_msg(same_tick(&tk, &ds.s), "tick %d", i);
        } else {
            const gear_state s = tick_state(&tk);
            ck_assert(s.rev == ds.s.rev);
            for (j = 0; j < GEAR_NX; ++j) {
                const double a = (double)s.x[j], b = (double)ds.s.x[j];
                diff[j] = fmax(diff[j], fabs(a - b));
                big[j] = fmax(big[j], fabs(b));
            }
        }
    }
    ck_assert_uint_eq(tk.n, 300u);
    for (j = 0; j < GEAR_NX; ++j) {
        if (big[j] > 0.0) {
            worst = fmax(worst, diff[j] / big[j]);
        }
    }
    return worst;
}

/* EXACT, the full 6 x 6 step (a table without its modal form): each tick
 * equals gear_discrete_step_torques, bit for bit. */
START_TEST(exact_tick_equals_discrete_stepper)
{
    static gear_tick_table tab;
    ck_assert_int_eq(gear_tick_table_compute(&tab, &P, 1e-3), GEAR_OK);
    ck_assert_uint_eq(tab.mo.on, 1u);
    tab.mo.on = 0u; /* the full step */
    tab.mo.step = gear_tick_step_full;
    (void)run_beside_discrete(&tab, &P, 1e-3, 1);
}
END_TEST

/* EXACT in modal coordinates (Table 1's table): the same steps as
 * gear_discrete_step_torques to round-off (the modal basis is well
 * conditioned). */
START_TEST(modal_tick_near_discrete_stepper)
{
    static gear_tick_table tab;
    double err;
    ck_assert_int_eq(gear_tick_table_compute(&tab, &P, 1e-3), GEAR_OK);
    ck_assert_uint_eq(tab.mo.on, 1u);
    err = run_beside_discrete(&tab, &P, 1e-3, 0);
    ck_assert(err < (GEAR_REAL_IS_FLOAT ? 5e-6 : 1e-13)); /* 3.5e-7, 1.4e-15 */
}
END_TEST

/* kc = 0 (a defective zero eigenvalue: a Jordan pair in one plane) keeps a
 * modal form; with no damping and no coupling stiffness either, the zero
 * eigenvalue is shared by two planes: the table keeps the full step, whose
 * ticks equal gear_discrete's bit for bit. */
START_TEST(modal_form_or_full_step)
{
    static gear_tick_table tab;
    gear_params q = P;
    double err;
    q.kc = 0.0;
    ck_assert_int_eq(gear_tick_table_compute(&tab, &q, 1e-3), GEAR_OK);
    ck_assert_uint_eq(tab.mo.on, 1u);
    err = run_beside_discrete(&tab, &q, 1e-3, 0);
    ck_assert(err < (GEAR_REAL_IS_FLOAT ? 1e-5 : 1e-12));
    q.qc = 0.0;
    q.qmb = 0.0;
    ck_assert_int_eq(gear_tick_table_compute(&tab, &q, 1e-3), GEAR_OK);
    ck_assert_uint_eq(tab.mo.on, 0u);
    (void)run_beside_discrete(&tab, &q, 1e-3, 1);
}
END_TEST

/* Random parameter sets (a fixed sequence): each table has a modal form
 * whose ticks stay near gear_discrete's, or keeps the full step, bit for
 * bit with it. */
START_TEST(modal_form_random_models)
{
    static gear_tick_table tab;
    unsigned seed = 12345u, modal = 0u;
    int it, j;
    for (it = 0; it < 40; ++it) {
        gear_params q = P;
        double f[9], h;
        for (j = 0; j < 9; ++j) { /* log-uniform factors in [0.01, 100] */
            seed = seed * 1103515245u + 12345u;
            f[j] = pow(10.0, 4.0 * (double)(seed >> 8) / 16777216.0 - 2.0);
        }
        q.Im *= sqrt(f[0]);
        q.Ip *= sqrt(f[1]);
        q.Ig *= sqrt(f[2]);
        q.IL *= sqrt(f[3]);
        q.kc *= f[4];
        q.kmb *= f[5];
        q.qc *= it % 5 == 1 ? 0.0 : f[6];
        q.qmb *= it % 7 == 2 ? 0.0 : f[7];
        h = 1e-3 * sqrt(f[8]);
        ck_assert_int_eq(gear_tick_table_compute(&tab, &q, h), GEAR_OK);
        if (tab.mo.on) {
            ++modal;
            /* float: both steps' own rounding (the full step's is up to
             * 4.5e-5 of the double reference here, the modal one's 8.6e-5) */
            ck_assert(run_beside_discrete(&tab, &q, h, 0) <
                      (GEAR_REAL_IS_FLOAT ? 3e-4 : 1e-8));
        } else {
            (void)run_beside_discrete(&tab, &q, h, 1);
        }
    }
    ck_assert_uint_ge(modal, 30u);
}
END_TEST

/* A state set in model coordinates reads back (through the modal basis)
 * to round-off. */
START_TEST(modal_state_round_trip)
{
    gear_tick tk;
    gear_state s, r;
    int j;
    gear_tick_init_table(&tk, &gearc_tick_table, NULL);
    s = tick_state(&tk);
    s.x[GEAR_X_S1] = GEAR_R(2e-3);
    s.x[GEAR_X_D] = GEAR_R(-4e-6);
    s.x[GEAR_X_S2] = GEAR_R(1e-3);
    s.x[GEAR_X_V1] = GEAR_R(0.5);
    s.x[GEAR_X_VD] = GEAR_R(-3e-3);
    s.x[GEAR_X_V2] = GEAR_R(0.2);
    s.x[GEAR_X_W1] = GEAR_R(300.0);
    ck_assert_int_eq(gear_tick_set_state(&tk, &s), GEAR_OK);
    r = tick_state(&tk);
    for (j = 0; j < GEAR_NX; ++j) {
        ck_assert(fabs((double)r.x[j] - (double)s.x[j]) <=
                  (GEAR_REAL_IS_FLOAT ? 1e-5 : 1e-13) * fabs((double)s.x[j]));
    }
}
END_TEST

/* The exported table (firmware_port/app/gear_table1_tick_1ms.h) is the
 * table computed here, bit for bit, for this build's real type. */
START_TEST(exported_table_equals_computed)
{
    static gear_tick_table tab;
    ck_assert_int_eq(gear_tick_table_compute(&tab, &P, 1e-3), GEAR_OK);
    ck_assert_uint_eq(gearc_tick_table.magic, GEAR_TICK_MAGIC);
    ck_assert_uint_eq(gearc_tick_table.fingerprint, tab.fingerprint);
    ck_assert_uint_eq(gearc_tick_table.tick_us, 1000u);
    ck_assert(memcmp(&gearc_tick_table.c, &tab.c, sizeof tab.c) == 0);
    ck_assert(gearc_tick_table.rho == tab.rho &&
              gearc_tick_table.inv_rg == tab.inv_rg &&
              gearc_tick_table.kmb == tab.kmb &&
              gearc_tick_table.qmb == tab.qmb &&
              gearc_tick_table.tick_s == tab.tick_s);
}
END_TEST

/* A table is refused for other parameters, another tick, the other build. */
START_TEST(table_checked_against_model)
{
    static gear_tick_table bad;
    gear_tick tk;
    gear_params q = P;
    ck_assert_int_eq(gear_tick_init_table(&tk, &gearc_tick_table, &P), GEAR_OK);
    ck_assert_int_eq(gear_tick_init_table(&tk, &gearc_tick_table, NULL),
                     GEAR_OK);
    q.kmb = 2.0 * P.kmb;
    ck_assert_int_eq(gear_tick_init_table(&tk, &gearc_tick_table, &q),
                     GEAR_ERR_RANGE);
    ck_assert_uint_ne(gear_tick_fingerprint(&P, 1000u),
                      gear_tick_fingerprint(&P, 999u));
    bad = gearc_tick_table;
    bad.mo.on = 0u; /* no modal form, and no full step named (the modal) */
    ck_assert(gearc_tick_table.mo.on == 1u &&
              bad.mo.step == gear_tick_step_modal);
    ck_assert_int_eq(gear_tick_init_table(&tk, &bad, NULL), GEAR_ERR_RANGE);
    bad.mo.step = NULL; /* no step named at all */
    ck_assert_int_eq(gear_tick_init_table(&tk, &bad, NULL), GEAR_ERR_RANGE);
    bad.mo.step = gear_tick_step_full;
    ck_assert_int_eq(gear_tick_init_table(&tk, &bad, NULL), GEAR_OK);
    bad.mo.on = 1u; /* a modal form that names the full step */
    ck_assert_int_eq(gear_tick_init_table(&tk, &bad, NULL), GEAR_ERR_RANGE);
    bad = gearc_tick_table;
    bad.magic ^= 0xcu; /* the other real type: 4 <-> 8 */
    ck_assert_int_eq(gear_tick_init_table(&tk, &bad, NULL), GEAR_ERR_RANGE);
    ck_assert_int_eq(gear_tick_init_table(NULL, &bad, NULL), GEAR_ERR_NULL);
}
END_TEST

/* NaN, inf and out-of-range torques are refused and change nothing, also as
 * the first command after init (issue 11: it poisoned the stepper). */
START_TEST(bad_inputs_refused_state_kept)
{
    gear_tick a, b;
    int i;
    gear_tick_init_table(&a, &gearc_tick_table, NULL);
    gear_tick_init_table(&b, &gearc_tick_table, NULL);
    ck_assert_int_eq(gear_tick_set_inputs(&a, (gear_real)NAN, GEAR_R(0.0)),
                     GEAR_ERR_NONFINITE);
    ck_assert_int_eq(gear_tick_set_inputs(&a, GEAR_R(1.0), (gear_real)INFINITY),
                     GEAR_ERR_NONFINITE);
    ck_assert_int_eq(gear_tick_set_inputs(&a, GEAR_R(2e6), GEAR_R(0.0)),
                     GEAR_ERR_RANGE);
    for (i = 0; i < 20; ++i) {
        ck_assert_int_eq(gear_tick_step(&a), GEAR_OK);
        gear_tick_step(&b);
    }
    ck_assert(same_ticks(&a, &b));
    /* the torques in force (their input rows) are still init's zeros */
    ck_assert(memcmp(a.u, b.u, sizeof a.u) == 0);
    /* and later: the torque in force stays */
    gear_tick_set_inputs(&a, GEAR_R(35.0), GEAR_R(0.0));
    gear_tick_set_inputs(&b, GEAR_R(35.0), GEAR_R(0.0));
    ck_assert_int_eq(gear_tick_set_inputs(&a, (gear_real)-NAN, GEAR_R(0.0)),
                     GEAR_ERR_NONFINITE);
    gear_tick_step(&a);
    gear_tick_step(&b);
    ck_assert(same_ticks(&a, &b));
}
END_TEST

/* A tick that would go non-finite is refused, the state kept. */
START_TEST(diverging_tick_refused)
{
    gear_tick tk;
    gear_state s, kept;
    gear_tick_init_table(&tk, &gearc_tick_table, NULL);
    s = tick_state(&tk);
    s.x[GEAR_X_V1] = GEAR_REAL_IS_FLOAT ? (gear_real)3e38 : (gear_real)1e308;
    ck_assert_int_eq(gear_tick_set_state(&tk, &s), GEAR_OK);
    kept = tick_state(&tk);
    ck_assert_int_eq(gear_tick_step(&tk), GEAR_ERR_DIVERGED);
    ck_assert(same_tick(&tk, &kept));
    ck_assert_uint_eq(tk.n, 0u);
    s.x[GEAR_X_D] = (gear_real)NAN;
    ck_assert_int_eq(gear_tick_set_state(&tk, &s), GEAR_ERR_NONFINITE);
    s.x[GEAR_X_D] = GEAR_R(0.0);
    s.x[GEAR_X_TH1] = GEAR_R(7.0);
    ck_assert_int_eq(gear_tick_set_state(&tk, &s), GEAR_ERR_RANGE);
}
END_TEST

/* RK4: each tick equals the substeps of gear_rk4 run by hand. */
START_TEST(rk4_tick_equals_substeps)
{
    static gear_tick_rk4 work;
    gear_tick tk;
    gear_model m, m2;
    gear_state s0;
    gear_rk4 rk;
    int i;
    uint32_t j;
    gear_model_init(&m, &P);
    gear_model_init(&m2, &P);
    ck_assert_int_eq(gear_tick_init_rk4(&tk, &work, &m, 1e-4, 0.0), GEAR_OK);
    ck_assert_uint_eq(work.substeps, 59u); /* h |lambda_max| <= 0.03 */
    gear_state_init(&s0, &m2, GEAR_START_REST, 0.0, 0.0, 0.0);
    gear_rk4_init(&rk, &m2, &s0, 1e-4 / 59.0, 0.0);
    for (i = 0; i < 50; ++i) {
        const gear_real tin = (gear_real)(i < 20 ? 35.0 : 5.0);
        ck_assert_int_eq(gear_tick_set_inputs(&tk, tin, GEAR_R(1.0)), GEAR_OK);
        ck_assert_int_eq(gear_tick_step(&tk), GEAR_OK);
        gear_model_set_torques(&m2, tin, GEAR_R(1.0));
        gear_rk4_inputs_changed(&rk);
        for (j = 0; j < 59u; ++j) {
            gear_rk4_step(&rk);
        }
        ck_assert_msg(same_tick(&tk, &rk.s), "tick %d", i);
    }
    ck_assert_int_eq(gear_tick_set_inputs(&tk, (gear_real)NAN, GEAR_R(0.0)),
                     GEAR_ERR_NONFINITE);
    ck_assert_int_eq(gear_tick_init_rk4(&tk, &work, &m, 0.0, 0.0),
                     GEAR_ERR_STEP);
}
END_TEST

/* n ticks of a and b with the same torques (tin_a for the first half,
 * then tin_b; tout): the same state after each, bit for bit. */
static void same_ticks_run(gear_tick *a, gear_tick *b, int n, gear_real tin_a,
                           gear_real tin_b, gear_real tout)
{
    int i;
    for (i = 0; i < n; ++i) {
        const gear_real tin = i < n / 2 ? tin_a : tin_b;
        ck_assert_int_eq(gear_tick_set_inputs(a, tin, tout), GEAR_OK);
        ck_assert_int_eq(gear_tick_set_inputs(b, tin, tout), GEAR_OK);
        ck_assert_int_eq(gear_tick_step(a), GEAR_OK);
        ck_assert_int_eq(gear_tick_step(b), GEAR_OK);
        ck_assert_msg(same_ticks(a, b), "tick %d", i);
    }
}

/* The linear-only RK4 init: the same ticks as gear_tick_init_rk4, bit for
 * bit; a model with a mesh refused at init, and at the step when it gets
 * one afterwards (the state kept). */
START_TEST(rk4_linear_init_equals_generic_init)
{
    static gear_tick_rk4 wl, wg;
    gear_tick tl, tg;
    gear_model ml, mg;
    gear_mesh mesh;
    gear_state kept;
    gear_model_init(&ml, &P);
    gear_model_init(&mg, &P);
    ck_assert_int_eq(gear_tick_init_rk4_linear(&tl, &wl, &ml, 1e-3, 0.0),
                     GEAR_OK);
    ck_assert_int_eq(gear_tick_init_rk4(&tg, &wg, &mg, 1e-3, 0.0), GEAR_OK);
    ck_assert_uint_eq(wl.substeps, wg.substeps);
    ck_assert(wl.rk.h_r == wg.rk.h_r && wl.rk.h_lo == wg.rk.h_lo);
    ck_assert(same_ticks(&tl, &tg));
    same_ticks_run(&tl, &tg, 30, GEAR_R(35.0), GEAR_R(-8.0), GEAR_R(1.5));
    ck_assert_int_eq(gear_tick_init_rk4_linear(&tl, &wl, &ml, 0.0, 0.0),
                     GEAR_ERR_STEP);
    ck_assert_int_eq(gear_tick_init_rk4_linear(&tl, &wl, &ml, 1e-3, 1e-3),
                     GEAR_ERR_UNSTABLE_STEP);
    ck_assert_int_eq(gear_tick_init_rk4_linear(NULL, &wl, &ml, 1e-3, 0.0),
                     GEAR_ERR_NULL);
    memset(&mesh, 0, sizeof mesh);
    mesh.backlash_m = 1e-5;
    ck_assert_int_eq(gear_model_set_mesh(&mg, &mesh), GEAR_OK);
    ck_assert_int_eq(gear_tick_init_rk4_linear(&tg, &wg, &mg, 1e-3, 0.0),
                     GEAR_ERR_RANGE);
    ck_assert_int_eq(gear_tick_init_rk4_linear(&tl, &wl, &ml, 1e-3, 0.0),
                     GEAR_OK);
    ck_assert_int_eq(gear_tick_set_inputs(&tl, GEAR_R(35.0), GEAR_R(0.0)),
                     GEAR_OK);
    ck_assert_int_eq(gear_tick_step(&tl), GEAR_OK);
    ck_assert_int_eq(gear_model_set_mesh(&ml, &mesh), GEAR_OK);
    kept = tick_state(&tl);
    ck_assert_int_eq(gear_tick_step(&tl), GEAR_ERR_RANGE);
    ck_assert(same_tick(&tl, &kept));
    ck_assert_uint_eq(tl.n, 1u);
}
END_TEST

/* The linear RK4 tick from a table (computed here, and the one exported in
 * gear_table1_tick_1ms.h): the same ticks as from the parameters, bit for
 * bit (wraps, torque changes, a state set); the exported table equal to the
 * computed one for this build's real type. */
START_TEST(rk4_table_equals_params)
{
    static gear_tick_rk4 wp, wt, we;
    static gear_tick_rk4_table tab;
    static gear_model mp, mt, me;
    const gear_tick_rk4_table *e = &gearc_tick_rk4_table;
    gear_tick tp, tt, te;
    gear_state s;
    ck_assert_int_eq(gear_model_init(&mp, &P), GEAR_OK);
    ck_assert_int_eq(gear_tick_init_rk4_linear(&tp, &wp, &mp, 1e-3, 0.0),
                     GEAR_OK);
    ck_assert_int_eq(gear_tick_rk4_table_compute(&tab, &P, 1e-3), GEAR_OK);
    ck_assert_uint_eq(tab.magic, GEAR_TICK_RK4_MAGIC);
    ck_assert_uint_eq(e->magic, GEAR_TICK_RK4_MAGIC);
    ck_assert_uint_eq(e->fingerprint, tab.fingerprint);
    ck_assert_uint_eq(e->fingerprint, gear_tick_fingerprint(&P, 1000u));
    ck_assert_uint_eq(e->tick_us, 1000u);
    ck_assert_uint_eq(e->substeps, wp.substeps);
    ck_assert(e->h_s == wp.rk.h && e->h == wp.rk.h_r && e->h_lo == wp.rk.h_lo);
    ck_assert(e->torque_max == tab.torque_max && e->rho == tab.rho &&
              e->inv_rg == tab.inv_rg && e->inv_Im == tab.inv_Im &&
              e->inv_Ip == tab.inv_Ip && e->inv_Ig == tab.inv_Ig &&
              e->inv_IL == tab.inv_IL && e->kc == tab.kc && e->qc == tab.qc &&
              e->kmb == tab.kmb && e->qmb == tab.qmb && e->rp == tab.rp &&
              e->rg == tab.rg && e->fc_rp == tab.fc_rp &&
              e->fc_rg == tab.fc_rg);
    ck_assert_int_eq(gear_tick_init_rk4_table(&tt, &wt, &mt, &tab, NULL),
                     GEAR_OK);
    ck_assert_int_eq(gear_tick_init_rk4_table(&te, &we, &me, e, &P), GEAR_OK);
    ck_assert(same_ticks(&tp, &tt) && same_ticks(&tp, &te));
    same_ticks_run(&tp, &tt, 40, GEAR_R(35.0), GEAR_R(-8.0), GEAR_R(1.5));
    ck_assert_int_eq(gear_tick_set_state(&te, &(gear_state){0}), GEAR_OK);
    ck_assert_int_eq(gear_tick_init_rk4_linear(&tp, &wp, &mp, 1e-3, 0.0),
                     GEAR_OK);
    same_ticks_run(&tp, &te, 40, GEAR_R(35.0), GEAR_R(-8.0), GEAR_R(1.5));
    s = tick_state(&tp);
    s.x[GEAR_X_W1] = GEAR_R(300.0);
    ck_assert_int_eq(gear_tick_set_state(&tp, &s), GEAR_OK);
    ck_assert_int_eq(gear_tick_set_state(&te, &s), GEAR_OK);
    same_ticks_run(&tp, &te, 20, GEAR_R(20.0), GEAR_R(0.0), GEAR_R(-3.0));
    ck_assert(tick_state(&tp).rev > 0);
    ck_assert_uint_eq(te.n, tp.n);
}
END_TEST

/* An RK4 table is refused for other parameters, another tick, the other
 * build or format, no substeps; NULLs. */
START_TEST(rk4_table_checked)
{
    static gear_tick_rk4 w;
    static gear_tick_rk4_table bad;
    static gear_model m;
    gear_tick tk;
    gear_params q = P;
    q.kmb = 2.0 * P.kmb;
    ck_assert_int_eq(
        gear_tick_init_rk4_table(&tk, &w, &m, &gearc_tick_rk4_table, &q),
        GEAR_ERR_RANGE);
    q = P;
    q.Im = 1.0000001 * P.Im;
    ck_assert_int_eq(
        gear_tick_init_rk4_table(&tk, &w, &m, &gearc_tick_rk4_table, &q),
        GEAR_ERR_RANGE);
    bad = gearc_tick_rk4_table;
    bad.tick_us = 999u;
    ck_assert_int_eq(gear_tick_init_rk4_table(&tk, &w, &m, &bad, &P),
                     GEAR_ERR_RANGE);
    bad = gearc_tick_rk4_table;
    bad.magic ^= 0x0cu; /* the other build's size */
    ck_assert_int_eq(gear_tick_init_rk4_table(&tk, &w, &m, &bad, NULL),
                     GEAR_ERR_RANGE);
    bad.magic = gearc_tick_table.magic; /* an EXACT table's magic */
    ck_assert_int_eq(gear_tick_init_rk4_table(&tk, &w, &m, &bad, NULL),
                     GEAR_ERR_RANGE);
    bad = gearc_tick_rk4_table;
    bad.substeps = 0u;
    ck_assert_int_eq(gear_tick_init_rk4_table(&tk, &w, &m, &bad, NULL),
                     GEAR_ERR_RANGE);
    ck_assert_int_eq(gear_tick_init_rk4_table(NULL, &w, &m, &bad, NULL),
                     GEAR_ERR_NULL);
    ck_assert_int_eq(gear_tick_init_rk4_table(&tk, &w, NULL, &bad, NULL),
                     GEAR_ERR_NULL);
    ck_assert_int_eq(gear_tick_rk4_table_compute(&bad, NULL, 1e-3),
                     GEAR_ERR_NULL);
    ck_assert_int_eq(gear_tick_rk4_table_compute(&bad, &P, 0.0), GEAR_ERR_STEP);
    ck_assert_uint_eq(bad.magic, 0u);
    ck_assert_int_eq(
        gear_tick_init_rk4_table(&tk, &w, &m, &gearc_tick_rk4_table, &P),
        GEAR_OK);
}
END_TEST

#if GEAR_NQ > 0
/* Zero integrands: a model with them steps through the generic RK4 step
 * (gear_rk4_stage.h's advance_with), one without through the linear-mesh
 * step (gear_rk4_advance_linear). */
static void zero_quad(const gear_model *m, const gear_real *y, gear_real tin,
                      gear_real tout, gear_real *f)
{
    int i;
    (void)m;
    (void)y;
    (void)tin;
    (void)tout;
    for (i = 0; i < GEAR_NQ; ++i) {
        f[i] = GEAR_R(0.0);
    }
}

/* The linear-mesh RK4 step equals the generic one bit for bit, through
 * gear_rk4_step (spinning at 3000 rpm, the angle wrapped every 20 ms,
 * torques changed) and through the RK4 tick. */
START_TEST(rk4_linear_step_equals_generic)
{
    static gear_tick_rk4 wl, wg;
    gear_tick tl, tg;
    gear_model ml, mg;
    gear_state s0;
    gear_rk4 rl, rg;
    int i;
    gear_model_init(&ml, &P);
    gear_model_init(&mg, &P);
    mg.quad = zero_quad;
    gear_model_set_torques(&ml, GEAR_R(35.0), GEAR_R(70.0));
    gear_model_set_torques(&mg, GEAR_R(35.0), GEAR_R(70.0));
    gear_state_init(&s0, &ml, GEAR_START_REST, 314.159265358979, 0.5, 0.0);
    gear_rk4_init(&rl, &ml, &s0, 1e-4 / 59.0, 0.0);
    gear_rk4_init(&rg, &mg, &s0, 1e-4 / 59.0, 0.0);
    for (i = 0; i < 30000; ++i) {
        if (i == 12000) {
            gear_model_set_torques(&ml, GEAR_R(-20.0), GEAR_R(3.0));
            gear_model_set_torques(&mg, GEAR_R(-20.0), GEAR_R(3.0));
        }
        gear_rk4_step(&rl);
        gear_rk4_step(&rg);
        ck_assert_msg(same_state(&rl.s, &rg.s), "step %d", i);
    }
    ck_assert(rl.s.rev > 0);
    ck_assert_int_eq(gear_tick_init_rk4(&tl, &wl, &ml, 1e-3, 0.0), GEAR_OK);
    ck_assert_int_eq(gear_tick_init_rk4(&tg, &wg, &mg, 1e-3, 0.0), GEAR_OK);
    ck_assert_int_eq(gear_tick_set_state(&tl, &s0), GEAR_OK);
    ck_assert_int_eq(gear_tick_set_state(&tg, &s0), GEAR_OK);
    same_ticks_run(&tl, &tg, 40, GEAR_R(35.0), GEAR_R(-5.0), GEAR_R(2.0));
}
END_TEST
#endif

/* The outputs: absolute angles and rates as gear_state_absolute gives
 * them, the mesh force as gear_model_mesh_force. */
START_TEST(read_outputs)
{
    gear_tick tk;
    gear_tick_out o;
    gear_model m;
    double th[4], om[4];
    int i;
    const double tol = GEAR_REAL_IS_FLOAT ? 2e-6 : 1e-13;
    gear_model_init(&m, &P);
    gear_tick_init_table(&tk, &gearc_tick_table, &P);
    gear_tick_set_inputs(&tk, GEAR_R(35.0), GEAR_R(2.0));
    for (i = 0; i < 40; ++i) {
        gear_tick_step(&tk);
    }
    gear_tick_read(&tk, &o);
    {
        const gear_state s = tick_state(&tk);
        gear_state_absolute(&s, &m, th, om);
    }
    for (i = 0; i < 4; ++i) {
        ck_assert_double_eq_tol(o.theta[i], th[i], tol * fabs(th[i]) + 1e-12);
        ck_assert_double_eq_tol(o.omega[i], om[i], tol * fabs(om[i]) + 1e-12);
    }
    ck_assert(o.theta1_rev == tk.s.rev);
    {
        const gear_state s = tick_state(&tk);
        ck_assert(o.mesh_deflection == s.x[GEAR_X_D]);
        ck_assert_double_eq_tol(o.mesh_force, gear_model_mesh_force(&m, s.x),
                                1e-5 * fabs(o.mesh_force));
    }
}
END_TEST

#if GEAR_REAL_IS_FLOAT
/* Reciprocals that overflow float are refused at init (Im = 1e-40: the
 * model's 1/Im; rg = 1e-40: the table's 1/rg). */
START_TEST(float_overflow_refused)
{
    static gear_tick_table tab;
    gear_model m;
    gear_params q = P;
    q.Im = 1e-40;
    ck_assert_int_eq(gear_model_init(&m, &q), GEAR_ERR_OVERFLOW);
    q = P;
    q.rg = 1e-40;
    ck_assert_int_eq(gear_tick_table_compute(&tab, &q, 1e-3),
                     GEAR_ERR_OVERFLOW);
}
END_TEST
#endif

int main(void)
{
    Suite *s = suite_create("tick");
    TCase *tc = tcase_create("tick");
    SRunner *sr;
    int failed;
    tcase_add_checked_fixture(tc, setup, NULL);
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, exact_tick_equals_discrete_stepper);
    tcase_add_test(tc, modal_tick_near_discrete_stepper);
    tcase_add_test(tc, modal_form_or_full_step);
    tcase_add_test(tc, modal_state_round_trip);
    tcase_add_test(tc, modal_form_random_models);
    tcase_add_test(tc, exported_table_equals_computed);
    tcase_add_test(tc, table_checked_against_model);
    tcase_add_test(tc, bad_inputs_refused_state_kept);
    tcase_add_test(tc, diverging_tick_refused);
    tcase_add_test(tc, rk4_tick_equals_substeps);
    tcase_add_test(tc, rk4_linear_init_equals_generic_init);
    tcase_add_test(tc, rk4_table_equals_params);
    tcase_add_test(tc, rk4_table_checked);
#if GEAR_NQ > 0
    tcase_add_test(tc, rk4_linear_step_equals_generic);
#endif
    tcase_add_test(tc, read_outputs);
#if GEAR_REAL_IS_FLOAT
    tcase_add_test(tc, float_overflow_refused);
#endif
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? 0 : 1;
}

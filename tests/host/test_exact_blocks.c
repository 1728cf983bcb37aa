/*
 * test_exact_blocks.c - `--solver exact --summary` with a sine torque
 * (issue 18): the terms block by block (gear_solve_exact_block.c: each
 * block of steps a set of quadratic forms in the run's point at its start
 * and the torques' phases) against the step-by-step closed form
 * (gear_solve_exact_pieces.c, gear_ex_step_curved), at every row. Both are
 * the exact solution through the stepper's sample polynomials from the
 * run's points, so they agree to rounding: within 1e-11 of each term and
 * 2e-12 of the row's input work (the step-by-step form's own error: its
 * balance residual reaches 1e-12 of the input work, a difference of the
 * Lyapunov forms at the two ends of each step). The blocks' balance closes
 * at every row within 1e-13 of the input work (with gear_analysis). Cases:
 * Table 1 driven by a sine (the bench's), a sine against a ramped load with
 * corners inside a step and on a step's end (those blocks step by step), rows
 * of 100 steps (blocks of 64 and 36), rows of one step, a sine load with a
 * phase, two sines, a ramp with a sine load. Also: the path is taken (the
 * blocks set up) for each.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#ifdef GEARC_HAVE_ANALYSIS
#include "gear_analysis.h"
#endif
#include "gear_case.h"
#include "gear_exact_energy_internal.h"
#include "gear_run.h"

#define MODEL                                                                  \
    "Im = 0.0012\nIp = 0.0012\nIg = 0.002\nIL = 0.0016\nkc = 163.33\n"         \
    "qc = 0.06\nkmb = 485303730.0\nqmb = 9429.55\nrp = 0.015\nrg = 0.03\n"     \
    "fc = 2333.33\nt_end = 0.02\noutput_dt = 0.0001\nsolver = exact\n"
#define MAX_ROWS 2100

static gear_case C;
static gear_run R;

typedef struct rows {
    size_t n;
    double q[MAX_ROWS][5], work[MAX_ROWS], resid[MAX_ROWS];
} rows;

static rows A, B;

static int keep(void *ctx, const gear_row *row)
{
    rows *r = ctx;
    ck_assert_uint_lt(r->n, MAX_ROWS);
    memcpy(r->q[r->n], row->q, sizeof r->q[0]);
#ifdef GEARC_HAVE_ANALYSIS
    {
        gear_energy e;
        gear_energy_from_run(&R, row, 0, &e);
        r->work[r->n] = e.input_work;
        r->resid[r->n] = e.residual;
    }
#else
    r->work[r->n] = fabs(row->q[0]) + fabs(row->q[1]);
#endif
    ++r->n;
    return 0;
}

static void run(const char *text, const char *const *set, size_t n_set)
{
    exact_energy e;
    ex_model x;
    ex_rows rw;
    gear_stats st;
    char msg[GEAR_CASE_MSG];
    double worst = 0.0, resid = 0.0, resid_steps = 0.0;
    size_t k;
    int i;
    ck_assert_msg(gear_case_load_buffer(&C, "b.params", text, strlen(text), set,
                                        n_set, msg) == 0,
                  "%s", msg);
    ck_assert_msg(gear_run_prepare(&R, &C, msg) == 0, "%s", msg);
    ck_assert_int_eq(gear_ex_init(&R, &e), 0);
    ck_assert_int_eq(gear_ex_model_init(&x, &R, &e), 0);
    ck_assert_int_eq(x.sine, 1);
    ck_assert_int_eq(
        gear_ex_rows_init(&rw, &x, R.h_exact,
                          (uint64_t)floor(C.output_dt / R.h_exact + 0.5)),
        0);
    ck_assert_int_eq(rw.on, 1);
    memset(&A, 0, sizeof A);
    memset(&B, 0, sizeof B);
    memset(&st, 0, sizeof st);
    ck_assert_msg(gear_ex_solve_profiles_by(&R, &e, 1, keep, &A, &st, msg) == 0,
                  "%s", msg);
    ck_assert_msg(gear_ex_solve_profiles_by(&R, &e, 0, keep, &B, &st, msg) == 0,
                  "%s", msg);
    ck_assert_uint_eq(A.n, B.n);
    ck_assert_uint_eq(A.n, R.n_rows);
    for (k = 0; k < A.n; ++k) {
        ck_assert_msg(fabs(A.resid[k]) <= 1e-13 * A.work[k],
                      "row %zu: residual %.3g J of %.3g", k, A.resid[k],
                      A.work[k]);
        resid = fmax(resid, fabs(A.resid[k]) / fmax(A.work[k], 1e-300));
        resid_steps =
            fmax(resid_steps, fabs(B.resid[k]) / fmax(B.work[k], 1e-300));
        for (i = 0; i < 5; ++i) {
            const double a = A.q[k][i], b = B.q[k][i];
            const double d = fabs(a - b);
            ck_assert_msg(d <= 1e-11 * fabs(b) + 2e-12 * A.work[k],
                          "row %zu term %d: blocks %.17g, steps %.17g", k, i, a,
                          b);
            if (k + 1 == A.n && fabs(b) > 1e-6 * A.work[k]) {
                worst = fmax(worst, d / fabs(b));
            }
        }
    }
    printf("exact blocks vs steps (%s): %.3g relative at the end; blocks' "
           "residual <= %.3g of the input work (steps': %.3g)\n",
           n_set > 0 ? set[0] : "defaults", worst, resid, resid_steps);
    gear_case_free(&C);
}

START_TEST(table1_driven_by_a_sine)
{
    run(MODEL "Tin_profile = sine 20 10 300\n", NULL, 0);
}
END_TEST

START_TEST(sine_against_a_ramped_load_with_corners)
{
    /* dt 1e-5: a corner on a step's end (0.003) and inside steps */
    static const char *const set[] = {"dt=1e-5"};
    run(MODEL "Tin_profile = sine 20 10 300\n"
              "Tout_profile = pwl 0 0 0.003 2 0.0060007 6 0.01234567 1\n",
        set, 1);
    run(MODEL "Tin_profile = sine 20 10 300\n"
              "Tout_profile = pwl 0 0 0.0060007 6\n",
        NULL, 0);
}
END_TEST

START_TEST(rows_of_100_steps_and_of_one)
{
    static const char *const hundred[] = {"dt=1e-5", "output_dt=1e-3"};
    static const char *const one[] = {"dt=1e-5", "output_dt=1e-5"};
    run(MODEL "Tin_profile = sine 20 10 300\n", hundred, 2);
    run(MODEL "Tin_profile = sine 20 10 300\n", one, 2);
}
END_TEST

START_TEST(sine_load_with_a_phase_two_sines_a_ramp)
{
    run(MODEL "Tin = 35\nTout_profile = sine 1 3 150 0.7\n", NULL, 0);
    run(MODEL "Tin_profile = sine 20 10 300 -1.1\n"
              "Tout_profile = sine 2 1 410 0.3\n",
        NULL, 0);
    run(MODEL "Tin_profile = pwl 0 0 0.004 35 0.00900003 20\n"
              "Tout_profile = sine 1 2 230\n",
        NULL, 0);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("exact_blocks");
    TCase *tc = tcase_create("blocks");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, table1_driven_by_a_sine);
    tcase_add_test(tc, sine_against_a_ramped_load_with_corners);
    tcase_add_test(tc, rows_of_100_steps_and_of_one);
    tcase_add_test(tc, sine_load_with_a_phase_two_sines_a_ramp);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    SRunner *sr = srunner_create(suite());
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? 0 : 1;
}

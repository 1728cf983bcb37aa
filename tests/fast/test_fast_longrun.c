/*
 * test_fast_longrun.c - 60 s at 3000 rpm under a balancing load, start =
 * steady, with the exact stepper at 1e-4 s (longrun_exact.c built for the
 * double and the float core): the float build within 1e-5 (relative) of the
 * double build in mesh deflection and within 1e-4 rad in every angle
 * (modulo 2 pi); the double build against the stage-wise RK4 run of
 * tests/longrun.c (the same motion by another method) within 1e-9 relative
 * in mesh deflection and 1e-6 rad; theta1(60 s) = 6000 pi.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define ROWS 61

typedef struct run_rows {
    int n;
    double th[ROWS][4], d[ROWS];
} run_rows;

static void run(const char *exe, run_rows *r)
{
    char cmd[1024];
    FILE *p;
    unsigned long sec;
    snprintf(cmd, sizeof cmd, "%s 60", exe);
    p = popen(cmd, "r");
    ck_assert_ptr_nonnull(p);
    r->n = 0;
    while (r->n < ROWS &&
           fscanf(p, "%lu %lf %lf %lf %lf %lf", &sec, &r->th[r->n][0],
                  &r->th[r->n][1], &r->th[r->n][2], &r->th[r->n][3],
                  &r->d[r->n]) == 6) {
        ++r->n;
    }
    ck_assert_int_eq(pclose(p), 0);
    ck_assert_int_eq(r->n, ROWS);
}

static double angle_diff(double a, double b)
{
    const double two_pi = 6.283185307179586;
    const double x = fmod(a - b, two_pi);
    return fmin(fabs(x), two_pi - fabs(x));
}

static void compare(const run_rows *a, const run_rows *b, double *angle,
                    double *defl)
{
    int k, j;
    *angle = *defl = 0.0;
    for (k = 0; k < ROWS; ++k) {
        for (j = 0; j < 4; ++j) {
            *angle = fmax(*angle, angle_diff(a->th[k][j], b->th[k][j]));
        }
        *defl = fmax(*defl, fabs(a->d[k] - b->d[k]) / fabs(b->d[k]));
    }
}

START_TEST(exact_float_tracks_double_at_3000rpm)
{
    static run_rows dbl, flt, rk4;
    double angle, defl;
    run(LONGRUN_EXACT_DOUBLE, &dbl);
    run(LONGRUN_EXACT_FLOAT, &flt);
    run(LONGRUN_RK4_DOUBLE, &rk4);
    ck_assert_double_eq_tol(dbl.th[ROWS - 1][0], 6000.0 * M_PI, 1e-7);
    compare(&flt, &dbl, &angle, &defl);
    fprintf(stderr,
            "exact float vs double: mesh deflection %.3g rel, angles "
            "%.3g rad\n",
            defl, angle);
    ck_assert_msg(defl <= 1e-5, "mesh deflection rel. error %g", defl);
    ck_assert_msg(angle <= 1e-4, "angle error %g rad", angle);
    compare(&dbl, &rk4, &angle, &defl);
    fprintf(stderr,
            "exact vs stage-wise RK4 (double): mesh deflection %.3g "
            "rel, angles %.3g rad\n",
            defl, angle);
    ck_assert_msg(defl <= 1e-9, "exact vs rk4 mesh deflection %g", defl);
    ck_assert_msg(angle <= 1e-6, "exact vs rk4 angle %g rad", angle);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("fast_longrun");
    TCase *tc = tcase_create("fast_longrun");
    SRunner *sr;
    int failed;
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, exact_float_tracks_double_at_3000rpm);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

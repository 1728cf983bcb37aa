/*
 * test_float_longrun.c - 60 s at 3000 rpm under a balancing load, start =
 * steady: the float build against the double build (longrun.c built twice).
 * Mesh deflection within 1e-5 relative, every angle within 1e-4 rad modulo
 * 2 pi (measured: 8.7e-9 and 2.0e-8 rad).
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

START_TEST(float_tracks_double_at_3000rpm)
{
    static run_rows dbl, flt;
    double worst_angle = 0.0, worst_d = 0.0;
    int k, j;
    run(LONGRUN_DOUBLE, &dbl);
    run(LONGRUN_FLOAT, &flt);
    for (k = 0; k < ROWS; ++k) {
        for (j = 0; j < 4; ++j) {
            worst_angle =
                fmax(worst_angle, angle_diff(flt.th[k][j], dbl.th[k][j]));
        }
        worst_d = fmax(worst_d, fabs(flt.d[k] - dbl.d[k]) / fabs(dbl.d[k]));
    }
    /* 60 s at 100 pi rad/s: theta1 = 6000 pi. */
    ck_assert_double_eq_tol(dbl.th[ROWS - 1][0], 6000.0 * M_PI, 1e-7);
    ck_assert_msg(worst_d <= 1e-5, "mesh deflection rel. error %g", worst_d);
    ck_assert_msg(worst_angle <= 1e-4, "angle error %g rad", worst_angle);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("float_longrun");
    TCase *tc = tcase_create("float_longrun");
    SRunner *sr;
    int failed;
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, float_tracks_double_at_3000rpm);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

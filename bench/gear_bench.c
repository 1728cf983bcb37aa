/* gear_bench.c - ns per RK4 step (median of 7 runs of 2e6 steps), Table 1
 * at its automatic step. Built for the double and the float core. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "gear/gear.h"

#define STEPS 2000000L
#define RUNS 7

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e9 * (double)ts.tv_sec + (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(void)
{
    static gear_params p;
    static gear_model m;
    gear_state s;
    gear_rk4 rk;
    double ns[RUNS], h;
    long i;
    int r;
    gear_params_table1(&p);
    gear_model_init(&m, &p);
    gear_model_set_torques(&m, GEAR_R(35.0), GEAR_R(0.0));
    gear_state_init(&s, &m, GEAR_START_REST, 0.0, 0.0, 0.0);
    h = gear_auto_step(&m, 1e-4);
    for (r = 0; r < RUNS; ++r) {
        double t0;
        gear_rk4_init(&rk, &m, &s, h, 0.0);
        t0 = now_ns();
        for (i = 0; i < STEPS; ++i) {
            gear_rk4_step(&rk);
        }
        ns[r] = (now_ns() - t0) / (double)STEPS;
        if (!gear_state_finite(&rk.s)) {
            return 1;
        }
    }
    qsort(ns, RUNS, sizeof ns[0], cmp);
    printf(
        "rk4 step (%s, stage-wise): median %.1f ns/step (min %.1f, max %.1f) "
        "over %d runs of %ld steps\n",
        sizeof(gear_real) == 4 ? "float" : "double", ns[RUNS / 2], ns[0],
        ns[RUNS - 1], RUNS, STEPS);
    return 0;
}

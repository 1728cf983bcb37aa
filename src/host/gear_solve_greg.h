/*
 * gear_solve_greg.h - private to gear_solve_energy*.c: Gregory's rule over
 * stretches of points at one spacing (the trapezoid sum with end
 * corrections from the 1st..6th differences, exact to degree 7), summed
 * with Neumaier's compensation.
 */
#ifndef GEAR_SOLVE_GREG_H
#define GEAR_SOLVE_GREG_H

#include <math.h>
#include <stdint.h>
#include <stddef.h>
#include <string.h>

#define GREG_K 6            /* end corrections up to the 6th differences */
#define GREG_P (GREG_K + 1) /* points used at each end */
#define GREG_RING 8u        /* the last points: a ring of 8 >= GREG_P */
#define GREG_F 6            /* v1^2, v2^2, F_d d', F_e d', Tin w1, -Tout w4 */

/* Gregory's rule over one stretch of points at spacing h. */
typedef struct greg_sum {
    double sum[GREG_F], comp[GREG_F]; /* sum of the points (Neumaier) */
    double head[GREG_P][GREG_F];      /* the first points */
    double tail[GREG_RING][GREG_F];   /* the last points */
    uint64_t n;                       /* points so far */
} greg_sum;

/* End weights by the number of differences used: the rule is
 * h (sum of the points - sum_i w[i] (f_i + f_{N-i})), the same weights at
 * both ends (c_k nabla^k f_N + (-1)^k c_k Delta^k f_0 puts (-1)^i C(k, i)
 * c_k on f_{N-i} and on f_i; w[0] has the trapezoid's 1/2 too). */
typedef double greg_weights_t[GREG_K + 1][GREG_P];

static inline void greg_weights(greg_weights_t greg_w)
{
    static const double c[GREG_K] = {1.0 / 12.0,      1.0 / 24.0,
                                     19.0 / 720.0,    3.0 / 160.0,
                                     863.0 / 60480.0, 275.0 / 24192.0};
    int kmax, k, i;
    for (kmax = 0; kmax <= GREG_K; ++kmax) {
        double *w = greg_w[kmax];
        for (i = 0; i < GREG_P; ++i) {
            w[i] = i == 0 ? 0.5 : 0.0;
        }
        for (k = 1; k <= kmax; ++k) {
            double binom = 1.0;
            for (i = 0; i <= k; ++i) {
                w[i] += ((i & 1) ? -1.0 : 1.0) * binom * c[k - 1];
                binom = binom * (double)(k - i) / (double)(i + 1);
            }
        }
    }
}

/* sum += v with the rounding error kept in comp (Neumaier's sum). */
static inline void add_comp(double *sum, double *comp, double v)
{
    const double t = *sum + v;
    *comp += fabs(*sum) >= fabs(v) ? (*sum - t) + v : (v - t) + *sum;
    *sum = t;
}

/* Sums of points taken outside greg_point (not among the first or the
 * last GREG_P of the stretch). */
static inline void greg_add(greg_sum *g, const double s[GREG_F], uint64_t count)
{
    int j;
    for (j = 0; j < GREG_F; ++j) {
        add_comp(&g->sum[j], &g->comp[j], s[j]);
    }
    g->n += count;
}

/* Point n of the stretch kept for the end corrections (f: the caller's,
 * not in g): in the ring, and among the first GREG_P in the head. */
static inline void greg_keep(greg_sum *g, const double f[GREG_F], uint64_t n)
{
    memcpy(g->tail[n % GREG_RING], f, sizeof g->tail[0]);
    if (n < GREG_P) {
        memcpy(g->head[n], f, sizeof g->head[0]);
    }
}

static inline void greg_point(greg_sum *g, const double f[GREG_F])
{
    int j;
    greg_keep(g, f, g->n);
    for (j = 0; j < GREG_F; ++j) {
        add_comp(&g->sum[j], &g->comp[j], f[j]);
    }
    ++g->n;
}

/* The integral over the stretch so far, in units of h (each channel's
 * corrections taken off in the order of i). */
static inline void greg_value(const greg_sum *g, const double *weights,
                              double out[GREG_F])
{
    const uint64_t n_int = g->n > 0 ? g->n - 1u : 0u; /* intervals */
    /* the two ends' points must not overlap */
    const int kmax = n_int / 2u < GREG_K ? (int)(n_int / 2u) : GREG_K;
    const double *w = weights + (size_t)kmax * GREG_P; /* greg_weights_t row */
    double v[GREG_F];
    int i, j;
    for (j = 0; j < GREG_F; ++j) {
        v[j] = g->sum[j] + g->comp[j];
    }
    for (i = 0; i <= kmax && (uint64_t)i < g->n; ++i) {
        const double *tail = g->tail[(g->n - 1u - (uint64_t)i) % GREG_RING];
        for (j = 0; j < GREG_F; ++j) {
            v[j] -= w[i] * (g->head[i][j] + tail[j]);
        }
    }
    for (j = 0; j < GREG_F; ++j) {
        out[j] = g->n < 2u ? 0.0 : v[j];
    }
}

#endif /* GEAR_SOLVE_GREG_H */

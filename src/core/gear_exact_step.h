/* gear_exact_step.h - private to the core: one step of the linear model's
 * step matrices (gear_discrete_coef), shared by the exact/propagator stepper
 * (gear_discrete.c) and the tick runtime (gear_tick.c): the only copy. */
#ifndef GEAR_EXACT_STEP_H
#define GEAR_EXACT_STEP_H

#include "gear/gear.h"
#include "gear/gear_discrete.h"
#include "gear_compensated.h"

/* The step's product is written out row by row for the 6 rows of z and
 * the th1 row without its zeros (fewest operations: what scalar FPUs such
 * as the Cortex-M4F's need; the same sums as the former 8-row column loop,
 * GEAR_DISCRETE_ROWS, which is gone). */

/* Row order of the step coefficients (gear_discrete_coef): pairs that sit
 * side by side in the state, then the two rigid-body rows. */
enum {
    GEAR_Q_S1 = 0,
    GEAR_Q_D = 1,
    GEAR_Q_V1 = 2,
    GEAR_Q_VD = 3,
    GEAR_Q_S2 = 4,
    GEAR_Q_V2 = 5,
    GEAR_Q_TH1 = 6,
    GEAR_Q_W1 = 7
};

/* One row of the step's product: dx_r = u_r + sum_j C[j][r] z_j. */
#if GEAR_EXACT_FMA
/* a chain of fused multiply-adds per row */
#define GEAR_EXACT_ROW(r)                                                      \
    GEAR_MAC(GEAR_MAC(GEAR_MAC(GEAR_MAC(GEAR_MAC(GEAR_MAC(u[r], C[0][r], z0),  \
                                                 C[1][r], z1),                 \
                                        C[2][r], z2),                          \
                               C[3][r], z3),                                   \
                      C[4][r], z4),                                            \
             C[5][r], z5)
#define GEAR_EXACT_ROW_TH1                                                     \
    GEAR_MAC(GEAR_MAC(GEAR_MAC(u[GEAR_Q_TH1], C[3][GEAR_Q_TH1], z3),           \
                      C[4][GEAR_Q_TH1], z4),                                   \
             C[5][GEAR_Q_TH1], z5)
#else
#define GEAR_EXACT_ROW(r)                                                      \
    (((u[r] + C[0][r] * z0) + (C[1][r] * z1 + C[2][r] * z2)) +                 \
     ((C[3][r] * z3 + C[4][r] * z4) + C[5][r] * z5))
/* the rigid-body row th1, with its zeros left out */
#define GEAR_EXACT_ROW_TH1                                                     \
    (u[GEAR_Q_TH1] + ((C[3][GEAR_Q_TH1] * z3 + C[4][GEAR_Q_TH1] * z4) +        \
                      C[5][GEAR_Q_TH1] * z5))
#endif

/* theta1's increment h w1 + inc_th of a step as hi + lo (h w1 exactly in
 * float, with the compensation terms of h and w1 = w1 + w1_lo): the rigid
 * rows' start, shared by the full and the modal step. w1 is the rate at
 * the step's start. */
GEAR_INLINE void gear_exact_h_w1(const gear_discrete_coef *c, gear_real w1,
                                 gear_real w1_lo, gear_real inc_th,
                                 gear_real *hi, gear_real *lo)
{
    gear_real p, e;
#if GEAR_REAL_IS_FLOAT
    /* h w1 exactly (Dekker), with the compensation terms of h and w1: in
     * float its rounding would otherwise dominate the angle's error. */
    gear_two_prod_split(c->h_r, c->h_hi, c->h_tail, w1, &p, &e);
#if GEAR_EXACT_FMA
    e = GEAR_MAC(GEAR_MAC(e, c->h_r, w1_lo), c->h_lo, w1) + inc_th;
#else
    e = (e + (c->h_r * w1_lo + c->h_lo * w1)) + inc_th;
#endif
#else
    /* the rounding of h w1 (1e-16 of the step's increment, as for the
     * increment's other terms) needs no compensation, and h_lo = 0 */
    p = c->h_r * w1;
    e = c->h_r * w1_lo + inc_th;
#endif
    *hi = p;
    *lo = e;
}

/* The rigid-body rows' end of a step (the full step): theta1 += h w1 +
 * inc_th (gear_exact_h_w1), w1 += inc_w, with the compensated sums of
 * gear_rk4. w1 is the rate at the step's start. Returns
 * gear_add_angle_near's far flag. */
GEAR_INLINE int gear_exact_rigid(gear_state *s, const gear_discrete_coef *c,
                                 gear_real w1, gear_real inc_th,
                                 gear_real inc_w)
{
    gear_real p, e;
    int far;
    gear_exact_h_w1(c, w1, s->w1_lo, inc_th, &p, &e);
    far = gear_add_angle_near(s, p, e);
    gear_add_rate(s, inc_w);
    return far;
}

/* Advance s by one step of c; u[r] holds the input terms of each state row
 * (rows of z: the G terms; th1: the torque part beyond h w1; w1: its
 * increment from the torques). The 6 x 6 product is written out row by row
 * (fixed sizes: no loop, no temporaries in memory) with short sums; theta1
 * and w1 then take the compensated sums of gear_rk4, with k.(dz) keeping
 * the momentum identities exact. Returns 1 when theta1 left [0, 2 pi) by
 * more than a revolution (or is not finite): gear_exact_advance then wraps
 * it with gear_wrap_angle_far; gear_exact_advance_near leaves that to its
 * caller (so that s can stay in registers). */
GEAR_INLINE int gear_exact_advance_near(gear_state *s,
                                        const gear_discrete_coef *c,
                                        const gear_real *u)
{
    const gear_real(*const C)[GEAR_NX] = c->C;
    gear_real *x = s->x;
    const gear_real w1 = x[GEAR_X_W1];
    const gear_real z0 = x[GEAR_X_S1], z1 = x[GEAR_X_D], z2 = x[GEAR_X_S2];
    const gear_real z3 = x[GEAR_X_V1], z4 = x[GEAR_X_VD], z5 = x[GEAR_X_V2];
    const gear_real d0 = GEAR_EXACT_ROW(GEAR_Q_S1);
    const gear_real d1 = GEAR_EXACT_ROW(GEAR_Q_D);
    const gear_real d2 = GEAR_EXACT_ROW(GEAR_Q_S2);
    const gear_real d3 = GEAR_EXACT_ROW(GEAR_Q_V1);
    const gear_real d4 = GEAR_EXACT_ROW(GEAR_Q_VD);
    const gear_real d5 = GEAR_EXACT_ROW(GEAR_Q_V2);
    const gear_real n0 = z0 + d0, n1 = z1 + d1, n2 = z2 + d2;
    const gear_real n3 = z3 + d3, n4 = z4 + d4, n5 = z5 + d5;
    const gear_real dth = GEAR_EXACT_ROW_TH1, dw = u[GEAR_Q_W1];
    gear_real inc_th, inc_w;
    x[GEAR_X_S1] = n0;
    x[GEAR_X_D] = n1;
    x[GEAR_X_S2] = n2;
    x[GEAR_X_V1] = n3;
    x[GEAR_X_VD] = n4;
    x[GEAR_X_V2] = n5;
#if GEAR_REAL_IS_FLOAT
    /* k times the changes as stored (n - z is exact): th1 and w1 stay
     * Th/J + k.s and L/J + k.v of the stored state also when a change
     * below half an ulp of z is lost. In float that happens at steady
     * speed (v1 settles at 2e-5 rad/s while s1 cannot move), and k.dz
     * would then run th1 off at 1.3e-5 rad/s. */
#if GEAR_EXACT_FMA
    inc_th =
        GEAR_MAC(GEAR_MAC(GEAR_MAC(dth, c->k[2], n2 - z2), c->k[1], n1 - z1),
                 c->k[0], n0 - z0);
    inc_w = GEAR_MAC(GEAR_MAC(GEAR_MAC(dw, c->k[2], n5 - z5), c->k[1], n4 - z4),
                     c->k[0], n3 - z3);
#else
    inc_th = (c->k[0] * (n0 - z0) + c->k[1] * (n1 - z1)) +
             (c->k[2] * (n2 - z2) + dth);
    inc_w = (c->k[0] * (n3 - z3) + c->k[1] * (n4 - z4)) +
            (c->k[2] * (n5 - z5) + dw);
#endif
#else
    /* In double the same effect is 1e-9 of float's (1e-12 rad in a
     * minute at 3000 rpm): k.dz, which saves the subtractions. */
    inc_th = (c->k[0] * d0 + c->k[1] * d1) + (c->k[2] * d2 + dth);
    inc_w = (c->k[0] * d3 + c->k[1] * d4) + (c->k[2] * d5 + dw);
#endif
    return gear_exact_rigid(s, c, w1, inc_th, inc_w);
}

static inline void gear_exact_advance(gear_state *s,
                                      const gear_discrete_coef *c,
                                      const gear_real *u)
{
    if (gear_exact_advance_near(s, c, u)) {
        gear_wrap_angle_far(s);
    }
}

/* The input rows u of torques (tin, tout) held over the step: the G0
 * columns on the rows of z, and tau = tin - rho tout through th_q[0] and
 * w_q[0] on th1 and w1. */
#if GEAR_EXACT_FMA
#define GEAR_EXACT_HELD_ROW(r)                                                 \
    GEAR_MAC(GEAR_MAC(c->Gu[2][r], c->Gu[1][r], tout), c->Gu[0][r], tin)
#else
#define GEAR_EXACT_HELD_ROW(r)                                                 \
    ((c->Gu[0][r] * tin + c->Gu[1][r] * tout) + c->Gu[2][r])
#endif
GEAR_INLINE void gear_exact_held_rows(const gear_discrete_coef *c,
                                      gear_real tin, gear_real tout,
                                      gear_real *u)
{
    const gear_real tau = tin - c->rho * tout;
    /* written out: fixed sizes, no loop */
    u[0] = GEAR_EXACT_HELD_ROW(0);
    u[1] = GEAR_EXACT_HELD_ROW(1);
    u[2] = GEAR_EXACT_HELD_ROW(2);
    u[3] = GEAR_EXACT_HELD_ROW(3);
    u[4] = GEAR_EXACT_HELD_ROW(4);
    u[5] = GEAR_EXACT_HELD_ROW(5);
    u[GEAR_Q_TH1] = c->th_q[0] * tau;
    u[GEAR_Q_W1] = c->w_q[0] * tau;
}

#endif /* GEAR_EXACT_STEP_H */

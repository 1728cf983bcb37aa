/* gear_rk4_linear.h - private to the core: one classic RK4 step of a model
 * with the paper's linear mesh and no quadratures (gear_rk4_linear.c). The
 * same step as gear_rk4_stage.h's advance_with on such a model, bit for bit
 * (its stages, weights, sums and compensated angle in the same order), with
 * the branches of the nonlinear mesh and of the quadratures taken out at
 * compile time: gear_rk4_step takes it for such a model, and the tick
 * runtime's RK4 stepper calls it alone (an RK4 application with the linear
 * mesh then links none of the generic step). */
#ifndef GEAR_RK4_LINEAR_H
#define GEAR_RK4_LINEAR_H

#include "gear/gear.h"
#include "gear_compensated.h"

/* The pieces both steps share (gear_rk4_stage.h includes this header), so
 * that their sums are the same code: */
static const gear_real SIXTH = GEAR_R(0.16666666666666666667);

/* Stage point y = x + c k, written out so it stays in registers. */
static inline void stage_point(const gear_real *x, const gear_real *k,
                               gear_real c, gear_real *y)
{
    y[GEAR_X_S1] = x[GEAR_X_S1] + c * k[GEAR_X_S1];
    y[GEAR_X_D] = x[GEAR_X_D] + c * k[GEAR_X_D];
    y[GEAR_X_S2] = x[GEAR_X_S2] + c * k[GEAR_X_S2];
    y[GEAR_X_V1] = x[GEAR_X_V1] + c * k[GEAR_X_V1];
    y[GEAR_X_VD] = x[GEAR_X_VD] + c * k[GEAR_X_VD];
    y[GEAR_X_V2] = x[GEAR_X_V2] + c * k[GEAR_X_V2];
}

/* The RK4 weights: (k1 + 2 k2 + 2 k3 + k4) / 6 of component i. */
#define GEAR_RK4_AVG(i)                                                        \
    (SIXTH * (k1[i] + GEAR_R(2.0) * (k2[i] + k3[i]) + k4[i]))

/* The step's end: x += h (k1 + 2 k2 + 2 k3 + k4) / 6, theta1 and w1 in
 * compensated form; w1 (the step's start) is still s->x[GEAR_X_W1]. */
GEAR_INLINE void gear_rk4_finish(gear_state *s, const gear_real *k1,
                                 const gear_real *k2, const gear_real *k3,
                                 const gear_real *k4, gear_real h,
                                 gear_real h_lo)
{
    const gear_real w1 = s->x[GEAR_X_W1];
    gear_real p, e;
    s->x[GEAR_X_S1] += h * GEAR_RK4_AVG(GEAR_X_S1);
    s->x[GEAR_X_D] += h * GEAR_RK4_AVG(GEAR_X_D);
    s->x[GEAR_X_S2] += h * GEAR_RK4_AVG(GEAR_X_S2);
    s->x[GEAR_X_V1] += h * GEAR_RK4_AVG(GEAR_X_V1);
    s->x[GEAR_X_VD] += h * GEAR_RK4_AVG(GEAR_X_VD);
    s->x[GEAR_X_V2] += h * GEAR_RK4_AVG(GEAR_X_V2);
    /* theta1 += h w1 + h^2/6 (a1' + a1'' + a1''') with w1 = x[4] + w1_lo:
     * the stage rates of theta1 are w1 plus the RK4 stage increments. */
    gear_two_prod(h, w1, &p, &e);
    gear_add_angle(s, p,
                   e + h * s->w1_lo + h_lo * w1 +
                       h * h * SIXTH *
                           (k1[GEAR_X_W1] + k2[GEAR_X_W1] + k3[GEAR_X_W1]));
    gear_add_rate(s, h * GEAR_RK4_AVG(GEAR_X_W1));
}

/* 1 when gear_rk4_advance_linear is the model's step: the linear mesh, and
 * no quadrature integrands. */
static inline int gear_rk4_is_linear(const gear_model *m)
{
#if GEAR_NQ > 0
    return !m->mesh.on && m->quad == NULL;
#else
    return !m->mesh.on;
#endif
}

/* One RK4 step of h (+ its compensation h_lo) with constant torques, N m,
 * for a model where gear_rk4_is_linear() holds. */
void gear_rk4_advance_linear(gear_state *s, const gear_model *m, gear_real tin,
                             gear_real tout, gear_real h, gear_real h_lo);

#endif /* GEAR_RK4_LINEAR_H */

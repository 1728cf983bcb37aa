/* gear_rk4_stage.h - private to the core: one classic RK4 step on the
 * relative state (its stages, weights and the compensated input-shaft
 * angle), shared by the plain stepper (gear_rk4.c) and the event-splitting
 * one (gear_rk4_events.c), so that neither calls the other: the event
 * stepper, reached from gear_rk4_step through the model's rk4_step_events
 * hook, takes its substeps from here, not back in gear_rk4.c. Included by
 * those two files only; the functions are static (each file its own copy,
 * compiled as before in gear_rk4.c). */
#ifndef GEAR_RK4_STAGE_H
#define GEAR_RK4_STAGE_H

#include "gear/gear.h"
#include "gear_compensated.h"
#include "gear_physics.h"
#include "gear_rk4_linear.h"

/* theta1 and w1 of a stage: only a mesh whose force depends on the pinion
 * angle reads them (theta1's own increment is formed by gear_add_angle,
 * gear_compensated.h). */
static inline void stage_angle(const gear_real *x, const gear_real *k,
                               gear_real c, gear_real *y)
{
    y[GEAR_X_TH1] = x[GEAR_X_TH1] + c * k[GEAR_X_TH1];
    y[GEAR_X_W1] = x[GEAR_X_W1] + c * k[GEAR_X_W1];
}

/* 1 when both torques are constant: no time needed (the time is a double,
 * in software on a single-precision FPU). */
static int inputs_constant(const gear_model *m)
{
    return m->tin.kind == GEAR_PROFILE_CONST &&
           m->tout.kind == GEAR_PROFILE_CONST;
}

/* Torques at the start, middle and end of a step (N m); pieces of the
 * profiles chosen at the midpoint. Constant inputs skip the evaluation. */
static void step_torques(const gear_model *m, gear_time t, gear_real h,
                         gear_real tin[3], gear_real tout[3])
{
    gear_time t_mid;
    if (inputs_constant(m)) {
        tin[0] = tin[1] = tin[2] = m->tin.value;
        tout[0] = tout[1] = tout[2] = m->tout.value;
        return;
    }
    t_mid = t + (gear_time)(GEAR_R(0.5) * h);
    gear_model_torques(m, t, t_mid, &tin[0], &tout[0]);
    gear_model_torques(m, t_mid, t_mid, &tin[1], &tout[1]);
    gear_model_torques(m, t + (gear_time)h, t_mid, &tin[2], &tout[2]);
}

/* One RK4 step of h with the torques at its start, middle and end. */
static void advance_with(gear_state *s, const gear_model *m,
                         const gear_real tin[3], const gear_real tout[3],
                         gear_real h, gear_real h_lo)
{
    const gear_real hh = GEAR_R(0.5) * h;
    gear_real k1[GEAR_NX], k2[GEAR_NX], k3[GEAR_NX], k4[GEAR_NX], y[GEAR_NX];
#if GEAR_NQ > 0
    gear_real f[4][GEAR_NQ];
    /* quad_frozen_only: only on a substep with a frozen piece */
    const int quad =
        m->quad != NULL && (!m->quad_frozen_only || m->mesh.piece >= 0);
    const int phase = m->mesh.phase || quad; /* quad reads the stage angle */
#else
    const int phase = m->mesh.phase;
#endif

    y[GEAR_X_TH1] = s->x[GEAR_X_TH1];
    y[GEAR_X_W1] = s->x[GEAR_X_W1];
    gear_physics_deriv(m, s->x, tin[0], tout[0], k1);
#if GEAR_NQ > 0
    if (quad) {
        m->quad(m, s->x, tin[0], tout[0], f[0]);
    }
#endif
    stage_point(s->x, k1, hh, y);
    if (phase) {
        stage_angle(s->x, k1, hh, y);
    }
    gear_physics_deriv(m, y, tin[1], tout[1], k2);
#if GEAR_NQ > 0
    if (quad) {
        m->quad(m, y, tin[1], tout[1], f[1]);
    }
#endif
    stage_point(s->x, k2, hh, y);
    if (phase) {
        stage_angle(s->x, k2, hh, y);
    }
    gear_physics_deriv(m, y, tin[1], tout[1], k3);
#if GEAR_NQ > 0
    if (quad) {
        m->quad(m, y, tin[1], tout[1], f[2]);
    }
#endif
    stage_point(s->x, k3, h, y);
    if (phase) {
        stage_angle(s->x, k3, h, y);
    }
    gear_physics_deriv(m, y, tin[2], tout[2], k4);
#if GEAR_NQ > 0
    if (quad) {
        int i;
        m->quad(m, y, tin[2], tout[2], f[3]);
        for (i = 0; i < GEAR_NQ; ++i) {
            s->q[i] += h * SIXTH *
                       (f[0][i] + GEAR_R(2.0) * (f[1][i] + f[2][i]) + f[3][i]);
        }
    }
#endif

    gear_rk4_finish(s, k1, k2, k3, k4, h, h_lo);
}

/* One RK4 step of h (+ its compensation h_lo) from t, the torques from the
 * profiles (gear_rk4_advance, gear.h). */
static void gear_rk4_stage_advance(gear_state *s, const gear_model *m,
                                   gear_time t, gear_real h, gear_real h_lo)
{
    gear_real tin[3], tout[3];
    step_torques(m, t, h, tin, tout);
    advance_with(s, m, tin, tout, h, h_lo);
}

/* t0 + n h from the step counter (gear_rk4_time, gear.h). */
static inline gear_time gear_rk4_stage_time(const gear_rk4 *self)
{
    /* n < 2^63: the signed conversion is one instruction on most FPUs. */
    return self->t0 + (gear_time)(int64_t)self->n * (gear_time)self->h;
}

#endif /* GEAR_RK4_STAGE_H */

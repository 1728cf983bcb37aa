/*
 * gear_solve_torque.h - private to gear_solve_energy_nl.c: a torque profile's
 * value at the run's consecutive points t_k = t0 + k h, as the works' T(t)
 * w need them, without a sin a point: a sine by rotation through the step's
 * angle from an anchor evaluated every TORQUE_ANCHOR points (as
 * gear_profile_eval: the same value there; between anchors the rotations'
 * rounding stays below ~1e-14 of the amplitude), the other kinds by
 * gear_profile_eval.
 */
#ifndef GEAR_SOLVE_TORQUE_H
#define GEAR_SOLVE_TORQUE_H

#include <math.h>

#include "gear/gear.h"

#define TORQUE_ANCHOR 64u /* points from one anchor to the next */
#define TORQUE_TWO_PI 6.283185307179586476925286766559

typedef struct point_torque {
    const gear_profile *p;
    int sine;
    double s, c;   /* sin and cos of the argument at the last point */
    double sd, cd; /* of the step's angle 2 pi f h */
    unsigned left; /* rotations before the next anchor */
} point_torque;

static inline void point_torque_init(point_torque *q, const gear_profile *p,
                                     double h)
{
    const double d = TORQUE_TWO_PI * (double)p->freq_hz * h;
    q->p = p;
    q->sine = p->kind == GEAR_PROFILE_SINE;
    q->s = q->c = 0.0;
    q->sd = sin(d);
    q->cd = cos(d);
    q->left = 0u;
}

/* The torque at the next point t (the previous call's t plus h), N m. */
static inline double point_torque_next(point_torque *q, gear_time t)
{
    const gear_profile *p = q->p;
    if (!q->sine) {
        return p->kind == GEAR_PROFILE_CONST
                   ? (double)p->value /* as gear_profile_eval */
                   : (double)gear_profile_eval(p, t, t);
    }
    if (q->left == 0u) {
        const double arg = TORQUE_TWO_PI * (double)p->freq_hz * (double)t +
                           (double)p->phase_rad;
        q->s = sin(arg);
        q->c = cos(arg);
        q->left = TORQUE_ANCHOR - 1u;
    } else {
        const double s = q->s * q->cd + q->c * q->sd;
        q->c = q->c * q->cd - q->s * q->sd;
        q->s = s;
        --q->left;
    }
    return (double)(p->offset + p->amp * (gear_real)q->s);
}

#endif /* GEAR_SOLVE_TORQUE_H */

/*
 * gear_discrete.h - fast paths for the linear model (constant mesh
 * stiffness, no backlash): one RK4 step as a matrix (the "propagator"), and
 * the exact discrete-time system of a step (zero/first-order hold).
 *
 * The model is x' = A x + B u with u = (Tin, Tout, 1) in the relative
 * coordinates of gear.h (gear_x_index: th1, s1, d, s2, w1, v1, vd, v2;
 * A and B from gear_linear_system). Over one step of length h, with the
 * inputs interpolated through their samples at the step's start, midpoint
 * and end (u0, um, u1) as
 *   u(t + sigma h) = u0 + sigma Delta + (2 sigma^2 - 2 sigma) delta2,
 *   Delta = u1 - u0,  delta2 = u0 - 2 um + u1   (0 <= sigma <= 1),
 * both kinds take the same form
 *   x_{n+1} = F x_n + G0 u0 + G1 Delta + G2 delta2.
 *
 *   GEAR_DISCRETE_EXACT: F = Phi = e^{hA}; G0 = Gamma0 = int_0^h e^{sA} ds B
 *     (zero-order hold), G1 = Gamma1 (first-order hold: the response to the
 *     ramp Delta), G2 = Gamma2 (the quadratic term). Exact to round-off for
 *     inputs that are constant or linear within each step (const, pwl and
 *     file profiles with their corners on step boundaries; corners inside a
 *     step split it). For sine profiles the quadratic through u0, um, u1
 *     leaves a hold error of at most h^3 |u'''| / (72 sqrt 3) in the torque;
 *     its symmetric (Simpson-like) shape cancels to first order over a step,
 *     so the local state error is O(h^5) and the global error 4th order in h
 *     (tests/core/test_fast.c: Tin = 20 + 15 sin(2 pi 300 t + 0.3) N m,
 *     normalised error 4.7e-8 at h = 1e-4 s, 2.9e-9 at 5e-5 s: ratio 16.0).
 *   GEAR_DISCRETE_RK4: F = R = I + hA + (hA)^2/2 + (hA)^3/6 + (hA)^4/24 and
 *     the G from the same stages: one classic RK4 step with the inputs
 *     sampled at t, t + h/2, t + h, exactly the method of gear_rk4_advance
 *     (the results agree to round-off).
 *
 * The matrices are computed in double at init, also in the float build
 * (which stores the step coefficients in float): e^{M} of the augmented
 * 17 x 17 system (x; u0; Delta-ramp; quadratic) by balancing (exact powers
 * of two), scaling to ||M||_1 <= 1 and a degree-18 Taylor polynomial, whose
 * truncation error is below 1/19! (8e-18) relative, then squaring in the
 * form E <- 2E + E^2 with E = e^M - I, so that F - I keeps full relative
 * accuracy for small steps. Cost: about 1e6 flops and 10 KB of stack, once.
 *
 * The step uses the structure of A: the vibration block z = (s1, d, s2, v1,
 * vd, v2) is closed given u, z_{n+1} = z_n + (F_zz - I) z_n + inputs (6 x 6),
 * and the input shaft follows from the chain's momentum identities
 *   w1  = L/J + k.(v1, vd, v2),   L'  = Tin - (rp/rg) Tout,
 *   th1 = Th/J + k.(s1, d, s2),   Th' = L,
 * (J = Im + Ip + (Ig + IL)(rp/rg)^2, k from the inertias), which hold for
 * the exact step and for RK4 alike (RK4 keeps linear invariants): theta1
 * and w1 advance by h w1 - h k.v + k.dz (th1) and k.dz (w1) plus the torque
 * terms, with the compensated sums of gear_rk4. Kept exact at the discrete
 * level (float: k times the increments as stored), they give no drift at
 * steady speed: 60 s at 3000 rpm in float stays within 1.3e-8 rad of the
 * double build, and the double build within 2e-12 rad of the stage-wise RK4.
 * A step: about 50 multiply-adds, no division; 12 ns in double on the
 * project's x86 host (bench/fast_bench.c; stage-wise RK4: 53 ns).
 */
#ifndef GEAR_DISCRETE_H
#define GEAR_DISCRETE_H

#include <stdint.h>

#include "gear/gear.h"

#ifdef __cplusplus
extern "C" {
#endif

#define GEAR_NZ 6 /* vibration block: s1, d, s2, v1, vd, v2 */
#define GEAR_NU 3 /* inputs: Tin (N m), Tout (N m), 1 (constant loads) */

typedef enum gear_discrete_kind {
    GEAR_DISCRETE_RK4 = 0,  /* one classic RK4 step as a matrix */
    GEAR_DISCRETE_EXACT = 1 /* the exact discretisation (ZOH/FOH) */
} gear_discrete_kind;

/* The matrices of one step in double, relative coordinates (row and column
 * order gear_x_index, input order Tin, Tout, 1). Fm holds F - I (F = Phi or
 * R): add the identity for F itself; Fm keeps its small entries exact. */
typedef struct gear_discrete_matrices {
    gear_discrete_kind kind;
    double h;                    /* step, s */
    double Fm[GEAR_NX][GEAR_NX]; /* F - I */
    double G0[GEAR_NX][GEAR_NU]; /* response to the held input u0 */
    double G1[GEAR_NX][GEAR_NU]; /* response to the ramp Delta */
    double G2[GEAR_NX][GEAR_NU]; /* response to the curvature delta2 */
} gear_discrete_matrices;

/* F, G0, G1, G2 for step h (s, > 0) of the model with parameters p.
 * GEAR_OK, or GEAR_ERR_NULL / the error of gear_params_validate /
 * GEAR_ERR_STEP (h not > 0 or not finite) / GEAR_ERR_RANGE (bad kind). */
int gear_discrete_matrices_compute(gear_discrete_matrices *self,
                                   const gear_params *p, double h,
                                   gear_discrete_kind kind);

/* Spectral radius of F's vibration block (the rigid-body pair of F has the
 * double eigenvalue 1 exactly). Above 1: unstable (RK4 above its limit). */
double gear_discrete_spectral_radius(const gear_discrete_matrices *self);

/* The step coefficients (what a step reads), in gear_real. (ro)
 * Laid out by columns over 8 rows so that the step's products vectorise;
 * rows in the order s1, d, v1, vd, s2, v2, th1, w1. C[j][q] is the gain of
 * z_j on row q (rows of z: F - I; th1: -h k on the rates; w1: 0), Gu[c][q]
 * that of input term c (Tin, Tout, 1 held; Delta Tin, Delta Tout; delta2
 * Tin, delta2 Tout) on the rows of z (0 on th1 and w1, which take
 * tau = Tin - rho Tout through w_q and th_q). */
typedef struct gear_discrete_coef {
    gear_real C[GEAR_NZ][GEAR_NX];
    gear_real Gu[7][GEAR_NX];
    gear_real k[3]; /* w1 = L/J + k.(v1, vd, v2), th1 = Th/J + k.(s1, d, s2) */
    gear_real
        w_q[3]; /* w1 gains of tau0, tauDelta, taudelta2: h/J (1, 1/2, -1/3) */
    gear_real th_q[3];      /* th1 gains: h^2/J (1/2, 1/6, -1/6) */
    gear_real rho;          /* rp/rg: tau = Tin - rho Tout */
    gear_real h_r, h_lo;    /* h = h_r + h_lo */
    gear_real h_hi, h_tail; /* Dekker split of h_r (for h w1 exactly) */
} gear_discrete_coef;

/* Coefficients from matrices (computed here or exported by gearc
 * --export-discrete); p gives J and k. GEAR_OK or GEAR_ERR_NULL. */
int gear_discrete_coef_init(gear_discrete_coef *self, const gear_params *p,
                            const gear_discrete_matrices *mats);

/* The stepper: caller-owned, like gear_rk4. Time t = t0 + n h from the
 * integer counter n. */
typedef struct gear_discrete {
    const gear_model *model; /* (ro) not owned */
    gear_state s;            /* the state; read it freely */
    uint64_t n;              /* (ro) steps taken */
    gear_time t0;            /* (ro) s */
    double h;                /* (ro) step, s */
    gear_discrete_kind kind; /* (ro) */
    gear_time next_corner;   /* (ro) next profile corner, or < 0 for none */
    gear_discrete_coef c;    /* (ro) */
    /* (ro) cache of the held-input terms for the last (tin, tout) */
    gear_real held_tin, held_tout, held_u[GEAR_NX]; /* input rows */
    int held_valid;
    /* (ro) after a gear_discrete_step with profiles: Tin, Tout (N m) as the
     * step sampled them at its end (on its last piece), for quadratures
     * along the run; not set by constant torques or step_torques */
    gear_real u_end[2];
} gear_discrete;

/* 1 when the model is linear and time-invariant (the fast paths apply).
 * 0 when a nonlinear mesh feature is on (gear_model_set_mesh). */
int gear_model_is_linear(const gear_model *m);

/* Compute the matrices for h and set up; the state is copied.
 * GEAR_OK; GEAR_ERR_NULL; GEAR_ERR_STEP (h not > 0); GEAR_ERR_UNSTABLE_STEP
 * (RK4 with h > m->h_max); GEAR_ERR_RANGE (bad kind, or the model is not
 * linear: use gear_rk4). Cost: see the top of this file (once). */
int gear_discrete_init(gear_discrete *self, const gear_model *m,
                       const gear_state *s0, double h, gear_time t0,
                       gear_discrete_kind kind);

/* The same from precomputed matrices (no matrix exponential: firmware with
 * the header of gearc --export-discrete). mats->h is the step. */
int gear_discrete_init_matrices(gear_discrete *self, const gear_model *m,
                                const gear_state *s0,
                                const gear_discrete_matrices *mats,
                                gear_time t0);

/* One step with the model's profiles (samples at t, t + h/2, t + h on the
 * piece of the step's midpoint, as gear_rk4). A profile corner strictly
 * inside the step splits it; the pieces' matrices are then computed on the
 * spot (about 1e6 flops and 10 KB of stack for EXACT; corners on step
 * boundaries cost nothing). */
void gear_discrete_step(gear_discrete *self);

/* One step with torques held over it (N m): the zero-order hold of a
 * real-time tick. No validation: pass finite values. About 60
 * multiply-adds; 12 more when the torques differ from the previous call. */
void gear_discrete_step_torques(gear_discrete *self, gear_real tin_Nm,
                                gear_real tout_Nm);

/* Time of step n: t0 + n h. */
gear_time gear_discrete_time(const gear_discrete *self);

/* Call after changing the model's profiles mid-run. */
void gear_discrete_inputs_changed(gear_discrete *self);

#ifdef __cplusplus
}
#endif

#endif /* GEAR_DISCRETE_H */

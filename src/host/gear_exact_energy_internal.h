/*
 * gear_exact_energy_internal.h - private to gear_solve_exact_energy.c and
 * gear_solve_exact_profile.c: the exact solver's one-pass --summary. The
 * Lyapunov matrices P_i of the vibration block z = (s1, d, s2, v1, vd, v2)
 * (gear_solve_exact_energy.c) serve both the constant-torque path (w =
 * z - z*, the equilibrium) and the time-varying one (w = z - p(t), the
 * polynomial particular solution of each step's input polynomial,
 * gear_solve_exact_profile.c).
 */
#ifndef GEAR_EXACT_ENERGY_INTERNAL_H
#define GEAR_EXACT_ENERGY_INTERNAL_H

#include "gear_run.h"

#define GEAR_EX_NZ 6

/* The block's variables in gear_x_index order, the rates last three. */
extern const int gear_ex_z_of[GEAR_EX_NZ];

typedef struct exact_energy {
    double P[3][GEAR_EX_NZ][GEAR_EX_NZ]; /* for v1, vd, v2, on w / scale */
    double scale[GEAR_EX_NZ];            /* balancing: z = scale . zhat */
    double zstar[GEAR_EX_NZ];            /* equilibrium (constant torques) */
    double Ah[GEAR_EX_NZ][GEAR_EX_NZ];   /* S^-1 A S / sigma, balanced */
    double sigma;                        /* the largest entry of S^-1 A S */
} exact_energy;

/* e for run r's linear model: 0, or -1 when the Lyapunov equations have no
 * well-conditioned solution (an undamped mode) or the model is not the
 * closed linear block this needs. */
int gear_ex_init(const gear_run *r, exact_energy *e);

/* (w / scale)^T P_i (w / scale) for the rate i (0: v1, 1: vd, 2: v2),
 * with w already divided by scale: the integral of w_i^2 from here to
 * infinity along w' = A w. */
double gear_ex_quad_form(const exact_energy *e, int i,
                         const double w[GEAR_EX_NZ]);

/* Time-varying torques (profiles): 1 when the path applies (e set up,
 * the block's A invertible), and the run with the terms. */
int gear_ex_profile_ready(const gear_run *r, const exact_energy *e);
int gear_ex_solve_profiles(const gear_run *r, const exact_energy *e,
                           gear_row_sink sink, void *ctx, gear_stats *st,
                           char *msg);

#endif /* GEAR_EXACT_ENERGY_INTERNAL_H */

/*
 * gear_solve_fast.h - host solvers on the linear model's fast paths
 * (gear_discrete.h), the --check figures and the matrix exporter.
 */
#ifndef GEAR_SOLVE_FAST_H
#define GEAR_SOLVE_FAST_H

#include <stdio.h>

#include "gear/gear_discrete.h"
#include "gear_run.h"

/* `--solver rk4`: RK4 as one propagator matrix per step when the model is
 * linear (gear_model_is_linear), the stage-wise core otherwise; the same
 * step r->h and results as gear_solve_rk4 to round-off. */
int gear_solve_rk4_fast(const gear_run *r, gear_row_sink sink, void *ctx,
                        gear_stats *st, char *msg);
/* With a quadrature hook attached (gear_model.quad: --summary), each row's
 * q holds the energy terms in the hook's order (gear_solve_energy.h). */

/* `--solver exact`: the exact discretisation with step dt when given, else
 * output_dt (one step per row). Exact to round-off for const, pwl and file
 * profiles (a corner inside a step splits it); sine: see gear_discrete.h. */
/* The exact solver's stepper for run r (the step and per_row steps a
 * row, st->desc set): 0, or 1 with msg (also for the nonlinear model). */
int gear_exact_stepper(const gear_run *r, gear_discrete *ds, uint64_t *per_row,
                       gear_stats *st, char *msg);

int gear_solve_exact(const gear_run *r, gear_row_sink sink, void *ctx,
                     gear_stats *st, char *msg);

/* The exact solver's step: dt when the case gives it, else output_dt. */
double gear_exact_step(const gear_run *r);

/* --check: spectral radii of Phi (exact step) and R (RK4 step r->h). */
void gear_fast_check(const gear_run *r, FILE *f);

/* Write a C header with the double and float matrices of the exact step of
 * tick_s seconds (tick_us for the name) to path (stdout when NULL; through
 * a temporary file and a rename otherwise). 0, 2 on bad input, 1 on a write
 * failure; msg set on failure. */
int gear_export_discrete(const gear_run *r, long tick_us, const char *path,
                         char *msg);

#endif /* GEAR_SOLVE_FAST_H */

/*
 * gear_arkode.h - the offline solvers: SUNDIALS ARKode on the core's one
 * right-hand side (gear_model_deriv, adapted with N_VGetArrayPointer), on
 * the same output grid and rows as the core's RK4. Host only; this header
 * includes no SUNDIALS header (gear_sundials_compat.h does, privately).
 *
 * State handed to ARKode (8 doubles, order gear_x_index): the core's
 * relative coordinates, except that y[0] and y[4] are the input shaft's
 * angle theta1 (rad) and rate w1 (rad/s) counted from their values at the
 * last restart, which are kept in the core's compensated form (revolutions,
 * angle within one, low parts). Rows are rebuilt as a gear_state and filled
 * by gear_run_row, so the CSV columns are exactly those of `rk4`.
 *
 * Torque-profile corners (pwl points of Tin and Tout) are never stepped
 * over: each solver stops at every corner (Set*StopTime), resets there, and
 * inside an interval evaluates the torques on that interval's piece
 * (gear_model_torques with t_seg = the interval's midpoint), as the core's
 * RK4 splits its steps.
 *
 * Mesh piece changes (arkode, arkode-implicit; a clearance, square-wave
 * stiffness or a crack): the RHS is the model
 * with its mesh piece frozen, ARKode's root finding stops at each of the
 * piece's boundaries (the core's gear_mesh_indicators; with separation =
 * force also the flanks' forces), the step that
 * found it is taken again up to the root, and ARKode is reset there in the
 * next piece, so no step has stages in two pieces (gear_arkode_events.c).
 * --summary lists the number of restarts.
 *
 * Tolerances (arkode, arkode-implicit): rtol = r->c->rtol or
 * GEAR_ARKODE_RTOL; a vector of absolute tolerances atol * scale_i with
 * atol = r->c->atol or GEAR_ARKODE_ATOL and scale 1 for the angles (rad)
 * and rates (rad/s), GEAR_ARKODE_SCALE_D for the mesh deflection (m) and
 * GEAR_ARKODE_SCALE_VD for its rate (m/s).
 *
 * Each returns 0, or 1 with msg (GEAR_CASE_MSG bytes) set on a runtime
 * failure: an ARKode flag < 0 (named, with the simulated time), a
 * non-finite state, or a sink that refused a row. st receives ARKode's
 * counters for --summary.
 */
#ifndef GEAR_ARKODE_H
#define GEAR_ARKODE_H

#include "gear_run.h"

#define GEAR_ARKODE_RTOL 1e-8     /* default relative tolerance */
#define GEAR_ARKODE_ATOL 1e-12    /* default absolute tolerance (scaled) */
#define GEAR_ARKODE_SCALE_D 1e-6  /* atol scale of the mesh deflection, m */
#define GEAR_ARKODE_SCALE_VD 1e-3 /* atol scale of its rate, m/s */
#define GEAR_ARKODE_MAX_STEPS                                                  \
    100000L /* internal steps per output interval,                             \
             */
#define GEAR_ARKODE_MAX_RATE                                                   \
    1e8 /* or per simulated second if more:                                    \
           beyond, ARK_TOO_MUCH_WORK (exit 1) */

/* `arkode`: adaptive explicit RK, ERKStep with ARKODE_VERNER_8_5_6
 * (8 stages, order 6, embedded order 5), named explicitly since the
 * default tables changed between SUNDIALS versions; loaded and given its
 * FSAL stage so that SUNDIALS 6.x runs it correctly (gear_arkode.c). */
int gear_solve_arkode(const gear_run *r, gear_row_sink sink, void *ctx,
                      gear_stats *st, char *msg);

/* `arkode-implicit`: ARKStep, fully implicit (the mesh terms are the stiff
 * part): the 5th-order, L-stable DIRK ARKODE_ARK548L2SA_DIRK_8_4_5 with a
 * dense direct linear solver. For the linear model, the exact (constant)
 * Jacobian, obtained from gear_model_deriv column by column, and ARKode is
 * told the problem is linear (one Newton iteration per stage); with a
 * nonlinear mesh, ARKode's difference-quotient Jacobian and full Newton. */
int gear_solve_arkode_implicit(const gear_run *r, gear_row_sink sink, void *ctx,
                               gear_stats *st, char *msg);

/* `arkode-rk4`: ERKStep with the classic RK4 table (built with
 * ARKodeButcherTable_Create; ARKode ships none) at the run's fixed step
 * r->h on the core's grid t = n h, one ARKode step per core step, split at
 * profile corners as the core splits: an independent check of the core's
 * stepper (for the linear mesh; the core also splits at the nonlinear
 * mesh's piece changes, which this does not). */
int gear_solve_arkode_rk4(const gear_run *r, gear_row_sink sink, void *ctx,
                          gear_stats *st, char *msg);

#endif /* GEAR_ARKODE_H */

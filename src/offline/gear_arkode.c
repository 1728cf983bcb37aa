/*
 * gear_arkode.c - SUNDIALS ARKode solvers on the core's right-hand side
 * (see gear_arkode.h): the driver (the output grid, restarts at profile
 * corners, the fixed-step pieces of arkode-rk4, the counters) and the
 * public solvers. The solver object, its RHS (gear_model_deriv(), nothing
 * else: ARKode's N_Vectors are handed to it through N_VGetArrayPointer)
 * and its set-up are in gear_arkode_setup.c.
 */
#define _POSIX_C_SOURCE 200809L
#include "gear_arkode_internal.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gear/gear_discrete.h" /* gear_model_is_linear */

/* ------------------------------------------------------------ counters */

static void read_counters(const ark_solver *a, long c[C_N])
{
    memset(c, 0, sizeof(long) * C_N);
    (void)GEAR_ARK(a->stepper, GetNumSteps)(a->mem, &c[C_STEPS]);
    (void)gear_sun_rhs_evals(a->stepper, a->mem, &c[C_RHS]);
    if (a->kind != ARK_KIND_RK4) {
        (void)GEAR_ARK(a->stepper, GetNumErrTestFails)(a->mem, &c[C_NETF]);
    }
    if (a->kind == ARK_KIND_DIRK) {
        (void)gear_sun_newton_iters(a->mem, &c[C_NNI]);
    }
}

/* Reset at (t, y) for the next interval, keeping the counters' sums and,
 * for the adaptive solvers, h0 or else the step ARKode would try next as
 * the first. */
int gear_ark_reset(ark_solver *a, double t, double h0, char *msg)
{
    long before[C_N], after[C_N];
    int i;
    read_counters(a, before);
    if (a->kind != ARK_KIND_RK4 && h0 > 0.0) {
        ARK_CHECK(a, "SetInitStep",
                  GEAR_ARK(a->stepper, SetInitStep)(a->mem, h0), t, msg);
    } else if (a->kind != ARK_KIND_RK4) {
        sunrealtype hnext = 0.0;
        if (GEAR_ARK(a->stepper, GetCurrentStep)(a->mem, &hnext) >= 0 &&
            hnext > 0.0) {
            ARK_CHECK(a, "SetInitStep",
                      GEAR_ARK(a->stepper, SetInitStep)(a->mem, hnext), t, msg);
        }
    }
    ARK_CHECK(a, "Reset", GEAR_ARK(a->stepper, Reset)(a->mem, t, a->y), t, msg);
    read_counters(a, after);
    for (i = 0; i < C_N; ++i) {
        if (after[i] < before[i]) {
            a->acc[i] += before[i];
        }
    }
    return 0;
}

/* --------------------------------------------------------- the driver */

/* Earliest profile corner strictly after t + tiny, or +inf. */
static double next_corner(const gear_model *m, double t, double tiny)
{
    double best = HUGE_VAL;
    const gear_profile *p[2];
    int i;
    p[0] = &m->tin;
    p[1] = &m->tout;
    for (i = 0; i < 2; ++i) {
        gear_time c, from = (gear_time)t;
        while (gear_profile_next_corner(p[i], from, &c)) {
            if ((double)c > t + tiny) {
                best = fmin(best, (double)c);
                break;
            }
            from = c;
        }
    }
    return best;
}

static int nonfinite(const ark_solver *a, double t, char *msg)
{
    snprintf(msg, GEAR_CASE_MSG,
             "%s: the solution went non-finite by "
             "t = %.9g s",
             a->name, t);
    return 1;
}

/* The row at t_row from the current state. */
static int emit(const ark_solver *a, const gear_run *r, double t_row,
                gear_row_sink sink, void *ctx, char *msg)
{
    gear_state s;
    gear_row row;
    memset(&s, 0, sizeof s);
    if (!gear_ark_current_state(a, &s)) {
        return nonfinite(a, t_row, msg);
    }
    gear_run_row(r, &s, t_row, &row);
    if (a->en.on) {
        gear_ark_energy_row(a, row.q);
    }
    if (sink(ctx, &row) != 0) {
        snprintf(msg, GEAR_CASE_MSG, "output failed at t = %.6g s", row.t);
        return 1;
    }
    return 0;
}

/* ARKode from its current point to target (its stop time), as
 * Evolve(ARK_NORMAL) would take it, but one step a call (ARK_ONE_STEP, the
 * same steps) so that the energy terms see every accepted step; the
 * library's per-call step limit kept by counting. */
static int evolve_steps(ark_solver *a, double target, sunrealtype *tret,
                        char *msg)
{
    long n = 0;
    for (;;) {
        const int flag = GEAR_ARK(a->stepper, Evolve)(a->mem, target, a->y,
                                                      tret, ARK_ONE_STEP);
        if (flag < 0) {
            return gear_ark_fail(a, "Evolve", flag, (double)*tret, msg);
        }
        (void)gear_ark_energy_step(a, (double)*tret);
        if (flag == ARK_TSTOP_RETURN || !((double)*tret < target)) {
            return 0;
        }
        if (a->max_steps > 0 && ++n >= a->max_steps) {
            return gear_ark_fail(a, "Evolve", ARK_TOO_MUCH_WORK, (double)*tret,
                                 msg);
        }
    }
}

/* arkode, arkode-implicit: intervals between corners; inside one, a stop at
 * every row (Set*StopTime: rows are ends of ARKode's own steps, never
 * interpolated). At a corner the state is rebased and ARKode reset. */
static int integrate_adaptive(ark_solver *a, const gear_run *r,
                              gear_row_sink sink, void *ctx, char *msg)
{
    const uint64_t n = r->n_rows;
    const double t_last = gear_run_row_time(r, n - 1u);
    /* times closer than this are one time (corners onto rows, ends) */
    const double tiny = 64.0 * DBL_EPSILON * fmax(t_last, r->c->output_dt);
    double t = 0.0;
    uint64_t k = 1;
    int moved = 0; /* ARKode has stepped since its last (re)start */
    if (emit(a, r, 0.0, sink, ctx, msg) != 0) {
        return 1;
    }
    while (k < n) {
        double t_end = next_corner(&r->model, t, tiny);
        if (t_end > t_last) {
            t_end = t_last;
        }
        if (moved) {
            gear_ark_fold(a);
            if (gear_ark_reset(a, t, 0.0, msg) != 0) {
                return 1;
            }
        }
        a->d.t_seg = (gear_time)(0.5 * (t + t_end));
        gear_ark_energy_restart(a, t);
        for (;;) {
            const double t_row = gear_run_row_time(r, k);
            const int at_row = t_row <= t_end + tiny;
            const double target = at_row ? t_row : t_end;
            if (target - t > tiny) {
                sunrealtype tret = t;
                gear_state s;
                int flag;
                ARK_CHECK(a, "SetStopTime",
                          GEAR_ARK(a->stepper, SetStopTime)(a->mem, target), t,
                          msg);
                if (a->ev.on) {
                    double te = t;
                    if (gear_ark_events_advance(a, target, tiny, &te, msg) !=
                        0) {
                        return 1;
                    }
                } else if (a->en.on) {
                    if (evolve_steps(a, target, &tret, msg) != 0) {
                        return 1;
                    }
                } else {
                    flag = GEAR_ARK(a->stepper, Evolve)(a->mem, target, a->y,
                                                        &tret, ARK_NORMAL);
                    if (flag < 0) {
                        return gear_ark_fail(a, "Evolve", flag, (double)tret,
                                             msg);
                    }
                }
                moved = 1;
                t = target;
                if (!gear_ark_current_state(a, &s)) {
                    return nonfinite(a, t, msg);
                }
            }
            if (at_row) {
                if (emit(a, r, t_row, sink, ctx, msg) != 0) {
                    return 1;
                }
                if (++k == n) {
                    break;
                }
            }
            if (target >= t_end - tiny) {
                break;
            }
        }
    }
    return 0;
}

/* One fixed step (or piece of a split step) from t_from of length hs.
 * ARKode is reset first when the state was rebased, the step length
 * changes, or a corner sits at t_from (new profile pieces). */
static int rk4_piece(ark_solver *a, double t_from, double hs, int restart,
                     int *moved, double *h_cur, char *msg)
{
    sunrealtype tret = t_from;
    int flag;
    a->d.t_seg = (gear_time)(t_from + 0.5 * hs); /* as gear_rk4_advance */
    if (*moved && (restart || !(hs == *h_cur))) {
        if (!(hs == *h_cur)) {
            ARK_CHECK(a, "SetFixedStep",
                      GEAR_ARK(a->stepper, SetFixedStep)(a->mem, hs), t_from,
                      msg);
        }
        if (gear_ark_reset(a, t_from, 0.0, msg) != 0) {
            return 1;
        }
    } else if (!(hs == *h_cur)) {
        ARK_CHECK(a, "SetFixedStep",
                  GEAR_ARK(a->stepper, SetFixedStep)(a->mem, hs), t_from, msg);
    }
    *h_cur = hs;
    flag = GEAR_ARK(a->stepper, Evolve)(a->mem, t_from + hs, a->y, &tret,
                                        ARK_ONE_STEP);
    if (flag < 0) {
        return gear_ark_fail(a, "Evolve", flag, (double)tret, msg);
    }
    *moved = 1;
    return 0;
}

/* arkode-rk4: the core's own step structure (gear_rk4_step): step n spans
 * [n h, (n+1) h] from the integer counter, and a step holding corners is
 * split at them; one ARKode step (ARK_ONE_STEP) per step or piece, so
 * there is no stop-time clipping (whose shortened steps, measured against
 * ARKode's accumulated time, drift from t = n h by round-off every row). */
static int integrate_fixed(ark_solver *a, const gear_run *r, gear_row_sink sink,
                           void *ctx, char *msg)
{
    const double h = r->h;
    /* durations this close to 0 are round-off (16 ulps of the end time) */
    const double tiny =
        16.0 * DBL_EPSILON * (double)r->n_rows * r->c->output_dt;
    uint64_t step = 0, k, i;
    int moved = 0, restart = 0;
    double h_cur = h;
    if (emit(a, r, 0.0, sink, ctx, msg) != 0) {
        return 1;
    }
    for (k = 1; k < r->n_rows; ++k) {
        for (i = 0; i < r->steps_per_row; ++i, ++step) {
            const double t0 = (double)step * h;
            const double t1 = (double)(step + 1u) * h;
            double t = t0, c = next_corner(&r->model, t0, 0.0);
            /* a corner on the step's start: the pieces change there */
            restart |= next_corner(&r->model, t0 - 0.5 * h, 0.0) <= t0;
            while (c > t && c < t1) {
                /* A piece within round-off of nothing (a corner on the grid
                 * in exact arithmetic, 1 ulp off it in t = n h) is not
                 * stepped: SUNDIALS 7 refuses it (ARK_TOO_CLOSE). A corner
                 * at the step's end is taken by the next step's restart,
                 * one at its start by a restart here. */
                if (t1 - c <= tiny) {
                    break;
                }
                if (c - t > tiny) {
                    if (rk4_piece(a, t, c - t, 1, &moved, &h_cur, msg) != 0) {
                        return 1;
                    }
                    t = c;
                } else {
                    restart = 1;
                }
                c = next_corner(&r->model, c, 0.0);
            }
            if (rk4_piece(a, t, t > t0 ? t1 - t : h, restart || t > t0, &moved,
                          &h_cur, msg) != 0) {
                return 1;
            }
            restart = t > t0; /* after a split the next step restarts too */
        }
        if (emit(a, r, gear_run_row_time(r, k), sink, ctx, msg) != 0) {
            return 1;
        }
        /* rebase at every row: theta1 and w1 stay compensated like the
         * core's (one extra RHS evaluation per row, at the restart) */
        gear_ark_fold(a);
        restart = 1;
    }
    return 0;
}

static void describe(const ark_solver *a, const gear_run *r, gear_stats *st)
{
    switch (a->kind) {
    case ARK_KIND_RK4:
        snprintf(st->desc, sizeof st->desc,
                 "arkode-rk4: ERKStep, classic RK4 table, fixed h = %.6g s "
                 "(%llu per output)",
                 r->h, (unsigned long long)r->steps_per_row);
        break;
    case ARK_KIND_DIRK:
        snprintf(
            st->desc, sizeof st->desc,
            "arkode-implicit: ARKStep DIRK ARK548L2SA_DIRK_8_4_5, dense LU, "
            "%s Jacobian, rtol %.3g, atol %.3g (scaled)",
            gear_model_is_linear(&r->model) ? "exact" : "difference-quotient",
            a->rtol, a->atol);
        break;
    case ARK_KIND_ERK:
    default:
        snprintf(st->desc, sizeof st->desc,
                 "arkode: ERKStep VERNER_8_5_6, rtol %.3g, atol %.3g (x1 rad, "
                 "rad/s; x%.0e m, x%.0e m/s)",
                 a->rtol, a->atol, GEAR_ARKODE_SCALE_D, GEAR_ARKODE_SCALE_VD);
        break;
    }
}

static int solve(const gear_run *r, ark_kind kind, const char *name,
                 gear_row_sink sink, void *ctx, gear_stats *st, char *msg)
{
    ark_solver a;
    long c[C_N];
    int rc;
    memset(&a, 0, sizeof a);
    a.kind = kind;
    a.name = name;
    a.stepper = kind == ARK_KIND_DIRK ? GEAR_ARKSTEP : GEAR_ERKSTEP;
    a.rtol = r->c->rtol > 0.0 ? r->c->rtol : GEAR_ARKODE_RTOL;
    a.atol = r->c->atol > 0.0 ? r->c->atol : GEAR_ARKODE_ATOL;
    describe(&a, r, st);
    rc = gear_ark_setup(&a, r, msg);
    if (rc == 0 && kind != ARK_KIND_RK4) {
        rc = gear_ark_events_init(&a, msg);
    }
    if (rc == 0) {
        gear_ark_energy_init(&a);
        rc = kind == ARK_KIND_RK4 ? integrate_fixed(&a, r, sink, ctx, msg)
                                  : integrate_adaptive(&a, r, sink, ctx, msg);
    }
    if (a.mem != NULL) {
        read_counters(&a, c);
        st->steps = a.acc[C_STEPS] + c[C_STEPS];
        st->rhs_evals = a.acc[C_RHS] + c[C_RHS];
        st->err_fails = a.acc[C_NETF] + c[C_NETF];
        st->newton_iters = a.acc[C_NNI] + c[C_NNI];
        /* a direct solver does one linear solve per Newton iteration */
        st->lin_solves = st->newton_iters;
        if (a.ev.on) {
            const size_t len = strlen(st->desc);
            snprintf(st->desc + len, sizeof st->desc - len,
                     "; restarted at %ld mesh piece changes%s", a.ev.roots,
                     a.ev.guards > 0 ? " and at step ends" : "");
        }
    }
    gear_ark_teardown(&a);
    return rc;
}

int gear_solve_arkode(const gear_run *r, gear_row_sink sink, void *ctx,
                      gear_stats *st, char *msg)
{
    return solve(r, ARK_KIND_ERK, "arkode", sink, ctx, st, msg);
}

int gear_solve_arkode_implicit(const gear_run *r, gear_row_sink sink, void *ctx,
                               gear_stats *st, char *msg)
{
    return solve(r, ARK_KIND_DIRK, "arkode-implicit", sink, ctx, st, msg);
}

int gear_solve_arkode_rk4(const gear_run *r, gear_row_sink sink, void *ctx,
                          gear_stats *st, char *msg)
{
    return solve(r, ARK_KIND_RK4, "arkode-rk4", sink, ctx, st, msg);
}

#if defined(SUNDIALS_ENABLE_PYTHON)
/* SUNDIALS built for its Python bindings (SUNDIALS_ENABLE_PYTHON, as in the
 * sundials4py wheel's static libraries that make test builds against): the
 * libraries call these destructors of the function tables that only the
 * Python layer creates and attaches. A C program never attaches one, so
 * there is nothing to free; the no-ops let the libraries link. They live in
 * this object because it is the one the linker takes from gear_offline. */
void SUNContextFunctionTable_Destroy(void *ptr);
void SUNLinearSolverFunctionTable_Destroy(void *ptr);
void SUNLoggerFunctionTable_Destroy(void *ptr);
void SUNNonlinearSolverFunctionTable_Destroy(void *ptr);
void SUNStepperFunctionTable_Destroy(void *ptr);
void arkode_user_supplied_fn_table_destroy(void *ptr);
void mristepinnerstepper_user_supplied_fn_table_destroy(void *ptr);

void SUNContextFunctionTable_Destroy(void *ptr)
{
    (void)ptr;
}
void SUNLinearSolverFunctionTable_Destroy(void *ptr)
{
    (void)ptr;
}
void SUNLoggerFunctionTable_Destroy(void *ptr)
{
    (void)ptr;
}
void SUNNonlinearSolverFunctionTable_Destroy(void *ptr)
{
    (void)ptr;
}
void SUNStepperFunctionTable_Destroy(void *ptr)
{
    (void)ptr;
}
void arkode_user_supplied_fn_table_destroy(void *ptr)
{
    (void)ptr;
}
void mristepinnerstepper_user_supplied_fn_table_destroy(void *ptr)
{
    (void)ptr;
}
#endif

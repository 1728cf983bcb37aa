/*
 * gear_arkode.c - SUNDIALS ARKode solvers on the core's right-hand side
 * (see gear_arkode.h). The physics is gear_model_deriv(), nothing else:
 * ARKode's N_Vectors are handed to it through N_VGetArrayPointer.
 */
#define _POSIX_C_SOURCE 200809L
#include "gear_arkode.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gear_sundials_compat.h"

#if GEAR_REAL_IS_FLOAT
#error "the ARKode solvers integrate in double: link the double core"
#endif

#define TWO_PI 6.283185307179586476925286766559

typedef enum ark_kind {
    ARK_KIND_ERK = 0,  /* arkode */
    ARK_KIND_DIRK = 1, /* arkode-implicit */
    ARK_KIND_RK4 = 2   /* arkode-rk4 */
} ark_kind;

/* user_data of the RHS: the model and the time that picks the torque
 * profiles' pieces for the current interval between corners. */
typedef struct seg_data {
    const gear_model *m;
    gear_time t_seg;
    double J[GEAR_NX][GEAR_NX]; /* arkode-implicit: the constant Jacobian */
} seg_data;

/* Counters, summed over resets (some versions zero them on a reset). */
enum { C_STEPS, C_RHS, C_NETF, C_NNI, C_NSETUPS, C_NJAC, C_N };

typedef struct ark_solver {
    ark_kind kind;
    gear_stepper stepper;
    const char *name;
    double rtol, atol;
    SUNContext ctx;
    N_Vector y, abstol;
    SUNMatrix A;
    SUNLinearSolver LS;
    ARKodeButcherTable B;
    void *mem;
    seg_data d;
    long acc[C_N];
} ark_solver;

/* ------------------------------------------------ the RHS and Jacobian */

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user_data)
{
    const seg_data *d = (const seg_data *)user_data;
    gear_real tin, tout;
    gear_model_torques(d->m, (gear_time)t, d->t_seg, &tin, &tout);
    gear_model_deriv(d->m, N_VGetArrayPointer(y), tin, tout,
                     N_VGetArrayPointer(ydot));
    return 0;
}

static int jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J,
               void *user_data, N_Vector tmp1, N_Vector tmp2, N_Vector tmp3)
{
    const seg_data *d = (const seg_data *)user_data;
    sunindextype i, j;
    (void)t;
    (void)y;
    (void)fy;
    (void)tmp1;
    (void)tmp2;
    (void)tmp3;
    for (j = 0; j < GEAR_NX; ++j) {
        for (i = 0; i < GEAR_NX; ++i) {
            SM_ELEMENT_D(J, i, j) = d->J[i][j];
        }
    }
    return 0;
}

/* The model is affine in the state (eqs. 1-4 are linear), so column j of
 * the Jacobian is deriv(e_j) - deriv(0), exact to round-off: derived from
 * the one physics function, not written out a second time. */
static void model_jacobian(const gear_model *m, double J[GEAR_NX][GEAR_NX])
{
    gear_real y[GEAR_NX] = {0}, f0[GEAR_NX], f1[GEAR_NX];
    int i, j;
    gear_model_deriv(m, y, GEAR_R(0.0), GEAR_R(0.0), f0);
    for (j = 0; j < GEAR_NX; ++j) {
        y[j] = GEAR_R(1.0);
        gear_model_deriv(m, y, GEAR_R(0.0), GEAR_R(0.0), f1);
        y[j] = GEAR_R(0.0);
        for (i = 0; i < GEAR_NX; ++i) {
            J[i][j] = (double)(f1[i] - f0[i]);
        }
    }
}

/* ------------------------------------------------------- state mapping */

/* ARKode's y from a core state: whole theta1 in y[0], whole w1 in y[4]. */
static void y_from_state(const gear_state *s, const gear_model *m, double *y)
{
    double theta[4], omega[4];
    int i;
    gear_state_absolute(s, m, theta, omega);
    for (i = 0; i < GEAR_NX; ++i) {
        y[i] = (double)s->x[i];
    }
    y[GEAR_X_TH1] = theta[0];
    y[GEAR_X_W1] = omega[0];
}

/* A core state from ARKode's y (0 when it is not representable). */
static int state_from_y(const double *y, gear_state *s)
{
    double rev;
    int i;
    for (i = 0; i < GEAR_NX; ++i) {
        if (!isfinite(y[i])) {
            return 0;
        }
        s->x[i] = (gear_real)y[i];
    }
    rev = floor(y[GEAR_X_TH1] / TWO_PI);
    if (fabs(rev) > 2147483647.0) {
        return 0;
    }
    s->rev = (int32_t)rev;
    gear_split_double(y[GEAR_X_TH1] - rev * TWO_PI, &s->x[GEAR_X_TH1],
                      &s->th1_lo);
    gear_split_double(y[GEAR_X_W1], &s->x[GEAR_X_W1], &s->w1_lo);
    return 1;
}

/* ----------------------------------------------------------- messages */

static const char *flag_hint(ark_kind kind, int flag)
{
    if (flag == ARK_TOO_MUCH_WORK) {
        return kind == ARK_KIND_ERK
                   ? " (too many steps per output interval: a very stiff "
                     "mesh? try --solver arkode-implicit)"
                   : " (too many steps per output interval)";
    }
    if (flag == ARK_TOO_MUCH_ACC) {
        return " (tolerances too tight for double precision: raise --rtol/--atol)";
    }
    return "";
}

static int ark_fail(const ark_solver *a, const char *call, int flag,
                    double t, char *msg)
{
    char *name = gear_sun_flag_name(a->stepper, (long)flag);
    snprintf(msg, GEAR_CASE_MSG, "%s: ARKode %s failed with %s (flag %d) at "
             "t = %.9g s%s",
             a->name, call, name != NULL ? name : "an unknown flag", flag, t,
             flag_hint(a->kind, flag));
    free(name);
    return 1;
}

#define ARK_CHECK(a, call, expr, t, msg)                                       \
    do {                                                                       \
        const int flag_ = (expr);                                              \
        if (flag_ < 0) {                                                       \
            return ark_fail((a), (call), flag_, (t), (msg));                   \
        }                                                                      \
    } while (0)

/* ------------------------------------------------------------ set-up */

static void teardown(ark_solver *a)
{
    if (a->mem != NULL) {
        gear_sun_free(a->stepper, &a->mem);
    }
    if (a->LS != NULL) {
        (void)SUNLinSolFree(a->LS);
    }
    if (a->A != NULL) {
        SUNMatDestroy(a->A);
    }
    if (a->B != NULL) {
        ARKodeButcherTable_Free(a->B);
    }
    if (a->abstol != NULL) {
        N_VDestroy(a->abstol);
    }
    if (a->y != NULL) {
        N_VDestroy(a->y);
    }
    if (a->ctx != NULL) {
        (void)SUNContext_Free(&a->ctx);
    }
}

static int alloc_fail(const ark_solver *a, const char *what, char *msg)
{
    snprintf(msg, GEAR_CASE_MSG, "%s: could not create the SUNDIALS %s",
             a->name, what);
    return 1;
}

/* SUNDIALS up to at least 6.4.1 takes every explicit table whose last node
 * is c_s = 1 for first-same-as-last and reuses its last stage as
 * f(t_n+1, y_n+1) (llnl/sundials#311): wrong unless the last row of A is b.
 * Classic RK4 and Verner 8-5-6 are such tables; 6.4.1 silently ran neither.
 * Appending the FSAL stage (c = 1, row of A = b, weight 0) gives the same
 * method under the old check and the fixed one, at the same cost of one new
 * RHS evaluation per stage. Consumes B. */
#define MAX_STAGES 16
static ARKodeButcherTable with_fsal_stage(ARKodeButcherTable B)
{
    sunrealtype c[MAX_STAGES], A[MAX_STAGES * MAX_STAGES], b[MAX_STAGES],
        d[MAX_STAGES];
    ARKodeButcherTable out;
    int s, n, i, j, fsal = 1;
    if (B == NULL) {
        return NULL;
    }
    s = B->stages;
    for (j = 0; j < s; ++j) {
        fsal = fsal && B->A[s - 1][j] == B->b[j];
    }
    if (!(B->c[s - 1] == 1.0) || fsal) {
        return B; /* read correctly by every version */
    }
    n = s + 1;
    if (n > MAX_STAGES) {
        ARKodeButcherTable_Free(B);
        return NULL;
    }
    memset(A, 0, sizeof A);
    for (i = 0; i < s; ++i) {
        c[i] = B->c[i];
        b[i] = B->b[i];
        d[i] = B->d != NULL ? B->d[i] : 0.0;
        for (j = 0; j < s; ++j) {
            A[i * n + j] = B->A[i][j];
        }
        A[s * n + i] = B->b[i];
    }
    c[s] = 1.0;
    b[s] = 0.0;
    d[s] = 0.0;
    out = ARKodeButcherTable_Create(n, B->q, B->p, c, A, b,
                                    B->d != NULL ? d : NULL);
    ARKodeButcherTable_Free(B);
    return out;
}

/* The classic RK4 tableau (c, A row-major, b), no embedding; with its FSAL
 * stage appended (see above). */
static ARKodeButcherTable classic_rk4(void)
{
    sunrealtype c[4] = {0.0, 0.5, 0.5, 1.0};
    sunrealtype A[16] = {0.0, 0.0, 0.0, 0.0,
                         0.5, 0.0, 0.0, 0.0,
                         0.0, 0.5, 0.0, 0.0,
                         0.0, 0.0, 1.0, 0.0};
    sunrealtype b[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
    return with_fsal_stage(ARKodeButcherTable_Create(4, 4, 0, c, A, b, NULL));
}

static int setup(ark_solver *a, const gear_run *r, char *msg)
{
    double *y;
    int i;
    if (SUNContext_Create(GEAR_SUN_COMM_NULL, &a->ctx) != 0 || a->ctx == NULL) {
        a->ctx = NULL;
        return alloc_fail(a, "context", msg);
    }
    a->y = N_VNew_Serial(GEAR_NX, a->ctx);
    a->abstol = N_VNew_Serial(GEAR_NX, a->ctx);
    if (a->y == NULL || a->abstol == NULL) {
        return alloc_fail(a, "vectors", msg);
    }
    y = N_VGetArrayPointer(a->y);
    y_from_state(&r->s0, &r->model, y);
    for (i = 0; i < GEAR_NX; ++i) {
        NV_Ith_S(a->abstol, i) = a->atol;
    }
    NV_Ith_S(a->abstol, GEAR_X_D) = a->atol * GEAR_ARKODE_SCALE_D;
    NV_Ith_S(a->abstol, GEAR_X_VD) = a->atol * GEAR_ARKODE_SCALE_VD;
    a->d.m = &r->model;
    a->d.t_seg = 0.0;

    if (a->kind == ARK_KIND_DIRK) {
        a->stepper = GEAR_ARKSTEP;
        a->mem = ARKStepCreate(NULL, rhs, 0.0, a->y, a->ctx);
    } else {
        a->stepper = GEAR_ERKSTEP;
        a->mem = ERKStepCreate(rhs, 0.0, a->y, a->ctx);
    }
    if (a->mem == NULL) {
        return alloc_fail(a, "integrator", msg);
    }
    gear_sun_quiet(a->ctx, a->mem, a->stepper);
    ARK_CHECK(a, "SetUserData", GEAR_ARK(a->stepper, SetUserData)(a->mem, &a->d),
              0.0, msg);
    ARK_CHECK(a, "SetMaxNumSteps",
              GEAR_ARK(a->stepper, SetMaxNumSteps)(a->mem, GEAR_ARKODE_MAX_STEPS),
              0.0, msg);

    switch (a->kind) {
    case ARK_KIND_ERK:
        a->B = with_fsal_stage(ARKodeButcherTable_LoadERK(ARKODE_VERNER_8_5_6));
        if (a->B == NULL) {
            return alloc_fail(a, "Butcher table", msg);
        }
        ARK_CHECK(a, "ERKStepSetTable", ERKStepSetTable(a->mem, a->B), 0.0, msg);
        ARK_CHECK(a, "SVtolerances",
                  GEAR_ARK(a->stepper, SVtolerances)(a->mem, a->rtol, a->abstol),
                  0.0, msg);
        break;
    case ARK_KIND_RK4:
        a->B = classic_rk4();
        if (a->B == NULL) {
            return alloc_fail(a, "Butcher table", msg);
        }
        ARK_CHECK(a, "ERKStepSetTable", ERKStepSetTable(a->mem, a->B), 0.0, msg);
        ARK_CHECK(a, "SetFixedStep",
                  GEAR_ARK(a->stepper, SetFixedStep)(a->mem, r->h), 0.0, msg);
        break;
    case ARK_KIND_DIRK:
    default:
        ARK_CHECK(a, "ARKStepSetTableNum",
                  ARKStepSetTableNum(a->mem, ARKODE_ARK548L2SA_DIRK_8_4_5,
                                     ARKODE_ERK_NONE),
                  0.0, msg);
        ARK_CHECK(a, "SVtolerances",
                  GEAR_ARK(a->stepper, SVtolerances)(a->mem, a->rtol, a->abstol),
                  0.0, msg);
        model_jacobian(&r->model, a->d.J);
        a->A = SUNDenseMatrix(GEAR_NX, GEAR_NX, a->ctx);
        if (a->A == NULL) {
            return alloc_fail(a, "dense matrix", msg);
        }
        a->LS = SUNLinSol_Dense(a->y, a->A, a->ctx);
        if (a->LS == NULL) {
            return alloc_fail(a, "dense linear solver", msg);
        }
#if GEAR_ARKODE_SHARED_API
        ARK_CHECK(a, "SetLinearSolver", ARKodeSetLinearSolver(a->mem, a->LS, a->A),
                  0.0, msg);
        ARK_CHECK(a, "SetJacFn", ARKodeSetJacFn(a->mem, jac), 0.0, msg);
        ARK_CHECK(a, "SetLinear", ARKodeSetLinear(a->mem, 0), 0.0, msg);
#else
        ARK_CHECK(a, "SetLinearSolver", ARKStepSetLinearSolver(a->mem, a->LS, a->A),
                  0.0, msg);
        ARK_CHECK(a, "SetJacFn", ARKStepSetJacFn(a->mem, jac), 0.0, msg);
        ARK_CHECK(a, "SetLinear", ARKStepSetLinear(a->mem, 0), 0.0, msg);
#endif
        break;
    }
    return 0;
}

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
        gear_sun_implicit_stats(a->mem, &c[C_NNI], &c[C_NSETUPS], &c[C_NJAC]);
    }
}

/* Reset at (t, y) for the next interval, keeping the counters' sums and,
 * for the adaptive solvers, the last step size as the first guess. */
static int reset_at(ark_solver *a, double t, char *msg)
{
    long before[C_N], after[C_N];
    int i;
    read_counters(a, before);
    if (a->kind != ARK_KIND_RK4) {
        sunrealtype hlast = 0.0;
        if (GEAR_ARK(a->stepper, GetLastStep)(a->mem, &hlast) >= 0 && hlast > 0.0) {
            ARK_CHECK(a, "SetInitStep",
                      GEAR_ARK(a->stepper, SetInitStep)(a->mem, hlast), t, msg);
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

/* End of the interval that starts at t: the next corner; for the fixed-step
 * RK4 also the next grid point n h when t is a corner off the grid, so that
 * the steps stay on the core's grid t = n h (the core splits the step that
 * holds a corner there). */
static double next_break(const ark_solver *a, const gear_run *r, double t,
                         double tiny)
{
    double end = next_corner(&r->model, t, tiny);
    if (a->kind == ARK_KIND_RK4) {
        const double q = t / r->h;
        if (fabs(floor(q + 0.5) * r->h - t) > tiny) {
            double g = (floor(q) + 1.0) * r->h;
            if (g <= t + tiny) {
                g += r->h;
            }
            end = fmin(end, g);
        }
    }
    return end;
}

static int emit(const ark_solver *a, const gear_run *r, double t,
                gear_row_sink sink, void *ctx, char *msg)
{
    gear_state s;
    gear_row row;
    memset(&s, 0, sizeof s);
    if (!state_from_y(N_VGetArrayPointer(a->y), &s)) {
        snprintf(msg, GEAR_CASE_MSG, "%s: the solution went non-finite by "
                 "t = %.9g s", a->name, t);
        return 1;
    }
    gear_run_row(r, &s, t, &row);
    if (sink(ctx, &row) != 0) {
        snprintf(msg, GEAR_CASE_MSG, "output failed at t = %.6g s", row.t);
        return 1;
    }
    return 0;
}

static int integrate(ark_solver *a, const gear_run *r, gear_row_sink sink,
                     void *ctx, char *msg)
{
    const uint64_t n = r->n_rows;
    const double t_last = gear_run_row_time(r, n - 1u);
    /* times closer than this are one time (corners onto rows, ends) */
    const double tiny = 64.0 * DBL_EPSILON * fmax(t_last, r->c->output_dt);
    double t = 0.0;
    uint64_t k = 1;
    if (emit(a, r, 0.0, sink, ctx, msg) != 0) {
        return 1;
    }
    while (k < n) {
        double t_end = next_break(a, r, t, tiny);
        if (t_end > t_last) {
            t_end = t_last;
        }
        a->d.t_seg = (gear_time)(0.5 * (t + t_end));
        if (t > 0.0 && reset_at(a, t, msg) != 0) {
            return 1;
        }
        for (;;) {
            const double t_row = gear_run_row_time(r, k);
            const int at_row = t_row <= t_end + tiny;
            const double target = at_row ? t_row : t_end;
            if (target - t > tiny) {
                sunrealtype tret = t;
                int flag;
                ARK_CHECK(a, "SetStopTime",
                          GEAR_ARK(a->stepper, SetStopTime)(a->mem, target), t, msg);
                flag = GEAR_ARK(a->stepper, Evolve)(a->mem, target, a->y, &tret,
                                                     ARK_NORMAL);
                if (flag < 0) {
                    return ark_fail(a, "Evolve", flag, (double)tret, msg);
                }
                t = target;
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
        snprintf(st->desc, sizeof st->desc,
                 "arkode-implicit: ARKStep DIRK ARK548L2SA_DIRK_8_4_5, dense LU, "
                 "exact Jacobian, rtol %.3g, atol %.3g (scaled)",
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
    rc = setup(&a, r, msg);
    if (rc == 0) {
        rc = integrate(&a, r, sink, ctx, msg);
    }
    if (a.mem != NULL) {
        read_counters(&a, c);
        st->steps = a.acc[C_STEPS] + c[C_STEPS];
        st->rhs_evals = a.acc[C_RHS] + c[C_RHS];
        st->err_fails = a.acc[C_NETF] + c[C_NETF];
        st->newton_iters = a.acc[C_NNI] + c[C_NNI];
        /* a direct solver does one linear solve per Newton iteration */
        st->lin_solves = st->newton_iters;
    }
    teardown(&a);
    return rc;
}

int gear_solve_arkode(const gear_run *r, gear_row_sink sink, void *ctx,
                      gear_stats *st, char *msg)
{
    return solve(r, ARK_KIND_ERK, "arkode", sink, ctx, st, msg);
}

int gear_solve_arkode_implicit(const gear_run *r, gear_row_sink sink,
                               void *ctx, gear_stats *st, char *msg)
{
    return solve(r, ARK_KIND_DIRK, "arkode-implicit", sink, ctx, st, msg);
}

int gear_solve_arkode_rk4(const gear_run *r, gear_row_sink sink, void *ctx,
                          gear_stats *st, char *msg)
{
    return solve(r, ARK_KIND_RK4, "arkode-rk4", sink, ctx, st, msg);
}

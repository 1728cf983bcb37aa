/*
 * gear_arkode_setup.c - the ARKode solver object of src/offline (see
 * gear_arkode_internal.h): the RHS and Jacobian handed to ARKode, the
 * state mapping between ARKode's vector and the core's compensated state,
 * the failure messages, and the integrator built for each solver kind and
 * torn down. The physics is gear_model_deriv(), nothing else.
 */
#define _POSIX_C_SOURCE 200809L
#include "gear_arkode_internal.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gear/gear_discrete.h" /* gear_model_is_linear */

/* ------------------------------------------------ the RHS and Jacobian */

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user_data)
{
    const seg_data *d = (const seg_data *)user_data;
    gear_real tin, tout, yc[GEAR_NX];
    memcpy(yc, N_VGetArrayPointer(y), sizeof yc);
    if (d->en != NULL) { /* --summary: the call recorded (ark_energy) */
        const unsigned k = d->en->n++ % ARK_RING;
        d->en->t[k] = (double)t;
        memcpy(d->en->y[k], yc, sizeof d->en->y[k]);
    }
    yc[GEAR_X_TH1] += d->th1_hi + d->th1_lo; /* theta1 as the core has it */
    /* and w1 (the mesh's relative damping reads w2 = w1 - v1; nothing
     * else in the derivatives but theta1' does) */
    yc[GEAR_X_W1] += d->w1_hi + d->w1_lo;
    gear_model_torques(d->m, (gear_time)t, d->t_seg, &tin, &tout);
    gear_model_deriv(d->m, yc, tin, tout, N_VGetArrayPointer(ydot));
    /* y[4] is w1 less the base (see the state mapping): theta1' = w1, the
     * base added to y[4] as before (compensated parts first) */
    NV_Ith_S(ydot, GEAR_X_TH1) = N_VGetArrayPointer(y)[GEAR_X_W1];
    NV_Ith_S(ydot, GEAR_X_TH1) += d->w1_lo + d->w1_hi;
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

/* The state handed to ARKode is the core's relative state (gear_x_index),
 * but with theta1 and w1 counted from their values at the last restart
 * (every corner; for arkode-rk4 also every row): y[0] = theta1 - theta1_b,
 * y[4] = w1 - w1_b. The whole angle and rate are carried between restarts
 * in compensated double-double form, as the core carries them, so that
 * arkode-rk4 stays within round-off of the core's RK4 on long, fast runs.
 * The RHS wrapper undoes the change of variables: it hands the core theta1
 * within one revolution (the mesh phase reads it) and adds w1_b to
 * theta1'. */

#define TWO_PI_HI 6.283185307179586232   /* 2 pi rounded to double */
#define TWO_PI_LO 2.4492935982947064e-16 /* 2 pi - TWO_PI_HI */

static void two_sum(double a, double b, double *s, double *e)
{
    const double sum = a + b;
    const double bb = sum - a;
    *s = sum;
    *e = (a - (sum - bb)) + (b - bb);
}

/* base (+)= increment, compensated; the angle kept within [0, 2 pi). */
static void base_add(base_state *b, double dtheta, double dw)
{
    double s, e;
    two_sum(b->a_hi, dtheta, &s, &e);
    two_sum(s, b->a_lo + e, &b->a_hi, &b->a_lo);
    if (!(b->a_hi >= 0.0 && b->a_hi < TWO_PI_HI) && isfinite(b->a_hi) &&
        fabs(b->a_hi) > 4.0 * TWO_PI_HI) {
        /* far outside: whole revolutions off at once (O(1), issue 15) */
        const double k = floor(b->a_hi / TWO_PI_HI);
        two_sum(b->a_hi, -k * TWO_PI_HI, &s, &e);
        two_sum(s, b->a_lo + e - k * TWO_PI_LO, &b->a_hi, &b->a_lo);
        b->rev += k;
    }
    if (isfinite(b->a_hi)) {
        int guard;
        for (guard = 0; guard < 8 && b->a_hi >= TWO_PI_HI; ++guard) {
            two_sum(b->a_hi, -TWO_PI_HI, &s, &e);
            two_sum(s, b->a_lo + e - TWO_PI_LO, &b->a_hi, &b->a_lo);
            b->rev += 1.0;
        }
        for (guard = 0; guard < 8 && b->a_hi < 0.0; ++guard) {
            two_sum(b->a_hi, TWO_PI_HI, &s, &e);
            two_sum(s, b->a_lo + e + TWO_PI_LO, &b->a_hi, &b->a_lo);
            b->rev -= 1.0;
        }
    }
    two_sum(b->w_hi, dw, &s, &e);
    two_sum(s, b->w_lo + e, &b->w_hi, &b->w_lo);
}

/* y's angle and rate counted from the base again (zero), and the base
 * handed to the RHS. */
static void from_base(ark_solver *a, double *y)
{
    y[GEAR_X_TH1] = 0.0;
    y[GEAR_X_W1] = 0.0;
    a->d.w1_hi = a->base.w_hi;
    a->d.w1_lo = a->base.w_lo;
    a->d.th1_hi = a->base.a_hi;
    a->d.th1_lo = a->base.a_lo;
}

/* Start: the base from the core's initial state, y its relative part. */
static void start_from_state(ark_solver *a, const gear_state *s0)
{
    double *y = N_VGetArrayPointer(a->y);
    int i;
    for (i = 0; i < GEAR_NX; ++i) {
        y[i] = (double)s0->x[i];
    }
    a->base.rev = (double)s0->rev;
    a->base.a_hi = 0.0;
    a->base.a_lo = 0.0;
    a->base.w_hi = 0.0;
    a->base.w_lo = 0.0;
    base_add(&a->base, (double)s0->x[GEAR_X_TH1], 0.0);
    base_add(&a->base, (double)s0->th1_lo, 0.0);
    a->base.w_hi = (double)s0->x[GEAR_X_W1];
    a->base.w_lo = (double)s0->w1_lo;
    from_base(a, y);
}

/* At a restart: fold y[0], y[4] into the base and zero them (the caller
 * has checked the state with gear_ark_current_state). */
void gear_ark_fold(ark_solver *a)
{
    double *y = N_VGetArrayPointer(a->y);
    base_add(&a->base, y[GEAR_X_TH1], y[GEAR_X_W1]);
    from_base(a, y);
}

/* The core state now: the base plus ARKode's y (0 when not finite or out
 * of the core's range). */
int gear_ark_current_state(const ark_solver *a, gear_state *s)
{
    const double *y = N_VGetArrayPointer(a->y);
    base_state b = a->base;
    int i;
    for (i = 0; i < GEAR_NX; ++i) {
        if (!isfinite(y[i])) {
            return 0;
        }
        s->x[i] = (gear_real)y[i];
    }
    base_add(&b, y[GEAR_X_TH1], y[GEAR_X_W1]);
    if (!isfinite(b.rev) || !(fabs(b.rev) <= (double)GEAR_REV_MAX)) {
        return 0;
    }
    s->rev = (int64_t)b.rev;
    s->x[GEAR_X_TH1] = (gear_real)b.a_hi;
    s->th1_lo = (gear_real)b.a_lo;
    s->x[GEAR_X_W1] = (gear_real)b.w_hi;
    s->w1_lo = (gear_real)b.w_lo;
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
        return " (tolerances too tight for double precision: raise "
               "--rtol/--atol)";
    }
    return "";
}

int gear_ark_fail(const ark_solver *a, const char *call, int flag, double t,
                  char *msg)
{
    char *name = gear_sun_flag_name(a->stepper, (long)flag);
    snprintf(msg, GEAR_CASE_MSG,
             "%s: ARKode %s failed with %s (flag %d) at "
             "t = %.9g s%s",
             a->name, call, name != NULL ? name : "an unknown flag", flag, t,
             flag_hint(a->kind, flag));
    free(name);
    return 1;
}

/* ------------------------------------------------------------ set-up */

void gear_ark_teardown(ark_solver *a)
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
 * method under the old check and the fixed one, at the same cost (s new RHS
 * evaluations per step, the first stage reused). Consumes B. */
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
    sunrealtype A[16] = {0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0,
                         0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0};
    sunrealtype b[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
    return with_fsal_stage(ARKodeButcherTable_Create(4, 4, 0, c, A, b, NULL));
}

/* The context, the state and tolerance vectors, the integrator. */
static int create_integrator(ark_solver *a, const gear_run *r, char *msg)
{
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
    a->d.m = &r->model;
    a->d.t_seg = 0.0;
    start_from_state(a, &r->s0);
    for (i = 0; i < GEAR_NX; ++i) {
        NV_Ith_S(a->abstol, i) = a->atol;
    }
    NV_Ith_S(a->abstol, GEAR_X_D) = a->atol * GEAR_ARKODE_SCALE_D;
    NV_Ith_S(a->abstol, GEAR_X_VD) = a->atol * GEAR_ARKODE_SCALE_VD;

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
    ARK_CHECK(a, "SetUserData",
              GEAR_ARK(a->stepper, SetUserData)(a->mem, &a->d), 0.0, msg);
    return 0;
}

static int set_max_steps(ark_solver *a, const gear_run *r, char *msg)
{
    long max_steps;
    /* steps per output interval (ARKode's limit is per Evolve call): the
     * adaptive solvers GEAR_ARKODE_MAX_STEPS, or GEAR_ARKODE_MAX_RATE per
     * simulated second on long rows; the fixed step steps_per_row plus the
     * corner splits (a negative limit switches the test off) */
    max_steps = GEAR_ARKODE_MAX_STEPS;
    if (r->c->output_dt * GEAR_ARKODE_MAX_RATE > (double)max_steps) {
        max_steps = r->c->output_dt * GEAR_ARKODE_MAX_RATE < 1e15
                        ? (long)(r->c->output_dt * GEAR_ARKODE_MAX_RATE)
                        : -1L;
    }
    if (a->kind == ARK_KIND_RK4) {
        max_steps = r->steps_per_row < 1000000000000000ULL
                        ? (long)r->steps_per_row + 64L
                        : -1L;
    }
    a->max_steps = max_steps;
    ARK_CHECK(a, "SetMaxNumSteps",
              GEAR_ARK(a->stepper, SetMaxNumSteps)(a->mem, max_steps), 0.0,
              msg);
    return 0;
}

/* The method of the solver's kind: its tableau, tolerances or fixed step,
 * and for the implicit one the linear solver and Jacobian. */
static int set_method(ark_solver *a, const gear_run *r, char *msg)
{
    switch (a->kind) {
    case ARK_KIND_ERK:
        a->B = with_fsal_stage(ARKodeButcherTable_LoadERK(ARKODE_VERNER_8_5_6));
        if (a->B == NULL) {
            return alloc_fail(a, "Butcher table", msg);
        }
        ARK_CHECK(a, "ERKStepSetTable", ERKStepSetTable(a->mem, a->B), 0.0,
                  msg);
        ARK_CHECK(
            a, "SVtolerances",
            GEAR_ARK(a->stepper, SVtolerances)(a->mem, a->rtol, a->abstol), 0.0,
            msg);
        break;
    case ARK_KIND_RK4:
        a->B = classic_rk4();
        if (a->B == NULL) {
            return alloc_fail(a, "Butcher table", msg);
        }
        ARK_CHECK(a, "ERKStepSetTable", ERKStepSetTable(a->mem, a->B), 0.0,
                  msg);
        ARK_CHECK(a, "SetFixedStep",
                  GEAR_ARK(a->stepper, SetFixedStep)(a->mem, r->h), 0.0, msg);
        break;
    case ARK_KIND_DIRK:
    default:
        ARK_CHECK(a, "ARKStepSetTableNum",
                  ARKStepSetTableNum(a->mem, ARKODE_ARK548L2SA_DIRK_8_4_5,
                                     ARKODE_ERK_NONE),
                  0.0, msg);
        ARK_CHECK(
            a, "SVtolerances",
            GEAR_ARK(a->stepper, SVtolerances)(a->mem, a->rtol, a->abstol), 0.0,
            msg);
        a->A = SUNDenseMatrix(GEAR_NX, GEAR_NX, a->ctx);
        if (a->A == NULL) {
            return alloc_fail(a, "dense matrix", msg);
        }
        a->LS = SUNLinSol_Dense(a->y, a->A, a->ctx);
        if (a->LS == NULL) {
            return alloc_fail(a, "dense linear solver", msg);
        }
        ARK_CHECK(a, "SetLinearSolver",
                  GEAR_ARK_LS(SetLinearSolver)(a->mem, a->LS, a->A), 0.0, msg);
        /* The linear model: its exact, constant Jacobian, and one Newton
         * iteration per stage. A nonlinear mesh (gear_model_set_mesh):
         * ARKode's difference-quotient Jacobian of the same RHS, and
         * Newton iterated to convergence. */
        if (gear_model_is_linear(&r->model)) {
            model_jacobian(&r->model, a->d.J);
            ARK_CHECK(a, "SetJacFn", GEAR_ARK_LS(SetJacFn)(a->mem, jac), 0.0,
                      msg);
            ARK_CHECK(a, "SetLinear", GEAR_ARK_LS(SetLinear)(a->mem, 0), 0.0,
                      msg);
        }
        break;
    }
    return 0;
}

int gear_ark_setup(ark_solver *a, const gear_run *r, char *msg)
{
    int rc = create_integrator(a, r, msg);
    if (rc == 0) {
        rc = set_max_steps(a, r, msg);
    }
    return rc == 0 ? set_method(a, r, msg) : rc;
}

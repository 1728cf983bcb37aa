/*
 * gear_arkode_energy.c - --summary with `arkode` in one pass (see
 * gear_arkode_internal.h, ark_energy): the energy terms integrated
 * alongside the run through ARKode's own accepted steps.
 *
 * The terms are the quadratures q' = f(t, y) of gear_model.quad (the
 * works of Tin and Tout, the three dissipations, the elastic work of a
 * time-varying mesh). Carried as extra components of ARKode's y they would
 * enter its error norm (the WRMS norm divides by the vector's length) and
 * so change the steps and the CSV; instead the RHS wrapper records the
 * (t, y) of every call, and after each accepted step (the driver runs
 * ARK_ONE_STEP when capturing) the step's stages are found among the recent
 * calls: the window of s - 1 consecutive calls at t_n + c_i h (i = 1 ..
 * s-1, h = ARKode's last step, in the order of the method; rejected tries
 * and the dense-output evaluations of a stop have other times), stage 0
 * being y_n itself. The step's increment is then h sum b_i f(stage i):
 * what ARKode computes for any component of y, to rounding, in the method
 * ARKode chose and on the steps it took (a discontinuous integrand, such
 * as the contact-only mesh damping, is treated as ARKode treats the
 * discontinuous RHS itself: by its step control). When no window matches
 * (another SUNDIALS's stage order), the terms are given up (NaN) and
 * --summary takes its second pass, saying so.
 */
#define _POSIX_C_SOURCE 200809L
#include "gear_arkode_internal.h"

#include <float.h>
#include <math.h>
#include <string.h>

void gear_ark_energy_init(ark_solver *a)
{
    memset(&a->en, 0, sizeof a->en);
#if GEAR_NQ >= ARK_NQ
    a->en.on = a->kind == ARK_KIND_ERK && a->d.m->quad != NULL;
#endif
    a->d.en = a->en.on ? &a->en : NULL;
}

#if GEAR_NQ >= ARK_NQ
/* gear_model.quad's terms with a nonlinear mesh from one evaluation of it
 * instead of two: the damping part F_d = qmb d' where the damping acts (in
 * the dead zone not, when it acts in contact only or the teeth separate;
 * as gear_solve_energy.c's damping_of), the rest of the force elastic. */
static void nonlinear_terms(const gear_model *m, const gear_real *y, double tin,
                            double tout, double g[ARK_NQ])
{
    int piece = 0;
    const double fm = (double)gear_mesh_force_piece(m, y, &piece);
    const double vd = (double)y[GEAR_X_VD], v1 = (double)y[GEAR_X_V1];
    const double v2 = (double)y[GEAR_X_V2], w1 = (double)y[GEAR_X_W1];
    const double w2 = w1 - v1;
    const double w4 =
        ((double)m->rp_over_rg * w2 - vd * (double)m->inv_rg) - v2;
    const int undamped = (m->mesh.damp_contact || m->mesh.sep_force) &&
                         (piece & GEAR_PIECE_DEAD) != 0;
    const double fd = undamped ? 0.0 : (double)m->qmb * vd;
    g[0] = tin * w1;
    g[1] = -tout * w4;
    g[2] = (double)m->qc * v1 * v1;
    g[3] = (double)m->qc * v2 * v2;
    g[4] = fd * vd;
    g[5] = (fm - fd) * vd;
}
#endif

/* The integrands at time t and ARKode state y (its variables: theta1 and
 * w1 from the base). */
static void integrands(const ark_solver *a, double t, const double *y,
                       double g[ARK_NQ])
{
#if GEAR_NQ >= ARK_NQ
    const seg_data *d = &a->d;
    gear_real yc[GEAR_NX], f[GEAR_NQ], tin, tout;
    int i;
    for (i = 0; i < GEAR_NX; ++i) {
        yc[i] = y[i];
    }
    yc[GEAR_X_TH1] += d->th1_hi + d->th1_lo;
    yc[GEAR_X_W1] += d->w1_hi + d->w1_lo;
    gear_model_torques(d->m, (gear_time)t, d->t_seg, &tin, &tout);
    if (d->m->mesh.on) {
        nonlinear_terms(d->m, yc, (double)tin, (double)tout, g);
        return;
    }
    d->m->quad(d->m, yc, tin, tout, f);
    for (i = 0; i < ARK_NQ; ++i) {
        g[i] = (double)f[i];
    }
#else
    (void)a;
    (void)t;
    (void)y;
    memset(g, 0, sizeof(double) * ARK_NQ);
#endif
}

void gear_ark_energy_restart(ark_solver *a, double t)
{
    if (!a->en.on) {
        return;
    }
    a->en.t_n = t;
    integrands(a, t, N_VGetArrayPointer(a->y), a->en.g_n);
}

/* The ring index of the call k calls before the last (0: the last). */
static unsigned back(const ark_energy *en, unsigned k)
{
    return (en->n - 1u - k) % ARK_RING;
}

/* The most recent window of s - 1 calls at the stage times of the step
 * from t_n of length h: the ring index of its stage 1, or -1. */
static int find_stages(const ark_energy *en, const ARKodeButcherTable B,
                       double h)
{
    const int s = B->stages;
    const double tol = 32.0 * DBL_EPSILON * (fabs(en->t_n) + fabs(h));
    unsigned last;
    if (s < 2 || en->n < (unsigned)(s - 1)) {
        return -1;
    }
    for (last = 0; last + (unsigned)(s - 1) <= en->n && last < ARK_RING;
         ++last) {
        int i, ok = 1;
        if (last + (unsigned)(s - 1) > ARK_RING) {
            break;
        }
        for (i = 1; i < s && ok; ++i) {
            const unsigned k = back(en, last + (unsigned)(s - 1 - i));
            ok = fabs(en->t[k] - (en->t_n + (double)B->c[i] * h)) <= tol;
        }
        if (ok) {
            return (int)back(en, last + (unsigned)(s - 2));
        }
    }
    return -1;
}

static void add(ark_energy *en, int i, double v)
{
    const double s = en->sum[i] + v;
    en->comp[i] += fabs(en->sum[i]) >= fabs(v) ? (en->sum[i] - s) + v
                                               : (v - s) + en->sum[i];
    en->sum[i] = s;
}

int gear_ark_energy_step(ark_solver *a, double t)
{
    ark_energy *en = &a->en;
    const ARKodeButcherTable B = a->B;
    sunrealtype hs = 0.0;
    double acc[ARK_NQ], g[ARK_NQ], h;
    int first, i, j;
    if (!en->on || en->lost) {
        return en->lost;
    }
    if (GEAR_ARK(a->stepper, GetLastStep)(a->mem, &hs) < 0 || B == NULL) {
        en->lost = 1;
        return 1;
    }
    h = (double)hs;
    first = find_stages(en, B, h);
    if (first < 0) {
        en->lost = 1;
        return 1;
    }
    for (j = 0; j < ARK_NQ; ++j) {
        acc[j] = (double)B->b[0] * en->g_n[j];
    }
    for (i = 1; i < B->stages; ++i) {
        const unsigned k = ((unsigned)first + (unsigned)(i - 1)) % ARK_RING;
        if (B->b[i] == 0.0) {
            continue; /* the FSAL stage */
        }
        integrands(a, en->t[k], en->y[k], g);
        for (j = 0; j < ARK_NQ; ++j) {
            acc[j] += (double)B->b[i] * g[j];
        }
    }
    for (j = 0; j < ARK_NQ; ++j) {
        add(en, j, h * acc[j]);
    }
    en->t_n = t;
    integrands(a, t, N_VGetArrayPointer(a->y), en->g_n);
    return 0;
}

void gear_ark_energy_row(const ark_solver *a, double *q)
{
    int j;
    for (j = 0; j < ARK_NQ && j < GEAR_NQ; ++j) {
        q[j] = a->en.lost ? (double)NAN : a->en.sum[j] + a->en.comp[j];
    }
}

/*
 * gear_arkode_events.c - arkode and arkode-implicit at the mesh's piece
 * changes (see gear_arkode_internal.h, ark_events): a clearance's contact
 * changes (the drive flank at delta = 0, the back flank at delta = -b),
 * the square-wave stiffness's and the crack's phase boundaries: where the
 * mesh force changes its formula (with backlash_damping = contact it jumps
 * by q_mb d' at every contact change).
 *
 * What the core's event stepper (gear_rk4_events.c) does for RK4, done
 * with ARKode's own machinery:
 * - The RHS is the model with its piece frozen (a copy of the run's model,
 *   mesh.piece set, as the event stepper's frozen model): one smooth force
 *   law, continued across the piece's boundaries.
 * - ARKode's root finding (*RootInit, ARKodeRootInit from SUNDIALS 7.1:
 *   GEAR_ARK of gear_sundials_compat.h) watches the piece's
 *   boundaries: the core's event indicators (gear_mesh_indicators: delta,
 *   delta + b, the phase sines), each times the sign it has inside the
 *   piece, so that a root is a function going negative (root direction -1):
 *   leaving the piece.
 * - At a root t* (ARK_ROOT_RETURN) the step that found it is taken again
 *   from its start t_n to t* (ARKode reset at t_n with the saved y_n, its
 *   first step t* - t_n, stop time t*), so that the state at t* is the
 *   method's own step end, not the dense output's, and --summary's terms
 *   (gear_arkode_energy.c, the stages of each accepted step) see a step
 *   that ends at the change. The crossed indicators' signs flip (and those
 *   of any other that crossed in the redone step: flip_across), the piece
 *   follows from the signs, and ARKode is reset at t* with the step it
 *   would have tried next.
 * - A step that ends outside its piece without a root (a start on a
 *   boundary, a grazing contact that turned back at the boundary) switches
 *   the piece at the step's end.
 * Profile corners and rows are stops as before (gear_arkode.c); the rows
 * stay on the output grid.
 *
 * With separation = force a flank is in contact while its deflection is
 * and its force is compressive: two more indicators, the drive and back
 * flanks' forces k delta + fd and k (delta + b) + fd, from the core's force
 * law (gear_mesh_force_in_piece in the flank's piece, plus fc).
 */
#define _POSIX_C_SOURCE 200809L
#include "gear_arkode_internal.h"

#include <math.h>
#include <string.h>

#define ARK_EVENT_DEGREE 4 /* the dense output's degree (see below) */

/* --------------------------------------------------- piece and signs */

/* The piece of the signs of the indicators (as gear_mesh_piece of a state
 * off the boundaries: drive contact delta >= 0, back flank delta <= -b,
 * else the dead zone; two pairs in contact where the square wave's two
 * sines differ in sign, i.e. frac(u) < eps - 1; the crack likewise). */
static int piece_of_signs(const gear_mesh_coef *c, const int *s)
{
    int piece = 0;
    if (c->backlash && c->sep_force) {
        /* as contact_bits: deflection and force both on the flank's side */
        if (!(s[0] > 0 && s[6] > 0)) {
            piece |= s[1] < 0 && s[7] < 0 ? GEAR_PIECE_BACK : GEAR_PIECE_DEAD;
        }
    } else if (c->backlash && s[0] < 0) {
        piece |= s[1] > 0 ? GEAR_PIECE_DEAD : GEAR_PIECE_BACK;
    }
    if (c->square && s[2] * s[3] < 0) {
        piece |= GEAR_PIECE_DOUBLE;
    }
    if (c->crack && s[4] * s[5] < 0) {
        piece |= GEAR_PIECE_CRACK;
    }
    return piece;
}

/* The core's relative state from ARKode's y (theta1 and w1 from the base,
 * as the RHS hands them to the core). */
static void core_y(const seg_data *d, const double *y, gear_real *yc)
{
    int i;
    for (i = 0; i < GEAR_NX; ++i) {
        yc[i] = y[i];
    }
    yc[GEAR_X_TH1] += d->th1_hi + d->th1_lo;
    yc[GEAR_X_W1] += d->w1_hi + d->w1_lo;
}

/* The indicators at the core state yc: gear_mesh_indicators', and with
 * separation = force the flanks' forces (F + fc in the drive and the back
 * flank's piece, the phase of the frozen piece: continuous within it). */
static void indicators(const gear_model *m, int phase_piece,
                       const gear_real *yc, gear_real *z)
{
    (void)gear_mesh_indicators(m, yc, z);
    z[6] = GEAR_R(1.0);
    z[7] = GEAR_R(1.0);
    if (m->mesh.backlash && m->mesh.sep_force) {
        const int ph = phase_piece & (GEAR_PIECE_DOUBLE | GEAR_PIECE_CRACK);
        z[6] = gear_mesh_force_in_piece(m, yc, ph) + m->mesh.fc;
        z[7] =
            gear_mesh_force_in_piece(m, yc, ph | GEAR_PIECE_BACK) + m->mesh.fc;
    }
}

/* The signs at state y in the piece gear_mesh_piece gives there: strict
 * signs, and for an indicator that is exactly zero the sign that gives
 * that piece. */
static void signs_at(const ark_solver *a, const double *y, int *sign)
{
    gear_real yc[GEAR_NX], z[ARK_EVENT_N];
    gear_model m = a->mf; /* unfrozen: the piece of the state */
    int i, zero[ARK_EVENT_N] = {0}, nz = 0, want;
    unsigned combo;
    core_y(&a->d, y, yc);
    m.mesh.piece = -1;
    want = gear_mesh_piece(&m, yc);
    indicators(&m, want, yc, z);
    for (i = 0; i < ARK_EVENT_N; ++i) {
        sign[i] = z[i] > GEAR_R(0.0) ? 1 : -1;
        if (z[i] == GEAR_R(0.0)) {
            zero[nz++] = i;
        }
    }
    for (combo = 0; nz > 0 && combo < (1u << nz); ++combo) {
        for (i = 0; i < nz; ++i) {
            sign[zero[i]] = (combo >> i) & 1u ? -1 : 1;
        }
        if (piece_of_signs(&m.mesh, sign) == want) {
            return;
        }
    }
}

static void set_piece(ark_solver *a)
{
    a->ev.piece = piece_of_signs(&a->mf.mesh, a->ev.sign);
    a->mf.mesh.piece = a->ev.piece;
}

/* ------------------------------------------------- the root functions */

static int root_g(sunrealtype t, N_Vector y, sunrealtype *gout, void *user_data)
{
    const seg_data *d = (const seg_data *)user_data;
    ark_events *ev = d->ev;
    gear_real yc[GEAR_NX], z[ARK_EVENT_N];
    int j, outside = 0;
    if (ev->muted) {
        for (j = 0; j < ev->n_g; ++j) {
            gout[j] = 1.0;
        }
        return 0;
    }
    core_y(d, N_VGetArrayPointer(y), yc);
    indicators(d->m, ev->piece, yc, z);
    for (j = 0; j < ev->n_g; ++j) {
        const int i = ev->idx[j];
        gout[j] = (double)ev->sign[i] * (double)z[i];
        outside |= gout[j] < 0.0;
    }
    ev->t_g = (double)t;
    ev->outside = outside;
    return 0;
}

int gear_ark_events_init(ark_solver *a, char *msg)
{
    ark_events *ev = &a->ev;
    const gear_mesh_coef *c = &a->d.m->mesh;
    int dir[ARK_EVENT_N], j;
    memset(ev, 0, sizeof *ev);
    if (!c->on || !c->events) {
        return 0;
    }
    a->mf = *a->d.m;
    a->mf.mesh.piece = -1;
    a->d.m = &a->mf;
    a->d.ev = ev;
    ev->on = 1;
    ev->t_g = -HUGE_VAL;
    if (c->backlash) {
        ev->idx[ev->n_g++] = 0;
        ev->idx[ev->n_g++] = 1;
    }
    if (c->backlash && c->sep_force) {
        ev->idx[ev->n_g++] = 6;
        ev->idx[ev->n_g++] = 7;
    }
    if (c->square) {
        ev->idx[ev->n_g++] = 2;
        ev->idx[ev->n_g++] = 3;
    }
    if (c->crack) {
        ev->idx[ev->n_g++] = 4;
        ev->idx[ev->n_g++] = 5;
    }
    signs_at(a, N_VGetArrayPointer(a->y), ev->sign);
    set_piece(a);
    for (j = 0; j < ev->n_g; ++j) {
        dir[j] = -1;
    }
    ARK_CHECK(a, "RootInit",
              GEAR_ARK(a->stepper, RootInit)(a->mem, ev->n_g, root_g), 0.0,
              msg);
    ARK_CHECK(a, "SetRootDirection",
              GEAR_ARK(a->stepper, SetRootDirection)(a->mem, dir), 0.0, msg);
    /* Root finding evaluates ARKode's dense output at every step's end;
     * the default degree-5 Hermite of SUNDIALS 6.4 costs 4 RHS evaluations
     * a step for it (it builds its quartic from the cubic), degree 4 two,
     * against 8 a step for the method: rows and root locations on degree 4
     * (measured on backlash_ks: the run 1.1e-10 from the event-split rk4,
     * degree 5 7.7e-11, degree 3 4.8e-9). */
    ARK_CHECK(
        a, "SetInterpolantDegree",
        GEAR_ARK(a->stepper, SetInterpolantDegree)(a->mem, ARK_EVENT_DEGREE),
        0.0, msg);
    ARK_CHECK(a, "SetNoInactiveRootWarn",
              GEAR_ARK(a->stepper, SetNoInactiveRootWarn)(a->mem), 0.0, msg);
    return 0;
}

/* ---------------------------------------------------------- the run */

/* One step (ARK_ONE_STEP) towards target from the saved (t_n, y_n). */
static int one_step(ark_solver *a, double target, sunrealtype *tret, int *flag,
                    char *msg)
{
    ark_events *ev = &a->ev;
    ev->t_n = (double)*tret;
    memcpy(ev->y_n, N_VGetArrayPointer(a->y), sizeof ev->y_n);
    *flag =
        GEAR_ARK(a->stepper, Evolve)(a->mem, target, a->y, tret, ARK_ONE_STEP);
    if (*flag < 0) {
        return gear_ark_fail(a, "Evolve", *flag, (double)*tret, msg);
    }
    return 0;
}

/* The step from (t_n, y_n) that found the root at t_root, taken again to
 * t_root on the same piece (root functions muted: its end is on the
 * boundary); a->y = the state at t_root. */
static int redo_to(ark_solver *a, double t_root, double tiny, char *msg)
{
    ark_events *ev = &a->ev;
    const double t_n = ev->t_n;
    sunrealtype tret = t_n;
    int flag = 0;
    memcpy(N_VGetArrayPointer(a->y), ev->y_n, sizeof ev->y_n);
    if (!(t_root - t_n > tiny)) {
        return 0; /* the change at the step's start: nothing to redo */
    }
    ev->muted = 1;
    if (gear_ark_reset(a, t_n, t_root - t_n, msg) != 0) {
        ev->muted = 0;
        return 1;
    }
    ARK_CHECK(a, "SetStopTime",
              GEAR_ARK(a->stepper, SetStopTime)(a->mem, t_root), t_n, msg);
    do {
        if (one_step(a, t_root, &tret, &flag, msg) != 0) {
            ev->muted = 0;
            return 1;
        }
        (void)gear_ark_energy_step(a, (double)tret);
    } while (flag != ARK_TSTOP_RETURN && (double)tret < t_root);
    ev->muted = 0;
    return 0;
}

/* Restart at t (a->y) in the piece of the current signs. */
static int switch_at(ark_solver *a, double t, double target, double h0,
                     char *msg)
{
    set_piece(a);
    gear_ark_fold(a);
    if (gear_ark_reset(a, t, h0, msg) != 0) {
        return 1;
    }
    gear_ark_energy_restart(a, t);
    ARK_CHECK(a, "SetStopTime",
              GEAR_ARK(a->stepper, SetStopTime)(a->mem, target), t, msg);
    return 0;
}

/* At a root at t (a->y the redone state; g0 the root functions at the
 * redone step's start): the signs of the crossed indicators flipped, and
 * of any other that crossed in the step too (two boundaries at one time,
 * such as a crack's and the square wave's at a tooth's entry, cross within
 * rounding of each other) or that the piece reached puts across (with
 * separation = force a flank's force jumps with the stiffness at a phase
 * change); each flips once, ev->piece the piece reached. A function that
 * only sits on its boundary (its own change just taken) does not flip. */
static void flip_across(ark_solver *a, double t, const int *found,
                        const sunrealtype *g0)
{
    ark_events *ev = &a->ev;
    sunrealtype g[ARK_EVENT_N] = {0}, prev[ARK_EVENT_N] = {0};
    int flipped[ARK_EVENT_N] = {0}, j, more = 1, pass;
    memcpy(prev, g0, sizeof prev);
    for (pass = 0; more && pass <= ev->n_g; ++pass) {
        (void)root_g(t, a->y, g, &a->d);
        more = 0;
        for (j = 0; j < ev->n_g; ++j) {
            const int across = g[j] < 0.0 && prev[j] > 0.0;
            if (!flipped[j] && ((pass == 0 && found[j] != 0) || across)) {
                ev->sign[ev->idx[j]] = -ev->sign[ev->idx[j]];
                flipped[j] = 1;
                more = 1;
            }
        }
        memcpy(prev, g, sizeof prev);
        set_piece(a);
    }
}

/* ARK_ROOT_RETURN at t_root: the step redone to it, the crossed
 * indicators' signs flipped, the restart there. */
static int at_root(ark_solver *a, double t_root, double target, double tiny,
                   char *msg)
{
    ark_events *ev = &a->ev;
    int found[ARK_EVENT_N] = {0};
    sunrealtype hnext = 0.0, g0[ARK_EVENT_N] = {0};
    ARK_CHECK(a, "GetRootInfo",
              GEAR_ARK(a->stepper, GetRootInfo)(a->mem, found), t_root, msg);
    (void)GEAR_ARK(a->stepper, GetCurrentStep)(a->mem, &hnext);
    memcpy(N_VGetArrayPointer(a->y), ev->y_n, sizeof ev->y_n);
    (void)root_g(ev->t_n, a->y, g0, &a->d);
    if (redo_to(a, t_root, tiny, msg) != 0) {
        return 1;
    }
    flip_across(a, t_root, found, g0);
    ++ev->roots;
    return switch_at(a, t_root, target, (double)hnext, msg);
}

/* After an accepted step ending at t: outside the piece without a root,
 * the piece of the state there. */
static int check_piece(ark_solver *a, double t, double target, char *msg)
{
    ark_events *ev = &a->ev;
    if (!(ev->t_g == t)) {
        sunrealtype g[ARK_EVENT_N] = {0};
        (void)root_g(t, a->y, g, &a->d);
    }
    if (!ev->outside) {
        return 0;
    }
    signs_at(a, N_VGetArrayPointer(a->y), ev->sign);
    ++ev->guards;
    return switch_at(a, t, target, 0.0, msg);
}

int gear_ark_events_advance(ark_solver *a, double target, double tiny,
                            double *t, char *msg)
{
    sunrealtype tret = *t;
    long n = 0;
    for (;;) {
        int flag = 0;
        if (one_step(a, target, &tret, &flag, msg) != 0) {
            return 1;
        }
        if (flag == ARK_ROOT_RETURN) {
            if (at_root(a, (double)tret, target, tiny, msg) != 0) {
                return 1;
            }
        } else {
            (void)gear_ark_energy_step(a, (double)tret);
            if (check_piece(a, (double)tret, target, msg) != 0) {
                return 1;
            }
        }
        if (flag == ARK_TSTOP_RETURN || !((double)tret < target - tiny)) {
            *t = target;
            return 0;
        }
        if (a->max_steps > 0 && ++n >= a->max_steps) {
            return gear_ark_fail(a, "Evolve", ARK_TOO_MUCH_WORK, (double)tret,
                                 msg);
        }
    }
}

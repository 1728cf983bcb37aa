/*
 * gear_solve_energy.c - the RK4 runs of --summary: the energy terms of
 * the balance integrated alongside the run, over its own trajectory
 * (gear_solve_energy.h).
 *
 * The terms, in gear_model.quad's order (gear_energy.c): the works of Tin
 * and Tout, the dissipations of the two shafts (qc v1^2, qc v2^2) and of
 * the mesh damping (F_d d', F_d = the mesh force less the force at d' = 0),
 * and the mesh's elastic work ((F - fc - F_d) d', for a time-varying
 * mesh). With constant torques:
 * - the works are Tin (th1(T) - th1(0)) and -Tout (th4(T) - th4(0)): what
 *   RK4's stage quadrature of Tin w1 gives, to rounding (the RK4 update of
 *   th1 is that quadrature), on every path;
 * - the other terms are integrals of functions of the state, taken on the
 *   run's own points (each step's end) by Gregory's rule: the trapezoid
 *   sum with end corrections from the 1st..6th differences of the first and
 *   last seven points of each smooth stretch, exact for polynomials of
 *   degree 7. RK4's stage quadrature (gear_model.quad through the core's
 *   stages) integrates along the stages, which are not points of the
 *   trajectory: on Table 1 it differs from a quadrature of the trajectory
 *   by 1.5e-9 relative for the mesh damping at h = 1e-6 s, this rule by
 *   about 1e-13 (tools/tests/test_summary_energy.py).
 * - A step in which the mesh changes piece (the event stepper splits it at
 *   located crossings, where the integrands jump or kink) ends a stretch;
 *   its terms are the stage quadrature of its substeps, each with its piece
 *   frozen (exact splitting: the hook, which the core calls on those only,
 *   quad_frozen_only, marks them), and the next stretch starts at its end.
 * Cost a step: the linear model's propagator, three products and sums;
 * the nonlinear mesh, none of the mesh (the stepper's own evaluation of a
 * plain step's end, gear_rk4.end_force and end_piece), nothing on the
 * stages of a plain step.
 * Time-varying torques: on the points too, the works as T(t) w, the
 * stretches ended at the profiles' corners, a step with a corner inside
 * by its stage quadrature (profile_step, nl_step).
 */
#include "gear_solve_energy.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#if GEAR_NQ >= 6

#include "gear_solve_acc.h"
#include "gear_solve_torque.h"

/* ----------------------------------------------- the integrands */

/* The works' integrands Tin w1 and -Tout w4 at y (gear_energy_integrands'
 * rates), or 0 with constant torques (their works come from the angles). */
static void works_of(const gear_model *m, const gear_real *y, double tin,
                     double tout, double w[2])
{
    const double w1 = (double)y[GEAR_X_W1];
    const double w2 = w1 - (double)y[GEAR_X_V1];
    const double w3 = m->rp_over_rg * w2 - (double)y[GEAR_X_VD] * m->inv_rg;
    const double w4 = w3 - (double)y[GEAR_X_V2];
    const int vary = !gear_fast_energy_points(m);
    w[0] = vary ? tin * w1 : 0.0;
    w[1] = vary ? -tout * w4 : 0.0;
}

/* The damping part F_d of the mesh force in piece (N): qmb d' where the
 * damping acts, as the force less the force at d' = 0 of
 * gear_energy_integrands (the piece does not depend on d'). With the
 * damping on d' - e' (mesh_damping = relative) the force's damping is
 * qmb (d' - e'), and the part that d' = 0 removes is still qmb d'. */
static double damping_of(const gear_model *m, int piece, double vd)
{
    const int undamped = m->mesh.on &&
                         (m->mesh.damp_contact || m->mesh.sep_force) &&
                         (piece & GEAR_PIECE_DEAD) != 0;
    return undamped ? 0.0 : (double)m->qmb * vd;
}

/* The stage quadrature of an event step's substeps (gear_model.quad's
 * order; the works are taken from the angles, 0 here): as
 * gear_energy_integrands, with one evaluation of the mesh instead of two
 * (F_d = qmb d' where the damping acts, from the piece: the frozen one of
 * a substep, else the state's). */
static void stage_terms(const gear_model *m, const gear_real *y,
                        gear_real tin_Nm, gear_real tout_Nm, gear_real *f)
{
    int piece = m->mesh.piece, i;
    const double fm =
        (double)(piece >= 0 ? gear_mesh_force_in_piece(m, y, piece)
                            : gear_mesh_force_piece(m, y, &piece));
    const double vd = (double)y[GEAR_X_VD];
    const double fd = damping_of(m, piece, vd);
    double w[2];
    works_of(m, y, (double)tin_Nm, (double)tout_Nm, w);
    f[0] = (gear_real)w[0];
    f[1] = (gear_real)w[1];
    f[2] = m->qc * y[GEAR_X_V1] * y[GEAR_X_V1];
    f[3] = m->qc * y[GEAR_X_V2] * y[GEAR_X_V2];
    f[4] = (gear_real)(fd * vd);
    f[5] = (gear_real)((fm - fd) * vd);
    for (i = 6; i < GEAR_NQ; ++i) {
        f[i] = GEAR_R(0.0);
    }
}

/* ------------------------------------------------- the linear model */

/* The works' integrands at a point of time t (torques on the piece of
 * t_seg) into f[4], f[5]: as works_of; a constant torque needs no
 * evaluation. */
static void point_works(const gear_model *m, const gear_real *x, gear_time t,
                        gear_time t_seg, double f[GREG_F])
{
    const double w1 = (double)x[GEAR_X_W1];
    const double w3 = m->rp_over_rg * (w1 - (double)x[GEAR_X_V1]) -
                      (double)x[GEAR_X_VD] * m->inv_rg;
    f[4] = (double)(m->tin.kind == GEAR_PROFILE_CONST
                        ? m->tin.value
                        : gear_profile_eval(&m->tin, t, t_seg)) *
           w1;
    f[5] = m->tout.kind == GEAR_PROFILE_CONST && m->tout.value == GEAR_R(0.0)
               ? 0.0
               : -(double)gear_profile_eval(&m->tout, t, t_seg) *
                     (w3 - (double)x[GEAR_X_V2]);
}

/* A point of the linear model (F_d d' = qmb d'^2: the scale holds qmb;
 * the elastic work is exact), the works with the torques of t_seg's piece */
static void linear_point(const gear_model *m, const gear_real *x, gear_time t,
                         gear_time t_seg, double f[GREG_F])
{
    f[0] = (double)x[GEAR_X_V1] * (double)x[GEAR_X_V1];
    f[1] = (double)x[GEAR_X_V2] * (double)x[GEAR_X_V2];
    f[2] = (double)x[GEAR_X_VD] * (double)x[GEAR_X_VD];
    f[3] = 0.0;
    point_works(m, x, t, t_seg, f);
}

/* Row k of the propagator's run (d_0: the first row's deflection, set
 * there). 0, or 1 with msg set. */
static int propagator_row(const gear_run *r, const gear_discrete *ds,
                          uint64_t k, energy_acc *a, double *d_0,
                          gear_row_sink sink, void *ctx, char *msg)
{
    gear_row row;
    if (k > 0 && !gear_state_finite(&ds->s)) {
        snprintf(msg, GEAR_CASE_MSG,
                 "rk4: the solution went non-finite by t = %.6g s",
                 gear_run_row_time(r, k));
        return 1;
    }
    gear_run_row(r, &ds->s, gear_run_row_time(r, k), &row);
    if (k == 0) {
        *d_0 = row.mesh_deflection_m;
    }
    acc_row(a, &row, k == 0, 1, r->model.p->kmb, *d_0);
    if (sink(ctx, &row) != 0) {
        snprintf(msg, GEAR_CASE_MSG, "output failed at t = %.6g s", row.t);
        return 1;
    }
    return 0;
}

/* One propagator step with time-varying torques and its point. A corner
 * of the profiles at the step's end ends the stretch there (the point with
 * the left piece's torques, then again with the right's); a corner inside
 * the step (the stepper splits it) ends the stretch at its start, and its
 * terms are the stage quadrature of the stage-wise core's substeps from
 * the same start (the same trajectory to rounding, each substep's stages
 * and weights), then a stretch starts at its end. */
static void profile_step(const gear_run *r, gear_discrete *ds,
                         const gear_model *m_full, energy_acc *a)
{
    const gear_time t = gear_discrete_time(ds);
    const gear_time t_end = ds->t0 + (gear_time)(ds->n + 1u) * (gear_time)ds->h;
    const gear_time c = ds->next_corner;
    double f[GREG_F], d[GREG_F];
    int j;
    if (c > t && c < t_end) {
        gear_rk4 rk;
        acc_close(a);
        if (gear_rk4_init(&rk, m_full, &ds->s, r->h, t) == GEAR_OK) {
            for (j = 0; j < GEAR_NQ; ++j) {
                rk.s.q[j] = GEAR_R(0.0);
            }
            gear_rk4_step(&rk);
            for (j = 0; j < GREG_F; ++j) {
                d[j] = (double)rk.s.q[q_of[j]];
            }
            d[3] = 0.0; /* the elastic work is exact */
            acc_add(a, d);
        }
    }
    gear_discrete_step(ds);
    if (c == t_end) {
        linear_point(&r->model, ds->s.x, t_end, t - 0.5 * (gear_time)ds->h, f);
        acc_point(a, f);
        acc_close(a);
    }
    linear_point(&r->model, ds->s.x, t_end, t_end, f);
    acc_point(a, f);
}

/* How many of the next n steps may be taken by plain_run: not among the
 * first GREG_P points of the open stretch, and more than GREG_RING steps
 * before a step that a profile corner ends or lies in (the points that a
 * closed stretch's end corrections read are then in the ring, kept by
 * profile_step). inv_h = 1/h. */
static uint64_t plain_steps(const gear_discrete *ds, const energy_acc *a,
                            uint64_t n, double inv_h)
{
    if (a->open.n + a->n_pend < GREG_P) {
        return 0u;
    }
    if (ds->next_corner >= 0.0) {
        /* the steps before the corner's, with a step of margin for the
         * rounding of the estimate */
        const double ahead =
            (double)(ds->next_corner - gear_discrete_time(ds)) * inv_h -
            (double)(GREG_RING + 2);
        if (!(ahead >= (double)n)) {
            return ahead >= 1.0 ? (uint64_t)ahead : 0u;
        }
    }
    return n;
}

/* n steps without a corner in or at their ends, their points summed
 * plainly into the open stretch (as acc_point's, in the same order), the
 * works with the torques that each step sampled at its end (u_end: no
 * profile evaluation here); the points from the keep-th on are also kept
 * in the ring (a row's last GREG_RING: its end corrections read them).
 * Channel 3 (the elastic work: exact) stays 0, channel 5 too without an
 * output torque. */
static void plain_run(const gear_model *m, gear_discrete *ds, energy_acc *a,
                      uint64_t n, uint64_t keep)
{
    const gear_real *x = ds->s.x;
    const int tout_zero =
        m->tout.kind == GEAR_PROFILE_CONST && m->tout.value == GEAR_R(0.0);
    double s0 = a->pend[0], s1 = a->pend[1], s2 = a->pend[2];
    double s4 = a->pend[4], s5 = a->pend[5];
    const uint64_t at = a->open.n + a->n_pend; /* the first one's position */
    uint64_t i;
    for (i = 0; i < n; ++i) {
        double w1, f0, f1, f2, f4, f5 = 0.0;
        gear_discrete_step(ds);
        w1 = (double)x[GEAR_X_W1];
        f0 = (double)x[GEAR_X_V1] * (double)x[GEAR_X_V1];
        f1 = (double)x[GEAR_X_V2] * (double)x[GEAR_X_V2];
        f2 = (double)x[GEAR_X_VD] * (double)x[GEAR_X_VD];
        f4 = (double)ds->u_end[0] * w1; /* the step's own end sample */
        if (!tout_zero) {
            const double w3 = m->rp_over_rg * (w1 - (double)x[GEAR_X_V1]) -
                              (double)x[GEAR_X_VD] * m->inv_rg;
            f5 = -(double)ds->u_end[1] * (w3 - (double)x[GEAR_X_V2]);
            s5 += f5;
        }
        s0 += f0;
        s1 += f1;
        s2 += f2;
        s4 += f4;
        if (i >= keep) {
            double *t = a->open.tail[(at + i) % GREG_RING];
            t[0] = f0;
            t[1] = f1;
            t[2] = f2;
            t[4] = f4;
            t[5] = f5;
        }
    }
    a->pend[0] = s0;
    a->pend[1] = s1;
    a->pend[2] = s2;
    a->pend[4] = s4;
    a->pend[5] = s5;
    a->n_pend += n;
}

/* The propagator's rows with time-varying torques: runs of plain points
 * (plain_run) and the steps around the rows' ends and the profiles'
 * corners one by one (profile_step). */
static int rows_profiles(const gear_run *r, gear_discrete *ds, uint64_t per_row,
                         energy_acc *a, gear_row_sink sink, void *ctx,
                         char *msg)
{
    gear_model m_full = r->model;
    const double inv_h = 1.0 / ds->h;
    double d_0 = 0.0, f[GREG_F];
    uint64_t k, i;
    m_full.quad = stage_terms;
    linear_point(&r->model, ds->s.x, gear_discrete_time(ds),
                 gear_discrete_time(ds), f);
    greg_point(&a->open, f);
    for (k = 0; k < r->n_rows; ++k) {
        for (i = 0; k > 0 && i < per_row;) {
            const uint64_t n = plain_steps(ds, a, per_row - i, inv_h);
            if (n > 0u) {
                /* the row's last GREG_RING points kept for its end */
                const uint64_t left = per_row - i;
                plain_run(&r->model, ds, a, n,
                          left > GREG_RING ? left - GREG_RING : 0u);
                i += n;
            } else {
                profile_step(r, ds, &m_full, a);
                ++i;
            }
        }
        acc_flush(a);
        if (propagator_row(r, ds, k, a, &d_0, sink, ctx, msg) != 0) {
            return 1;
        }
    }
    return 0;
}

int gear_energy_rows_propagator(const gear_run *r, gear_discrete *ds,
                                uint64_t per_row, gear_row_sink sink, void *ctx,
                                char *msg)
{
    energy_acc a;
    const double qmb = r->model.p->qmb;
    double d_0 = 0.0;
    greg_sum *g = &a.open;
    uint64_t k, i;
    acc_init(&a, r);
    a.scale[2] = qmb * r->h; /* the points hold d'^2: F_d d' = qmb d'^2 */
    if (a.works_points) {
        return rows_profiles(r, ds, per_row, &a, sink, ctx, msg);
    }
    for (k = 0; k < r->n_rows; ++k) {
        double s[GREG_F] = {0.0}; /* this row's points */
        /* the points of the row's steps (the first row: the start); those
         * that the end corrections may read are also kept */
        const uint64_t n_pts = k > 0 ? per_row : 1u;
        const uint64_t plain =
            g->n >= GREG_P && n_pts > GREG_RING ? n_pts - GREG_RING : 0u;
        for (i = 0; i < plain; ++i) {
            const gear_real *x = ds->s.x;
            gear_discrete_step(ds);
            s[0] += (double)x[GEAR_X_V1] * (double)x[GEAR_X_V1];
            s[1] += (double)x[GEAR_X_V2] * (double)x[GEAR_X_V2];
            s[2] += (double)x[GEAR_X_VD] * (double)x[GEAR_X_VD];
        }
        for (; i < n_pts; ++i) {
            const gear_real *x = ds->s.x;
            double f[GREG_F];
            if (k > 0) {
                gear_discrete_step(ds);
            }
            f[0] = (double)x[GEAR_X_V1] * (double)x[GEAR_X_V1];
            f[1] = (double)x[GEAR_X_V2] * (double)x[GEAR_X_V2];
            f[2] = (double)x[GEAR_X_VD] * (double)x[GEAR_X_VD];
            f[3] = f[4] = f[5] = 0.0;
            s[0] += f[0];
            s[1] += f[1];
            s[2] += f[2];
            greg_keep(g, f, g->n + i);
        }
        greg_add(g, s, n_pts);
        if (propagator_row(r, ds, k, &a, &d_0, sink, ctx, msg) != 0) {
            return 1;
        }
    }
    return 0;
}

/* ---------------------------------------------- the nonlinear mesh */

/* The hook of the run (quad_frozen_only: the core calls it on the
 * substeps taken with a frozen piece only, those of a step that the event
 * stepper splits; a plain step's stages call nothing, its terms come from
 * the points): the stage quadrature of the terms (stage_terms) and a mark
 * (1 a second added to q[0], the work of Tin: nl_change takes the step's
 * h off again). */
static void event_terms(const gear_model *m, const gear_real *y,
                        gear_real tin_Nm, gear_real tout_Nm, gear_real *f)
{
    stage_terms(m, y, tin_Nm, tout_Nm, f);
    f[0] += GEAR_R(1.0);
}

/* The integrands at a point in piece with mesh force fm (N), its piece */
static inline int mesh_terms(const gear_model *m, const gear_real *x, int piece,
                             double fm, double f[GREG_F])
{
    const double vd = (double)x[GEAR_X_VD];
    const double fd = damping_of(m, piece, vd);
    f[0] = (double)x[GEAR_X_V1] * (double)x[GEAR_X_V1];
    f[1] = (double)x[GEAR_X_V2] * (double)x[GEAR_X_V2];
    f[2] = fd * vd;
    f[3] = (fm - fd) * vd;
    f[4] = f[5] = 0.0; /* constant torques: the works from the angles */
    return piece;
}

/* The same, from one evaluation of the mesh, or in a known piece (known
 * >= 0) as gear_mesh_force_in_piece (none in the clearance's dead zone) */
static inline int point_terms(const gear_model *m, const gear_real *x,
                              int known, double f[GREG_F])
{
    int piece = known;
    const double fm =
        (double)(known >= 0 ? gear_mesh_force_in_piece(m, x, known)
                            : gear_mesh_force_piece(m, x, &piece));
    return mesh_terms(m, x, piece, fm, f);
}

/* The nonlinear run: the stepper, its two models, the terms. */
typedef struct nl_run {
    gear_rk4 rk, before;
    gear_model m_mark; /* the stage quadrature on event steps only */
    gear_model m_full; /* the stage quadrature throughout (a redo) */
    energy_acc a;
    double sum[GREG_F]; /* the points of the row so far */
    uint64_t n_sum;
    int piece;      /* of the open stretch */
    int dead_known; /* the dead zone's force needs no evaluation */
    long changes, grazed;
    point_torque tq[2]; /* Tin, Tout at the points (time-varying torques) */
} nl_run;

/* Points summed in nl_step into the open stretch. */
static void nl_flush(nl_run *c)
{
    greg_add(&c->a.open, c->sum, c->n_sum);
    memset(c->sum, 0, sizeof c->sum);
    c->n_sum = 0;
}

/* A step with a piece change ends the stretch; its terms are the stage
 * quadrature of its kept substeps, which the hook took (q[2..5]); a change
 * the stepper did not split at (grazing) has them from a redo of the step
 * with the stage quadrature throughout (the state comes out bit for bit
 * the same: the hooks do not touch it). The stepper's q is 0 at each
 * step's start (taken and cleared here), so q holds the step's terms. */
static void nl_change(nl_run *c, int p1, int redo)
{
    double d[GREG_F];
    double mark = c->rk.h; /* the mark's integral over the kept substeps */
    int j;
    nl_flush(c);
    acc_close(&c->a);
    if (redo || !(c->rk.s.q[0] > 0.0 || c->rk.s.q[0] < 0.0)) {
        c->rk = c->before;
        c->rk.model = &c->m_full;
        gear_rk4_step(&c->rk);
        c->rk.model = &c->m_mark;
        ++c->grazed;
        mark = 0.0;
    }
    for (j = 0; j < GREG_F; ++j) {
        d[j] = (double)c->rk.s.q[q_of[j]];
    }
    for (j = 0; j < GEAR_NQ; ++j) {
        c->rk.s.q[j] = GEAR_R(0.0);
    }
    d[4] -= mark;
    acc_add(&c->a, d);
    c->piece = p1;
    ++c->changes;
}

/* One step and its point. In the dead zone the piece is not evaluated: a
 * change from there is always split by the stepper (its frozen dead
 * advance overshoots the contact that the unfrozen one reaches), so
 * marked. */
static inline void nl_point(nl_run *c, const double f[GREG_F])
{
    const uint64_t at = c->a.open.n + c->n_sum;
    int j;
    if (at < GREG_P) {
        greg_keep(&c->a.open, f, at);
    } else {
        /* past the stretch's head: the ring (the works' channels stay 0
         * with constant torques: their integrals come from the angles) */
        double *t = c->a.open.tail[at % GREG_RING];
        t[0] = f[0];
        t[1] = f[1];
        t[2] = f[2];
        t[3] = f[3];
        if (c->a.works_points) {
            t[4] = f[4];
            t[5] = f[5];
        }
    }
    for (j = 0; j < 4; ++j) {
        c->sum[j] += f[j];
    }
    if (c->a.works_points) { /* else the works come from the angles */
        c->sum[4] += f[4];
        c->sum[5] += f[5];
    }
    ++c->n_sum;
}

/* point_works at t_end (t_seg = t_end), the torques from the trackers */
static void nl_works(nl_run *c, gear_time t_end, double f[GREG_F])
{
    const gear_model *m = &c->m_mark;
    const gear_real *x = c->rk.s.x;
    const double w1 = (double)x[GEAR_X_W1];
    const double w3 = m->rp_over_rg * (w1 - (double)x[GEAR_X_V1]) -
                      (double)x[GEAR_X_VD] * m->inv_rg;
    f[4] = point_torque_next(&c->tq[0], t_end) * w1;
    f[5] = m->tout.kind == GEAR_PROFILE_CONST && m->tout.value == GEAR_R(0.0)
               ? 0.0
               : -point_torque_next(&c->tq[1], t_end) *
                     (w3 - (double)x[GEAR_X_V2]);
}

/* With time-varying torques a profile corner inside the step (the core
 * splits it) makes it a change with the stage quadrature redone
 * throughout; a corner at its end closes the stretch there (the point with
 * the left piece's torques) and opens the next (the right's). */
static void nl_step(nl_run *c)
{
    const int dead = c->dead_known && (c->piece & GEAR_PIECE_DEAD) != 0;
    const int prof = c->a.works_points;         /* time-varying torques */
    const gear_time corner = c->rk.next_corner; /* < 0: none */
    const gear_time t = prof ? gear_rk4_time(&c->rk) : 0.0;
    const gear_time t_end =
        prof ? c->rk.t0 + (gear_time)(c->rk.n + 1u) * (gear_time)c->rk.h : 0.0;
    const int inside = prof && corner > t && corner < t_end;
    double f[GREG_F];
    int p1, marked, changed;
    if (!dead || inside) {
        c->before = c->rk;
    }
    gear_rk4_step(&c->rk);
    marked = c->rk.s.q[0] > 0.0 || c->rk.s.q[0] < 0.0; /* q is 0 before */
    if (c->rk.end_piece >= 0) { /* the stepper's evaluation of the end */
        p1 = mesh_terms(&c->m_mark, c->rk.s.x, c->rk.end_piece,
                        (double)c->rk.end_force, f);
    } else {
        p1 = point_terms(&c->m_mark, c->rk.s.x, dead && !marked ? c->piece : -1,
                         f);
    }
    changed = inside || marked || p1 != c->piece;
    if (changed) {
        nl_change(c, p1, inside);
    }
    if (prof) {
        if (corner >= 0.0 && corner == t_end && !changed) {
            point_works(&c->m_mark, c->rk.s.x, t_end,
                        t - 0.5 * (gear_time)c->rk.h, f);
            nl_point(c, f);
            nl_flush(c);
            acc_close(&c->a);
        }
        nl_works(c, t_end, f);
    }
    nl_point(c, f);
}

int gear_solve_rk4_energy(const gear_run *r, gear_row_sink sink, void *ctx,
                          gear_stats *st, char *msg)
{
    nl_run c;
    gear_row row;
    uint64_t k, i;
    int err, j;
    double f[GREG_F];
    if (r->model.quad == NULL) {
        return gear_solve_rk4(r, sink, ctx, st, msg);
    }
    memset(&c, 0, sizeof c);
    c.m_full = r->model;
    c.m_full.quad = stage_terms;
    c.m_mark = r->model;
    c.m_mark.quad = event_terms;
    c.m_mark.quad_frozen_only = 1;
    /* in the dead zone the force needs no evaluation, unless the damping
     * acts on d' - e' there (e' needs the phase) */
    c.dead_known = r->model.mesh.on && r->model.mesh.backlash &&
                   !r->model.mesh.sep_force && !r->model.mesh.damp_rel;
    err = gear_rk4_init(&c.rk, &c.m_mark, &r->s0, r->h, 0.0);
    if (err != GEAR_OK) {
        snprintf(msg, GEAR_CASE_MSG, "rk4: %s", gear_strerror(err));
        return 1;
    }
    acc_init(&c.a, r);
    for (j = 0; j < GEAR_NQ; ++j) {
        c.rk.s.q[j] = GEAR_R(0.0); /* nl_change reads a step's terms in q */
    }
    c.piece = point_terms(&c.m_mark, c.rk.s.x, -1, f);
    if (c.a.works_points) {
        point_works(&c.m_mark, c.rk.s.x, 0.0, 0.0, f);
        point_torque_init(&c.tq[0], &r->model.tin, r->h);
        point_torque_init(&c.tq[1], &r->model.tout, r->h);
    }
    greg_point(&c.a.open, f);
    for (k = 0; k < r->n_rows; ++k) {
        for (i = 0; k > 0 && i < r->steps_per_row; ++i) {
            nl_step(&c);
        }
        nl_flush(&c);
        if (k > 0 && !gear_state_finite(&c.rk.s)) {
            snprintf(msg, GEAR_CASE_MSG,
                     "rk4: the solution went non-finite by t = %.6g s",
                     gear_run_row_time(r, k));
            return 1;
        }
        gear_run_row(r, &c.rk.s, gear_run_row_time(r, k), &row);
        acc_row(&c.a, &row, k == 0, 0, 0.0, 0.0);
        if (sink(ctx, &row) != 0) {
            snprintf(msg, GEAR_CASE_MSG, "output failed at t = %.6g s", row.t);
            return 1;
        }
    }
    snprintf(st->desc, sizeof st->desc,
             "rk4 (core, stage-wise), h = %.6g s (%llu per output, "
             "h |lambda_max| = %.3g; %ld steps with a piece change)",
             r->h, (unsigned long long)r->steps_per_row,
             r->h * r->model.lambda_max, c.changes);
    st->steps = (long)c.rk.n;
    st->rhs_evals = 4L * ((long)c.rk.n + c.grazed);
    return 0;
}

#else /* GEAR_NQ < 6: no quadratures in the state */

int gear_energy_rows_propagator(const gear_run *r, gear_discrete *ds,
                                uint64_t per_row, gear_row_sink sink, void *ctx,
                                char *msg)
{
    (void)r;
    (void)ds;
    (void)per_row;
    (void)sink;
    (void)ctx;
    snprintf(msg, GEAR_CASE_MSG, "--summary needs GEAR_NQ >= 6");
    return 1;
}

int gear_solve_rk4_energy(const gear_run *r, gear_row_sink sink, void *ctx,
                          gear_stats *st, char *msg)
{
    return gear_solve_rk4(r, sink, ctx, st, msg);
}

#endif

int gear_fast_energy_points(const gear_model *m)
{
#if GEAR_NQ >= 6
    return m->tin.kind == GEAR_PROFILE_CONST &&
           m->tout.kind == GEAR_PROFILE_CONST;
#else
    (void)m;
    return 0;
#endif
}

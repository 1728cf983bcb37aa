/*
 * gear_solve_energy_nl.c - the stage-wise core's runs of --summary (a
 * nonlinear mesh, or rk4-stagewise): the energy terms on the run's points
 * by Gregory's rule, stretch by stretch between the mesh's piece changes,
 * a step with a piece change (or a profile corner inside) by the stage
 * quadrature of its substeps (the rules: gear_solve_energy.c).
 */
#include "gear_solve_energy.h"

#include <stdio.h>
#include <string.h>

#if GEAR_NQ >= 6

#include "gear_solve_acc.h"
#include "gear_solve_terms.h"
#include "gear_solve_torque.h"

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
    gear_rk4 rk;
    gear_state s_before;     /* the step's start (a redo), */
    gear_time corner_before; /* and its next corner */
    gear_model m_mark;       /* the stage quadrature on event steps only */
    gear_model m_full;       /* the stage quadrature throughout (a redo) */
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
        c->rk.s = c->s_before;
        c->rk.next_corner = c->corner_before;
        --c->rk.n;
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
    const gear_time t = prof && corner >= 0.0 ? gear_rk4_time(&c->rk) : 0.0;
    const gear_time t_end =
        prof ? c->rk.t0 + (gear_time)(c->rk.n + 1u) * (gear_time)c->rk.h : 0.0;
    const int inside = prof && corner > t && corner < t_end;
    double f[GREG_F];
    int p1, marked, changed;
    if (!dead || inside) {
        c->s_before = c->rk.s;
        c->corner_before = c->rk.next_corner;
    }
    gear_rk4_step(&c->rk);
    marked = c->rk.s.q[0] > 0.0 || c->rk.s.q[0] < 0.0; /* q is 0 before */
    if (c->rk.end_piece >= 0 &&
        (!dead || marked || c->rk.end_piece == c->piece)) {
        /* the stepper's own evaluation of the step's end */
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

int gear_solve_rk4_energy(const gear_run *r, gear_row_sink sink, void *ctx,
                          gear_stats *st, char *msg)
{
    return gear_solve_rk4(r, sink, ctx, st, msg);
}

#endif

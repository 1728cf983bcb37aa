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

#include <stdio.h>

#if GEAR_NQ >= 6

#include "gear_solve_acc.h"
#include "gear_solve_terms.h"

/* ------------------------------------------------- the linear model */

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
        i = 0;
        if (plain > 0u) { /* the sums in locals, not in s, while stepping */
            const gear_real *x = ds->s.x;
            double s0 = 0.0, s1 = 0.0, s2 = 0.0;
            for (; i < plain; ++i) {
                gear_discrete_step(ds);
                s0 += (double)x[GEAR_X_V1] * (double)x[GEAR_X_V1];
                s1 += (double)x[GEAR_X_V2] * (double)x[GEAR_X_V2];
                s2 += (double)x[GEAR_X_VD] * (double)x[GEAR_X_VD];
            }
            s[0] = s0;
            s[1] = s1;
            s[2] = s2;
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

/*
 * gear_rk4_events.c - the RK4 step of a model whose mesh switches piece
 * (square-wave stiffness, crack, clearance: gear_model.mesh.events):
 * gear_rk4_step_events(), which gear_rk4_step() reaches through the
 * model's rk4_step_events hook. gear_model_set_mesh() installs the hook
 * only for such a mesh, so an application with the linear mesh (or a mesh
 * without pieces) links none of this file nor the mesh it calls.
 *
 * Profile corners split the step first (gear_corner_split.h, as in
 * gear_rk4_step). A corner-free segment whose end lies in another piece
 * than its start is redone: the crossing is located on the RK4 solution
 * itself (regula falsi, Illinois variant, on the frozen piece's continuous
 * boundary function, the mesh's event indicators of gear_mesh_internal.h,
 * each trial an RK4 substep with the piece frozen, gear_rk4_stage.h: the
 * same step as gear_rk4.c's, not a call back into it), the segment is split
 * there, and each substep evaluates every stage with its own piece frozen,
 * so that no stage straddles a discontinuity (what t_seg does for profile
 * corners). Segments without a piece change cost two piece evaluations
 * more; the location (a few divisions, ~5-10 substeps) happens only at
 * crossings.
 */
#include "gear/gear.h"
#include "gear_corner_split.h"
#include "gear_mesh_internal.h"
#include "gear_rk4_stage.h"

#define MAX_SPLITS 8 /* per step and corner-free segment */
#define MAX_ITER 60  /* regula falsi iterations per crossing */

/* One RK4 substep of length h with the piece frozen. */
static void advance_frozen(gear_model *mf, int piece, gear_state *s,
                           gear_time t, gear_real h)
{
    mf->mesh.piece = piece;
    gear_rk4_stage_advance(s, mf, t, h, GEAR_R(0.0));
}

#if GEAR_NQ > 0
typedef void (*quad_fn)(const gear_model *m, const gear_real *y,
                        gear_real tin_Nm, gear_real tout_Nm, gear_real *f);
#endif

/* First tau in (0, H] where boundary comp crosses zero (g0 > 0 > g1), by
 * regula falsi (Illinois); *at gets the state just beyond (g < 0). The
 * trials run without the quadratures (gear_model.quad: the state never
 * reads them); the one kept is redone with them from the same start, the
 * same state bit for bit. */
static gear_real locate(gear_model *mf, const gear_event_ref *r,
                        const gear_state *s, gear_time t, gear_real H, int comp,
                        gear_real g0, gear_real g1, const gear_state *end,
                        gear_state *at)
{
    gear_real a = GEAR_R(0.0), b = H, ga = g0, gb = g1;
    int side = 0, it;
#if GEAR_NQ > 0
    const quad_fn quad = mf->quad;
    mf->quad = NULL;
#endif
    *at = *end;
    for (it = 0; it < MAX_ITER && b - a > mf->mesh.tol * H; ++it) {
        gear_real tc = b - gb * (b - a) / (gb - ga), gc;
        gear_state st = *s;
        if (!(tc > a && tc < b)) {
            tc = GEAR_R(0.5) * (a + b);
        }
        advance_frozen(mf, r->piece, &st, t, tc);
        gc = gear_mesh_event_g(&mf->mesh, r, &st, comp);
        if (gc < GEAR_R(0.0)) {
            b = tc;
            gb = gc;
            *at = st;
            if (side == -1) {
                ga *= GEAR_R(0.5);
            }
            side = -1;
        } else {
            a = tc;
            ga = gc;
            if (side == 1) {
                gb *= GEAR_R(0.5);
            }
            side = 1;
        }
    }
#if GEAR_NQ > 0
    mf->quad = quad;
    if (quad != NULL && b < H) { /* a trial was kept: its quadratures */
        *at = *s;
        advance_frozen(mf, r->piece, at, t, b);
    }
#endif
    return b;
}

/* 1 when the plain step's end trial lies in piece p0. With
 * quad_frozen_only the end's force is kept with its piece (gear_rk4's
 * end_piece, end_force: the caller's points need no evaluation of their
 * own), from the same evaluation of the mesh. */
static int trial_in(const gear_model *m, const gear_state *trial, int p0,
                    gear_rk4 *rk)
{
#if GEAR_NQ > 0
    if (m->quad != NULL && m->quad_frozen_only) {
        int p1;
        const gear_real f1 = gear_mesh_force_piece(m, trial->x, &p1);
        if (p1 != p0) {
            return 0;
        }
        rk->end_piece = p1;
        rk->end_force = f1;
        return 1;
    }
#else
    (void)rk;
#endif
    return gear_mesh_piece(m, trial->x) == p0;
}

/* [t, t + H], free of profile corners. */
static void segment(const gear_model *m, gear_model *mf, int *have_mf,
                    gear_rk4 *rk, gear_time t, gear_real H, gear_real h_lo)
{
    gear_state *s = &rk->s;
    const int p0 = gear_mesh_piece(m, s->x);
    const gear_state start = *s;
    gear_state trial, end;
    gear_real anchor_u = GEAR_R(0.0);
    int piece = p0, anchored = 0, split;
    /* the plain step, in place (one copy of the state kept, not two) */
    gear_rk4_stage_advance(s, m, t, H, h_lo);
    if (trial_in(m, s, p0, rk)) {
        return; /* no piece change: the plain step */
    }
    trial = *s;
    *s = start;
#if GEAR_NQ > 0
    rk->end_piece = -1; /* the end not evaluated (a later piece may) */
#endif
    if (!*have_mf) {
        *mf = *m;
        *have_mf = 1;
    }
    for (split = 0; split < MAX_SPLITS; ++split) {
        gear_event_ref r;
        gear_state at, best_at;
        gear_real tau = H, g0, g1;
        int comp, best = -1;
        gear_mesh_event_ref(&mf->mesh, s, piece, anchor_u, anchored, &r);
        end = *s;
        advance_frozen(mf, piece, &end, t, H);
        for (comp = GEAR_EVENT_PHASE; comp <= GEAR_EVENT_CONTACT; ++comp) {
            if ((comp == GEAR_EVENT_PHASE && !r.phase_events) ||
                (comp == GEAR_EVENT_CONTACT && !r.contact_events)) {
                continue;
            }
            g0 = gear_mesh_event_g(&mf->mesh, &r, s, comp);
            g1 = gear_mesh_event_g(&mf->mesh, &r, &end, comp);
            if (!(g1 < GEAR_R(0.0)) || !(g0 > GEAR_R(0.0))) {
                continue;
            }
            {
                const gear_real tc =
                    locate(mf, &r, s, t, H, comp, g0, g1, &end, &at);
                if (tc < tau || best < 0) {
                    tau = tc;
                    best = comp;
                    best_at = at;
                }
            }
        }
        if (best < 0) {
            /* No crossing of the frozen piece's boundaries. A start on a
             * boundary (the pinion at rest on a switch angle, contact just
             * reached): the whole segment lies in the end's piece. Else
             * grazing or a double crossing inside the step: keep it. */
            const int p1 = gear_mesh_piece(m, (split == 0 ? trial : end).x);
            if (p1 != piece) {
                gear_state other = *s;
                advance_frozen(mf, p1, &other, t, H);
                if (gear_mesh_piece(m, other.x) == p1) {
                    *s = other;
                    return;
                }
            }
            *s = split == 0 ? trial : end;
            return;
        }
        if (!(tau < H)) {
            *s = end; /* the crossing is the step's end */
            return;
        }
        piece = gear_mesh_event_piece_after(&mf->mesh, &r, &best_at, best,
                                            &anchor_u, &anchored);
        *s = best_at;
        t += (gear_time)tau;
        H -= tau;
    }
    advance_frozen(mf, piece, s, t, H);
}

/* A piece of a step: its segment, with located event splits. */
typedef struct events_ctx {
    const gear_model *m;
    gear_model mf; /* the model with a frozen piece, made on first need */
    int have_mf;
    gear_rk4 *rk;
} events_ctx;

static void events_piece(void *ctx, gear_time t, gear_real len,
                         gear_real len_lo, int whole)
{
    events_ctx *c = (events_ctx *)ctx;
    (void)whole;
    segment(c->m, &c->mf, &c->have_mf, c->rk, t, len, len_lo);
}

void gear_rk4_step_events(gear_rk4 *self)
{
    events_ctx ctx;
    const gear_time t_end =
        self->t0 + (gear_time)(self->n + 1u) * (gear_time)self->h;
    ctx.m = self->model;
    ctx.have_mf = 0;
    ctx.rk = self;
    gear_corner_split(self->model, &self->next_corner,
                      gear_rk4_stage_time(self), t_end, self->h_r, self->h_lo,
                      events_piece, &ctx);
    ++self->n;
}

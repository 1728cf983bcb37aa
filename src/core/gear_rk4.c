/* gear_rk4.c - fixed-step classic RK4 on the relative state, with the
 * input-shaft angle and rate carried in compensated (double-length) form.
 * Time is t0 + n h from the step counter; a step holding profile corners is
 * split at them (gear_corner_split.h). A model whose mesh switches piece
 * steps through its rk4_step_events hook instead: gear_rk4_step_events
 * (gear_rk4_events.c), which splits at located piece changes as well. The
 * hook, installed by gear_model_set_mesh, keeps this file from naming the
 * event stepper, so a linear-mesh application links neither it nor the
 * mesh; the RK4 step itself (stages, weights, compensated angle) is
 * gear_rk4_stage.h, which both include, so the event stepper never calls
 * back into this file. Live torques with the linear mesh (and no
 * quadratures) take gear_rk4_advance_linear (gear_rk4_linear.c), the same
 * step without the nonlinear mesh's and the quadratures' branches. */
#include "gear/gear.h"
#include "gear_corner_split.h"
#include "gear_rk4_linear.h"
#include "gear_rk4_stage.h"

void gear_rk4_advance(gear_state *s, const gear_model *m, gear_time t,
                      gear_real h, gear_real h_lo)
{
    gear_rk4_stage_advance(s, m, t, h, h_lo);
}

int gear_rk4_init(gear_rk4 *self, const gear_model *m, const gear_state *s0,
                  double h, gear_time t0)
{
    if (self == NULL || m == NULL || s0 == NULL) {
        return GEAR_ERR_NULL;
    }
    if (!(h > 0.0) || !(h < 1e300)) {
        return GEAR_ERR_STEP;
    }
    if (h > m->h_max) {
        return GEAR_ERR_UNSTABLE_STEP;
    }
    self->model = m;
    self->s = *s0;
    self->n = 0;
    self->t0 = t0;
    self->h = h;
    gear_split_double(h, &self->h_r, &self->h_lo);
    self->next_corner = gear_model_next_corner(m, t0);
#if GEAR_NQ > 0
    self->end_piece = -1;
    self->end_force = GEAR_R(0.0);
#endif
    return GEAR_OK;
}

gear_time gear_rk4_time(const gear_rk4 *self)
{
    return gear_rk4_stage_time(self);
}

void gear_rk4_inputs_changed(gear_rk4 *self)
{
    self->next_corner =
        gear_model_next_corner(self->model, gear_rk4_time(self));
}

/* A piece of a step without mesh events: one RK4 step over it. */
typedef struct plain_piece_ctx {
    gear_state *s;
    const gear_model *m;
} plain_piece_ctx;

static void plain_piece(void *ctx, gear_time t, gear_real len, gear_real len_lo,
                        int whole)
{
    const plain_piece_ctx *c = (const plain_piece_ctx *)ctx;
    (void)whole;
    gear_rk4_advance(c->s, c->m, t, len, len_lo);
}

void gear_rk4_step(gear_rk4 *self)
{
    const gear_model *m = self->model;
    gear_time t_end;
    if (m->mesh.events) {
        m->rk4_step_events(self); /* gear_rk4_step_events */
        return;
    }
    if (inputs_constant(m) && gear_rk4_is_linear(m)) {
        /* live torques, the linear mesh: the same step, specialised */
        gear_rk4_advance_linear(&self->s, m, m->tin.value, m->tout.value,
                                self->h_r, self->h_lo);
        ++self->n;
        return;
    }
    if (inputs_constant(m)) { /* live torques: no time, no corners */
        const gear_real tin[3] = {m->tin.value, m->tin.value, m->tin.value};
        const gear_real tout[3] = {m->tout.value, m->tout.value, m->tout.value};
        advance_with(&self->s, m, tin, tout, self->h_r, self->h_lo);
        ++self->n;
        return;
    }
    if (self->next_corner < (gear_time)0) { /* no corner ahead */
        gear_rk4_advance(&self->s, m, gear_rk4_time(self), self->h_r,
                         self->h_lo);
        ++self->n;
        return;
    }
    t_end = self->t0 + (gear_time)(int64_t)(self->n + 1u) * (gear_time)self->h;
    {
        plain_piece_ctx ctx;
        ctx.s = &self->s;
        ctx.m = m;
        gear_corner_split(m, &self->next_corner, gear_rk4_time(self), t_end,
                          self->h_r, self->h_lo, plain_piece, &ctx);
    }
    ++self->n;
}

/* gear_tick_rk4.c - the tick runtime's RK4 stepper (gear_tick.h): substeps
 * of gear_rk4_step over the caller's model, any mesh
 * (gear_tick_init_rk4), or of gear_rk4_advance_linear alone for the
 * linear mesh (gear_tick_init_rk4_linear: what gear_rk4_step does for such
 * a model with live torques, bit for bit, without linking the generic step,
 * the profiles or the state's initial conditions). */
#include <math.h>

#include "gear/gear_tick.h"
#include "gear_compensated.h"
#include "gear_linalg.h"
#include "gear_rk4_linear.h"

/* Past this many substeps per tick the step is refused (as the batch RK4
 * solvers refuse more than 1e9 steps per output). */
#define MAX_SUBSTEPS 1e9

static void set_torques(gear_tick_rk4 *w, gear_real tin, gear_real tout)
{
    gear_model_set_torques(w->model, tin, tout);
    gear_rk4_inputs_changed(&w->rk);
}

/* The linear tick: constant torques need no corner search. */
static void set_torques_linear(gear_tick_rk4 *w, gear_real tin, gear_real tout)
{
    gear_model_set_torques(w->model, tin, tout);
}

/* 1 when the model steps by gear_rk4_advance_linear: the linear mesh, no
 * quadratures, constant torques (what the tick's set_inputs gives). */
static int linear_model(const gear_model *m)
{
    return gear_rk4_is_linear(m) && m->tin.kind == GEAR_PROFILE_CONST &&
           m->tout.kind == GEAR_PROFILE_CONST;
}

/* The linear mesh without quadratures: gear_rk4_step's substeps
 * (gear_rk4_advance_linear, the same bits) on a state in this frame. */
static int step_linear(gear_tick *self)
{
    gear_tick_rk4 *w = self->rk;
    const gear_model *m = w->model;
    const gear_real tin = m->tin.value, tout = m->tout.value;
    const gear_real h = w->rk.h_r, h_lo = w->rk.h_lo;
    gear_state s;
    uint32_t i;
    GEAR_COPY_CORE(&s, &self->s);
    for (i = 0; i < w->substeps; ++i) {
        gear_rk4_advance_linear(&s, m, tin, tout, h, h_lo);
    }
    if (!gear_state_finite(&s)) {
        return GEAR_ERR_DIVERGED;
    }
    GEAR_COPY_CORE(&self->s, &s);
    w->rk.n += w->substeps;
    ++self->n;
    return GEAR_OK;
}

/* gear_tick_init_rk4_linear's step: refused (GEAR_ERR_RANGE, nothing
 * changed) if the model was given a mesh or quadratures since. */
static int step_linear_only(gear_tick *self)
{
    if (!linear_model(self->rk->model)) {
        return GEAR_ERR_RANGE;
    }
    return step_linear(self);
}

/* Any model (nonlinear mesh, quadratures): gear_rk4_step's substeps. */
static int step_generic(gear_tick *self)
{
    gear_tick_rk4 *w = self->rk;
    const gear_state kept = w->rk.s; /* its quadratures, if refused */
    uint32_t i;
    GEAR_COPY_CORE(&w->rk.s, &self->s);
    for (i = 0; i < w->substeps; ++i) {
        gear_rk4_step(&w->rk);
    }
    if (!gear_state_finite(&w->rk.s)) {
        w->rk.s = kept;
        return GEAR_ERR_DIVERGED;
    }
    GEAR_COPY_CORE(&self->s, &w->rk.s);
    ++self->n;
    return GEAR_OK;
}

static int step_rk4(gear_tick *self)
{
    return linear_model(self->rk->model) ? step_linear(self)
                                         : step_generic(self);
}

/* Both inits: the substeps (gear_rk4_init's checks), a state at rest, the
 * torques 0, the tick's step and set_torques. */
static int
init_rk4(gear_tick *self, gear_tick_rk4 *work, gear_model *m, double tick_s,
         double h_substep, int (*step)(gear_tick *self),
         void (*set)(gear_tick_rk4 *w, gear_real tin, gear_real tout))
{
    double h = h_substep, n;
    int i;
    if (!(tick_s > 0.0) || !(tick_s < 1e300)) {
        return GEAR_ERR_STEP;
    }
    if (!(h > 0.0)) {
        h = gear_auto_step(m, tick_s);
    }
    /* ceil(T / h), with a relative guard so that T / h = N (1 + tiny)
     * still gives N */
    n = ceil(tick_s / h * (1.0 - 1e-12));
    if (!(n <= MAX_SUBSTEPS)) {
        return GEAR_ERR_STEP;
    }
    if (n < 1.0) {
        n = 1.0;
    }
    h = tick_s / n;
    if (!(h > 0.0) || !(h < 1e300)) {
        return GEAR_ERR_STEP;
    }
    if (h > m->h_max) {
        return GEAR_ERR_UNSTABLE_STEP;
    }
    /* at rest: gear_state_init's GEAR_START_REST at omega0 = theta0 = 0 */
    gear_zero_bytes(&work->rk.s, sizeof work->rk.s);
    work->rk.model = m;
    work->rk.n = 0u;
    work->rk.t0 = (gear_time)0;
    work->rk.h = h;
    gear_split_double(h, &work->rk.h_r, &work->rk.h_lo);
    work->rk.next_corner = (gear_time)-1; /* constant torques (below) */
    work->model = m;
    work->substeps = (uint32_t)n;
    work->torque_max = (gear_real)GEAR_TICK_TORQUE_MAX;
    work->rho = (gear_real)m->rp_over_rg;
    work->inv_rg = (gear_real)m->inv_rg;
    work->mesh_force = gear_model_mesh_force;
    work->set_torques = set;
    work->step = step;
    GEAR_COPY_CORE(&self->s, &work->rk.s);
    for (i = 0; i < GEAR_NX; ++i) {
        self->u[i] = GEAR_R(0.0);
    }
    self->n = 0u;
    self->tab = NULL;
    self->rk = work;
    set(work, GEAR_R(0.0), GEAR_R(0.0));
    return GEAR_OK;
}

int gear_tick_init_rk4(gear_tick *self, gear_tick_rk4 *work, gear_model *m,
                       double tick_s, double h_substep)
{
    if (self == NULL || work == NULL || m == NULL || m->p == NULL) {
        return GEAR_ERR_NULL;
    }
    return init_rk4(self, work, m, tick_s, h_substep, step_rk4, set_torques);
}

int gear_tick_init_rk4_linear(gear_tick *self, gear_tick_rk4 *work,
                              gear_model *m, double tick_s, double h_substep)
{
    if (self == NULL || work == NULL || m == NULL || m->p == NULL) {
        return GEAR_ERR_NULL;
    }
    if (!gear_rk4_is_linear(m)) {
        return GEAR_ERR_RANGE; /* a mesh installed, or quadratures */
    }
    return init_rk4(self, work, m, tick_s, h_substep, step_linear_only,
                    set_torques_linear);
}

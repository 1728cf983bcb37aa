/* gear_tick.c - the tick runtime (gear_tick.h): what both steppers share
 * (inputs, state, outputs, the step's dispatch). Links no RK4, no nonlinear
 * mesh, no libm call and no double arithmetic in the float build: the
 * EXACT stepper is gear_tick_exact.c, the RK4 side gear_tick_rk4.c, the
 * table computation gear_tick_table.c. */
#include "gear/gear_tick.h"
#include "gear_compensated.h"
#include "gear_exact_step.h"
#include "gear_tick_internal.h"

#if GEAR_REAL_IS_FLOAT
#define R_TWO_PI GEAR_R(6.28318531)
#else
#define R_TWO_PI GEAR_R(6.283185307179586)
#endif

/* 1 when the tick keeps modal coordinates (gear_tick_modal). */
static int is_modal(const gear_tick *self)
{
    return self->tab != NULL && self->tab->mo.on;
}

/* 1 when |v| <= max (0 for NaN). */
static int in_range(gear_real v, gear_real max)
{
    return v <= max && v >= -max;
}

/* set_inputs past the fast path: a refused torque, or the RK4 stepper
 * (EXACT with both torques finite and in range took the fast path). */
GEAR_NOINLINE static int set_inputs_other(gear_tick *self, gear_real tin_Nm,
                                          gear_real tout_Nm)
{
    if (!gear_real_finite(tin_Nm) || !gear_real_finite(tout_Nm)) {
        return GEAR_ERR_NONFINITE;
    }
    if (self->tab != NULL || !in_range(tin_Nm, self->rk->torque_max) ||
        !in_range(tout_Nm, self->rk->torque_max)) {
        return GEAR_ERR_RANGE;
    }
    self->rk->set_torques(self->rk, tin_Nm, tout_Nm);
    return GEAR_OK;
}

int gear_tick_set_inputs(gear_tick *self, gear_real tin_Nm, gear_real tout_Nm)
{
    const gear_tick_table *const tab = self->tab;
    /* EXACT with both torques within range (false for NaN and inf) */
    if (tab != NULL && GEAR_FABS(tin_Nm) <= tab->torque_max &&
        GEAR_FABS(tout_Nm) <= tab->torque_max) {
        /* the torques, and the rigid-body rows of tau = tin - rho tout (as
         * gear_exact_held_rows): the tick takes the rest */
        const gear_real tau = tin_Nm - tab->c.rho * tout_Nm;
        self->u[0] = tin_Nm;
        self->u[1] = tout_Nm;
        self->u[GEAR_Q_TH1] = tab->c.th_q[0] * tau;
        self->u[GEAR_Q_W1] = tab->c.w_q[0] * tau;
        return GEAR_OK;
    }
    return set_inputs_other(self, tin_Nm, tout_Nm);
}

int gear_tick_step(gear_tick *self)
{
    if (self->tab != NULL) {
        return self->tab->mo.step(self); /* modal or full: the table's */
    }
    return self->rk->step(self);
}

int gear_tick_set_state(gear_tick *self, const gear_state *s)
{
    int i;
    if (self == NULL || s == NULL) {
        return GEAR_ERR_NULL;
    }
    for (i = 0; i < GEAR_NX; ++i) {
        if (!(s->x[i] - s->x[i] >= GEAR_R(0.0))) {
            return GEAR_ERR_NONFINITE;
        }
    }
    if (!(s->th1_lo - s->th1_lo >= GEAR_R(0.0)) ||
        !(s->w1_lo - s->w1_lo >= GEAR_R(0.0))) {
        return GEAR_ERR_NONFINITE;
    }
    if (!(s->x[GEAR_X_TH1] >= GEAR_R(0.0) && s->x[GEAR_X_TH1] < R_TWO_PI) ||
        s->rev > GEAR_REV_MAX || s->rev < -GEAR_REV_MAX) {
        return GEAR_ERR_RANGE;
    }
    GEAR_COPY_CORE(&self->s, s);
    if (is_modal(self)) {
        gear_tick_modal_map(self->tab->mo.W, s->x, self->s.x); /* m = W z */
    }
    if (self->rk != NULL) {
        self->rk->rk.s = *s; /* its quadratures */
    }
    return GEAR_OK;
}

void gear_tick_get_state(const gear_tick *self, gear_state *out)
{
    int i;
    if (self->rk != NULL) {
        *out = self->rk->rk.s;
    } else {
#if GEAR_NQ > 0
        for (i = 0; i < GEAR_NQ; ++i) {
            out->q[i] = GEAR_R(0.0);
        }
#endif
    }
    (void)i;
    GEAR_COPY_CORE(out, &self->s);
    if (is_modal(self)) {
        gear_tick_modal_map(self->tab->mo.V, self->s.x, out->x); /* z = V m */
    }
}

void gear_tick_read(const gear_tick *self, gear_tick_out *out)
{
    gear_real z[GEAR_NX], base[2];
    const gear_real *x = self->s.x; /* (z slots: with a modal table z) */
    const gear_tick_table *const tab = self->tab;
    gear_real rho, inv_rg;
    int i;
    if (tab != NULL) {
        if (tab->mo.on) {
            gear_tick_modal_map(tab->mo.V, x, z); /* z = V m */
            x = z;
        }
        rho = tab->rho;
        inv_rg = tab->inv_rg;
        out->mesh_force = tab->kmb * x[GEAR_X_D] + tab->qmb * x[GEAR_X_VD];
    } else {
        rho = self->rk->rho;
        inv_rg = self->rk->inv_rg;
        out->mesh_force = self->rk->mesh_force(self->rk->model, x);
    }
    out->theta1_rev = self->s.rev;
    out->theta1_in_rev = self->s.x[GEAR_X_TH1] + self->s.th1_lo;
    base[0] = gear_i64_to_real(self->s.rev) * R_TWO_PI + out->theta1_in_rev;
    base[1] = self->s.x[GEAR_X_W1] + self->s.w1_lo;
    for (i = 0; i < 2; ++i) {
        /* the angles from (s1, d, s2), then the rates from (v1, vd, v2) */
        const gear_real *const r = &x[GEAR_X_S1 + 4 * i];
        gear_real *const o = i == 0 ? out->theta : out->omega;
        gear_real a = base[i];
        o[0] = a;
        a -= r[0];
        o[1] = a;
        a = rho * a - r[1] * inv_rg;
        o[2] = a;
        o[3] = a - r[2];
    }
    out->mesh_deflection = x[GEAR_X_D];
}

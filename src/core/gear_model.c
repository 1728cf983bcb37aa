/* gear_model.c - the model: the step's coefficients from the parameters
 * (no division in the step), the torques and their profile corners, and the
 * public faces of the physics (gear_model_deriv, gear_rhs,
 * gear_model_mesh_force). Equations (1)-(4) themselves are in
 * gear_physics.h, their only copy. */
#include <math.h>

#include "gear/gear.h"
#include "gear_linalg.h"
#include "gear_physics.h"

/* The mesh off: the linear mesh, pieces from the state (gear_mesh_setup.c
 * calls it too; it lives here so that the model never calls into the
 * mesh). */
void gear_mesh_reset(gear_mesh_coef *c)
{
    gear_zero_bytes(c, sizeof *c);
    c->piece = -1;
}

/* 1 when every step coefficient is finite in gear_real. */
static int coefficients_finite(const gear_model *m)
{
    const gear_real v[] = {m->inv_Im, m->inv_Ip, m->inv_Ig, m->inv_IL,
                           m->kc,     m->qc,     m->kmb,    m->qmb,
                           m->rp,     m->rg,     m->fc_rp,  m->fc_rg};
    size_t i;
    for (i = 0; i < sizeof v / sizeof v[0]; ++i) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return isfinite(m->rp_over_rg) && isfinite(m->inv_rg);
}

int gear_model_init(gear_model *self, const gear_params *p)
{
    int err;
    if (self == NULL || p == NULL) {
        return GEAR_ERR_NULL;
    }
    err = gear_params_validate(p);
    if (err != GEAR_OK) {
        return err;
    }
    self->p = p;
    self->inv_Im = (gear_real)(1.0 / p->Im);
    self->inv_Ip = (gear_real)(1.0 / p->Ip);
    self->inv_Ig = (gear_real)(1.0 / p->Ig);
    self->inv_IL = (gear_real)(1.0 / p->IL);
    self->kc = (gear_real)p->kc;
    self->qc = (gear_real)p->qc;
    self->kmb = (gear_real)p->kmb;
    self->qmb = (gear_real)p->qmb;
    self->rp = (gear_real)p->rp;
    self->rg = (gear_real)p->rg;
    self->fc_rp = (gear_real)(p->fc * p->rp);
    self->fc_rg = (gear_real)(p->fc * p->rg);
    self->rp_over_rg = p->rp / p->rg;
    self->inv_rg = 1.0 / p->rg;
    if (!coefficients_finite(self)) {
        return GEAR_ERR_OVERFLOW; /* e.g. 1/Im for Im = 1e-40 in float */
    }
    gear_profile_const(&self->tin, GEAR_R(0.0));
    gear_profile_const(&self->tout, GEAR_R(0.0));
    gear_stability_figures(p, &self->lambda_max, &self->h_max);
    self->zeta_fast = gear_fast_mode_damping(p, self->lambda_max);
    self->guard_kmb = p->kmb;
    gear_mesh_reset(&self->mesh);
    self->mesh_force_nl = NULL;
    self->rk4_step_events = NULL;
    self->mesh_static_deflection = NULL;
#if GEAR_NQ > 0
    self->quad = NULL;
    self->quad_ctx = NULL;
    self->quad_frozen_only = 0;
#endif
    return GEAR_OK;
}

int gear_model_set_profiles(gear_model *self, const gear_profile *tin,
                            const gear_profile *tout)
{
    int err;
    if (self == NULL || tin == NULL || tout == NULL) {
        return GEAR_ERR_NULL;
    }
    err = gear_profile_validate(tin);
    if (err == GEAR_OK) {
        err = gear_profile_validate(tout);
    }
    if (err != GEAR_OK) {
        return err;
    }
    self->tin = *tin;
    self->tout = *tout;
    return GEAR_OK;
}

void gear_model_set_torques(gear_model *self, gear_real tin_Nm,
                            gear_real tout_Nm)
{
    gear_profile_const(&self->tin, tin_Nm);
    gear_profile_const(&self->tout, tout_Nm);
}

void gear_model_torques(const gear_model *self, gear_time t, gear_time t_seg,
                        gear_real *tin_Nm, gear_real *tout_Nm)
{
    *tin_Nm = gear_profile_eval(&self->tin, t, t_seg);
    *tout_Nm = gear_profile_eval(&self->tout, t, t_seg);
}

gear_time gear_model_next_corner(const gear_model *self, gear_time t)
{
    gear_time a, b;
    const int ha = gear_profile_next_corner(&self->tin, t, &a);
    const int hb = gear_profile_next_corner(&self->tout, t, &b);
    if (ha && hb) {
        return a < b ? a : b;
    }
    return ha ? a : (hb ? b : (gear_time)-1);
}

/* Elastic plus damping mesh force on the line of action, N: the paper's
 * linear mesh, or the nonlinear one of gear_mesh (gear_mesh.c, through the
 * mesh_force_nl hook). */
gear_real gear_model_mesh_force(const gear_model *self, const gear_real *y)
{
    return gear_physics_mesh_force(self, y);
}

gear_real gear_model_dte(const gear_model *self, const gear_real *y)
{
    const double kmb = self->p->kmb;
    const double d0 = kmb > 0.0 ? self->p->fc / kmb : 0.0;
    return y[GEAR_X_D] + (gear_real)d0;
}

void gear_model_deriv(const gear_model *m, const gear_real *y, gear_real tin_Nm,
                      gear_real tout_Nm, gear_real *ydot)
{
    gear_physics_deriv(m, y, tin_Nm, tout_Nm, ydot);
}

int gear_rhs(gear_time t, const gear_real *y, gear_real *ydot, void *user_data)
{
    const gear_model *m = (const gear_model *)user_data;
    gear_real tin, tout;
    gear_model_torques(m, t, t, &tin, &tout);
    gear_model_deriv(m, y, tin, tout, ydot);
    return 0;
}

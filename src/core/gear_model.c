/* gear_model.c - the physics: equations (1)-(4) of the seed paper in the
 * relative coordinates of gear.h. This file holds the only copy. */
#include "gear/gear.h"
#include "gear_mesh_internal.h"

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
    gear_profile_const(&self->tin, GEAR_R(0.0));
    gear_profile_const(&self->tout, GEAR_R(0.0));
    gear_stability_figures(p, &self->lambda_max, &self->h_max);
    self->zeta_fast = gear_fast_mode_damping(p, self->lambda_max);
    self->guard_kmb = p->kmb;
    gear_mesh_reset(&self->mesh);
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

/* Elastic plus damping mesh force on the line of action, N: the paper's
 * linear mesh, or the nonlinear one of gear_mesh (gear_mesh.c). */
static gear_real mesh_force(const gear_model *m, const gear_real *y)
{
    if (!m->mesh.on) {
        return m->kmb * y[GEAR_X_D] + m->qmb * y[GEAR_X_VD];
    }
    return gear_mesh_force_nl(m, y);
}

gear_real gear_model_mesh_force(const gear_model *self, const gear_real *y)
{
    return mesh_force(self, y);
}

void gear_model_deriv(const gear_model *m, const gear_real *y, gear_real tin_Nm,
                      gear_real tout_Nm, gear_real *ydot)
{
    /* Shaft torques (N m) and mesh force (N), then eqs. (1)-(4) solved for
     * the four angular accelerations (rad/s^2). */
    const gear_real t1 = m->kc * y[GEAR_X_S1] + m->qc * y[GEAR_X_V1];
    const gear_real t2 = m->kc * y[GEAR_X_S2] + m->qc * y[GEAR_X_V2];
    const gear_real fm = mesh_force(m, y);
    const gear_real a1 = (tin_Nm - t1) * m->inv_Im;                /* (1) */
    const gear_real a2 = (t1 - m->rp * fm - m->fc_rp) * m->inv_Ip; /* (2) */
    const gear_real a3 = (m->rg * fm + m->fc_rg - t2) * m->inv_Ig; /* (3) */
    const gear_real a4 = (t2 - tout_Nm) * m->inv_IL;               /* (4) */
    ydot[GEAR_X_TH1] = y[GEAR_X_W1];
    ydot[GEAR_X_S1] = y[GEAR_X_V1];
    ydot[GEAR_X_D] = y[GEAR_X_VD];
    ydot[GEAR_X_S2] = y[GEAR_X_V2];
    ydot[GEAR_X_W1] = a1;
    ydot[GEAR_X_V1] = a1 - a2;
    ydot[GEAR_X_VD] = m->rp * a2 - m->rg * a3;
    ydot[GEAR_X_V2] = a3 - a4;
}

int gear_rhs(gear_time t, const gear_real *y, gear_real *ydot, void *user_data)
{
    const gear_model *m = (const gear_model *)user_data;
    gear_real tin, tout;
    gear_model_torques(m, t, t, &tin, &tout);
    gear_model_deriv(m, y, tin, tout, ydot);
    return 0;
}

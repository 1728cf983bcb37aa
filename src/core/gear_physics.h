/*
 * gear_physics.h - private to the core: equations (1)-(4) of the seed paper
 * in the relative coordinates of gear.h. This is the only copy of the
 * physics; it is inline so that the RK4 stepper can keep a stage in
 * registers. gear_model_deriv() and gear_rhs() are its public faces.
 */
#ifndef GEAR_PHYSICS_H
#define GEAR_PHYSICS_H

#include "gear/gear.h"
#include "gear_mesh_internal.h"

/* Mesh force on the line of action, N: k_mb d + q_mb d' for the linear
 * mesh, else the nonlinear law of gear_mesh.c. */
static inline gear_real gear_physics_mesh_force_linear(const gear_model *m,
                                                       const gear_real *y)
{
    return m->kmb * y[GEAR_X_D] + m->qmb * y[GEAR_X_VD];
}

static inline gear_real gear_physics_mesh_force(const gear_model *m,
                                                const gear_real *y)
{
    if (!m->mesh.on) {
        return gear_physics_mesh_force_linear(m, y);
    }
    return m->mesh_force_nl(m, y); /* gear_mesh_force_nl (gear_mesh.c) */
}

/* Eqs. (1)-(4) with the mesh force fm (N) of the state y given. */
static inline void gear_physics_deriv_fm(const gear_model *m,
                                         const gear_real *y, gear_real fm,
                                         gear_real tin_Nm, gear_real tout_Nm,
                                         gear_real *ydot)
{
    /* Shaft torques (N m), then eqs. (1)-(4) solved for the four angular
     * accelerations (rad/s^2). */
    const gear_real t1 = m->kc * y[GEAR_X_S1] + m->qc * y[GEAR_X_V1];
    const gear_real t2 = m->kc * y[GEAR_X_S2] + m->qc * y[GEAR_X_V2];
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

static inline void gear_physics_deriv(const gear_model *m, const gear_real *y,
                                      gear_real tin_Nm, gear_real tout_Nm,
                                      gear_real *ydot)
{
    gear_physics_deriv_fm(m, y, gear_physics_mesh_force(m, y), tin_Nm, tout_Nm,
                          ydot);
}

#endif /* GEAR_PHYSICS_H */

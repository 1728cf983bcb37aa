/*
 * gear_solve_terms.h - private to gear_solve_energy.c and
 * gear_solve_energy_nl.c: the integrands of the energy terms of --summary
 * (gear_model.quad's order, gear_energy.c) at a stage and the works at a
 * point.
 */
#ifndef GEAR_SOLVE_TERMS_H
#define GEAR_SOLVE_TERMS_H

#include "gear_solve_acc.h"

/* The works' integrands Tin w1 and -Tout w4 at y (gear_energy_integrands'
 * rates), or 0 with constant torques (their works come from the angles). */
static inline void works_of(const gear_model *m, const gear_real *y, double tin,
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
static inline double damping_of(const gear_model *m, int piece, double vd)
{
    const int undamped = (piece & GEAR_PIECE_DEAD) != 0 && m->mesh.on &&
                         (m->mesh.damp_contact || m->mesh.sep_force);
    return undamped ? 0.0 : (double)m->qmb * vd;
}

/* The stage quadrature of an event step's substeps (gear_model.quad's
 * order; the works are taken from the angles, 0 here): as
 * gear_energy_integrands, with one evaluation of the mesh instead of two
 * (F_d = qmb d' where the damping acts, from the piece: the frozen one of
 * a substep, else the state's). */
static inline void stage_terms(const gear_model *m, const gear_real *y,
                               gear_real tin_Nm, gear_real tout_Nm,
                               gear_real *f)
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

/* The works' integrands at a point of time t (torques on the piece of
 * t_seg) into f[4], f[5]: as works_of; a constant torque needs no
 * evaluation. */
static inline void point_works(const gear_model *m, const gear_real *x,
                               gear_time t, gear_time t_seg, double f[GREG_F])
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

#endif /* GEAR_SOLVE_TERMS_H */

/* gear_rk4_linear.c - one classic RK4 step of a model with the paper's
 * linear mesh and no quadratures (gear_rk4_linear.h): the physics of
 * gear_physics.h with its linear mesh force, the stages, weights and
 * compensated input-shaft angle of gear_rk4_stage.h's advance_with in the
 * same order (the same bits), the state in registers. */
#include "gear_rk4_linear.h"
#include "gear_compensated.h"
#include "gear_physics.h"

/* k = f(y): the physics with the linear mesh force. */
GEAR_INLINE void deriv_linear(const gear_model *m, const gear_real *y,
                              gear_real tin, gear_real tout, gear_real *k)
{
    gear_physics_deriv_fm(m, y, gear_physics_mesh_force_linear(m, y), tin, tout,
                          k);
}

void gear_rk4_advance_linear(gear_state *s, const gear_model *m, gear_real tin,
                             gear_real tout, gear_real h, gear_real h_lo)
{
    const gear_real hh = GEAR_R(0.5) * h;
    const gear_real *x = s->x;
    gear_real k1[GEAR_NX], k2[GEAR_NX], k3[GEAR_NX], k4[GEAR_NX], y[GEAR_NX];
    /* theta1 and w1 of the stages: not read by the linear mesh (their
     * derivatives are not used) */
    y[GEAR_X_TH1] = x[GEAR_X_TH1];
    y[GEAR_X_W1] = x[GEAR_X_W1];
    deriv_linear(m, x, tin, tout, k1);
    stage_point(x, k1, hh, y);
    deriv_linear(m, y, tin, tout, k2);
    stage_point(x, k2, hh, y);
    deriv_linear(m, y, tin, tout, k3);
    stage_point(x, k3, h, y);
    deriv_linear(m, y, tin, tout, k4);
    gear_rk4_finish(s, k1, k2, k3, k4, h, h_lo);
}

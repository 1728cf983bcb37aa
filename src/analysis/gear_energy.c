/*
 * gear_energy.c - the energy balance of a run (gear_analysis.h).
 *
 * Multiplying eqs. (1)-(4) by w1..w4 and adding:
 *   d/dt [KE + kc s1^2/2 + kc s2^2/2] + qc v1^2 + qc v2^2 + F vd
 *       = Tin w1 - Tout w4,     F = mesh force + fc (the total contact force)
 * and F vd = (F_el - fc) vd + fc vd + F_d vd with F_d the damping part. The
 * integrals of Tin w1, -Tout w4 and the three dissipations are carried as
 * extra states of the same RK4, so they are as accurate as the state; the
 * residual then measures RK4's own energy error at the run's step.
 */
#include <math.h>
#include <string.h>

#include "gear_analysis.h"
#include "gear_fmt.h"

#define NQ 6 /* W_Tin, W_Tout, D_qc1, D_qc2, D_qmb, mesh elastic work */
#define NY (GEAR_NX + NQ)

typedef struct aug_ctx {
    const gear_model *m;
    const gear_params *p;
    double rp_rg, inv_rg;
} aug_ctx;

/* Absolute rates of the bodies from a relative state (double, unwrapped). */
static void rates(const aug_ctx *a, const double *Y, double w[4])
{
    w[0] = Y[GEAR_X_W1];
    w[1] = w[0] - Y[GEAR_X_V1];
    w[2] = a->rp_rg * w[1] - Y[GEAR_X_VD] * a->inv_rg;
    w[3] = w[2] - Y[GEAR_X_V2];
}

/* Damping part of the mesh force at y, N. */
static double mesh_damping(const gear_model *m, const gear_real *y)
{
    if (m->mesh.on && m->mesh.damp_contact &&
        (gear_mesh_piece(m, y) & GEAR_PIECE_DEAD)) {
        return 0.0;
    }
    return (double)m->qmb * (double)y[GEAR_X_VD];
}

static void aug_deriv(const aug_ctx *a, const double *Y, double tin,
                      double tout, double *F)
{
    gear_real y[GEAR_NX], yd[GEAR_NX];
    double w[4], fd, fm;
    int i;
    for (i = 0; i < GEAR_NX; ++i) {
        y[i] = (gear_real)Y[i];
    }
    gear_model_deriv(a->m, y, (gear_real)tin, (gear_real)tout, yd);
    for (i = 0; i < GEAR_NX; ++i) {
        F[i] = (double)yd[i];
    }
    rates(a, Y, w);
    fm = (double)gear_model_mesh_force(a->m, y);
    fd = mesh_damping(a->m, y);
    F[GEAR_NX + 0] = tin * w[0];
    F[GEAR_NX + 1] = -tout * w[3];
    F[GEAR_NX + 2] = a->p->qc * Y[GEAR_X_V1] * Y[GEAR_X_V1];
    F[GEAR_NX + 3] = a->p->qc * Y[GEAR_X_V2] * Y[GEAR_X_V2];
    F[GEAR_NX + 4] = fd * Y[GEAR_X_VD];
    F[GEAR_NX + 5] = (fm - fd) * Y[GEAR_X_VD];
}

/* One classic RK4 step of length h from t; torque pieces chosen at the
 * step's midpoint (as gear_rk4_advance). */
static void aug_step(const aug_ctx *a, double *Y, double t, double h)
{
    double k1[NY], k2[NY], k3[NY], k4[NY], Z[NY], tin, tout;
    const double tm = t + 0.5 * h;
    gear_real ti, to;
    int i;
    gear_model_torques(a->m, t, tm, &ti, &to);
    aug_deriv(a, Y, (double)ti, (double)to, k1);
    gear_model_torques(a->m, tm, tm, &ti, &to);
    tin = (double)ti;
    tout = (double)to;
    for (i = 0; i < NY; ++i) {
        Z[i] = Y[i] + 0.5 * h * k1[i];
    }
    aug_deriv(a, Z, tin, tout, k2);
    for (i = 0; i < NY; ++i) {
        Z[i] = Y[i] + 0.5 * h * k2[i];
    }
    aug_deriv(a, Z, tin, tout, k3);
    gear_model_torques(a->m, t + h, tm, &ti, &to);
    for (i = 0; i < NY; ++i) {
        Z[i] = Y[i] + h * k3[i];
    }
    aug_deriv(a, Z, (double)ti, (double)to, k4);
    for (i = 0; i < NY; ++i) {
        Y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
}

static double kinetic(const aug_ctx *a, const double *Y)
{
    double w[4];
    rates(a, Y, w);
    return 0.5 * (a->p->Im * w[0] * w[0] + a->p->Ip * w[1] * w[1] +
                  a->p->Ig * w[2] * w[2] + a->p->IL * w[3] * w[3]);
}

static double shafts(const aug_ctx *a, const double *Y)
{
    return 0.5 * a->p->kc *
           (Y[GEAR_X_S1] * Y[GEAR_X_S1] + Y[GEAR_X_S2] * Y[GEAR_X_S2]);
}

/* Mesh potential: kmb d^2/2, or k g(delta)^2/2 - fc d - kmb d0^2/2 with a
 * clearance (the same for the linear mesh, up to round-off). */
static double mesh_potential(const aug_ctx *a, const double *Y)
{
    const gear_model *m = a->m;
    const double d = Y[GEAR_X_D];
    gear_real y[GEAR_NX];
    double k, g, d0;
    int i, piece;
    if (!m->mesh.on) {
        return 0.5 * a->p->kmb * d * d;
    }
    for (i = 0; i < GEAR_NX; ++i) {
        y[i] = (gear_real)Y[i];
    }
    piece = gear_mesh_piece(m, y);
    k = (double)gear_mesh_stiffness(m, y);
    d0 = (double)m->mesh.d0;
    g = (piece & GEAR_PIECE_DEAD)   ? 0.0
        : (piece & GEAR_PIECE_BACK) ? d + d0 + (double)m->mesh.b
                                    : d + d0;
    return 0.5 * k * g * g - a->p->fc * d - 0.5 * a->p->kmb * d0 * d0;
}

/* The context of run r and its initial state as Y (absolute th1 and w1,
 * integrals zero); e cleared. */
static void start_balance(const gear_run *r, aug_ctx *a, double Y[NY],
                          gear_energy *e)
{
    double theta[4], omega[4];
    int i;
    memset(e, 0, sizeof *e);
    a->m = &r->model;
    a->p = r->model.p;
    a->rp_rg = a->p->rp / a->p->rg;
    a->inv_rg = 1.0 / a->p->rg;
    gear_state_absolute(&r->s0, &r->model, theta, omega);
    for (i = 0; i < NY; ++i) {
        Y[i] = i < GEAR_NX ? (double)r->s0.x[i] : 0.0;
    }
    Y[GEAR_X_TH1] = theta[0];
    Y[GEAR_X_W1] = omega[0];
    e->mesh_quadrature = r->model.mesh.on && r->model.mesh.phase;
}

int gear_energy_balance(const gear_run *r, gear_energy *e)
{
    aug_ctx a;
    double Y[NY], t = 0.0, corner;
    const uint64_t n_steps = (r->n_rows - 1u) * r->steps_per_row;
    uint64_t n;
    int i;
    start_balance(r, &a, Y, e);
    e->ke0 = kinetic(&a, Y);
    e->pe_shafts0 = shafts(&a, Y);
    e->e_mesh0 = e->mesh_quadrature ? 0.0 : mesh_potential(&a, Y);
    {
        const double d_start = Y[GEAR_X_D];
        corner = (double)gear_model_next_corner(a.m, 0.0);
        for (n = 0; n < n_steps; ++n) {
            const double t_end = (double)(n + 1u) * r->h;
            while (corner > t && corner < t_end) {
                aug_step(&a, Y, t, corner - t);
                t = corner;
                corner = (double)gear_model_next_corner(a.m, t);
            }
            aug_step(&a, Y, t, t_end - t);
            t = t_end;
            if (corner >= 0.0 && corner <= t) {
                corner = (double)gear_model_next_corner(a.m, t);
            }
        }
        for (i = 0; i < NY; ++i) {
            if (!isfinite(Y[i])) {
                return -1;
            }
        }
        e->w_fc = -a.p->fc * (Y[GEAR_X_D] - d_start);
    }
    e->t_end = t;
    e->steps = (long)n_steps;
    e->w_tin = Y[GEAR_NX + 0];
    e->w_tout = Y[GEAR_NX + 1];
    e->d_qc1 = Y[GEAR_NX + 2];
    e->d_qc2 = Y[GEAR_NX + 3];
    e->d_qmb = Y[GEAR_NX + 4];
    e->ke1 = kinetic(&a, Y);
    e->pe_shafts1 = shafts(&a, Y);
    e->e_mesh1 = e->mesh_quadrature ? Y[GEAR_NX + 5] : mesh_potential(&a, Y);
    e->input_work = fabs(e->w_tin) + fabs(e->w_tout) + fabs(e->w_fc);
    e->residual = (e->w_tin + e->w_tout + e->w_fc) -
                  ((e->ke1 - e->ke0) + (e->pe_shafts1 - e->pe_shafts0) +
                   (e->e_mesh1 - e->e_mesh0) + e->d_qc1 + e->d_qc2 + e->d_qmb);
    return 0;
}

/* ----------------------------------------------------------- one pass */

#if GEAR_NQ < NQ
#error "the one-pass energy balance needs GEAR_NQ >= 6"
#endif

void gear_energy_integrands(const gear_model *m, const gear_real *y,
                            gear_real tin_Nm, gear_real tout_Nm, gear_real *f)
{
    gear_real y0[GEAR_NX];
    double w1, w2, w3, w4, fm, fe, fd;
    int i;
    for (i = 0; i < GEAR_NX; ++i) {
        y0[i] = y[i];
    }
    y0[GEAR_X_VD] = GEAR_R(0.0);
    w1 = (double)y[GEAR_X_W1];
    w2 = w1 - (double)y[GEAR_X_V1];
    w3 = m->rp_over_rg * w2 - (double)y[GEAR_X_VD] * m->inv_rg;
    w4 = w3 - (double)y[GEAR_X_V2];
    /* the damping part: the force less the force at d' = 0 (the piece, and
     * so the clearance's dead zone, does not depend on d') */
    fm = (double)gear_model_mesh_force(m, y);
    fe = (double)gear_model_mesh_force(m, y0);
    fd = fm - fe;
    f[0] = (gear_real)((double)tin_Nm * w1);
    f[1] = (gear_real)(-(double)tout_Nm * w4);
    f[2] = m->qc * y[GEAR_X_V1] * y[GEAR_X_V1];
    f[3] = m->qc * y[GEAR_X_V2] * y[GEAR_X_V2];
    f[4] = (gear_real)(fd * (double)y[GEAR_X_VD]);
    f[5] = (gear_real)(fe * (double)y[GEAR_X_VD]);
}

void gear_energy_attach(gear_model *m)
{
    m->quad = gear_energy_integrands;
}

void gear_energy_detach(gear_model *m)
{
    m->quad = NULL;
}

void gear_energy_from_run(const gear_run *r, const gear_row *last, long steps,
                          gear_energy *e)
{
    aug_ctx a;
    double Y0[NY], Y1[NY];
    int i;
    start_balance(r, &a, Y0, e);
    for (i = 0; i < GEAR_NX; ++i) {
        Y1[i] = last->x[i];
    }
    Y1[GEAR_X_TH1] = last->theta[0];
    Y1[GEAR_X_W1] = last->omega[0];
    e->one_pass = 1;
    e->t_end = last->t;
    e->steps = steps;
    e->ke0 = kinetic(&a, Y0);
    e->ke1 = kinetic(&a, Y1);
    e->pe_shafts0 = shafts(&a, Y0);
    e->pe_shafts1 = shafts(&a, Y1);
    e->e_mesh0 = e->mesh_quadrature ? 0.0 : mesh_potential(&a, Y0);
    e->e_mesh1 = e->mesh_quadrature ? last->q[5] : mesh_potential(&a, Y1);
    e->w_tin = last->q[0];
    e->w_tout = last->q[1];
    e->d_qc1 = last->q[2];
    e->d_qc2 = last->q[3];
    e->d_qmb = last->q[4];
    e->w_fc = -a.p->fc * (Y1[GEAR_X_D] - Y0[GEAR_X_D]);
    e->input_work = fabs(e->w_tin) + fabs(e->w_tout) + fabs(e->w_fc);
    e->residual = (e->w_tin + e->w_tout + e->w_fc) -
                  ((e->ke1 - e->ke0) + (e->pe_shafts1 - e->pe_shafts0) +
                   (e->e_mesh1 - e->e_mesh0) + e->d_qc1 + e->d_qc2 + e->d_qmb);
}

void gear_energy_print(const gear_energy *e, FILE *f)
{
    fprintf(
        f,
        e->one_pass == 3
            ? "energy balance over 0..%.6g s (exact, %ld steps: integrated "
              "alongside the run, from its own points: works from the "
              "angles turned, the dissipations in closed form by the "
              "Lyapunov equation of the vibration block, exact between "
              "the points):\n"
        : e->one_pass == 6
            ? "energy balance over 0..%.6g s (arkode, %ld steps: integrated "
              "alongside the run through ARKode's own steps: the "
              "integrands at each accepted step's stages with the "
              "method's weights, as components of y would be, the "
              "steps and the error norm untouched):\n"
        : e->one_pass == 5
            ? "energy balance over 0..%.6g s (exact, %ld steps: integrated "
              "alongside the run, step by step in closed form on its own "
              "trajectory: the input polynomials' particular solutions, "
              "the Lyapunov equation of the vibration block and the "
              "moments of e^{sA}, exact between the points):\n"
        : e->one_pass == 4
            ? "energy balance over 0..%.6g s (RK4, %ld steps: integrated "
              "alongside the run, on its own steps: all terms by "
              "Gregory's rule between the profiles' corners, a step "
              "with a corner inside or a piece change by its stage "
              "quadrature):\n"
        : e->one_pass == 2
            ? "energy balance over 0..%.6g s (RK4, %ld steps: integrated "
              "alongside the run, on its own steps: works from the "
              "angles turned, the other terms by Gregory's rule, a step "
              "with a piece change by its stage quadrature):\n"
        : e->one_pass
            ? "energy balance over 0..%.6g s (RK4, %ld steps: integrated "
              "alongside the run, through its own steps and substeps):\n"
            : "energy balance over 0..%.6g s (RK4, %ld steps, the "
              "integrals as extra states: a second pass, as the run's "
              "solver is not RK4):\n",
        e->t_end, e->steps);
    /* the terms in full (the shortest decimals that read back to them):
     * a reader can check them against a quadrature of the CSV */
    char b[10][GEAR_FMT_MAX];
    gear_fmt_double(e->w_tin, b[0]);
    gear_fmt_double(e->w_tout, b[1]);
    gear_fmt_double(e->w_fc, b[2]);
    gear_fmt_double(e->ke1, b[3]);
    gear_fmt_double(e->ke1 - e->ke0, b[4]);
    gear_fmt_double(e->pe_shafts1, b[5]);
    gear_fmt_double(e->e_mesh1, b[6]);
    gear_fmt_double(e->d_qc1, b[7]);
    gear_fmt_double(e->d_qc2, b[8]);
    gear_fmt_double(e->d_qmb, b[9]);
    fprintf(f,
            "  work of Tin %s J, of Tout %s J, of fc %s J "
            "(-fc (d(T) - d(0)))\n",
            b[0], b[1], b[2]);
    fprintf(f, "  kinetic energy %s J (change %s J)\n", b[3], b[4]);
    fprintf(f,
            "  elastic energy: shafts %s J, mesh %s J%s (changes %.12g, "
            "%.12g J)\n",
            b[5], b[6],
            e->mesh_quadrature ? " (elastic work: time-varying mesh)" : "",
            e->pe_shafts1 - e->pe_shafts0, e->e_mesh1 - e->e_mesh0);
    fprintf(f,
            "  dissipated: input shaft qc %s J, output shaft qc %s J, "
            "mesh qmb %s J\n",
            b[7], b[8], b[9]);
    fprintf(f, "  residual %.3g J = %.3g of the input work\n", e->residual,
            e->input_work > 0.0 ? fabs(e->residual) / e->input_work : 0.0);
}

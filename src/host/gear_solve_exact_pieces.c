/*
 * gear_solve_exact_pieces.c - the terms of the exact solver's one-pass
 * --summary with time-varying torques (gear_exact_energy_internal.h; the
 * set-up, the rules and the run are in gear_solve_exact_profile.c).
 *
 * Curved inputs (a sine profile): step by step, as the stepper takes its
 * steps and corner pieces. Linear inputs between corners (pwl, file):
 * piece by piece, each from its corner to the next: there the particular
 * solution is affine in time with constant rates, w = z - p is continuous
 * through the steps, and every term telescopes:
 *   int v_i^2 = w_a^T P_i w_a - w^T P_i w + 2 p_v,i (w_s,i - w_a,s,i)
 *               + p_v,i^2 S,
 *   int T v_j = al_T [w_s,j] + be_T (S w_s,j - (A^-1 [w])_s,j)
 *               + p_v,j int T            (T = al_T + be_T s, w_s' = w_v),
 * so a row costs three quadratic forms and a few products, a step nothing
 * but the corner test.
 */
#include "gear_exact_energy_internal.h"

#include <math.h>
#include <string.h>

#if GEAR_NQ >= 6

#define NZ GEAR_EX_NZ

/* tq[n] = S^(n+1) / (n+1), n < count (<= 7): no division */
static void powers_over(double S, double *tq, int count)
{
    static const double inv[7] = {1.0, 0.5,       1.0 / 3.0, 0.25,
                                  0.2, 1.0 / 6.0, 1.0 / 7.0};
    double p = S;
    int n;
    for (n = 0; n < count; ++n) {
        tq[n] = p * inv[n];
        p *= S;
    }
}

/* The input polynomial of the piece from t of length len, as profile_step
 * samples it: u(s) = a + b s + c s^2 (Tin, Tout, 1). */
static void piece_inputs(const ex_model *x, gear_time t, gear_real len,
                         double a[3], double b[3], double c[3])
{
    const gear_time t_mid = t + (gear_time)(GEAR_R(0.5) * len);
    gear_real u0[2], u1[2], du[2], dd[2] = {GEAR_R(0.0), GEAR_R(0.0)};
    const double il = 1.0 / (double)len;
    int i;
    gear_model_torques(x->m, t, t_mid, &u0[0], &u0[1]);
    gear_model_torques(x->m, t + (gear_time)len, t_mid, &u1[0], &u1[1]);
    du[0] = u1[0] - u0[0];
    du[1] = u1[1] - u0[1];
    if (x->sine) {
        gear_real um[2];
        gear_model_torques(x->m, t_mid, t_mid, &um[0], &um[1]);
        dd[0] = (u0[0] - GEAR_R(2.0) * um[0]) + u1[0];
        dd[1] = (u0[1] - GEAR_R(2.0) * um[1]) + u1[1];
    }
    /* u(sigma) = u0 + sigma du + (2 sigma^2 - 2 sigma) dd, sigma = s/len */
    for (i = 0; i < 2; ++i) {
        a[i] = (double)u0[i];
        b[i] = ((double)du[i] - 2.0 * (double)dd[i]) * il;
        c[i] = 2.0 * (double)dd[i] * il * il;
    }
    a[2] = 1.0;
    b[2] = 0.0;
    c[2] = 0.0;
}

/* One piece [0, tau] from z0 (and r0 = w1 - k.v there) to z1 (the run's
 * end point, or NULL: computed here into z_end); the terms added; returns
 * r at the end. */
static double step_piece(ex_model *x, const ex_moments *mo, const double z0[NZ],
                         double r0, const double *z1, double z_end[NZ],
                         gear_time t, gear_real len)
{
    const double tau = mo->tau;
    double a[3], b[3], c[3], p[3][NZ], w0[NZ], wt[NZ], M[3][NZ];
    double tq[7], v[NZ], rpoly[4], rates_int[2][3], dq[4];
    int i, j, l;
    piece_inputs(x, t, len, a, b, c);
    /* p2 = -A^-1 g2, p1 = A^-1 (2 p2 - g1), p0 = A^-1 (p1 - g0), g = B_z u:
     * with G_k = A^-(k+1) B_z */
    for (i = 0; i < NZ; ++i) {
        const double *G0 = x->G[0][i], *G1 = x->G[1][i], *G2 = x->G[2][i];
        const double c1 = G0[0] * c[0] + G0[1] * c[1];
        const double c2 = G1[0] * c[0] + G1[1] * c[1];
        const double c3 = G2[0] * c[0] + G2[1] * c[1];
        const double b1 = G0[0] * b[0] + G0[1] * b[1];
        const double b2 = G1[0] * b[0] + G1[1] * b[1];
        const double a1 = G0[0] * a[0] + G0[1] * a[1] + G0[2];
        p[2][i] = -c1;
        p[1][i] = -2.0 * c2 - b1;
        p[0][i] = (-2.0 * c3 - b2) - a1;
    }
    for (i = 0; i < NZ; ++i) {
        w0[i] = z0[i] - p[0][i];
    }
    for (l = 0; l < 3; ++l) { /* the moments' rates rows only */
        for (j = 3; j < NZ; ++j) {
            double m = 0.0;
            for (i = 0; i < NZ; ++i) {
                m += mo->N[l][j][i] * w0[i];
            }
            M[l][j] = m;
        }
    }
    if (z1 == NULL) {
        gear_ex_mat_vec(&mo->E[0][0], w0, z_end);
        for (i = 0; i < NZ; ++i) {
            z_end[i] += p[0][i] + tau * (p[1][i] + tau * p[2][i]);
        }
        z1 = z_end;
    }
    for (i = 0; i < NZ; ++i) {
        wt[i] = z1[i] - (p[0][i] + tau * (p[1][i] + tau * p[2][i]));
    }
    powers_over(tau, tq, 7);
    gear_ex_diff_forms(x->e->Pz, w0, wt, dq);
    /* the dissipations: int v_i^2 for v1, vd, v2 */
    for (j = 0; j < 3; ++j) {
        const int zi = 3 + j;
        const double pi[3] = {p[0][zi], p[1][zi], p[2][zi]};
        v[j] = dq[j] +
               2.0 * (pi[0] * M[0][zi] + pi[1] * M[1][zi] + pi[2] * M[2][zi]) +
               gear_ex_pint(pi, 3, pi, 3, tq);
    }
    gear_ex_add_term(x, 2, (double)x->m->p->qc * v[0]);
    gear_ex_add_term(x, 3, (double)x->m->p->qc * v[2]);
    gear_ex_add_term(x, 4, (double)x->m->p->qmb * v[1]);
    /* the works: int T w1 = int T r + k . int T v; w4 = R w1 + c4 . v */
    rpoly[0] = r0;
    rpoly[1] = x->rr[0] * a[0] + x->rr[1] * a[1] + x->rr[2];
    rpoly[2] = 0.5 * (x->rr[0] * b[0] + x->rr[1] * b[1]);
    rpoly[3] = (x->rr[0] * c[0] + x->rr[1] * c[1]) / 3.0;
    for (l = 0; l < 2; ++l) {
        const double T[3] = {a[l], b[l], c[l]};
        double tw1 = gear_ex_pint(T, 3, rpoly, 4, tq);
        for (j = 0; j < 3; ++j) {
            const int zi = 3 + j;
            const double pj[3] = {p[0][zi], p[1][zi], p[2][zi]};
            rates_int[l][j] = T[0] * M[0][zi] + T[1] * M[1][zi] +
                              T[2] * M[2][zi] + gear_ex_pint(T, 3, pj, 3, tq);
            tw1 += x->k[j] * rates_int[l][j];
        }
        if (l == 0) {
            gear_ex_add_term(x, 0, tw1);
        } else {
            gear_ex_add_term(x, 1,
                             -(x->R * tw1 + x->c4[0] * rates_int[1][0] +
                               x->c4[1] * rates_int[1][1] +
                               x->c4[2] * rates_int[1][2]));
        }
    }
    return r0 + tau * (rpoly[1] + tau * (rpoly[2] + tau * rpoly[3]));
}

/* z and r = w1 - k.v of a state. */
double gear_ex_state_z(const ex_model *x, const gear_state *s, double z[NZ])
{
    int i;
    for (i = 0; i < NZ; ++i) {
        z[i] = (double)s->x[gear_ex_z_of[i]];
    }
    return ((double)s->x[GEAR_X_W1] + (double)s->w1_lo) -
           (x->k[0] * z[3] + x->k[1] * z[4] + x->k[2] * z[5]);
}

/* One step of the run with its terms: the pieces gear_corner_split takes
 * (a corner strictly inside splits it), then the run's own step. */
void gear_ex_step_curved(ex_model *x, gear_discrete *ds)
{
    const gear_time t0 = gear_discrete_time(ds);
    const gear_time t_end = ds->t0 + (gear_time)(ds->n + 1u) * (gear_time)ds->h;
    double z[NZ], zn[NZ], z1[NZ];
    const double r0 = gear_ex_state_z(x, &ds->s, z);
    gear_time nc = ds->next_corner, t = t0;
    double r = r0;
    if (nc > t && nc < t_end) {
        while (nc > t && nc < t_end) {
            const gear_real len = (gear_real)(nc - t);
            if (len > GEAR_R(0.0)) {
                gear_ex_moments(x->e, (double)len, &x->mc);
                r = step_piece(x, &x->mc, z, r, NULL, zn, t, len);
                memcpy(z, zn, sizeof z);
            }
            t = nc;
            nc = gear_model_next_corner(x->m, nc);
        }
        gear_discrete_step(ds);
        (void)gear_ex_state_z(x, &ds->s, z1);
        {
            const gear_real len = (gear_real)(t_end - t);
            if (len > GEAR_R(0.0)) {
                gear_ex_moments(x->e, (double)len, &x->mc);
                (void)step_piece(x, &x->mc, z, r, z1, zn, t, len);
            }
        }
        return;
    }
    gear_discrete_step(ds);
    (void)gear_ex_state_z(x, &ds->s, z1);
    (void)step_piece(x, &x->mh, z, r0, z1, zn, t0, ds->c.h_r);
}

/* ------------------------------------------------- linear inputs */

/* The piece from ta at state (z, r): its line (the profiles on the piece
 * up to the next corner), particular solution and start. */
static void ramp_open(ex_model *x, gear_time ta, const double z[NZ], double r)
{
    ex_piece *pc = &x->pc;
    const gear_time nc = gear_model_next_corner(x->m, ta);
    const gear_time tb = nc > ta ? nc : ta + (gear_time)1.0;
    const gear_time seg = ta + (gear_time)0.5 * (tb - ta);
    gear_real ua[2], ub[2];
    double g0[NZ], g1[NZ], v[NZ];
    int i;
    gear_model_torques(x->m, ta, seg, &ua[0], &ua[1]);
    gear_model_torques(x->m, tb, seg, &ub[0], &ub[1]);
    pc->ta = ta;
    for (i = 0; i < 2; ++i) {
        pc->al[i] = (double)ua[i];
        pc->be[i] = ((double)ub[i] - (double)ua[i]) / (double)(tb - ta);
    }
    pc->al[2] = 1.0;
    pc->be[2] = 0.0;
    for (i = 0; i < NZ; ++i) {
        g0[i] = x->Bz[i][0] * pc->al[0] + x->Bz[i][1] * pc->al[1] + x->Bz[i][2];
        g1[i] = x->Bz[i][0] * pc->be[0] + x->Bz[i][1] * pc->be[1];
    }
    /* A p1 = -g1, A p0 = p1 - g0 */
    for (i = 0; i < NZ; ++i) {
        v[i] = -g1[i];
    }
    gear_ex_mat_vec(&x->Ainv[0][0], v, pc->p1);
    for (i = 0; i < NZ; ++i) {
        v[i] = pc->p1[i] - g0[i];
    }
    gear_ex_mat_vec(&x->Ainv[0][0], v, pc->p0);
    for (i = 0; i < NZ; ++i) {
        pc->wa[i] = z[i] - pc->p0[i];
    }
    gear_ex_quad_forms(x->e->Pz, pc->wa, pc->qa);
    pc->ra = r;
    pc->r1 = x->rr[0] * pc->al[0] + x->rr[1] * pc->al[1] + x->rr[2];
    pc->r2 = 0.5 * (x->rr[0] * pc->be[0] + x->rr[1] * pc->be[1]);
}

/* The open piece's terms from ta to ta + S, where the block is at z. */
static void ramp_terms(const ex_model *x, double S, const double z[NZ],
                       double q[5])
{
    const ex_piece *pc = &x->pc;
    const gear_params *p = x->m->p;
    double w[NZ], dw[NZ], iw[NZ], tq[4], d[3], tw[2], tv[2][3], qw[4];
    const double rp[3] = {pc->ra, pc->r1, pc->r2};
    /* int (T0 + T1 s) r: r's moments */
    double rm[2];
    int i, j, l;
    for (i = 0; i < NZ; ++i) {
        w[i] = z[i] - (pc->p0[i] + pc->p1[i] * S);
        dw[i] = w[i] - pc->wa[i];
    }
    for (j = 0; j < 3; ++j) { /* int w_s = (A^-1 [w])_s: the twists' rows */
        double a = 0.0;
        for (i = 0; i < NZ; ++i) {
            a += x->Ainv[j][i] * dw[i];
        }
        iw[j] = a;
    }
    powers_over(S, tq, 4);
    gear_ex_quad_forms(x->e->Pz, w, qw);
    for (j = 0; j < 3; ++j) {
        const double pv = pc->p0[3 + j];
        d[j] = (pc->qa[j] - qw[j]) + 2.0 * pv * dw[j] + pv * pv * S;
    }
    rm[0] = (rp[0] * tq[0] + rp[1] * tq[1]) + rp[2] * tq[2];
    rm[1] = (rp[0] * tq[1] + rp[1] * tq[2]) + rp[2] * tq[3];
    for (l = 0; l < 2; ++l) {
        const double T[2] = {pc->al[l], pc->be[l]};
        const double iT = T[0] * tq[0] + T[1] * tq[1];
        tw[l] = T[0] * rm[0] + T[1] * rm[1];
        for (j = 0; j < 3; ++j) {
            tv[l][j] =
                T[0] * dw[j] + T[1] * (S * w[j] - iw[j]) + pc->p0[3 + j] * iT;
            tw[l] += x->k[j] * tv[l][j];
        }
    }
    q[0] = tw[0];
    q[1] = -(x->R * tw[1] + x->c4[0] * tv[1][0] + x->c4[1] * tv[1][1] +
             x->c4[2] * tv[1][2]);
    q[2] = p->qc * d[0];
    q[3] = p->qc * d[2];
    q[4] = p->qmb * d[1];
}

/* Close the open piece at t (block at z, r there) and open the next. */
static void ramp_corner(ex_model *x, gear_time t, const double z[NZ], double r)
{
    double q[5];
    int i;
    ramp_terms(x, (double)(t - x->pc.ta), z, q);
    for (i = 0; i < 5; ++i) {
        gear_ex_add_term(x, i, q[i]);
    }
    ramp_open(x, t, z, r);
}

void gear_ex_ramps_start(ex_model *x, const gear_discrete *ds)
{
    double z[NZ];
    const double r = gear_ex_state_z(x, &ds->s, z);
    ramp_open(x, gear_discrete_time(ds), z, r);
}

void gear_ex_step_ramps(ex_model *x, gear_discrete *ds)
{
    const gear_time t0 = gear_discrete_time(ds);
    const gear_time t_end = ds->t0 + (gear_time)(ds->n + 1u) * (gear_time)ds->h;
    gear_time nc = ds->next_corner, t = t0;
    double z[NZ], w[NZ], zc[NZ];
    int i;
    if (nc > t && nc < t_end) {
        /* corners inside the step (the stepper splits it there): the
         * block at each from the last point, e^{(c - t) A} w + p(c) */
        (void)gear_ex_state_z(x, &ds->s, z);
        while (nc > t && nc < t_end) {
            const ex_piece *pc = &x->pc;
            const double Sc = (double)(nc - pc->ta);
            const double St = (double)(t - pc->ta);
            for (i = 0; i < NZ; ++i) {
                w[i] = z[i] - (pc->p0[i] + pc->p1[i] * St);
            }
            gear_ex_moments(x->e, (double)(nc - t), &x->mc);
            gear_ex_mat_vec(&x->mc.E[0][0], w, zc);
            for (i = 0; i < NZ; ++i) {
                zc[i] += pc->p0[i] + pc->p1[i] * Sc;
            }
            ramp_corner(x, nc, zc, pc->ra + Sc * (pc->r1 + Sc * pc->r2));
            memcpy(z, zc, sizeof z);
            t = nc;
            nc = gear_model_next_corner(x->m, nc);
        }
    }
    gear_discrete_step(ds);
    if (nc == t_end) {
        /* a corner on the step's end: the next piece starts there */
        const double r = gear_ex_state_z(x, &ds->s, z);
        ramp_corner(x, t_end, z, r);
    }
}

void gear_ex_ramps_row(ex_model *x, gear_discrete *ds, uint64_t steps)
{
    const gear_time t_b =
        ds->t0 + (gear_time)(ds->n + steps) * (gear_time)ds->h;
    const gear_time nc = ds->next_corner; /* > now, or < 0: none */
    uint64_t i;
    if (nc >= (gear_time)0 && nc <= t_b) {
        for (i = 0; i < steps; ++i) {
            gear_ex_step_ramps(x, ds);
        }
        return;
    }
    for (i = 0; i < steps; ++i) { /* no corner: the piece stays open */
        gear_discrete_step(ds);
    }
}

void gear_ex_terms_now(const ex_model *x, const gear_discrete *ds, double q[5])
{
    int i;
    if (x->ramps) {
        double z[NZ];
        (void)gear_ex_state_z(x, &ds->s, z);
        ramp_terms(x, (double)(gear_discrete_time(ds) - x->pc.ta), z, q);
        for (i = 0; i < 5; ++i) {
            q[i] += x->sum[i] + x->comp[i];
        }
        return;
    }
    for (i = 0; i < 5; ++i) {
        q[i] = x->sum[i] + x->comp[i];
    }
}

#endif

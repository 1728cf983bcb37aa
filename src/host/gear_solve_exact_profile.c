/*
 * gear_solve_exact_profile.c - the exact solver's --summary in one pass
 * with time-varying torques (profiles): the energy terms of the run's own
 * trajectory in closed form, step by step (gear_exact_energy_internal.h).
 *
 * The exact stepper (gear_discrete.c) takes each step, or each piece of a
 * step split at a profile corner, as the exact solution of x' = A x + B u
 * with the input polynomial through its samples at the piece's start,
 * midpoint and end (linear: pwl; quadratic: sine), on the piece of its
 * midpoint. Over such a piece (local time s in [0, tau]) the vibration
 * block z = (s1, d, s2, v1, vd, v2) has the polynomial particular solution
 *   p(s) = p0 + p1 s + p2 s^2:  A p2 = -g2, A p1 = 2 p2 - g1,
 *   A p0 = p1 - g0                (g(s) = B_z u(s) = g0 + g1 s + g2 s^2),
 * and w = z - p obeys w' = A w. So, with P_i the Lyapunov matrices of the
 * constant-torque path (d/dt w^T P_i w = -w_i^2),
 *   int v_i^2 = w(0)^T P_i w(0) - w(tau)^T P_i w(tau)
 *               + 2 sum_k p_k,i M_k,i + int p_i(s)^2,
 * M_k = int_0^tau s^k w(s) ds = N_k(tau) w(0), N_k = int s^k e^{As}: the
 * moments of the matrix exponential, computed once per piece length
 * (scaling and squaring in long double: Taylor at tau / 2^j, then
 * N_k(2t) = N_k + E sum_l C(k,l) t^(k-l) N_l, E = e^{tA}). The works:
 * w1 = r + k.v with r' = (B_w1 - k^T B_v) u (the chain's momentum identity
 * of gear_discrete.h: r is L / J, a polynomial), w4 = R w1 - R v1 - vd/rg
 * - v2 (R = rp/rg), so int T w1 = int T r + sum_j k_j int T v_j with
 * int T v_j = sum_k T_k M_k,j + int T p_j: polynomials and the moments
 * again. Every term is exact (to rounding) for the trajectory through the
 * run's points, at any step; w(tau) is taken from the run's own end point,
 * and at a corner inside a step z there is E w(0) + p(tau).
 *
 * Cost: the moments once (and once per corner piece), a step: the input
 * samples, three 6 x 6 products, three quadratic forms at each end and
 * polynomials; the run itself (gear_discrete_step) is untouched, so the
 * CSV is the one without --summary, bit for bit.
 */
#include "gear_exact_energy_internal.h"
#include "gear_solve_energy.h"
#include "gear_solve_fast.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gear/gear_discrete.h"

#if GEAR_NQ >= 6

#define NZ GEAR_EX_NZ

typedef long double ld;

static void mat_mul(ld a[NZ][NZ], ld b[NZ][NZ], ld out[NZ][NZ])
{
    int i, j, l;
    for (i = 0; i < NZ; ++i) {
        for (j = 0; j < NZ; ++j) {
            ld s = 0.0L;
            for (l = 0; l < NZ; ++l) {
                s += a[i][l] * b[l][j];
            }
            out[i][j] = s;
        }
    }
}

/* acc += M (a + b) */
static void mat_mul_add(ld M[NZ][NZ], ld a[NZ][NZ], ld b[NZ][NZ],
                        ld acc[NZ][NZ])
{
    int i, j, l;
    for (i = 0; i < NZ; ++i) {
        for (j = 0; j < NZ; ++j) {
            ld s = 0.0L;
            for (l = 0; l < NZ; ++l) {
                s += M[i][l] * (a[l][j] + b[l][j]);
            }
            acc[i][j] += s;
        }
    }
}

/* The moments for tau, on the balanced block (the time in units of
 * 1 / sigma), then unscaled: A = sigma S Ah S^-1, so N_k(A) =
 * S N_k(sigma Ah) S^-1. */
void gear_ex_moments_ld(const exact_energy *e, double tau, ld Eo[NZ][NZ],
                        ld No[3][NZ][NZ])
{
    ld X[NZ][NZ], T[NZ][NZ], U[NZ][NZ], E[NZ][NZ], N[3][NZ][NZ];
    ld N0[NZ][NZ], N1[NZ][NZ], N2[NZ][NZ], t = (ld)tau, a;
    int i, j, n, k, sq = 0;
    while (t * (ld)e->sigma > 0.25L && sq < 200) {
        t *= 0.5L;
        ++sq;
    }
    memset(E, 0, sizeof E);
    memset(N, 0, sizeof N);
    for (i = 0; i < NZ; ++i) {
        for (j = 0; j < NZ; ++j) {
            X[i][j] = t * (ld)e->sigma * (ld)e->Ah[i][j];
            T[i][j] = i == j ? 1.0L : 0.0L; /* (tA)^n / n! */
        }
    }
    /* E = sum T_n, N_k = t^(k+1) sum T_n / (n + k + 1) */
    for (n = 0; n < 40; ++n) {
        ld big = 0.0L;
        for (i = 0; i < NZ; ++i) {
            for (j = 0; j < NZ; ++j) {
                E[i][j] += T[i][j];
                for (k = 0; k < 3; ++k) {
                    N[k][i][j] += T[i][j] / (ld)(n + k + 1);
                }
                big = fabsl(T[i][j]) > big ? fabsl(T[i][j]) : big;
            }
        }
        if (big < 1e-24L) {
            break;
        }
        mat_mul(T, X, U);
        for (i = 0; i < NZ; ++i) {
            for (j = 0; j < NZ; ++j) {
                T[i][j] = U[i][j] / (ld)(n + 1);
            }
        }
    }
    for (i = 0; i < NZ; ++i) {
        for (j = 0; j < NZ; ++j) {
            N[0][i][j] *= t;
            N[1][i][j] *= t * t;
            N[2][i][j] *= t * t * t;
        }
    }
    /* doubling: N_k(2t) = N_k + E (sum_l C(k,l) t^(k-l) N_l), E <- E^2 */
    for (; sq > 0; --sq) {
        for (i = 0; i < NZ; ++i) {
            for (j = 0; j < NZ; ++j) {
                N0[i][j] = N[0][i][j];
                N1[i][j] = N[1][i][j] + t * N[0][i][j];
                N2[i][j] = 2.0L * t * N[1][i][j] + t * t * N[0][i][j];
                X[i][j] = N[2][i][j];
                U[i][j] = 0.0L;
            }
        }
        mat_mul_add(E, X, N2, N[2]);
        mat_mul_add(E, N1, U, N[1]);
        mat_mul_add(E, N0, U, N[0]);
        mat_mul(E, E, U);
        memcpy(E, U, sizeof E);
        t *= 2.0L;
    }
    /* back to the unscaled variables and time: z = S zhat, s = shat */
    for (i = 0; i < NZ; ++i) {
        for (j = 0; j < NZ; ++j) {
            a = (ld)e->scale[i] / (ld)e->scale[j];
            Eo[i][j] = E[i][j] * a;
            for (k = 0; k < 3; ++k) {
                No[k][i][j] = N[k][i][j] * a;
            }
        }
    }
}

void gear_ex_moments(const exact_energy *e, double tau, ex_moments *o)
{
    ld E[NZ][NZ], N[3][NZ][NZ];
    int i, j, k;
    gear_ex_moments_ld(e, tau, E, N);
    o->tau = tau;
    for (i = 0; i < NZ; ++i) {
        for (j = 0; j < NZ; ++j) {
            o->E[i][j] = (double)E[i][j];
            for (k = 0; k < 3; ++k) {
                o->N[k][i][j] = (double)N[k][i][j];
            }
        }
    }
}

/* A^-1 of the 6 x 6 block by Gauss-Jordan with partial pivoting in long
 * double; -1 when singular (a pivot below 1e-14 of the largest entry). */
int gear_ex_invert(double A[NZ][NZ], double out[NZ][NZ])
{
    ld M[NZ][2 * NZ], big = 0.0L;
    int i, j, c;
    for (i = 0; i < NZ; ++i) {
        for (j = 0; j < NZ; ++j) {
            M[i][j] = (ld)A[i][j];
            M[i][NZ + j] = i == j ? 1.0L : 0.0L;
            big = fabsl(M[i][j]) > big ? fabsl(M[i][j]) : big;
        }
    }
    for (c = 0; c < NZ; ++c) {
        int p = c;
        for (i = c + 1; i < NZ; ++i) {
            p = fabsl(M[i][c]) > fabsl(M[p][c]) ? i : p;
        }
        if (!(fabsl(M[p][c]) > 1e-14L * big)) {
            return -1;
        }
        for (j = 0; j < 2 * NZ; ++j) {
            const ld t = M[c][j];
            M[c][j] = M[p][j];
            M[p][j] = t;
        }
        for (i = 0; i < NZ; ++i) {
            if (i != c) {
                const ld f = M[i][c] / M[c][c];
                for (j = 0; j < 2 * NZ; ++j) {
                    M[i][j] -= f * M[c][j];
                }
            }
        }
    }
    for (i = 0; i < NZ; ++i) {
        for (j = 0; j < NZ; ++j) {
            out[i][j] = (double)(M[i][NZ + j] / M[i][i]);
        }
    }
    return 0;
}

/* A sine's forced response z = X sin + Y cos (z' = A z + b amp sin(w t)):
 * (A^2 + w^2 I) Y = -w amp b, X = A Y / w; 0, or -1 (singular). */
int gear_ex_forced(const ex_model *x, double A[NZ][NZ], int c, double w,
                   double amp, double X[NZ], double Y[NZ])
{
    double M[NZ][NZ], Mi[NZ][NZ];
    int i, j, k;
    for (i = 0; i < NZ; ++i) {
        for (j = 0; j < NZ; ++j) {
            double s = i == j ? w * w : 0.0;
            for (k = 0; k < NZ; ++k) {
                s += A[i][k] * A[k][j];
            }
            M[i][j] = s;
        }
    }
    if (!(w > 0.0) || gear_ex_invert(M, Mi) != 0) {
        return -1;
    }
    for (i = 0; i < NZ; ++i) {
        double s = 0.0;
        for (j = 0; j < NZ; ++j) {
            s += Mi[i][j] * x->Bz[j][c];
        }
        Y[i] = -w * amp * s;
    }
    for (i = 0; i < NZ; ++i) {
        double s = 0.0;
        for (j = 0; j < NZ; ++j) {
            s += A[i][j] * Y[j];
        }
        X[i] = s / w;
    }
    return 0;
}

/* The block's A, B_z, A^-1, the momentum identity's k and rr, and the
 * check that w1 - k.v is driven by the inputs alone. */
int gear_ex_model_init(ex_model *x, const gear_run *r, const exact_energy *e)
{
    double A[GEAR_NX][GEAR_NX], B[GEAR_NX][3], Az[NZ][NZ], S[3][3], rhs[3];
    const gear_model *m = &r->model;
    int i, j;
    memset(x, 0, sizeof *x);
    x->m = m;
    x->e = e;
    gear_linear_system(m->p, A, B);
    for (i = 0; i < NZ; ++i) {
        for (j = 0; j < NZ; ++j) {
            Az[i][j] = A[gear_ex_z_of[i]][gear_ex_z_of[j]];
        }
        for (j = 0; j < 3; ++j) {
            x->Bz[i][j] = B[gear_ex_z_of[i]][j];
        }
    }
    if (gear_ex_invert(Az, x->Ainv) != 0) {
        return -1;
    }
    for (i = 0; i < 3; ++i) { /* G_i = A^-1 G_(i-1), G_-1 = B_z */
        for (j = 0; j < NZ; ++j) {
            int l, c;
            for (c = 0; c < 3; ++c) {
                double s = 0.0;
                for (l = 0; l < NZ; ++l) {
                    s += x->Ainv[j][l] *
                         (i == 0 ? x->Bz[l][c] : x->G[i - 1][l][c]);
                }
                x->G[i][j][c] = s;
            }
        }
    }
    /* k from the twists' columns: A_w1,s = k^T A_v,s (Cramer) */
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j) {
            S[i][j] = A[gear_ex_z_of[3 + j]][gear_ex_z_of[i]]; /* S = A_v,s^T */
        }
    }
    for (j = 0; j < 3; ++j) {
        rhs[j] = A[GEAR_X_W1][gear_ex_z_of[j]];
    }
    if (gear_ex_solve3(&S[0][0], rhs, x->k) != 0) {
        return -1;
    }
    /* the rates' columns too (and th1, w1: none), to rounding */
    for (i = 0; i < GEAR_NX; ++i) {
        double s = A[GEAR_X_W1][i], big = fabs(s);
        for (j = 0; j < 3; ++j) {
            const double t = x->k[j] * A[gear_ex_z_of[3 + j]][i];
            s -= t;
            big = fmax(big, fabs(t));
        }
        if (!(fabs(s) <= 1e-12 * big)) {
            return -1;
        }
    }
    for (i = 0; i < 3; ++i) {
        x->rr[i] = B[GEAR_X_W1][i] -
                   (x->k[0] * B[GEAR_X_V1][i] + x->k[1] * B[GEAR_X_VD][i] +
                    x->k[2] * B[GEAR_X_V2][i]);
    }
    x->R = (double)m->rp_over_rg;
    x->c4[0] = -x->R;
    x->c4[1] = -(double)m->inv_rg;
    x->c4[2] = -1.0;
    x->sine =
        m->tin.kind == GEAR_PROFILE_SINE || m->tout.kind == GEAR_PROFILE_SINE;
    x->ramps = !x->sine;
    for (i = 0; i < 3; ++i) { /* P_i on w itself: P / (scale scale^T) */
        for (j = 0; j < NZ; ++j) {
            int l;
            for (l = 0; l < NZ; ++l) {
                x->Pu[i][j][l] = e->P[i][j][l] / (e->scale[j] * e->scale[l]);
            }
        }
    }
    return 0;
}

int gear_ex_profile_ready(const gear_run *r, const exact_energy *e)
{
    ex_model x; /* 8 KB: host stack; no state kept (threads) */
    return gear_ex_model_init(&x, r, e) == 0;
}

/* int_0^tau a(s) b(s) ds of two polynomials (coefficients by power);
 * tq[n] = tau^(n+1) / (n+1). */
double gear_ex_pint(const double *a, int na, const double *b, int nb,
                    const double *tq)
{
    double s = 0.0;
    int i, j;
    for (i = 0; i < na; ++i) {
        for (j = 0; j < nb; ++j) {
            s += a[i] * b[j] * tq[i + j];
        }
    }
    return s;
}

/* out = M v, M row-major NZ x NZ */
void gear_ex_mat_vec(const double *M, const double *v, double *out)
{
    int i, j;
    for (i = 0; i < NZ; ++i) {
        double s = 0.0;
        for (j = 0; j < NZ; ++j) {
            s += M[i * NZ + j] * v[j];
        }
        out[i] = s;
    }
}

void gear_ex_add_term(ex_model *x, int i, double v)
{
    const double s = x->sum[i] + v;
    x->comp[i] +=
        fabs(x->sum[i]) >= fabs(v) ? (x->sum[i] - s) + v : (v - s) + x->sum[i];
    x->sum[i] = s;
}

/* The row of the stepper's state at t_row with the terms so far (the
 * elastic energy of the mesh: kmb (d^2 - d0^2) / 2 from the first row's
 * deflection). */
static int put_row(const gear_run *r, const ex_model *x,
                   const gear_discrete *ds, double t_row, double d0,
                   gear_row_sink sink, void *ctx, char *msg)
{
    gear_row row;
    gear_run_row(r, &ds->s, t_row, &row);
    gear_ex_terms_now(x, ds, row.q);
    row.q[5] = 0.5 * r->model.p->kmb * (row.mesh_deflection_m - d0) *
               (row.mesh_deflection_m + d0);
    if (sink(ctx, &row) != 0) {
        snprintf(msg, GEAR_CASE_MSG, "output failed at t = %.6g s", row.t);
        return 1;
    }
    return 0;
}

int gear_ex_solve_profiles(const gear_run *r, const exact_energy *e,
                           gear_row_sink sink, void *ctx, gear_stats *st,
                           char *msg)
{
    return gear_ex_solve_profiles_by(r, e, 1, sink, ctx, st, msg);
}

int gear_ex_solve_profiles_by(const gear_run *r, const exact_energy *e,
                              int blocks, gear_row_sink sink, void *ctx,
                              gear_stats *st, char *msg)
{
    ex_model x; /* 8 KB: host stack; no state kept (threads) */
    ex_rows rows;
    gear_discrete ds;
    uint64_t per_row, k, i;
    double d0 = 0.0;
    if (gear_ex_model_init(&x, r, e) != 0) {
        return gear_solve_exact(r, sink, ctx, st, msg);
    }
    /* as gear_solve_exact: the same stepper, the same rows */
    if (gear_exact_stepper(r, &ds, &per_row, st, msg) != 0) {
        return 1;
    }
    rows.on = 0;
    if (x.ramps) {
        gear_ex_ramps_start(&x, &ds);
    } else {
        gear_ex_moments(e, (double)ds.c.h_r, &x.mh);
        if (blocks) {
            (void)gear_ex_rows_init(&rows, &x, (double)ds.c.h_r, per_row);
        }
    }
    for (k = 0; k < r->n_rows; ++k) {
        if (k > 0) {
            if (rows.on) {
                gear_ex_rows_advance(&x, &rows, &ds, per_row);
            } else if (x.ramps) {
                gear_ex_ramps_row(&x, &ds, per_row);
            } else {
                for (i = 0; i < per_row; ++i) {
                    gear_ex_step_curved(&x, &ds);
                }
            }
            if (!gear_state_finite(&ds.s)) {
                snprintf(msg, GEAR_CASE_MSG,
                         "exact: the solution went non-finite by t = %.6g s",
                         gear_run_row_time(r, k));
                return 1;
            }
        } else {
            d0 = (double)ds.s.x[GEAR_X_D];
        }
        if (put_row(r, &x, &ds, gear_run_row_time(r, k), d0, sink, ctx, msg) !=
            0) {
            return 1;
        }
    }
    st->steps = (long)ds.n;
    st->rhs_evals = 0;
    return 0;
}

#else /* GEAR_NQ < 6 */

int gear_ex_profile_ready(const gear_run *r, const exact_energy *e)
{
    (void)r;
    (void)e;
    return 0;
}

int gear_ex_solve_profiles(const gear_run *r, const exact_energy *e,
                           gear_row_sink sink, void *ctx, gear_stats *st,
                           char *msg)
{
    (void)e;
    return gear_solve_exact(r, sink, ctx, st, msg);
}

int gear_ex_solve_profiles_by(const gear_run *r, const exact_energy *e,
                              int blocks, gear_row_sink sink, void *ctx,
                              gear_stats *st, char *msg)
{
    (void)blocks;
    return gear_ex_solve_profiles(r, e, sink, ctx, st, msg);
}

#endif

/*
 * gear_solve_exact_energy.c - the exact solver's --summary in one pass
 * (gear_solve_energy.h): the energy terms from the run's own points, in
 * closed form, exact between them.
 *
 * The exact stepper's points are samples of the true solution of the
 * linear model, and its step (output_dt by default) is far too long for a
 * point rule (Table 1: the mesh mode turns 1.8 rad a step). But between
 * the points the trajectory is known: with constant torques the vibration
 * block z = (s1, d, s2, v1, vd, v2) obeys z' = A z + b, whose equilibrium
 * z* has no rates (s1' = v1, d' = vd, s2' = v2). With w = z - z* and P_i
 * the solution of the Lyapunov equation A^T P_i + P_i A = -e_i e_i^T
 * (i = v1, vd, v2; it exists when every mode of the block is damped),
 * d/dt (w^T P_i w) = -w_i^2 = -z_i^2, so
 *     integral_0^t z_i^2 = w(0)^T P_i w(0) - w(t)^T P_i w(t):
 * the dissipations qc v1^2, qc v2^2 and qmb vd^2 of the trajectory through
 * the run's points, exactly (to rounding), at any step. The works are
 * Tin (th1(t) - th1(0)) and -Tout (th4(t) - th4(0)), the mesh's elastic
 * energy kmb (d(t)^2 - d(0)^2) / 2: also exact. Cost: the 21 x 21
 * Lyapunov system of a symmetric P once (long double, one refinement
 * step), three quadratic forms of six variables a row; nothing a step.
 * When the system is singular or too ill-conditioned (an undamped mode)
 * gear_exact_energy_ready says 0 and --summary keeps the second RK4 pass.
 */
#include "gear_exact_energy_internal.h"
#include "gear_solve_energy.h"
#include "gear_solve_fast.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#if GEAR_NQ >= 6

#define NZ GEAR_EX_NZ
#define NK (NZ * (NZ + 1) / 2) /* unknowns of a symmetric P */

/* The vibration block's variables in gear_x_index, rates last three. */
const int gear_ex_z_of[GEAR_EX_NZ] = {GEAR_X_S1, GEAR_X_D,  GEAR_X_S2,
                                      GEAR_X_V1, GEAR_X_VD, GEAR_X_V2};
#define z_of gear_ex_z_of

/* LU with partial pivoting of M (n x n, row-major) in place; 0, or -1 when
 * a pivot is below 1e-14 of the largest entry. */
static int lu(long double *M, int *piv, int n)
{
    long double big = 0.0L;
    int i, j, k;
    for (i = 0; i < n * n; ++i) {
        big = fabsl(M[i]) > big ? fabsl(M[i]) : big;
    }
    for (k = 0; k < n; ++k) {
        int p = k;
        for (i = k + 1; i < n; ++i) {
            p = fabsl(M[i * n + k]) > fabsl(M[p * n + k]) ? i : p;
        }
        if (!(fabsl(M[p * n + k]) > 1e-14L * big)) {
            return -1;
        }
        piv[k] = p;
        for (j = 0; j < n; ++j) {
            const long double t = M[k * n + j];
            M[k * n + j] = M[p * n + j];
            M[p * n + j] = t;
        }
        for (i = k + 1; i < n; ++i) {
            const long double f = M[i * n + k] / M[k * n + k];
            M[i * n + k] = f;
            for (j = k + 1; j < n; ++j) {
                M[i * n + j] -= f * M[k * n + j];
            }
        }
    }
    return 0;
}

static void lu_solve(const long double *LU, const int *piv, int n,
                     long double *x)
{
    int i, j;
    for (i = 0; i < n; ++i) {
        const long double t = x[i];
        x[i] = x[piv[i]];
        x[piv[i]] = t;
    }
    for (i = 0; i < n; ++i) {
        for (j = 0; j < i; ++j) {
            x[i] -= LU[i * n + j] * x[j];
        }
    }
    for (i = n - 1; i >= 0; --i) {
        for (j = i + 1; j < n; ++j) {
            x[i] -= LU[i * n + j] * x[j];
        }
        x[i] /= LU[i * n + i];
    }
}

/* The block A (scaled: Ah = S^-1 A S / sigma, S diagonal powers of two
 * balancing rows and columns), its inputs' term b, and the checks that
 * the block is closed (no th1 or w1 in it) and s' = v. */
static int scaled_block(const gear_run *r, long double Ah[NZ][NZ], double b[NZ],
                        double scale[NZ], double *sigma)
{
    double A[GEAR_NX][GEAR_NX], B[GEAR_NX][3], a[NZ][NZ];
    const double u[3] = {(double)r->model.tin.value,
                         (double)r->model.tout.value, 1.0};
    int i, j, it;
    gear_linear_system(r->model.p, A, B);
    for (i = 0; i < NZ; ++i) {
        const int zi = z_of[i];
        if (A[zi][GEAR_X_TH1] != 0.0 || A[zi][GEAR_X_W1] != 0.0) {
            return -1;
        }
        b[i] = B[zi][0] * u[0] + B[zi][1] * u[1] + B[zi][2] * u[2];
        for (j = 0; j < NZ; ++j) {
            a[i][j] = A[zi][z_of[j]];
        }
        scale[i] = 1.0;
    }
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < NZ; ++j) {
            if (a[i][j] != (j == i + 3 ? 1.0 : 0.0)) {
                return -1;
            }
        }
        if (b[i] != 0.0) {
            return -1;
        }
    }
    for (it = 0; it < 20; ++it) { /* balance: row and column norms alike */
        for (i = 0; i < NZ; ++i) {
            double rn = 0.0, cn = 0.0;
            for (j = 0; j < NZ; ++j) {
                if (j != i) {
                    rn += fabs(a[i][j]);
                    cn += fabs(a[j][i]);
                }
            }
            if (rn > 0.0 && cn > 0.0) {
                int e;
                (void)frexp(sqrt(rn / cn), &e);
                const double f = ldexp(1.0, e);
                for (j = 0; j < NZ; ++j) {
                    a[i][j] /= f; /* row i of S^-1 A S */
                    a[j][i] *= f;
                }
                scale[i] *= f;
            }
        }
    }
    *sigma = 0.0;
    for (i = 0; i < NZ; ++i) {
        for (j = 0; j < NZ; ++j) {
            *sigma = fmax(*sigma, fabs(a[i][j]));
        }
    }
    if (!(*sigma > 0.0) || !isfinite(*sigma)) {
        return -1;
    }
    for (i = 0; i < NZ; ++i) {
        for (j = 0; j < NZ; ++j) {
            Ah[i][j] = (long double)a[i][j] / (long double)*sigma;
        }
    }
    return 0;
}

/* The unknown of P[k][l] = P[l][k] (the upper triangle, by rows). */
static int sym_at(int k, int l)
{
    const int lo = k < l ? k : l, hi = k < l ? l : k;
    return lo * NZ - lo * (lo - 1) / 2 + (hi - lo);
}

/* The Lyapunov system Ah^T P + P Ah = -E on the NK unknowns of the
 * symmetric P, one equation for each (k, l), k <= l. */
static void lyap_matrix(long double Ah[NZ][NZ], long double *M)
{
    int k, l, m;
    memset(M, 0, sizeof(long double) * NK * NK);
    for (k = 0; k < NZ; ++k) {
        for (l = k; l < NZ; ++l) {
            long double *row = &M[(size_t)sym_at(k, l) * NK];
            for (m = 0; m < NZ; ++m) {
                row[sym_at(m, l)] += Ah[m][k];
                row[sym_at(k, m)] += Ah[m][l];
            }
        }
    }
}

/* P for the rate i (3..5) of the block: solve, refine once, accept when
 * the refinement moved P by less than 1e-9 of it (the system is then
 * conditioned well below 1/eps of long double). */
static int lyap_solve(const long double *M, const long double *LU,
                      const int *piv, int i, double P[NZ][NZ])
{
    long double x[NK], res[NK];
    long double dn = 0.0L, pn = 0.0L;
    const int ii = sym_at(i, i);
    int k, j;
    for (k = 0; k < NK; ++k) {
        x[k] = k == ii ? -1.0L : 0.0L;
    }
    lu_solve(LU, piv, NK, x);
    for (k = 0; k < NK; ++k) {
        long double s = k == ii ? -1.0L : 0.0L;
        for (j = 0; j < NK; ++j) {
            s -= M[k * NK + j] * x[j];
        }
        res[k] = s;
    }
    lu_solve(LU, piv, NK, res);
    for (k = 0; k < NK; ++k) {
        x[k] += res[k];
        dn = fmaxl(dn, fabsl(res[k]));
        pn = fmaxl(pn, fabsl(x[k]));
    }
    if (!(dn <= 1e-9L * pn) || !(pn > 0.0L)) {
        return -1;
    }
    for (k = 0; k < NZ; ++k) {
        for (j = 0; j < NZ; ++j) {
            P[k][j] = (double)x[sym_at(k, j)];
        }
    }
    return 0;
}

/* The determinant of a 3 x 3 matrix, row-major. */
static double det3(const double *m)
{
    return m[0] * (m[4] * m[8] - m[5] * m[7]) -
           m[1] * (m[3] * m[8] - m[5] * m[6]) +
           m[2] * (m[3] * m[7] - m[4] * m[6]);
}

int gear_ex_solve3(const double *m, const double rhs[3], double x[3])
{
    const double det = det3(m);
    int i, k;
    if (!(fabs(det) > 0.0) || !isfinite(det)) {
        return -1;
    }
    for (k = 0; k < 3; ++k) { /* Cramer's rule */
        double c[9];
        for (i = 0; i < 9; ++i) {
            c[i] = i % 3 == k ? rhs[i / 3] : m[i];
        }
        x[k] = det3(c) / det;
    }
    return 0;
}

int gear_ex_init(const gear_run *r, exact_energy *e)
{
    long double M[NK * NK], LU[NK * NK]; /* 15 KB: host stack */
    long double Ah[NZ][NZ];
    double b[NZ], sigma, s[3][3], rhs[3], Pz[3][NZ][NZ];
    int piv[NK], i, j, k;
    if (!gear_model_is_linear(&r->model) ||
        scaled_block(r, Ah, b, e->scale, &sigma) != 0) {
        return -1;
    }
    e->sigma = sigma;
    for (i = 0; i < NZ; ++i) {
        for (j = 0; j < NZ; ++j) {
            e->Ah[i][j] = (double)Ah[i][j];
        }
    }
    lyap_matrix(Ah, M);
    memcpy(LU, M, sizeof M);
    if (lu(LU, piv, NK) != 0) {
        return -1;
    }
    for (i = 0; i < 3; ++i) {
        if (lyap_solve(M, LU, piv, 3 + i, e->P[i]) != 0) {
            return -1;
        }
    }
    /* equilibrium: no rates; the twists from the rates' rows (unscaled
     * A: a = S Ah S^-1 sigma), A_vs s* = -b_v, Cramer's rule */
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j) {
            s[i][j] =
                (double)Ah[3 + i][j] * sigma * e->scale[3 + i] / e->scale[j];
        }
        rhs[i] = -b[3 + i];
    }
    if (gear_ex_solve3(&s[0][0], rhs, e->zstar) != 0) {
        return -1;
    }
    for (k = 0; k < 3; ++k) {
        e->zstar[3 + k] = 0.0;
    }
    /* P of the scaled, time-scaled system: integral z_i^2 dt =
     * scale_i^2 / sigma (w / scale)^T P (w / scale) */
    for (i = 0; i < 3; ++i) {
        const double f = e->scale[3 + i] * e->scale[3 + i] / sigma;
        for (j = 0; j < NZ; ++j) {
            for (k = 0; k < NZ; ++k) {
                e->P[i][j][k] *= f;
                Pz[i][j][k] = e->P[i][j][k] / (e->scale[j] * e->scale[k]);
            }
        }
    }
    gear_ex_pack3(Pz, e->Pz);
    return 0;
}

/* w = z - z* of the state x. */
static void state_w(const exact_energy *e, const double *x, double w[NZ])
{
    int j;
    for (j = 0; j < NZ; ++j) {
        w[j] = x[z_of[j]] - e->zstar[j];
    }
}

void gear_ex_pack3(double P[3][NZ][NZ], gear_ex_forms3 out)
{
    int a, b, i, p = 0;
    for (a = 0; a < NZ; ++a) {
        for (b = a; b < NZ; ++b, ++p) {
            for (i = 0; i < 3; ++i) {
                out[p][i] = a == b ? P[i][a][a] : P[i][a][b] + P[i][b][a];
            }
            out[p][3] = 0.0;
        }
    }
}

/* The pairs a <= b of the block, row by row. */
static const unsigned char pair_a[GEAR_EX_NPZ] = {
    0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 4, 4, 5};
static const unsigned char pair_b[GEAR_EX_NPZ] = {
    0, 1, 2, 3, 4, 5, 1, 2, 3, 4, 5, 2, 3, 4, 5, 3, 4, 5, 4, 5, 5};

/* The pairs of two vectors (d_a s_b + d_b s_a) / 2 against the packed
 * forms; d = s: the forms of d. */
static void forms(const gear_ex_forms3 f, const double d[NZ],
                  const double s[NZ], double q[4])
{
    double acc[4] = {0.0, 0.0, 0.0, 0.0};
    int p;
    for (p = 0; p < GEAR_EX_NPZ; ++p) { /* unrolled: two by two (SSE2) */
        const int i = pair_a[p], j = pair_b[p];
        const double ds =
            i == j ? d[i] * s[i] : 0.5 * (d[i] * s[j] + d[j] * s[i]);
        acc[0] += f[p][0] * ds;
        acc[1] += f[p][1] * ds;
        acc[2] += f[p][2] * ds;
        acc[3] += f[p][3] * ds;
    }
    for (p = 0; p < 4; ++p) {
        q[p] = acc[p];
    }
}

void gear_ex_diff_forms(const gear_ex_forms3 f, const double a[NZ],
                        const double b[NZ], double q[4])
{
    double d[NZ], s[NZ];
    int p;
    for (p = 0; p < NZ; ++p) {
        d[p] = a[p] - b[p];
        s[p] = a[p] + b[p];
    }
    forms(f, d, s, q);
}

void gear_ex_quad_forms(const gear_ex_forms3 f, const double w[NZ], double q[4])
{
    double acc[4] = {0.0, 0.0, 0.0, 0.0};
    int p;
    for (p = 0; p < GEAR_EX_NPZ; ++p) { /* unrolled: two by two (SSE2) */
        const double ww = w[pair_a[p]] * w[pair_b[p]];
        acc[0] += f[p][0] * ww;
        acc[1] += f[p][1] * ww;
        acc[2] += f[p][2] * ww;
        acc[3] += f[p][3] * ww;
    }
    for (p = 0; p < 4; ++p) {
        q[p] = acc[p];
    }
}

int gear_exact_energy_ready(const gear_run *r)
{
    exact_energy e; /* no state kept: runs in threads (tools/python) */
    return gear_ex_init(r, &e) == 0 &&
           (gear_fast_energy_points(&r->model) || gear_ex_profile_ready(r, &e));
}

/* The run's rows on their way to the caller's sink: the terms from 0 to
 * the row, from the first row's state and its own. */
typedef struct exact_rows {
    const gear_run *r;
    const exact_energy *e;
    gear_row_sink sink;
    void *ctx;
    double v0[4], th1_0, th4_0, d_0;
    int started;
} exact_rows;

static int exact_row(void *ctx, const gear_row *in)
{
    exact_rows *c = ctx;
    const exact_energy *e = c->e;
    const gear_params *p = c->r->model.p;
    gear_row row = *in;
    double w[NZ], v[4];
    state_w(e, row.x, w);
    gear_ex_quad_forms(e->Pz, w, v);
    if (!c->started) {
        memcpy(c->v0, v, sizeof c->v0);
        c->th1_0 = row.theta[0];
        c->th4_0 = row.theta[3];
        c->d_0 = row.mesh_deflection_m;
        c->started = 1;
    }
    row.q[0] = (double)c->r->model.tin.value * (row.theta[0] - c->th1_0);
    row.q[1] = 0.0 - (double)c->r->model.tout.value *
                         (row.theta[3] - c->th4_0); /* no -0 */
    row.q[2] = p->qc * (c->v0[0] - v[0]);
    row.q[3] = p->qc * (c->v0[2] - v[2]);
    row.q[4] = p->qmb * (c->v0[1] - v[1]);
    row.q[5] = 0.5 * p->kmb * (row.mesh_deflection_m - c->d_0) *
               (row.mesh_deflection_m + c->d_0);
    return c->sink(c->ctx, &row);
}

int gear_solve_exact_energy(const gear_run *r, gear_row_sink sink, void *ctx,
                            gear_stats *st, char *msg)
{
    exact_rows c;
    exact_energy e;
    if (gear_ex_init(r, &e) != 0) {
        return gear_solve_exact(r, sink, ctx, st, msg);
    }
    if (!gear_fast_energy_points(&r->model)) {
        /* time-varying torques: step by step (gear_solve_exact_profile.c) */
        return gear_ex_solve_profiles(r, &e, sink, ctx, st, msg);
    }
    memset(&c, 0, sizeof c);
    c.r = r;
    c.e = &e;
    c.sink = sink;
    c.ctx = ctx;
    return gear_solve_exact(r, exact_row, &c, st, msg); /* the same run */
}

#else /* GEAR_NQ < 6: no quadratures in the rows */

int gear_exact_energy_ready(const gear_run *r)
{
    (void)r;
    return 0;
}

int gear_solve_exact_energy(const gear_run *r, gear_row_sink sink, void *ctx,
                            gear_stats *st, char *msg)
{
    return gear_solve_exact(r, sink, ctx, st, msg);
}

#endif

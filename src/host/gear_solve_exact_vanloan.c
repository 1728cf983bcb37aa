/*
 * gear_solve_exact_vanloan.c - one step of the exact solver's --summary
 * with time-varying torques as a linear system of its own
 * (gear_exact_energy_internal.h): over a step of length h the stepper's
 * inputs are polynomials (u = a + b s + c s^2 through its samples), so
 * xi = (z, r, per torque (u, h u', h^2 u''), 1) obeys xi' = F xi (z' = A z
 * + B_z u, r' = rr . u, the polynomials' chains), and each term of the
 * step is a quadratic form in xi at its start:
 *   int_0^h xi^T Q xi ds = xi(0)^T (int_0^h e^{F^T s} Q e^{F s} ds) xi(0),
 * with Q the term's form (v_i^2; T (r + k.v) for the works). The integral
 * is Van Loan's (1978): the exponential of [[-F^T, Q], [0, F]] h holds
 * e^{F h} in its lower right block and e^{-F^T h} times the integral in
 * its upper right one. Computed in long double on the balanced block (z
 * over its scale, the time over h), by scaling and squaring. No particular
 * solution anywhere: above the modes the step's polynomial particular
 * solution is (w / w_mode)^2 larger than the motion, and the terms
 * written about it cancel (1e-9 of the output shaft's dissipation at
 * 3 kHz, issue 18).
 */
#include "gear_exact_energy_internal.h"

#include <math.h>
#include <string.h>

#if GEAR_NQ >= 6

#define NZ GEAR_EX_NZ
#define NX GEAR_EX_NXI

typedef long double ld;

/* out = a b, or a^T b (ta) */
static void mul(int n, ld a[NX][NX], ld b[NX][NX], int ta, ld out[NX][NX])
{
    int i, j, l;
    memset(out, 0, sizeof(ld) * NX * NX);
    for (i = 0; i < n; ++i) {
        for (l = 0; l < n; ++l) {
            const ld v = ta ? a[l][i] : a[i][l];
            if (v != 0.0L) {
                for (j = 0; j < n; ++j) {
                    out[i][j] += v * b[l][j];
                }
            }
        }
    }
}

/* X's nonzero entries (the step's F is mostly zeros) */
typedef struct sparse {
    int n; /* entries */
    unsigned char l[NX * NX], j[NX * NX];
    ld v[NX * NX];
} sparse;

static void sparse_of(int n, ld X[NX][NX], sparse *o)
{
    int l, j;
    o->n = 0; /* X's n x n corner */
    for (l = 0; l < n; ++l) {
        for (j = 0; j < n; ++j) {
            if (X[l][j] != 0.0L) {
                o->l[o->n] = (unsigned char)l;
                o->j[o->n] = (unsigned char)j;
                o->v[o->n] = X[l][j];
                ++o->n;
            }
        }
    }
}

/* out = a X */
static void mul_sparse(int n, ld a[NX][NX], const sparse *X, ld out[NX][NX])
{
    int i, k;
    memset(out, 0, sizeof(ld) * NX * NX);
    for (k = 0; k < X->n; ++k) {
        const int l = X->l[k], j = X->j[k];
        const ld v = X->v[k];
        for (i = 0; i < n; ++i) {
            out[i][j] += a[i][l] * v;
        }
    }
}

static ld max_abs(int n, ld a[NX][NX])
{
    ld big = 0.0L;
    int i, j;
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            big = fabsl(a[i][j]) > big ? fabsl(a[i][j]) : big;
        }
    }
    return big;
}

static ld norm_inf(int n, ld a[NX][NX])
{
    ld big = 0.0L;
    int i, j;
    for (i = 0; i < n; ++i) {
        ld s = 0.0L;
        for (j = 0; j < n; ++j) {
            s += fabsl(a[i][j]);
        }
        big = s > big ? s : big;
    }
    return big;
}

/* E = e^X (Taylor; X small) */
static void expm_small(int nx, const sparse *X, ld E[NX][NX])
{
    ld T[NX][NX], U[NX][NX];
    int i, j, n;
    for (i = 0; i < NX; ++i) {
        for (j = 0; j < NX; ++j) {
            T[i][j] = i == j ? 1.0L : 0.0L;
            E[i][j] = 0.0L;
        }
    }
    for (n = 1; n < 60; ++n) {
        for (i = 0; i < nx; ++i) {
            for (j = 0; j < nx; ++j) {
                E[i][j] += T[i][j];
            }
        }
        if (max_abs(nx, T) < 1e-22L) {
            break;
        }
        mul_sparse(nx, T, X, U);
        for (i = 0; i < nx; ++i) {
            for (j = 0; j < nx; ++j) {
                T[i][j] = U[i][j] * (1.0L / (ld)n);
            }
        }
    }
}

/* W = int_0^1 e^{X^T s} Q e^{X s} ds (X small): sum S_n / (n + 1), S_0 =
 * Q, S_n = (S_(n-1) X + X^T S_(n-1)) / n (Q symmetric, so are the S_n) */
static void gram_small(int nx, const sparse *X, ld Q[NX][NX], ld W[NX][NX])
{
    ld S[NX][NX], U[NX][NX];
    const ld q = max_abs(nx, Q);
    int i, j, n;
    memcpy(S, Q, sizeof S);
    memset(W, 0, sizeof S);
    for (n = 1; n < 60; ++n) {
        const ld inv = 1.0L / (ld)n;
        for (i = 0; i < nx; ++i) {
            for (j = 0; j < nx; ++j) {
                W[i][j] += S[i][j] * inv;
            }
        }
        if (!(max_abs(nx, S) >= 1e-22L * q)) {
            break;
        }
        mul_sparse(nx, S, X, U);
        for (i = 0; i < nx; ++i) {
            for (j = i; j < nx; ++j) {
                S[i][j] = (U[i][j] + U[j][i]) * inv;
                S[j][i] = S[i][j];
            }
        }
    }
}

/* xi's layout for model x: z, r, 1, then the chains of the torques that
 * are not constant (a constant one is part of the 1); the size. */
static int layout_of(const ex_model *x, int u_at[2], ld val[2])
{
    const gear_profile *pr[2] = {&x->m->tin, &x->m->tout};
    int c, n = GEAR_EX_XI_ONE + 1;
    for (c = 0; c < 2; ++c) {
        val[c] = (ld)pr[c]->value;
        u_at[c] = -1;
        if (pr[c]->kind != GEAR_PROFILE_CONST) {
            u_at[c] = n;
            n += 3;
        }
    }
    return n;
}

/* F on the balanced xi (z / scale, the time over h) and the scales */
static void system_of(const ex_model *x, const ex_vl *o, ld h, ld F[NX][NX],
                      ld d[NX])
{
    const exact_energy *e = x->e;
    int i, j, c;
    memset(F, 0, sizeof(ld) * NX * NX);
    for (i = 0; i < NX; ++i) {
        d[i] = i < NZ ? (ld)e->scale[i] : 1.0L;
    }
    for (i = 0; i < NZ; ++i) {
        for (j = 0; j < NZ; ++j) {
            F[i][j] = h * (ld)e->sigma * (ld)e->Ah[i][j];
        }
        F[i][GEAR_EX_XI_ONE] = h * (ld)x->Bz[i][2] / d[i];
    }
    F[GEAR_EX_XI_R][GEAR_EX_XI_ONE] = h * (ld)x->rr[2];
    for (c = 0; c < 2; ++c) {
        const int u = o->u_at[c];
        const int col = u >= 0 ? u : GEAR_EX_XI_ONE;
        const ld f = u >= 0 ? 1.0L : o->val[c];
        for (i = 0; i < NZ; ++i) {
            F[i][col] += h * f * (ld)x->Bz[i][c] / d[i];
        }
        F[GEAR_EX_XI_R][col] += h * f * (ld)x->rr[c];
        if (u >= 0) {
            F[u][u + 1] = 1.0L;
            F[u + 1][u + 2] = 1.0L;
        }
    }
}

/* The five terms' forms Q (on the balanced xi): works, then qc v1^2,
 * qc v2^2, qmb vd^2 (gear_ex_add_term's order). */
static void forms_of(const ex_model *x, const ex_vl *o, const ld d[NX],
                     ld Q[5][NX][NX])
{
    const gear_params *p = x->m->p;
    ld a[NX], b[NX];
    int t, i, j;
    memset(Q, 0, sizeof(ld) * 5 * NX * NX);
    Q[2][3][3] = (ld)p->qc * d[3] * d[3];
    Q[3][5][5] = (ld)p->qc * d[5] * d[5];
    Q[4][4][4] = (ld)p->qmb * d[4] * d[4];
    for (t = 0; t < 2; ++t) {
        /* Tin (r + k.v); -Tout (R r + (R k + c4) . v) */
        const ld sg = t == 0 ? 1.0L : -(ld)x->R;
        memset(a, 0, sizeof a);
        memset(b, 0, sizeof b);
        if (o->u_at[t] >= 0) {
            a[o->u_at[t]] = 1.0L;
        } else {
            a[GEAR_EX_XI_ONE] = o->val[t];
        }
        b[GEAR_EX_XI_R] = sg * d[GEAR_EX_XI_R];
        for (j = 0; j < 3; ++j) {
            const ld kj =
                t == 0 ? (ld)x->k[j] : -((ld)x->R * (ld)x->k[j] + (ld)x->c4[j]);
            b[3 + j] = kj * d[3 + j];
        }
        for (i = 0; i < NX; ++i) {
            for (j = 0; j < NX; ++j) {
                Q[t][i][j] = 0.5L * (a[i] * b[j] + b[i] * a[j]);
            }
        }
    }
}

/* Phi and the W_t on the balanced xi (its n x n corner) over a step of 1
 * (the time over h): at 2^-j by series, then doubled: W(2t) = W(t) +
 * Phi(t)^T W(t) Phi(t), Phi(2t) = Phi(t)^2 (the upper right block of Van
 * Loan's exponential, squared). */
static void step_forms(int n, ld F[NX][NX], ld Q[5][NX][NX], ld Phi[NX][NX],
                       ld W[5][NX][NX])
{
    ld X[NX][NX], T[NX][NX], U[NX][NX];
    sparse xs;
    ld sc = 1.0L;
    int i, j, t, sq = 0;
    const ld nrm = norm_inf(n, F);
    while (nrm * sc > 1.0L && sq < 200) {
        sc *= 0.5L;
        ++sq;
    }
    for (i = 0; i < NX; ++i) {
        for (j = 0; j < NX; ++j) {
            X[i][j] = F[i][j] * sc;
        }
    }
    sparse_of(n, X, &xs);
    expm_small(n, &xs, Phi);
    for (t = 0; t < 5; ++t) {
        gram_small(n, &xs, Q[t], W[t]);
        for (i = 0; i < NX; ++i) {
            for (j = 0; j < NX; ++j) {
                W[t][i][j] *= sc;
            }
        }
    }
    for (; sq > 0; --sq) {
        for (t = 0; t < 5; ++t) {
            mul(n, W[t], Phi, 0, T);
            mul(n, Phi, T, 1, U);
            for (i = 0; i < NX; ++i) {
                for (j = 0; j < NX; ++j) {
                    W[t][i][j] += U[i][j];
                }
            }
        }
        mul(n, Phi, Phi, 0, U);
        memcpy(Phi, U, sizeof U);
    }
}

void gear_ex_vanloan(const ex_model *x, double h, ex_vl *o)
{
    ld F[NX][NX], d[NX], Q[5][NX][NX], Phi[NX][NX], W[5][NX][NX];
    const ld hl = (ld)h;
    int t, i, j;
    o->n = layout_of(x, o->u_at, o->val);
    system_of(x, o, hl, F, d);
    forms_of(x, o, d, Q);
    step_forms(o->n, F, Q, Phi, W);
    for (i = 0; i < NX; ++i) { /* back to xi: D^-1 W D^-1 h, D Phi D^-1 */
        for (j = 0; j < NX; ++j) {
            for (t = 0; t < 5; ++t) {
                o->W[t][i][j] = hl * W[t][i][j] / (d[i] * d[j]);
            }
            o->Phi[i][j] = d[i] * Phi[i][j] / d[j];
        }
    }
}

#endif

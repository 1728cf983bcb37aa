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
#define NC (2 * NX)

typedef long double ld;

/* out = a b (NC x NC) */
static void mul(ld a[NC][NC], ld b[NC][NC], ld out[NC][NC])
{
    int i, j, l;
    for (i = 0; i < NC; ++i) {
        for (j = 0; j < NC; ++j) {
            out[i][j] = 0.0L;
        }
        for (l = 0; l < NC; ++l) {
            const ld v = a[i][l];
            if (v != 0.0L) {
                for (j = 0; j < NC; ++j) {
                    out[i][j] += v * b[l][j];
                }
            }
        }
    }
}

static ld norm_inf(ld a[NC][NC])
{
    ld big = 0.0L;
    int i, j;
    for (i = 0; i < NC; ++i) {
        ld s = 0.0L;
        for (j = 0; j < NC; ++j) {
            s += fabsl(a[i][j]);
        }
        big = s > big ? s : big;
    }
    return big;
}

/* E = e^C: Taylor at C / 2^j (norm below 1/2), then j squarings */
static void expm(ld C[NC][NC], ld E[NC][NC])
{
    ld X[NC][NC], T[NC][NC], U[NC][NC];
    ld sc = 1.0L;
    int i, j, n, sq = 0;
    const ld nrm = norm_inf(C);
    while (nrm * sc > 0.5L && sq < 200) {
        sc *= 0.5L;
        ++sq;
    }
    for (i = 0; i < NC; ++i) {
        for (j = 0; j < NC; ++j) {
            X[i][j] = C[i][j] * sc;
            T[i][j] = i == j ? 1.0L : 0.0L;
            E[i][j] = 0.0L;
        }
    }
    for (n = 1; n < 60; ++n) {
        ld big = 0.0L;
        for (i = 0; i < NC; ++i) {
            for (j = 0; j < NC; ++j) {
                E[i][j] += T[i][j];
                big = fabsl(T[i][j]) > big ? fabsl(T[i][j]) : big;
            }
        }
        if (big < 1e-23L) {
            break;
        }
        mul(T, X, U);
        for (i = 0; i < NC; ++i) {
            for (j = 0; j < NC; ++j) {
                T[i][j] = U[i][j] / (ld)n;
            }
        }
    }
    for (; sq > 0; --sq) {
        mul(E, E, U);
        memcpy(E, U, sizeof U);
    }
}

/* F on the balanced xi (z / scale, the time over h) and the scales */
static void system_of(const ex_model *x, ld h, ld F[NX][NX], ld d[NX])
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
        for (c = 0; c < 2; ++c) {
            F[i][GEAR_EX_XI_U(c)] = h * (ld)x->Bz[i][c] / d[i];
        }
        F[i][GEAR_EX_XI_ONE] = h * (ld)x->Bz[i][2] / d[i];
    }
    for (c = 0; c < 2; ++c) {
        F[GEAR_EX_XI_R][GEAR_EX_XI_U(c)] = h * (ld)x->rr[c];
        F[GEAR_EX_XI_U(c)][GEAR_EX_XI_U(c) + 1] = 1.0L;
        F[GEAR_EX_XI_U(c) + 1][GEAR_EX_XI_U(c) + 2] = 1.0L;
    }
    F[GEAR_EX_XI_R][GEAR_EX_XI_ONE] = h * (ld)x->rr[2];
}

/* The five terms' forms Q (on the balanced xi): works, then qc v1^2,
 * qc v2^2, qmb vd^2 (gear_ex_add_term's order). */
static void forms_of(const ex_model *x, const ld d[NX], ld Q[5][NX][NX])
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
        a[GEAR_EX_XI_U(t)] = 1.0L;
        b[GEAR_EX_XI_R] = sg * d[GEAR_EX_XI_R];
        for (j = 0; j < 3; ++j) {
            const ld kj = t == 0 ? (ld)x->k[j]
                                 : -((ld)x->R * (ld)x->k[j] + (ld)x->c4[j]);
            b[3 + j] = kj * d[3 + j];
        }
        for (i = 0; i < NX; ++i) {
            for (j = 0; j < NX; ++j) {
                Q[t][i][j] = 0.5L * (a[i] * b[j] + b[i] * a[j]);
            }
        }
    }
}

void gear_ex_vanloan(const ex_model *x, double h, ex_vl *o)
{
    ld C[NC][NC], G[NC][NC], Q[5][NX][NX];
    ld F[NX][NX], d[NX];
    const ld hl = (ld)h;
    int t, i, j, k;
    system_of(x, hl, F, d);
    forms_of(x, d, Q);
    for (t = 0; t < 5; ++t) {
        ld qn = 0.0L;
        for (i = 0; i < NX; ++i) {
            for (j = 0; j < NX; ++j) {
                qn = fabsl(Q[t][i][j]) > qn ? fabsl(Q[t][i][j]) : qn;
            }
        }
        qn = qn > 0.0L ? qn : 1.0L;
        memset(C, 0, sizeof C);
        for (i = 0; i < NX; ++i) {
            for (j = 0; j < NX; ++j) {
                C[i][j] = -F[j][i];
                C[i][NX + j] = Q[t][i][j] / qn;
                C[NX + i][NX + j] = F[i][j];
            }
        }
        expm(C, G);
        /* W = h qn G22^T G12, back to xi: D^-1 W D^-1 */
        for (i = 0; i < NX; ++i) {
            for (j = 0; j < NX; ++j) {
                ld s = 0.0L;
                for (k = 0; k < NX; ++k) {
                    s += G[NX + k][NX + i] * G[k][NX + j];
                }
                o->W[t][i][j] = hl * qn * s / (d[i] * d[j]);
            }
        }
    }
    for (i = 0; i < NX; ++i) { /* Phi = D G22 D^-1 */
        for (j = 0; j < NX; ++j) {
            o->Phi[i][j] = d[i] * G[NX + i][NX + j] / d[j];
        }
    }
}

#endif

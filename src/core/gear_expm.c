/* gear_expm.c - private to the core: the matrix exponential of the exact
 * discretisation (balancing, scaling and squaring of a Taylor polynomial),
 * for the full augmented system of gear_discrete.c and for the vibration
 * block alone (the tick runtime's table: gear_discrete_internal.h). */
#include <math.h>

#include "gear/gear.h"
#include "gear_compensated.h"
#include "gear_discrete_internal.h"
#include "gear_linalg.h"

#define TAYLOR_DEGREE 18 /* on ||Y||_1 <= 1: truncation <= 1/19! = 8.2e-18 */
#define NZA GEAR_NZA

/* The vibration block z in gear_x_index order. */
static const int ZI[GEAR_NZ] = {GEAR_X_S1, GEAR_X_D,  GEAR_X_S2,
                                GEAR_X_V1, GEAR_X_VD, GEAR_X_V2};

/* ------------------------------------------------ dense double helpers */

double gear_norm1(const double *M, int n, int nr, int ld)
{
    double best = 0.0;
    int i, j;
    for (j = 0; j < n; ++j) {
        double s = 0.0;
        for (i = 0; i < nr; ++i) {
            s += fabs(M[i * ld + j]);
        }
        best = s > best ? s : best;
    }
    return best;
}

/* Parlett-Reinsch balancing with powers of two (exact): M <- D^-1 M D, for
 * M with zero rows from nr on (stored nr x n; those rows and their columns
 * keep d = 1). Rows or columns without off-diagonal entries are left
 * alone. */
void gear_balance(double *M, double *d, int n, int nr)
{
    int i, j, sweep, done = 0;
    for (i = 0; i < n; ++i) {
        d[i] = 1.0;
    }
    for (sweep = 0; sweep < 64 && !done; ++sweep) {
        done = 1;
        for (i = 0; i < nr; ++i) {
            double c = 0.0, r = 0.0, f = 1.0, s;
            for (j = 0; j < n; ++j) {
                if (j != i) {
                    c += j < nr ? fabs(M[j * n + i]) : 0.0;
                    r += fabs(M[i * n + j]);
                }
            }
            if (!(c > 0.0) || !(r > 0.0) || !isfinite(c) || !isfinite(r)) {
                continue; /* (the caller refuses non-finite systems) */
            }
            s = c + r;
            /* at most ~1100 halvings or doublings between finite sums */
            while (c < 0.5 * r && f < 1e300) {
                f *= 2.0;
                c *= 4.0;
            }
            while (c > 2.0 * r && f > 1e-300) {
                f *= 0.5;
                c *= 0.25;
            }
            if ((c + r) / f < 0.95 * s) {
                done = 0;
                d[i] *= f;
                for (j = 0; j < n; ++j) {
                    M[i * n + j] /= f;
                }
                for (j = 0; j < nr; ++j) {
                    M[j * n + i] *= f;
                }
            }
        }
    }
}

/* M <- e^M - I: balancing, scaling by 2^-s to ||Y||_1 <= 1, the Taylor
 * polynomial of degree TAYLOR_DEGREE for e^Y - I by Horner, then s
 * squarings E <- 2E + E^2, which keep e^M - I accurate when it is small.
 * M is n x n with zero rows from nr on (the held inputs' rows of an
 * augmented system): only its nr x n top is stored and worked on, as are
 * the work areas T, U (nr x n) and d (n). */
void gear_expm_minus_identity(double *M, int n, int nr, double *T, double *U,
                              double *d)
{
    const int m = nr * n;
    double nrm;
    int i, j, k, s = 0;
    gear_zero(T, m);
    gear_zero(U, m);
    gear_balance(M, d, n, nr);
    nrm = gear_norm1(M, n, nr, n);
    while (nrm > 1.0 && s < 1000) {
        nrm *= 0.5;
        ++s;
    }
    for (i = 0; i < m; ++i) {
        M[i] = ldexp(M[i], -s);
    }
    /* T = I + Y/m; T <- I + Y T / k for k = m-1 .. 2; E = Y T. */
    for (i = 0; i < m; ++i) {
        T[i] = M[i] / (double)TAYLOR_DEGREE;
    }
    for (i = 0; i < nr; ++i) {
        T[i * n + i] += 1.0;
    }
    for (k = TAYLOR_DEGREE - 1; k >= 2; --k) {
        const double inv_k = 1.0 / (double)k; /* (one division, not m) */
        gear_mat_mul_top(M, T, U, n, nr, 1);
        for (i = 0; i < m; ++i) {
            T[i] = U[i] * inv_k;
        }
        for (i = 0; i < nr; ++i) {
            T[i * n + i] += 1.0;
        }
    }
    gear_mat_mul_top(M, T, U, n, nr, 1);
    for (k = 0; k < s; ++k) {
        gear_mat_mul_top(U, U, T, n, nr, 0);
        for (i = 0; i < m; ++i) {
            U[i] = 2.0 * U[i] + T[i];
        }
    }
    for (i = 0; i < nr; ++i) {
        for (j = 0; j < n; ++j) {
            M[i * n + j] = U[i * n + j] * d[i] / d[j];
        }
    }
}

/* 1 when every s v[i] is finite. */
int gear_all_finite(const double *v, int n, double s)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(s * v[i])) {
            return 0;
        }
    }
    return 1;
}

#define NZA GEAR_NZA

/* h [A_zz B_z] (6 x 9: the input rows below are zero) from p. Its own frame
 * (A and B, 704 bytes) is gone before the exponential runs. */
static GEAR_NOINLINE void fill_z(const gear_params *p, double h, double *M)
{
    double A[GEAR_NX][GEAR_NX], B[GEAR_NX][GEAR_NU];
    int i, j;
    gear_linear_system(p, A, B);
    for (i = 0; i < GEAR_NZ; ++i) {
        for (j = 0; j < GEAR_NZ; ++j) {
            M[i * NZA + j] = h * A[ZI[i]][ZI[j]];
        }
        for (j = 0; j < GEAR_NU; ++j) {
            M[i * NZA + GEAR_NZ + j] = h * B[ZI[i]][j];
        }
    }
}

/* M <- e^M - I of the 9 x 9 (6 x 9 stored), its work areas in a frame of
 * their own (not live while fill_z runs). */
static GEAR_NOINLINE void expm_z(double *M)
{
    double T[GEAR_NZ * NZA], U[GEAR_NZ * NZA], d[NZA];
    gear_expm_minus_identity(M, NZA, GEAR_NZ, T, U, d);
}

int gear_discrete_exact_z(const gear_params *p, double h, double *E)
{
    fill_z(p, h, E);
    if (!gear_all_finite(E, GEAR_NZ * NZA, 1.0)) {
        return GEAR_ERR_OVERFLOW;
    }
    expm_z(E);
    if (!gear_all_finite(E, GEAR_NZ * NZA, 1.0)) {
        return GEAR_ERR_OVERFLOW;
    }
    return GEAR_OK;
}

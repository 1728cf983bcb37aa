/* gear_linear.c - the model's linear system x' = A x + B u (u = Tin, Tout, 1)
 * in the relative coordinates of gear.h, its spectral radius, and the RK4
 * stability limit and automatic step derived from it. Init-time only. */
#include <math.h>

#include "gear/gear.h"
#include "gear_compensated.h"
#include "gear_linalg.h"

#define NZ 6 /* vibration subsystem: s1, d, s2, v1, vd, v2 */

/* The acceleration of body i (0..3) as a row over the state (8) and the
 * inputs (3): the same equations (1)-(4) as gear_model_deriv, linear. */
static void accel_rows(const gear_params *p, double a[4][GEAR_NX],
                       double b[4][3])
{
    gear_zero(&a[0][0], 4 * GEAR_NX);
    gear_zero(&b[0][0], 4 * 3);
    a[0][GEAR_X_S1] = -p->kc / p->Im;
    a[0][GEAR_X_V1] = -p->qc / p->Im;
    b[0][0] = 1.0 / p->Im;
    a[1][GEAR_X_S1] = p->kc / p->Ip;
    a[1][GEAR_X_V1] = p->qc / p->Ip;
    a[1][GEAR_X_D] = -p->rp * p->kmb / p->Ip;
    a[1][GEAR_X_VD] = -p->rp * p->qmb / p->Ip;
    b[1][2] = -p->fc * p->rp / p->Ip;
    a[2][GEAR_X_D] = p->rg * p->kmb / p->Ig;
    a[2][GEAR_X_VD] = p->rg * p->qmb / p->Ig;
    a[2][GEAR_X_S2] = -p->kc / p->Ig;
    a[2][GEAR_X_V2] = -p->qc / p->Ig;
    b[2][2] = p->fc * p->rg / p->Ig;
    a[3][GEAR_X_S2] = p->kc / p->IL;
    a[3][GEAR_X_V2] = p->qc / p->IL;
    b[3][1] = -1.0 / p->IL;
}

/* row = ca * accel[i] + cb * accel[j] */
static void combine(double *row, double *brow, double a[4][GEAR_NX],
                    double b[4][3], int i, double ci, int j, double cj)
{
    int k;
    for (k = 0; k < GEAR_NX; ++k) {
        row[k] = ci * a[i][k] + cj * a[j][k];
    }
    for (k = 0; k < 3; ++k) {
        brow[k] = ci * b[i][k] + cj * b[j][k];
    }
}

void gear_linear_system(const gear_params *p, double A[GEAR_NX][GEAR_NX],
                        double B[GEAR_NX][3])
{
    double a[4][GEAR_NX], b[4][3];
    accel_rows(p, a, b);
    gear_zero(&A[0][0], GEAR_NX * GEAR_NX);
    gear_zero(&B[0][0], GEAR_NX * 3);
    A[GEAR_X_TH1][GEAR_X_W1] = 1.0;
    A[GEAR_X_S1][GEAR_X_V1] = 1.0;
    A[GEAR_X_D][GEAR_X_VD] = 1.0;
    A[GEAR_X_S2][GEAR_X_V2] = 1.0;
    combine(A[GEAR_X_W1], B[GEAR_X_W1], a, b, 0, 1.0, 0, 0.0);
    combine(A[GEAR_X_V1], B[GEAR_X_V1], a, b, 0, 1.0, 1, -1.0);
    combine(A[GEAR_X_VD], B[GEAR_X_VD], a, b, 1, p->rp, 2, -p->rg);
    combine(A[GEAR_X_V2], B[GEAR_X_V2], a, b, 2, 1.0, 3, -1.0);
}

static double max_abs(const double *M, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n * n; ++i) {
        const double v = fabs(M[i]);
        m = v > m ? v : m;
    }
    return m;
}

void gear_zero(double *v, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        v[i] = 0.0;
    }
}

void gear_zero_bytes(void *p, size_t n)
{
    unsigned char *b = (unsigned char *)p;
    size_t i;
    for (i = 0; i < n; ++i) {
        b[i] = 0u;
    }
}

/* P = Y T for 6 x 6 (the vibration block: the stability figures' ~1400
 * powers at every model init), a row's six sums in registers. Every entry
 * is the plain triple loop's sum in its order, (((+0 + Y[i][0] T[0][j]) +
 * Y[i][1] T[1][j]) + ...) + Y[i][5] T[5][j]: bit for bit. */
static void mat_mul6(const double *restrict Y, const double *restrict T,
                     double *restrict P)
{
    int i, k;
    for (i = 0; i < NZ; ++i) {
        double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0, a4 = 0.0, a5 = 0.0;
        for (k = 0; k < NZ; ++k) {
            const double y = Y[i * NZ + k];
            const int t = k * NZ;
            a0 += y * T[t + 0];
            a1 += y * T[t + 1];
            a2 += y * T[t + 2];
            a3 += y * T[t + 3];
            a4 += y * T[t + 4];
            a5 += y * T[t + 5];
        }
        P[i * NZ + 0] = a0;
        P[i * NZ + 1] = a1;
        P[i * NZ + 2] = a2;
        P[i * NZ + 3] = a3;
        P[i * NZ + 4] = a4;
        P[i * NZ + 5] = a5;
    }
}

/* Row by row: each entry of the row summed over k in order from +0 (the
 * plain triple loop's sum, bit for bit), the inner loop across the row.
 * Terms with Y[i][k] = 0 are left out: a sum that starts at +0 is never
 * -0 (round to nearest), so adding the zero y t (t finite) leaves it as it
 * is. (A non-finite t has come from an overflow in its own row of an
 * exponential, which stays non-finite and is refused by the callers'
 * finiteness checks either way.) The exact discretisation's augmented
 * systems are sparse (about 40 of the 289 entries of the 17 x 17 Y), so
 * their Taylor products cost a fraction of dense ones. */
void gear_mat_mul_top(const double *Y, const double *T, double *P, int n,
                      int nr, int eye)
{
    int i, j, k;
    if (n == NZ && nr == NZ) {
        mat_mul6(Y, T, P);
        return;
    }
    for (i = 0; i < nr; ++i) {
        const int p = i * n;
        for (j = 0; j < n; ++j) {
            P[p + j] = 0.0;
        }
        for (k = 0; k < nr; ++k) {
            const double y = Y[p + k];
            const int t = k * n;
            if (!(y < 0.0) && !(y > 0.0) && !isnan(y)) {
                continue; /* a zero term: the sum unchanged (above) */
            }
            for (j = 0; j < n; ++j) {
                P[p + j] += y * T[t + j];
            }
        }
        for (j = nr; eye && j < n; ++j) {
            P[p + j] += Y[p + j];
        }
    }
}

void gear_mat_mul(const double *A, const double *B, double *C, int n)
{
    gear_mat_mul_top(A, B, C, n, n, 0);
}

/* Gelfand's formula for an n x n M (1 <= n <= GEAR_NX); inlined with n
 * constant for the vibration block (6 x 6: the stability figures' many
 * calls), the same operations in the same order either way. */
GEAR_INLINE double spectral_radius_of(const double *M, int n)
{
    /* rho = lim ||M^k||^(1/k), k = 2^m: square, normalise, and sum the logs
     * of the norms with weights 2^-i. */
    double X[GEAR_NX * GEAR_NX], Y[GEAR_NX * GEAR_NX];
    double norm = max_abs(M, n), log_rho, weight = 1.0;
    int i, j;
    if (!(norm > 0.0) || !isfinite(norm)) {
        return isfinite(norm) ? 0.0 : norm;
    }
    log_rho = log(norm);
    for (j = 0; j < n * n; ++j) {
        X[j] = M[j] / norm;
    }
    for (i = 1; i <= GEAR_SPECTRAL_SQUARINGS; ++i) {
        if (n == NZ) {
            mat_mul6(X, X, Y); /* what gear_mat_mul does for 6 x 6 */
        } else {
            gear_mat_mul(X, X, Y, n);
        }
        norm = max_abs(Y, n);
        if (!(norm > 0.0)) {
            return 0.0; /* nilpotent */
        }
        weight *= 0.5;
        log_rho += weight * log(norm);
        for (j = 0; j < n * n; ++j) {
            X[j] = Y[j] / norm;
        }
    }
    return exp(log_rho);
}

/* The vibration block's radius: the stability figures call it alone, so
 * that an application that only initialises models links neither the
 * general n x n radius nor the general product (flash). */
static GEAR_NOINLINE double spectral_radius6(const double *M)
{
    return spectral_radius_of(M, NZ);
}

double gear_spectral_radius(const double *M, int n)
{
    if (n < 1 || n > GEAR_NX) {
        const double norm = n < 1 ? 0.0 : max_abs(M, n);
        return isfinite(norm) ? 0.0 : norm;
    }
    return n == NZ ? spectral_radius6(M) : spectral_radius_of(M, n);
}

/* The vibration subsystem (no rigid-body integrators) of A. */
static void vibration_block(const gear_params *p, double Az[NZ * NZ])
{
    static const int idx[NZ] = {GEAR_X_S1, GEAR_X_D,  GEAR_X_S2,
                                GEAR_X_V1, GEAR_X_VD, GEAR_X_V2};
    double A[GEAR_NX][GEAR_NX], B[GEAR_NX][3];
    int i, j;
    gear_linear_system(p, A, B);
    for (i = 0; i < NZ; ++i) {
        for (j = 0; j < NZ; ++j) {
            Az[i * NZ + j] = A[idx[i]][idx[j]];
        }
    }
}

/* R = I + hA + (hA)^2/2 + (hA)^3/6 + (hA)^4/24 by Horner (6 x 6). */
static void rk4_amplification(const double *A, double h, double *R)
{
    double T[NZ * NZ];
    int i, j, k;
    for (j = 0; j < NZ * NZ; ++j) {
        R[j] = (j % (NZ + 1) == 0) ? 1.0 : 0.0;
    }
    for (k = 4; k >= 1; --k) {
        /* R <- I + (h/k) A R */
        mat_mul6(A, R, T);
        for (i = 0; i < NZ * NZ; ++i) {
            R[i] = T[i] * (h / (double)k) + ((i % (NZ + 1) == 0) ? 1.0 : 0.0);
        }
    }
}

static double vibration_rk4_radius(const double *Az, double h)
{
    double R[NZ * NZ];
    rk4_amplification(Az, h, R);
    return spectral_radius6(R);
}

double gear_rk4_amplification_radius(const gear_params *p, double h)
{
    double Az[NZ * NZ];
    vibration_block(p, Az);
    return vibration_rk4_radius(Az, h);
}

#define GEAR_STABLE_TOL 1e-9

void gear_stability_figures(const gear_params *p, double *lambda_max,
                            double *h_max)
{
    double Az[NZ * NZ], lo = 0.0, hi;
    int i;
    vibration_block(p, Az);
    *lambda_max = spectral_radius6(Az);
    if (!(*lambda_max > 0.0)) {
        *h_max = HUGE_VAL; /* no vibration dynamics: any step is stable */
        return;
    }
    hi = 4.0 / *lambda_max;
    for (i = 0; i < 60 && vibration_rk4_radius(Az, hi) <= 1.0 + GEAR_STABLE_TOL;
         ++i) {
        lo = hi;
        hi *= 2.0;
    }
    for (i = 0; i < 32; ++i) { /* bracket / 2^32: h_max to ~1e-9 relative */
        const double mid = 0.5 * (lo + hi);
        if (vibration_rk4_radius(Az, mid) <= 1.0 + GEAR_STABLE_TOL) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    *h_max = lo;
}

double gear_fast_mode_damping(const gear_params *p, double lambda_max)
{
    /* Shift by sigma = |lambda|: the fastest pair moves to modulus
     * |lambda| sqrt(2 - 2 zeta), the slow modes to about sigma. Valid for
     * zeta <= 0.5; larger damping reads as 0.5. */
    double Az[NZ * NZ], rho, zeta;
    int i;
    if (!(lambda_max > 0.0)) {
        return 1.0;
    }
    vibration_block(p, Az);
    for (i = 0; i < NZ; ++i) {
        Az[i * NZ + i] += lambda_max;
    }
    rho = spectral_radius6(Az) / lambda_max;
    zeta = 1.0 - 0.5 * rho * rho;
    return zeta < 1e-9 ? 1e-9 : (zeta > 0.5 ? 0.5 : zeta);
}

double gear_auto_step(const gear_model *m, double output_dt)
{
    return gear_auto_step_span(m, output_dt, HUGE_VAL);
}

double gear_auto_step_span(const gear_model *m, double output_dt, double t_span)
{
    /* RK4's error in the fastest mode grows with the number of periods it
     * rings: N = min(1/zeta, |lambda| t_span). Past GEAR_AUTO_RING_REF
     * periods, shrink h |lambda| as N^(-1/4) to keep the error level. */
    const double ring = fmin(1.0 / m->zeta_fast, m->lambda_max * t_span);
    const double target =
        GEAR_AUTO_H_LAMBDA * (ring > GEAR_AUTO_RING_REF
                                  ? pow(GEAR_AUTO_RING_REF / ring, 0.25)
                                  : 1.0);
    double n = ceil(output_dt * m->lambda_max / target);
    if (!(n >= 1.0)) {
        n = 1.0;
    }
    if (output_dt / n > m->h_max) {
        n = ceil(output_dt / m->h_max); /* h |lambda| = 0.03 is far below */
    }
    return output_dt / n;
}

/* gear_modal.c - private to the core: the vibration block's step in modal
 * (block-diagonal) coordinates, for the tick runtime's table
 * (gear_discrete_internal.h). In double, once, at table time.
 *
 * Fm = F_zz - I (6 x 6) is balanced (exact powers of two), reduced to
 * Hessenberg form and its eigenvalues found by Francis's double-shift QR;
 * they are grouped in three quadratic factors q(x) = x^2 - t x + p (a
 * complex pair, or two real eigenvalues). The null space of q(Fm), found
 * by Gaussian elimination with complete pivoting, is the factor's
 * invariant plane; its orthonormal basis gives two columns of V and the
 * 2 x 2 block V_b^T Fm V_b. Then W = V^-1, G = W Gamma0, and each pair's
 * basis is scaled and turned in its plane (a rotation: cond 1) so that
 * Tin's gain on it is (1, 0). The result is refused (the caller keeps the
 * full 6 x 6 step) when the QR does not converge, a plane is not invariant
 * to round-off (a repeated eigenvalue whose planes mix: with kc = 0 and no
 * damping the zero eigenvalue is shared by two planes), V is singular or
 * badly conditioned, or Tin does not reach a pair. Cost on a Cortex-M4F
 * (soft double): about 0.8 M instructions (the exponential before it:
 * 0.9 M), its deepest stack 72 B above the exponential's. */
#include <math.h>

#include "gear/gear.h"
#include "gear_compensated.h"
#include "gear_discrete_internal.h"
#include "gear_linalg.h"
#include "gear_tick_internal.h"

#define N GEAR_NZ
#define LD GEAR_NZA /* row stride of E (and of F, W kept in it) */
#define QR_MAX_ITER 60
#define COND_MAX 1e4 /* ||V||_1 ||W||_1 in balanced coordinates */
/* F V_b - V_b B_b relative to ||F||_1: the plane's accuracy. Table 1:
 * 2.6e-16; over 1000 random parameter sets (inertias x 0.1..10, stiffnesses
 * x 0.01..100, dampings x 0.01..100 or 0, ticks 1e-5..1e-2 s) 94 % modal
 * and those within 6e-10 normalised of the full step over 500 ticks in
 * double (5e-12 for residuals below 1e-14); float: its own rounding. */
#define OFF_BLOCK_TOL 1e-12

/* One Householder reflector P = I - 2 v v^T / (v^T v) of length n that
 * maps x to (-sign(x0) |x|, 0, ...): v in v[0..n), returns v^T v / 2
 * (0: x is already zero). */
static GEAR_NOINLINE double householder(const double *x, double *v, int n)
{
    double s = 0.0, a;
    int i;
    for (i = 0; i < n; ++i) {
        s += x[i] * x[i];
        v[i] = x[i];
    }
    if (!(s > 0.0)) {
        return 0.0;
    }
    a = sqrt(s);
    if (x[0] < 0.0) {
        a = -a;
    }
    v[0] += a;
    return s + a * x[0];
}

/* H <- P H P for the reflector (v, beta2 = v^T v / 2) on indices k..k+n-1,
 * rows and columns restricted to the window lo..hi. */
static GEAR_NOINLINE void reflect(double *H, const double *v, double beta2,
                                  int n, int k, int lo, int hi)
{
    double ib;
    int i, j;
    if (!(beta2 > 0.0)) {
        return;
    }
    ib = 1.0 / beta2;
    for (j = lo; j <= hi; ++j) { /* rows k..k+n-1: P H */
        double s = 0.0;
        for (i = 0; i < n; ++i) {
            s += v[i] * H[(k + i) * N + j];
        }
        s *= ib;
        for (i = 0; i < n; ++i) {
            H[(k + i) * N + j] -= s * v[i];
        }
    }
    for (i = lo; i <= hi; ++i) { /* columns k..k+n-1: H P */
        double s = 0.0;
        for (j = 0; j < n; ++j) {
            s += H[i * N + k + j] * v[j];
        }
        s *= ib;
        for (j = 0; j < n; ++j) {
            H[i * N + k + j] -= s * v[j];
        }
    }
}

/* H to upper Hessenberg form by Householder similarity transforms. */
static GEAR_NOINLINE void hessenberg(double *H)
{
    double x[N] = {0.0}, v[N];
    int k, i;
    for (k = 0; k < N - 2; ++k) {
        const int n = N - k - 1;
        for (i = 0; i < n; ++i) {
            x[i] = H[(k + 1 + i) * N + k];
        }
        reflect(H, v, householder(x, v, n), n, k + 1, 0, N - 1);
        for (i = k + 2; i < N; ++i) {
            H[i * N + k] = 0.0;
        }
    }
}

/* One Francis double-shift step on the Hessenberg window lo..hi (at least
 * 3 x 3) with the shifts' sum s and product t. */
static GEAR_NOINLINE void francis_step(double *H, int lo, int hi, double s,
                                       double t)
{
    double x[3], v[3];
    int k;
    x[0] = H[lo * N + lo] * H[lo * N + lo] +
           H[lo * N + lo + 1] * H[(lo + 1) * N + lo] - s * H[lo * N + lo] + t;
    x[1] =
        H[(lo + 1) * N + lo] * (H[lo * N + lo] + H[(lo + 1) * N + lo + 1] - s);
    x[2] = H[(lo + 1) * N + lo] * H[(lo + 2) * N + lo + 1];
    for (k = lo; k <= hi - 2; ++k) {
        reflect(H, v, householder(x, v, 3), 3, k, lo, hi);
        if (k > lo) { /* the bulge's column is now (x, 0, 0) */
            H[(k + 1) * N + k - 1] = 0.0;
            H[(k + 2) * N + k - 1] = 0.0;
        }
        x[0] = H[(k + 1) * N + k];
        x[1] = H[(k + 2) * N + k];
        if (k + 3 <= hi) {
            x[2] = H[(k + 3) * N + k];
        }
    }
    /* the last 2 x 2 reflector (rows hi-1, hi) */
    reflect(H, v, householder(x, v, 2), 2, hi - 1, lo, hi);
    if (hi - 2 >= lo) {
        H[hi * N + hi - 2] = 0.0;
    }
}

/* Eigenvalues of the Hessenberg H as three quadratic factors x^2 - t x + p
 * (fs[f], fp[f]). 0, or -1 when the QR does not converge. */
static GEAR_NOINLINE int quadratic_factors(double *H, double *fs, double *fp)
{
    double real[N];
    int nreal = 0, nf = 0, hi = N - 1, iter = 0, i;
    while (hi >= 0) {
        int lo = hi;
        while (lo > 0) {
            const double sub = fabs(H[lo * N + lo - 1]);
            const double diag =
                fabs(H[(lo - 1) * N + lo - 1]) + fabs(H[lo * N + lo]);
            if (sub <= 1e-14 * diag || !(sub > 0.0)) {
                H[lo * N + lo - 1] = 0.0;
                break;
            }
            --lo;
        }
        if (lo == hi) {
            real[nreal++] = H[hi * N + hi];
            hi -= 1;
            iter = 0;
        } else if (lo == hi - 1) {
            const double a = H[lo * N + lo], b = H[lo * N + hi];
            const double c = H[hi * N + lo], d = H[hi * N + hi];
            fs[nf] = a + d;
            fp[nf] = a * d - b * c;
            ++nf;
            hi -= 2;
            iter = 0;
        } else {
            double s, t;
            if (++iter > QR_MAX_ITER) {
                return -1;
            }
            if (iter % 11 == 10) { /* exceptional shift */
                const double e =
                    fabs(H[hi * N + hi - 1]) + fabs(H[(hi - 1) * N + hi - 2]);
                s = 1.5 * e + 2.0 * H[hi * N + hi];
                t = e * e;
            } else {
                s = H[(hi - 1) * N + hi - 1] + H[hi * N + hi];
                t = H[(hi - 1) * N + hi - 1] * H[hi * N + hi] -
                    H[(hi - 1) * N + hi] * H[hi * N + hi - 1];
            }
            francis_step(H, lo, hi, s, t);
        }
    }
    for (i = 0; i + 1 < nreal; i += 2) {
        fs[nf] = real[i] + real[i + 1];
        fp[nf] = real[i] * real[i + 1];
        ++nf;
    }
    return nf == N / 2 ? 0 : -1;
}

/* Step k of Gaussian elimination with complete pivoting on Q: the largest
 * |Q[i][j]|, i, j >= k, to (k, k) (its column's index kept in perm), then
 * the rows below eliminated. Returns the pivot's magnitude. */
static GEAR_NOINLINE double eliminate(double *Q, int *perm, int k)
{
    int pr = k, pc = k, i, j, c;
    double piv = 0.0;
    for (i = k; i < N; ++i) {
        for (j = k; j < N; ++j) {
            if (fabs(Q[i * N + j]) > piv) {
                piv = fabs(Q[i * N + j]);
                pr = i;
                pc = j;
            }
        }
    }
    if (!(piv > 0.0)) {
        return 0.0;
    }
    for (j = 0; j < N; ++j) { /* rows k <-> pr */
        const double tmp = Q[k * N + j];
        Q[k * N + j] = Q[pr * N + j];
        Q[pr * N + j] = tmp;
    }
    for (i = 0; i < N; ++i) { /* columns k <-> pc */
        const double tmp = Q[i * N + k];
        Q[i * N + k] = Q[i * N + pc];
        Q[i * N + pc] = tmp;
    }
    c = perm[k];
    perm[k] = perm[pc];
    perm[pc] = c;
    for (i = k + 1; i < N; ++i) {
        const double f = Q[i * N + k] / Q[k * N + k];
        for (j = k; j < N; ++j) {
            Q[i * N + j] -= f * Q[k * N + j];
        }
    }
    return piv;
}

/* V's columns col, col + 1 <- x[0], x[1] made orthonormal (Gram-Schmidt,
 * twice for the second). 0, or -1 when they are dependent. */
static GEAR_NOINLINE int orthonormal_pair(double x[2][N], double *V, int col)
{
    int c, k, pass;
    for (c = 0; c < 2; ++c) {
        double nrm = 0.0;
        for (pass = 0; pass < (c == 0 ? 0 : 2); ++pass) {
            double d = 0.0;
            for (k = 0; k < N; ++k) {
                d += x[0][k] * x[1][k];
            }
            for (k = 0; k < N; ++k) {
                x[1][k] -= d * x[0][k];
            }
        }
        for (k = 0; k < N; ++k) {
            nrm += x[c][k] * x[c][k];
        }
        if (!(nrm > 0.0)) {
            return -1;
        }
        nrm = 1.0 / sqrt(nrm);
        for (k = 0; k < N; ++k) {
            x[c][k] *= nrm;
            V[k * N + col + c] = x[c][k];
        }
    }
    return 0;
}

/* The 2-dimensional null space of Q (N x N, destroyed) by Gaussian
 * elimination with complete pivoting: two columns of V from column col,
 * orthonormal. 0, or -1 when Q's rank is not N - 2. */
static GEAR_NOINLINE int null_plane(double *Q, double *V, int col)
{
    int perm[N], k, j, c;
    double x[2][N], big = 0.0;
    for (k = 0; k < N; ++k) {
        perm[k] = k;
    }
    for (k = 0; k < N - 2; ++k) {
        const double piv = eliminate(Q, perm, k);
        if (k == 0) {
            big = piv;
        }
        if (!(piv > 1e-9 * big) || !(big > 0.0)) {
            return -1; /* rank below N - 2 */
        }
    }
    for (c = 0; c < 2; ++c) { /* free unknowns N-2, N-1 in pivot order */
        double y[N];
        y[N - 2] = c == 0 ? 1.0 : 0.0;
        y[N - 1] = c == 0 ? 0.0 : 1.0;
        for (k = N - 3; k >= 0; --k) {
            double s = 0.0;
            for (j = k + 1; j < N; ++j) {
                s += Q[k * N + j] * y[j];
            }
            y[k] = -s / Q[k * N + k];
        }
        for (k = 0; k < N; ++k) {
            x[c][perm[k]] = y[k];
        }
    }
    return orthonormal_pair(x, V, col);
}

/* W = V^-1 by Gauss-Jordan with partial pivoting (W with row stride LD;
 * T: work, N x N). 0, or -1 when V is singular. */
static GEAR_NOINLINE int invert(const double *V, double *W, double *T)
{
    int i, j, k;
    for (i = 0; i < N; ++i) {
        for (j = 0; j < N; ++j) {
            T[i * N + j] = V[i * N + j];
            W[i * LD + j] = i == j ? 1.0 : 0.0;
        }
    }
    for (k = 0; k < N; ++k) {
        int p = k;
        double f;
        for (i = k + 1; i < N; ++i) {
            if (fabs(T[i * N + k]) > fabs(T[p * N + k])) {
                p = i;
            }
        }
        if (!(fabs(T[p * N + k]) > 1e-300)) {
            return -1;
        }
        for (j = 0; j < N; ++j) {
            double tmp = T[k * N + j];
            T[k * N + j] = T[p * N + j];
            T[p * N + j] = tmp;
            tmp = W[k * LD + j];
            W[k * LD + j] = W[p * LD + j];
            W[p * LD + j] = tmp;
        }
        f = 1.0 / T[k * N + k];
        for (j = 0; j < N; ++j) {
            T[k * N + j] *= f; /* (columns before k are zero on row k) */
            W[k * LD + j] *= f;
        }
        for (i = 0; i < N; ++i) {
            if (i != k) {
                const double g = T[i * N + k];
                for (j = k; j < N; ++j) {
                    T[i * N + j] -= g * T[k * N + j];
                }
                for (j = 0; j < N; ++j) {
                    W[i * LD + j] -= g * W[k * LD + j];
                }
            }
        }
    }
    return 0;
}

/* H = F X (F with row stride LD, X and H N x N). */
static GEAR_NOINLINE void mul_f(const double *F, const double *X, double *H)
{
    int i, j, k;
    for (i = 0; i < N; ++i) {
        for (j = 0; j < N; ++j) {
            double s = 0.0;
            for (k = 0; k < N; ++k) {
                s += F[i * LD + k] * X[k * N + j];
            }
            H[i * N + j] = s;
        }
    }
}

/* The blocks B_b = V_b^T F V_b of F's invariant planes (V_b: V's columns
 * 2b, 2b + 1, orthonormal) into Bd (3 x 4). 0, or -1 when a plane is not
 * invariant to round-off (F V_b - V_b B_b). H: work (F V). */
static GEAR_NOINLINE int blocks(const double *F, const double *V, double *H,
                                double (*Bd)[4])
{
    double worst = 0.0;
    int b, i, j, k;
    mul_f(F, V, H);
    for (b = 0; b < N / 2; ++b) {
        double *const Bb = Bd[b];
        for (i = 0; i < 2; ++i) {
            for (j = 0; j < 2; ++j) {
                double s = 0.0;
                for (k = 0; k < N; ++k) {
                    s += V[k * N + 2 * b + i] * H[k * N + 2 * b + j];
                }
                Bb[2 * i + j] = s;
            }
        }
        for (k = 0; k < N; ++k) {
            for (j = 0; j < 2; ++j) {
                const double r =
                    H[k * N + 2 * b + j] - (V[k * N + 2 * b] * Bb[j] +
                                            V[k * N + 2 * b + 1] * Bb[2 + j]);
                worst = fabs(r) > worst ? fabs(r) : worst;
            }
        }
    }
    return worst <= OFF_BLOCK_TOL * gear_norm1(F, N, N, LD) ? 0 : -1;
}

/* The planes of F's three quadratic factors as V's orthonormal column
 * pairs and their blocks (F balanced, kept; H: work). 0 or -1. */
static GEAR_NOINLINE int planes(const double *F, double *V, double *H,
                                double (*Bd)[4])
{
    double t[N / 2], p[N / 2];
    int i, j, f;
    for (i = 0; i < N; ++i) {
        for (j = 0; j < N; ++j) {
            H[i * N + j] = F[i * LD + j];
        }
    }
    hessenberg(H);
    if (quadratic_factors(H, t, p) != 0) {
        return -1;
    }
    for (f = 0; f < N / 2; ++f) {
        /* H <- q(F) = F^2 - t F + p I (F^2 again each time: a matrix less
         * on the stack) */
        for (i = 0; i < N; ++i) {
            for (j = 0; j < N; ++j) {
                double s = 0.0;
                int k;
                for (k = 0; k < N; ++k) {
                    s += F[i * LD + k] * F[k * LD + j];
                }
                H[i * N + j] =
                    (s - t[f] * F[i * LD + j]) + (i == j ? p[f] : 0.0);
            }
        }
        if (null_plane(H, V, 2 * f) != 0) {
            return -1;
        }
    }
    return blocks(F, V, H, Bd);
}

/* Pair b's basis scaled and turned in its plane (T = [a -b; b a], a
 * rotation times |g|: cond 1) so that Tin's gain on it, g = (a, b), becomes
 * (1, 0): then Tin enters the tick as one addition. V <- V T, W <- T^-1 W,
 * B <- T^-1 B T, G <- T^-1 G on the pair (model coordinates, G = W G0 in
 * G[c][j]). 0, or -1 when Tin does not reach the pair (g = 0). */
static GEAR_NOINLINE int unit_tin(double *V, double *W, double (*Bd)[4],
                                  double *G, int b)
{
    const int p = 2 * b, q = 2 * b + 1;
    const double a = G[p], s = G[q], n2 = a * a + s * s;
    double *const B = Bd[b], t[4];
    int i;
    if (!(n2 > 1e-60) || !(n2 < 1e60)) {
        return -1;
    }
    for (i = 0; i < N; ++i) {
        const double v0 = V[i * N + p], v1 = V[i * N + q];
        const double w0 = W[p * LD + i], w1 = W[q * LD + i];
        V[i * N + p] = a * v0 + s * v1;
        V[i * N + q] = a * v1 - s * v0;
        W[p * LD + i] = (a * w0 + s * w1) / n2;
        W[q * LD + i] = (a * w1 - s * w0) / n2;
    }
    for (i = 0; i < GEAR_NU; ++i) {
        const double g0 = G[i * N + p], g1 = G[i * N + q];
        G[i * N + p] = (a * g0 + s * g1) / n2;
        G[i * N + q] = (a * g1 - s * g0) / n2;
    }
    G[p] = 1.0; /* (exactly) */
    G[q] = 0.0;
    /* t = B T, then B = T^-1 t */
    t[0] = B[0] * a + B[1] * s;
    t[1] = B[1] * a - B[0] * s;
    t[2] = B[2] * a + B[3] * s;
    t[3] = B[3] * a - B[2] * s;
    B[0] = (a * t[0] + s * t[2]) / n2;
    B[1] = (a * t[1] + s * t[3]) / n2;
    B[2] = (a * t[2] - s * t[0]) / n2;
    B[3] = (a * t[3] - s * t[1]) / n2;
    return 0;
}

int gear_modal_compute(double *E, const double k[3], double h,
                       gear_tick_modal *mo)
{
    /* E = [F - I, G0] (6 x 9): balanced in place as the top of the 9 x 9
     * [F - I, G0; 0, 0] (the inputs' columns keep their scale); F's
     * columns then hold W. */
    double V[N * N], H[N * N], d[GEAR_NZA], Bd[N / 2][4];
    double *const F = E, *const W = E, *const G = H; /* G[c N + j] */
    int i, j, c;
    gear_zero_bytes(mo, sizeof *mo);
    gear_balance(E, d, GEAR_NZA, N); /* F <- D^-1 F D, G0 <- D^-1 G0 */
    if (planes(F, V, H, Bd) != 0 || invert(V, W, H) != 0 ||
        !(gear_norm1(V, N, N, N) * gear_norm1(W, N, N, LD) <= COND_MAX)) {
        return -1;
    }
    for (j = 0; j < N; ++j) {
        for (c = 0; c < GEAR_NU; ++c) { /* G = W G0 (both balanced) */
            double s = 0.0;
            for (i = 0; i < N; ++i) {
                s += W[j * LD + i] * E[i * LD + N + c];
            }
            G[c * N + j] = s;
        }
    }
    for (j = 0; j < N; ++j) { /* model coordinates: V <- D V, W <- W D^-1 */
        for (i = 0; i < N; ++i) {
            V[i * N + j] *= d[i];
            W[j * LD + i] /= d[i];
        }
    }
    for (j = 0; j < N / 2; ++j) {
        if (unit_tin(V, W, Bd, G, j) != 0) {
            return -1;
        }
    }
    for (j = 0; j < N; ++j) {
        /* m_j (pair b = j / 2, row r = j % 2) in the state's slot of s_b
         * (r = 0) or v_b (r = 1): V's columns and W's rows in slot order */
        const int b = j / 2, r = j % 2, slot = b + 3 * r, row = 2 * r;
        gear_tick_pair *const pr = &mo->p[b];
        double ks = 0.0, kv = 0.0;
        for (i = 0; i < N; ++i) {
            mo->V[i][slot] = (gear_real)V[i * N + j];
            mo->W[slot][i] = (gear_real)W[j * LD + i];
        }
        pr->g[row] = (gear_real)G[N + j];         /* Tout */
        pr->g[row + 1] = (gear_real)G[2 * N + j]; /* the constant */
        for (i = 0; i < 3; ++i) {
            ks += k[i] * V[i * N + j];
            kv += k[i] * V[(i + 3) * N + j];
        }
        pr->ks[r] = (gear_real)ks;
        pr->kv[r] = (gear_real)kv;
        pr->hkv[r] = (gear_real)(-h * kv);
    }
    for (j = 0; j < N / 2; ++j) {
        for (i = 0; i < 4; ++i) {
            mo->p[j].b[i] = (gear_real)Bd[j][i];
        }
    }
    mo->on = 1u;
    return 0;
}

/* gear_state.c - initial conditions and the absolute angles and rates. */
#include <math.h>

#include "gear/gear.h"
#include "gear_compensated.h"

#define TWO_PI 6.283185307179586476925286766559

/* Deflections of the steady state under constant torques: uniform
 * acceleration alpha of the rigid chain (zero relative rates), from
 * eqs. (1), (2) and (4) with all relative accelerations zero. */
int gear_steady_deflections(const gear_params *p, double tin, double tout,
                            double *s1, double *d, double *s2)
{
    const double alpha = gear_rigid_accel(p, tin, tout);
    const double alpha_gear = alpha * p->rp / p->rg;
    if (!(p->kc > 0.0 && p->kmb > 0.0)) {
        return GEAR_ERR_NO_STEADY;
    }
    *s1 = (tin - p->Im * alpha) / p->kc;
    *s2 = (p->IL * alpha_gear + tout) / p->kc;
    *d = (p->kc * *s1 - p->Ip * alpha - p->fc * p->rp) / (p->rp * p->kmb);
    return GEAR_OK;
}

void gear_split_double(double v, gear_real *hi, gear_real *lo)
{
    /* The volatile keeps the rounded hi from being folded away: GCC 12's
     * SLP vectorizer was seen to turn (float)(v - (double)(float)v) into 0. */
    volatile gear_real rounded = (gear_real)v;
    *hi = rounded;
    *lo = (gear_real)(v - (double)*hi);
}

#if GEAR_REAL_IS_FLOAT
#define R_INV_TWO_PI GEAR_R(0.159154943)
#else
#define R_INV_TWO_PI GEAR_R(0.15915494309189535)
#endif

/* k (whole, |k| <= 2^62) as int64_t. In float in two 31-bit halves with
 * hardware conversions: a direct float -> int64 conversion is a libgcc
 * routine that works in software double (__aeabi_f2lz). */
static int64_t real_to_i64(gear_real k)
{
#if GEAR_REAL_IS_FLOAT
    const gear_real two31 = GEAR_R(2147483648.0);
    /* k / 2^31 and its truncation are exact (a power of two; a float's
     * integer part has at most 24 significant bits), so is the rest */
    const int32_t hi = (int32_t)(k * GEAR_R(4.656612873077392578125e-10));
    const gear_real rest = k - (gear_real)hi * two31;
    return (int64_t)hi * 2147483648 + (int64_t)(int32_t)rest;
#else
    return (int64_t)k;
#endif
}

/* floor(k) for |k| <= 2^62, exactly, without libm: below 2^23 (double:
 * 2^52) truncated through an integer and one down for negatives; beyond,
 * k is whole already. */
static gear_real floor_real(gear_real k)
{
#if GEAR_REAL_IS_FLOAT
    if (GEAR_FABS(k) < GEAR_R(8388608.0)) {
        const gear_real t = (gear_real)(int32_t)k;
#else
    if (GEAR_FABS(k) < 4503599627370496.0) {
        const gear_real t = (gear_real)(int64_t)k;
#endif
        return t > k ? t - GEAR_R(1.0) : t;
    }
    return k;
}

void gear_wrap_angle_far(gear_state *s)
{
    int pass;
    /* (x and th1_lo stay finite below: |k| <= 2^62) */
    if (gear_real_finite(s->x[GEAR_X_TH1]) && gear_real_finite(s->th1_lo)) {
        /* k = floor(x / 2 pi) is exact to a revolution or two for moderate
         * x and to x's own ulp beyond: two passes and one correction
         * suffice (four passes, then x must be in range) */
        for (pass = 0;; ++pass) {
            const gear_real x = s->x[GEAR_X_TH1];
            gear_real k, p, e, sum, err;
            int64_t dk;
            if (gear_angle_in_range(x)) {
                return;
            }
            k = x * R_INV_TWO_PI;
            if (pass == 4 || !(GEAR_FABS(k) <= (gear_real)GEAR_REV_MAX)) {
                break;
            }
            /* at least one revolution off: a floor of 0 (x just past
             * 2 pi, or k of a tiny negative x rounded to -0) is one */
            k = floor_real(k);
            if (!(k < GEAR_R(0.0)) && !(k > GEAR_R(0.0))) {
                /* (+-1 from x's sign without a constant per branch) */
                k = GEAR_R(1.0) - (gear_real)(2 * (x < GEAR_R(0.0)));
            }
            dk = real_to_i64(k);
            /* |rev|, |dk| <= 2^62: the sum as uint64_t, in range when
             * |rev + dk| <= 2^62 */
            if ((uint64_t)s->rev + (uint64_t)dk + (uint64_t)GEAR_REV_MAX >
                2u * (uint64_t)GEAR_REV_MAX) {
                break;
            }
            /* x - k 2 pi: k HI exactly as p + e, x - p exactly (two-sum) */
            gear_two_prod(k, GEAR_TWO_PI_HI, &p, &e);
            gear_two_sum(x, -p, &sum, &err);
            gear_two_sum(sum, ((s->th1_lo + err) - e) - k * GEAR_TWO_PI_LO,
                         &s->x[GEAR_X_TH1], &s->th1_lo);
            s->rev += dk;
        }
    }
    /* the state past the count's range, or not finite: NaN, so that the
     * caller's gear_state_finite() stops the run (never a wrapped count) */
    s->x[GEAR_X_TH1] = (gear_real)NAN;
    s->th1_lo = (gear_real)NAN;
}

static void split_angle(double theta, gear_state *s)
{
    const double rev = floor(theta / TWO_PI);
    s->rev = (int64_t)rev;
    gear_split_double(theta - rev * TWO_PI, &s->x[GEAR_X_TH1], &s->th1_lo);
}

int gear_state_init(gear_state *self, const gear_model *m, gear_start start,
                    double omega0, double theta0, gear_time t0)
{
    double s1 = 0.0, d = 0.0, s2 = 0.0;
    int i;
    if (self == NULL || m == NULL) {
        return GEAR_ERR_NULL;
    }
    if (!isfinite(omega0) || !isfinite(theta0) || !isfinite(t0)) {
        return GEAR_ERR_NONFINITE;
    }
    if (!(fabs(theta0) <= (double)GEAR_REV_MAX * TWO_PI)) {
        return GEAR_ERR_RANGE;
    }
    if (start == GEAR_START_STEADY) {
        gear_real tin, tout;
        int err;
        gear_model_torques(m, t0, t0, &tin, &tout);
        err = gear_steady_deflections(m->p, (double)tin, (double)tout, &s1, &d,
                                      &s2);
        if (err != GEAR_OK) {
            return err;
        }
    } else if (start != GEAR_START_REST) {
        return GEAR_ERR_RANGE;
    }
    for (i = 0; i < GEAR_NX; ++i) {
        self->x[i] = GEAR_R(0.0);
    }
    split_angle(theta0, self);
    self->x[GEAR_X_S1] = (gear_real)s1;
    if (start == GEAR_START_STEADY && m->mesh.on) {
        /* the same total contact force through the nonlinear mesh */
        /* (gear_mesh_static_deflection, the hook set_mesh installed) */
        d = m->mesh_static_deflection(m, self->x, m->p->kmb * d + m->p->fc);
    }
    self->x[GEAR_X_D] = (gear_real)d;
    self->x[GEAR_X_S2] = (gear_real)s2;
    gear_split_double(omega0, &self->x[GEAR_X_W1], &self->w1_lo);
#if GEAR_NQ > 0
    for (i = 0; i < GEAR_NQ; ++i) {
        self->q[i] = GEAR_R(0.0);
    }
#endif
    return GEAR_OK;
}

void gear_state_absolute(const gear_state *self, const gear_model *m,
                         double theta[4], double omega[4])
{
    const gear_real *x = self->x;
    if (theta != NULL) {
        theta[0] = (double)self->rev * TWO_PI + (double)x[GEAR_X_TH1] +
                   (double)self->th1_lo;
        theta[1] = theta[0] - (double)x[GEAR_X_S1];
        theta[2] = m->rp_over_rg * theta[1] - (double)x[GEAR_X_D] * m->inv_rg;
        theta[3] = theta[2] - (double)x[GEAR_X_S2];
    }
    if (omega != NULL) {
        omega[0] = (double)x[GEAR_X_W1] + (double)self->w1_lo;
        omega[1] = omega[0] - (double)x[GEAR_X_V1];
        omega[2] = m->rp_over_rg * omega[1] - (double)x[GEAR_X_VD] * m->inv_rg;
        omega[3] = omega[2] - (double)x[GEAR_X_V2];
    }
}

int gear_state_finite(const gear_state *self)
{
    int i;
    for (i = 0; i < GEAR_NX; ++i) {
        if (!isfinite(self->x[i])) {
            return 0;
        }
    }
    return isfinite(self->th1_lo) && isfinite(self->w1_lo);
}

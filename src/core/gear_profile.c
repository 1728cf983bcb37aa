/* gear_profile.c - torque profiles: constant, piecewise linear, sine. */
#include <math.h>

#include "gear/gear.h"

#define GEAR_TWO_PI 6.283185307179586476925286766559

void gear_profile_const(gear_profile *p, gear_real value)
{
    p->kind = GEAR_PROFILE_CONST;
    p->value = value;
    p->t = NULL;
    p->v = NULL;
    p->slope = NULL;
    p->n = 0;
    p->offset = p->amp = p->freq_hz = p->phase_rad = GEAR_R(0.0);
}

void gear_profile_pwl(gear_profile *p, const gear_time *t, const gear_real *v,
                      gear_real *slope, size_t n)
{
    size_t i;
    gear_profile_const(p, GEAR_R(0.0));
    p->kind = GEAR_PROFILE_PWL;
    p->t = t;
    p->v = v;
    p->slope = slope;
    p->n = n;
    if (t == NULL || v == NULL || slope == NULL) {
        return; /* gear_profile_validate reports it */
    }
    for (i = 0; i + 1 < n; ++i) {
        const gear_time dt = t[i + 1] - t[i];
        slope[i] = dt > 0 ? (gear_real)((gear_time)(v[i + 1] - v[i]) / dt)
                          : GEAR_R(0.0);
    }
    if (n > 0) {
        slope[n - 1] = GEAR_R(0.0);
    }
}

void gear_profile_sine(gear_profile *p, gear_real offset, gear_real amp,
                       gear_real freq_hz, gear_real phase_rad)
{
    gear_profile_const(p, GEAR_R(0.0));
    p->kind = GEAR_PROFILE_SINE;
    p->offset = offset;
    p->amp = amp;
    p->freq_hz = freq_hz;
    p->phase_rad = phase_rad;
}

static int validate_pwl(const gear_profile *p)
{
    size_t i;
    if (p->t == NULL || p->v == NULL || p->slope == NULL) {
        return GEAR_ERR_NULL;
    }
    if (p->n == 0) {
        return GEAR_ERR_PROFILE;
    }
    for (i = 0; i < p->n; ++i) {
        if (!isfinite(p->t[i]) || !isfinite(p->v[i])) {
            return GEAR_ERR_NONFINITE;
        }
        if (i > 0 && p->t[i] < p->t[i - 1]) {
            return GEAR_ERR_PROFILE;
        }
    }
    return GEAR_OK;
}

int gear_profile_validate(const gear_profile *p)
{
    if (p == NULL) {
        return GEAR_ERR_NULL;
    }
    switch (p->kind) {
    case GEAR_PROFILE_CONST:
        return isfinite(p->value) ? GEAR_OK : GEAR_ERR_NONFINITE;
    case GEAR_PROFILE_PWL: return validate_pwl(p);
    case GEAR_PROFILE_SINE:
        if (!isfinite(p->offset) || !isfinite(p->amp) ||
            !isfinite(p->freq_hz) || !isfinite(p->phase_rad)) {
            return GEAR_ERR_NONFINITE;
        }
        return p->freq_hz >= GEAR_R(0.0) ? GEAR_OK : GEAR_ERR_PROFILE;
    default: return GEAR_ERR_PROFILE;
    }
}

/* Largest index i with t[i] <= t (0 when t is before the first point). */
static size_t pwl_piece(const gear_profile *p, gear_time t)
{
    size_t lo = 0, hi = p->n;
    while (hi - lo > 1) {
        const size_t mid = lo + (hi - lo) / 2;
        if (p->t[mid] <= t) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

static gear_real eval_pwl(const gear_profile *p, gear_time t, gear_time t_seg)
{
    const size_t i = pwl_piece(p, t_seg);
    if (t_seg < p->t[0] || i + 1 >= p->n) {
        return t_seg < p->t[0] ? p->v[0] : p->v[p->n - 1];
    }
    /* t[i] <= t_seg < t[i+1]: the piece has positive length. */
    return p->v[i] + p->slope[i] * (gear_real)(t - p->t[i]);
}

gear_real gear_profile_eval(const gear_profile *p, gear_time t, gear_time t_seg)
{
    switch (p->kind) {
    case GEAR_PROFILE_PWL: return eval_pwl(p, t, t_seg);
    case GEAR_PROFILE_SINE: {
        const double arg =
            GEAR_TWO_PI * (double)p->freq_hz * (double)t + (double)p->phase_rad;
        return p->offset + p->amp * (gear_real)sin(arg);
    }
    case GEAR_PROFILE_CONST:
    default: return p->value;
    }
}

int gear_profile_next_corner(const gear_profile *p, gear_time t,
                             gear_time *t_next)
{
    size_t i;
    if (p->kind != GEAR_PROFILE_PWL || p->n == 0) {
        return 0;
    }
    if (t < p->t[0]) {
        *t_next = p->t[0];
        return 1;
    }
    i = pwl_piece(p, t);
    if (i + 1 >= p->n) {
        return 0;
    }
    *t_next = p->t[i + 1];
    return 1;
}

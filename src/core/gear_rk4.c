/* gear_rk4.c - fixed-step classic RK4 on the relative state, with the
 * input-shaft angle and rate carried in compensated (double-length) form. */
#include "gear/gear.h"
#include "gear_compensated.h"

static const gear_real SIXTH = GEAR_R(0.16666666666666666667);

/* theta1 += inc_hi + inc_lo, kept as rev 2pi + x[0] + th1_lo. */
static void add_angle(gear_state *s, gear_real inc_hi, gear_real inc_lo)
{
    gear_real sum, err;
    gear_two_sum(s->x[GEAR_X_TH1], inc_hi, &sum, &err);
    gear_fast_two_sum(sum, s->th1_lo + err + inc_lo, &s->x[GEAR_X_TH1],
                      &s->th1_lo);
    while (s->x[GEAR_X_TH1] >= GEAR_TWO_PI_HI) {
        gear_two_sum(s->x[GEAR_X_TH1], -GEAR_TWO_PI_HI, &sum, &err);
        gear_fast_two_sum(sum, s->th1_lo + err - GEAR_TWO_PI_LO,
                          &s->x[GEAR_X_TH1], &s->th1_lo);
        ++s->rev;
    }
    while (s->x[GEAR_X_TH1] < GEAR_R(0.0)) {
        gear_two_sum(s->x[GEAR_X_TH1], GEAR_TWO_PI_HI, &sum, &err);
        gear_fast_two_sum(sum, s->th1_lo + err + GEAR_TWO_PI_LO,
                          &s->x[GEAR_X_TH1], &s->th1_lo);
        --s->rev;
    }
}

/* w1 += inc, kept as x[4] + w1_lo. */
static void add_rate(gear_state *s, gear_real inc)
{
    gear_real sum, err;
    gear_two_sum(s->x[GEAR_X_W1], inc, &sum, &err);
    gear_fast_two_sum(sum, s->w1_lo + err, &s->x[GEAR_X_W1], &s->w1_lo);
}

static void stage_point(const gear_real *x, const gear_real *k, gear_real c,
                        gear_real *y)
{
    int i;
    for (i = 0; i < GEAR_NX; ++i) {
        y[i] = x[i] + c * k[i];
    }
}

void gear_rk4_advance(gear_state *s, const gear_model *m, gear_time t,
                      gear_real h, gear_real h_lo)
{
    const gear_real hh = GEAR_R(0.5) * h;
    const gear_time t_mid = t + (gear_time)hh;
    const gear_real w1 = s->x[GEAR_X_W1];
    gear_real k1[GEAR_NX], k2[GEAR_NX], k3[GEAR_NX], k4[GEAR_NX], y[GEAR_NX];
    gear_real tin, tout, p, e;
    int i;

    gear_model_torques(m, t, t_mid, &tin, &tout);
    gear_model_deriv(m, s->x, tin, tout, k1);
    gear_model_torques(m, t_mid, t_mid, &tin, &tout);
    stage_point(s->x, k1, hh, y);
    gear_model_deriv(m, y, tin, tout, k2);
    stage_point(s->x, k2, hh, y);
    gear_model_deriv(m, y, tin, tout, k3);
    gear_model_torques(m, t + (gear_time)h, t_mid, &tin, &tout);
    stage_point(s->x, k3, h, y);
    gear_model_deriv(m, y, tin, tout, k4);

    for (i = GEAR_X_S1; i < GEAR_NX; ++i) {
        if (i != GEAR_X_W1) {
            s->x[i] += h * SIXTH *
                       (k1[i] + GEAR_R(2.0) * (k2[i] + k3[i]) + k4[i]);
        }
    }
    /* theta1 += h w1 + h^2/6 (a1' + a1'' + a1''') with w1 = x[4] + w1_lo:
     * the stage rates of theta1 are w1 plus the RK4 stage increments. */
    gear_two_prod(h, w1, &p, &e);
    add_angle(s, p,
              e + h * s->w1_lo + h_lo * w1 +
                  h * h * SIXTH * (k1[GEAR_X_W1] + k2[GEAR_X_W1] + k3[GEAR_X_W1]));
    add_rate(s, h * SIXTH *
                    (k1[GEAR_X_W1] + GEAR_R(2.0) * (k2[GEAR_X_W1] + k3[GEAR_X_W1]) +
                     k4[GEAR_X_W1]));
}

/* Earliest corner of either profile strictly after t, or -1. */
static gear_time next_corner(const gear_model *m, gear_time t)
{
    gear_time a, b;
    const int ha = gear_profile_next_corner(&m->tin, t, &a);
    const int hb = gear_profile_next_corner(&m->tout, t, &b);
    if (ha && hb) {
        return a < b ? a : b;
    }
    return ha ? a : (hb ? b : (gear_time)-1);
}

int gear_rk4_init(gear_rk4 *self, const gear_model *m, const gear_state *s0,
                  double h, gear_time t0)
{
    if (self == NULL || m == NULL || s0 == NULL) {
        return GEAR_ERR_NULL;
    }
    if (!(h > 0.0) || !(h < 1e300)) {
        return GEAR_ERR_STEP;
    }
    if (h > m->h_max) {
        return GEAR_ERR_UNSTABLE_STEP;
    }
    self->model = m;
    self->s = *s0;
    self->n = 0;
    self->t0 = t0;
    self->h = h;
    gear_split_double(h, &self->h_r, &self->h_lo);
    self->next_corner = next_corner(m, t0);
    return GEAR_OK;
}

gear_time gear_rk4_time(const gear_rk4 *self)
{
    return self->t0 + (gear_time)self->n * (gear_time)self->h;
}

void gear_rk4_inputs_changed(gear_rk4 *self)
{
    self->next_corner = next_corner(self->model, gear_rk4_time(self));
}

void gear_rk4_step(gear_rk4 *self)
{
    const gear_model *m = self->model;
    gear_time t = gear_rk4_time(self);
    const gear_time t_end =
        self->t0 + (gear_time)(self->n + 1u) * (gear_time)self->h;
    if (self->next_corner > t && self->next_corner < t_end) {
        /* Split at each corner inside the step so no stage straddles one. */
        while (self->next_corner > t && self->next_corner < t_end) {
            const gear_time c = self->next_corner;
            gear_rk4_advance(&self->s, m, t, (gear_real)(c - t), GEAR_R(0.0));
            t = c;
            self->next_corner = next_corner(m, c);
        }
        gear_rk4_advance(&self->s, m, t, (gear_real)(t_end - t), GEAR_R(0.0));
    } else {
        gear_rk4_advance(&self->s, m, t, self->h_r, self->h_lo);
    }
    ++self->n;
    if (self->next_corner >= (gear_time)0 && self->next_corner <= t_end) {
        self->next_corner = next_corner(m, t_end);
    }
}

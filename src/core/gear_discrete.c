/* gear_discrete.c - the linear model's step as matrices: the RK4 propagator
 * and the exact (zero/first-order hold) discretisation, computed once in
 * double; the stepper that applies them (gear_discrete.h). No malloc, no
 * stdio; the step does no division. */
#include <math.h>

#include "gear/gear.h"
#include "gear/gear_discrete.h"
#include "gear_linalg.h"
#include "gear_corner_split.h"
#include "gear_discrete_internal.h"
#include "gear_exact_step.h"

/* Augmented system: x (8), then the input coefficients of
 * u(t + sigma h) = a + b sigma + c sigma^2, each 3 wide. */
#define NA (GEAR_NX + 3 * GEAR_NU)

/* The vibration block z in gear_x_index order. */
static const int ZI[GEAR_NZ] = {GEAR_X_S1, GEAR_X_D,  GEAR_X_S2,
                                GEAR_X_V1, GEAR_X_VD, GEAR_X_V2};

/* Row order of the step coefficients: GEAR_Q_* of gear_exact_step.h. */
enum {
    Q_S1 = GEAR_Q_S1,
    Q_D = GEAR_Q_D,
    Q_V1 = GEAR_Q_V1,
    Q_VD = GEAR_Q_VD,
    Q_S2 = GEAR_Q_S2,
    Q_V2 = GEAR_Q_V2,
    Q_TH1 = GEAR_Q_TH1,
    Q_W1 = GEAR_Q_W1
};
static const int RO[GEAR_NX] = {GEAR_X_S1, GEAR_X_D,  GEAR_X_V1,  GEAR_X_VD,
                                GEAR_X_S2, GEAR_X_V2, GEAR_X_TH1, GEAR_X_W1};

int gear_model_is_linear(const gear_model *m)
{
    return !m->mesh.on; /* the nonlinear mesh (gear_mesh.c) is not */
}

static void compute_exact(gear_discrete_matrices *o, const gear_params *p,
                          double A[][GEAR_NX], double B[][GEAR_NU], double h)
{
    double M[NA * NA], T[NA * NA], U[NA * NA], d[NA];
    double E[GEAR_NZ * GEAR_NZA];
    int i, j;
    gear_zero(M, NA * NA);
    for (i = 0; i < GEAR_NX; ++i) {
        for (j = 0; j < GEAR_NX; ++j) {
            M[i * NA + j] = h * A[i][j];
        }
        for (j = 0; j < GEAR_NU; ++j) {
            M[i * NA + GEAR_NX + j] = h * B[i][j];
        }
    }
    /* In sigma = tau / h: a' = b, b' = 2 c, c' = 0. */
    for (j = 0; j < GEAR_NU; ++j) {
        M[(GEAR_NX + j) * NA + GEAR_NX + GEAR_NU + j] = 1.0;
        M[(GEAR_NX + GEAR_NU + j) * NA + GEAR_NX + 2 * GEAR_NU + j] = 2.0;
    }
    gear_expm_minus_identity(M, NA, NA, T, U, d);
    for (i = 0; i < GEAR_NX; ++i) {
        for (j = 0; j < GEAR_NX; ++j) {
            o->Fm[i][j] = M[i * NA + j];
        }
        for (j = 0; j < GEAR_NU; ++j) {
            /* Responses to a, b, c: Gamma0, Gamma1, Q2. With a = u0,
             * b = Delta - 2 delta2, c = 2 delta2: G2 = 2 Q2 - 2 Gamma1. */
            const double g1 = M[i * NA + GEAR_NX + GEAR_NU + j];
            const double q2 = M[i * NA + GEAR_NX + 2 * GEAR_NU + j];
            o->G0[i][j] = M[i * NA + GEAR_NX + j];
            o->G1[i][j] = g1;
            o->G2[i][j] = 2.0 * q2 - 2.0 * g1;
        }
    }
    /* The vibration block and its held-input response as the tick runtime
     * computes them (gear_tick_table_compute: the 9 x 9 system alone), so
     * that both steppers take the same steps. */
    if (gear_discrete_exact_z(p, h, E) == GEAR_OK) {
        for (i = 0; i < GEAR_NZ; ++i) {
            for (j = 0; j < GEAR_NZ; ++j) {
                o->Fm[ZI[i]][ZI[j]] = E[i * GEAR_NZA + j];
            }
            for (j = 0; j < GEAR_NU; ++j) {
                o->G0[ZI[i]][j] = E[i * GEAR_NZA + GEAR_NZ + j];
            }
        }
    }
}

/* RK4 with samples u0, um, u1 (X = hA, b = hB u):
 *   x+ = (I + X + X^2/2 + X^3/6 + X^4/24) x + P0 b0 + Pm bm + P1 b1,
 *   P0 = (I + X + X^2/2 + X^3/4)/6, Pm = (4I + 2X + X^2/2)/6, P1 = I/6;
 * in the hold form G0 = P0 + Pm + P1 = I + X/2 + X^2/6 + X^3/24 (times hB),
 * G1 = Pm/2 + P1 = I/2 + X/6 + X^2/24, G2 = -Pm/2 = -(I/3 + X/6 + X^2/24). */
static void compute_rk4(gear_discrete_matrices *o, double A[][GEAR_NX],
                        double B[][GEAR_NU], double h)
{
    double X[GEAR_NX * GEAR_NX], T[GEAR_NX * GEAR_NX], U[GEAR_NX * GEAR_NX];
    double hB[GEAR_NX][GEAR_NU], XB[GEAR_NX][GEAR_NU], X2B[GEAR_NX][GEAR_NU];
    int i, j, k;
    for (i = 0; i < GEAR_NX; ++i) {
        for (j = 0; j < GEAR_NX; ++j) {
            X[i * GEAR_NX + j] = h * A[i][j];
        }
        for (j = 0; j < GEAR_NU; ++j) {
            hB[i][j] = h * B[i][j];
        }
    }
    /* T = I + X/2 (I + X/3 (I + X/4)); R - I = X T; G0 = T hB. */
    for (i = 0; i < GEAR_NX * GEAR_NX; ++i) {
        T[i] = X[i] / 4.0 + ((i % (GEAR_NX + 1) == 0) ? 1.0 : 0.0);
    }
    for (k = 3; k >= 2; --k) {
        gear_mat_mul(X, T, U, GEAR_NX);
        for (i = 0; i < GEAR_NX * GEAR_NX; ++i) {
            T[i] = U[i] / (double)k + ((i % (GEAR_NX + 1) == 0) ? 1.0 : 0.0);
        }
    }
    gear_mat_mul(X, T, U, GEAR_NX);
    for (i = 0; i < GEAR_NX; ++i) {
        for (j = 0; j < GEAR_NX; ++j) {
            o->Fm[i][j] = U[i * GEAR_NX + j];
        }
    }
    for (i = 0; i < GEAR_NX; ++i) {
        for (j = 0; j < GEAR_NU; ++j) {
            double g = 0.0, xb = 0.0;
            for (k = 0; k < GEAR_NX; ++k) {
                g += T[i * GEAR_NX + k] * hB[k][j];
                xb += X[i * GEAR_NX + k] * hB[k][j];
            }
            o->G0[i][j] = g;
            XB[i][j] = xb;
        }
    }
    for (i = 0; i < GEAR_NX; ++i) {
        for (j = 0; j < GEAR_NU; ++j) {
            double s = 0.0;
            for (k = 0; k < GEAR_NX; ++k) {
                s += X[i * GEAR_NX + k] * XB[k][j];
            }
            X2B[i][j] = s;
        }
    }
    for (i = 0; i < GEAR_NX; ++i) {
        for (j = 0; j < GEAR_NU; ++j) {
            o->G1[i][j] = hB[i][j] / 2.0 + XB[i][j] / 6.0 + X2B[i][j] / 24.0;
            o->G2[i][j] = -(hB[i][j] / 3.0 + XB[i][j] / 6.0 + X2B[i][j] / 24.0);
        }
    }
}

int gear_discrete_matrices_compute(gear_discrete_matrices *self,
                                   const gear_params *p, double h,
                                   gear_discrete_kind kind)
{
    double A[GEAR_NX][GEAR_NX], B[GEAR_NX][GEAR_NU];
    int err;
    if (self == NULL || p == NULL) {
        return GEAR_ERR_NULL;
    }
    err = gear_params_validate(p);
    if (err != GEAR_OK) {
        return err;
    }
    if (!(h > 0.0) || !(h < 1e300)) {
        return GEAR_ERR_STEP;
    }
    if (kind != GEAR_DISCRETE_RK4 && kind != GEAR_DISCRETE_EXACT) {
        return GEAR_ERR_RANGE;
    }
    gear_linear_system(p, A, B);
    if (!gear_all_finite(&A[0][0], GEAR_NX * GEAR_NX, h) ||
        !gear_all_finite(&B[0][0], GEAR_NX * GEAR_NU, h)) {
        return GEAR_ERR_OVERFLOW; /* rg = 1e300, fc = 1e308: refuse */
    }
    self->kind = kind;
    self->h = h;
    if (kind == GEAR_DISCRETE_EXACT) {
        compute_exact(self, p, A, B, h);
    } else {
        compute_rk4(self, A, B, h);
    }
    if (!gear_all_finite(&self->Fm[0][0], GEAR_NX * GEAR_NX, 1.0) ||
        !gear_all_finite(&self->G0[0][0], GEAR_NX * GEAR_NU, 1.0) ||
        !gear_all_finite(&self->G1[0][0], GEAR_NX * GEAR_NU, 1.0) ||
        !gear_all_finite(&self->G2[0][0], GEAR_NX * GEAR_NU, 1.0)) {
        return GEAR_ERR_OVERFLOW;
    }
    return GEAR_OK;
}

double gear_discrete_spectral_radius(const gear_discrete_matrices *self)
{
    double Fz[GEAR_NZ * GEAR_NZ];
    int i, j;
    for (i = 0; i < GEAR_NZ; ++i) {
        for (j = 0; j < GEAR_NZ; ++j) {
            Fz[i * GEAR_NZ + j] = self->Fm[ZI[i]][ZI[j]] + (i == j ? 1.0 : 0.0);
        }
    }
    return gear_spectral_radius(Fz, GEAR_NZ);
}

void gear_discrete_k(const gear_params *p, double k[3])
{
    const double rho = p->rp / p->rg;
    const double J = p->Im + p->Ip + (p->Ig + p->IL) * rho * rho;
    /* J th1 = Th + (Ip + rho^2 (Ig + IL)) s1 + rho (Ig + IL)/rg d + rho IL s2,
     * and the same for w1 with the rates (Th' = L, L' = Tin - rho Tout). */
    k[0] = (p->Ip + rho * rho * (p->Ig + p->IL)) / J;
    k[1] = rho * (p->Ig + p->IL) / (p->rg * J);
    k[2] = rho * p->IL / J;
}

/* Everything of the coefficients but the vibration block's rows (C and Gu
 * on rows Q_S1 .. Q_V2), from p and the step h. */
static void coef_common(gear_discrete_coef *self, const gear_params *p,
                        double h)
{
    double rho, J, k[3];
    gear_real split;
    int j;
    gear_zero_bytes(self, sizeof *self);
    rho = p->rp / p->rg;
    J = p->Im + p->Ip + (p->Ig + p->IL) * rho * rho;
    gear_discrete_k(p, k);
    for (j = 0; j < GEAR_NZ; ++j) {
        /* th1 += h w1 - h k.v + k.ds: the rates' gains on row th1 */
        self->C[j][Q_TH1] = (gear_real)(j >= 3 ? -h * k[j - 3] : 0.0);
        self->C[j][Q_W1] = GEAR_R(0.0);
    }
    for (j = 0; j < 3; ++j) {
        self->k[j] = (gear_real)k[j];
    }
    self->w_q[0] = (gear_real)(h / J);
    self->w_q[1] = (gear_real)(h / (2.0 * J));
    self->w_q[2] = (gear_real)(-h / (3.0 * J));
    self->th_q[0] = (gear_real)(h * h / (2.0 * J));
    self->th_q[1] = (gear_real)(h * h / (6.0 * J));
    self->th_q[2] = (gear_real)(-h * h / (6.0 * J));
    self->rho = (gear_real)rho;
    gear_split_double(h, &self->h_r, &self->h_lo);
    split = GEAR_SPLITTER * self->h_r;
    self->h_hi = split - (split - self->h_r);
    self->h_tail = self->h_r - self->h_hi;
}

int gear_discrete_coef_init(gear_discrete_coef *self, const gear_params *p,
                            const gear_discrete_matrices *mats)
{
    int i, j;
    if (self == NULL || p == NULL || mats == NULL) {
        return GEAR_ERR_NULL;
    }
    coef_common(self, p, mats->h);
    for (j = 0; j < GEAR_NZ; ++j) {
        for (i = 0; i < GEAR_NZ; ++i) {
            self->C[j][i] = (gear_real)mats->Fm[RO[i]][ZI[j]];
        }
    }
    for (j = 0; j < 7; ++j) {
        /* input term j: (matrix, column) */
        const double(*G)[GEAR_NU] =
            j < 3 ? mats->G0 : (j < 5 ? mats->G1 : mats->G2);
        const int col = j < 3 ? j : (j - 3) % 2;
        for (i = 0; i < GEAR_NZ; ++i) {
            self->Gu[j][i] = (gear_real)G[RO[i]][col];
        }
    }
    return GEAR_OK;
}

/* Row q (Q_S1 .. Q_V2) of the coefficients: index in z (ZI order). */
static const int RZ[GEAR_NZ] = {0, 1, 3, 4, 2, 5};

int gear_discrete_coef_init_z(gear_discrete_coef *self, const gear_params *p,
                              double h, const double *E)
{
    int i, j;
    if (self == NULL || p == NULL || E == NULL) {
        return GEAR_ERR_NULL;
    }
    coef_common(self, p, h);
    for (i = 0; i < GEAR_NZ; ++i) {
        const int row = RZ[i] * GEAR_NZA;
        for (j = 0; j < GEAR_NZ; ++j) {
            self->C[j][i] = (gear_real)E[row + j];
        }
        for (j = 0; j < GEAR_NU; ++j) {
            self->Gu[j][i] = (gear_real)E[row + GEAR_NZ + j];
        }
    }
    return GEAR_OK;
}

/* --------------------------------------------------------------- steps */

/* Input rows for samples u0 and the ramp/curvature Delta, delta2. */
static void input_rows(const gear_discrete_coef *c, const gear_real u0[2],
                       const gear_real du[2], const gear_real dd[2],
                       gear_real *u)
{
    const gear_real tau0 = u0[0] - c->rho * u0[1];
    const gear_real tau1 = du[0] - c->rho * du[1];
    const gear_real tau2 = dd[0] - c->rho * dd[1];
    int r;
    for (r = 0; r < GEAR_NX; ++r) {
        u[r] = ((c->Gu[0][r] * u0[0] + c->Gu[1][r] * u0[1]) + c->Gu[2][r]) +
               ((c->Gu[3][r] * du[0] + c->Gu[4][r] * du[1]) +
                (c->Gu[5][r] * dd[0] + c->Gu[6][r] * dd[1]));
    }
    u[Q_TH1] += (c->th_q[0] * tau0 + c->th_q[1] * tau1) + c->th_q[2] * tau2;
    u[Q_W1] += (c->w_q[0] * tau0 + c->w_q[1] * tau1) + c->w_q[2] * tau2;
}

/* The held-input rows for (tin, tout). */
static void held_refresh(gear_discrete *self, gear_real tin, gear_real tout)
{
    gear_exact_held_rows(&self->c, tin, tout, self->held_u);
    self->held_tin = tin;
    self->held_tout = tout;
    self->held_valid = 1;
}

/* Refresh them only when (tin, tout) changed. */
static inline void held_terms(gear_discrete *self, gear_real tin,
                              gear_real tout)
{
    if (!self->held_valid || tin < self->held_tin || tin > self->held_tin ||
        tout < self->held_tout || tout > self->held_tout) {
        held_refresh(self, tin, tout);
    }
}

void gear_discrete_step_torques(gear_discrete *self, gear_real tin_Nm,
                                gear_real tout_Nm)
{
    held_terms(self, tin_Nm, tout_Nm);
    gear_exact_advance(&self->s, &self->c, self->held_u);
    ++self->n;
}

/* One step of length c->h_r from t with the model's profiles, sampled as
 * gear_rk4 does: at t, t + h/2 and t + h on the piece of the midpoint (the
 * end sample kept in u_end). The midpoint sample matters only for curved
 * (sine) inputs or RK4. */
static void profile_step(const gear_model *m, gear_state *s,
                         const gear_discrete_coef *c, gear_discrete_kind kind,
                         gear_time t, gear_real u_end[2])
{
    const gear_real h = c->h_r;
    const gear_time t_mid = t + (gear_time)(GEAR_R(0.5) * h);
    gear_real u0[2], u1[2], du[2], dd[2] = {GEAR_R(0.0), GEAR_R(0.0)};
    gear_real u[GEAR_NX];
    gear_model_torques(m, t, t_mid, &u0[0], &u0[1]);
    gear_model_torques(m, t + (gear_time)h, t_mid, &u1[0], &u1[1]);
    du[0] = u1[0] - u0[0];
    du[1] = u1[1] - u0[1];
    if (kind == GEAR_DISCRETE_RK4 || m->tin.kind == GEAR_PROFILE_SINE ||
        m->tout.kind == GEAR_PROFILE_SINE) {
        gear_real um[2];
        gear_model_torques(m, t_mid, t_mid, &um[0], &um[1]);
        dd[0] = (u0[0] - GEAR_R(2.0) * um[0]) + u1[0];
        dd[1] = (u0[1] - GEAR_R(2.0) * um[1]) + u1[1];
    }
    input_rows(c, u0, du, dd, u);
    gear_exact_advance(s, c, u);
    u_end[0] = u1[0];
    u_end[1] = u1[1];
}

/* A piece of a split step: its own matrices, computed here. */
static void sub_step(gear_discrete *self, gear_time t, gear_real len_r)
{
    gear_discrete_matrices mats;
    gear_discrete_coef c;
    if (!(len_r > GEAR_R(0.0)) ||
        gear_discrete_matrices_compute(&mats, self->model->p, (double)len_r,
                                       self->kind) != GEAR_OK) {
        return; /* a piece below gear_real's resolution: nothing to do */
    }
    gear_discrete_coef_init(&c, self->model->p, &mats); /* h_lo = 0 */
    profile_step(self->model, &self->s, &c, self->kind, t, self->u_end);
}

gear_time gear_discrete_time(const gear_discrete *self)
{
    return self->t0 + (gear_time)self->n * (gear_time)self->h;
}

void gear_discrete_inputs_changed(gear_discrete *self)
{
    self->next_corner =
        gear_model_next_corner(self->model, gear_discrete_time(self));
    self->held_valid = 0;
}

/* A piece of a step: the step's own coefficients for the whole step, the
 * piece's computed on the spot for a split one. */
static void discrete_piece(void *ctx, gear_time t, gear_real len,
                           gear_real len_lo, int whole)
{
    gear_discrete *self = (gear_discrete *)ctx;
    (void)len_lo;
    if (whole) {
        profile_step(self->model, &self->s, &self->c, self->kind, t,
                     self->u_end);
    } else {
        sub_step(self, t, len);
    }
}

void gear_discrete_step(gear_discrete *self)
{
    const gear_model *m = self->model;
    gear_time t_end;
    if (m->tin.kind == GEAR_PROFILE_CONST &&
        m->tout.kind == GEAR_PROFILE_CONST) {
        held_terms(self, m->tin.value, m->tout.value);
        gear_exact_advance(&self->s, &self->c, self->held_u);
        ++self->n;
        return;
    }
    t_end = self->t0 + (gear_time)(self->n + 1u) * (gear_time)self->h;
    gear_corner_split(m, &self->next_corner, gear_discrete_time(self), t_end,
                      self->c.h_r, self->c.h_lo, discrete_piece, self);
    ++self->n;
}

/* ---------------------------------------------------------------- init */

static int init_common(gear_discrete *self, const gear_model *m,
                       const gear_state *s0, gear_time t0)
{
    if (self == NULL || m == NULL || s0 == NULL || m->p == NULL) {
        return GEAR_ERR_NULL;
    }
    if (!gear_model_is_linear(m)) {
        return GEAR_ERR_RANGE;
    }
    if (!isfinite(t0)) {
        return GEAR_ERR_NONFINITE;
    }
    return GEAR_OK;
}

int gear_discrete_init_matrices(gear_discrete *self, const gear_model *m,
                                const gear_state *s0,
                                const gear_discrete_matrices *mats,
                                gear_time t0)
{
    int err = init_common(self, m, s0, t0);
    if (err != GEAR_OK) {
        return err;
    }
    if (mats == NULL) {
        return GEAR_ERR_NULL;
    }
    if (!(mats->h > 0.0) || !(mats->h < 1e300)) {
        return GEAR_ERR_STEP;
    }
    if (mats->kind != GEAR_DISCRETE_RK4 && mats->kind != GEAR_DISCRETE_EXACT) {
        return GEAR_ERR_RANGE;
    }
    if (mats->kind == GEAR_DISCRETE_RK4 && mats->h > m->h_max) {
        return GEAR_ERR_UNSTABLE_STEP;
    }
    gear_zero_bytes(self, sizeof *self);
    self->model = m;
    self->s = *s0;
    self->n = 0;
    self->t0 = t0;
    self->h = mats->h;
    self->kind = mats->kind;
    gear_discrete_coef_init(&self->c, m->p, mats);
    self->held_valid = 0;
    self->next_corner = gear_model_next_corner(m, t0);
    return GEAR_OK;
}

int gear_discrete_init(gear_discrete *self, const gear_model *m,
                       const gear_state *s0, double h, gear_time t0,
                       gear_discrete_kind kind)
{
    gear_discrete_matrices mats;
    int err = init_common(self, m, s0, t0);
    if (err != GEAR_OK) {
        return err;
    }
    if (!(h > 0.0) || !(h < 1e300)) {
        return GEAR_ERR_STEP;
    }
    if (kind == GEAR_DISCRETE_RK4 && h > m->h_max) {
        return GEAR_ERR_UNSTABLE_STEP;
    }
    err = gear_discrete_matrices_compute(&mats, m->p, h, kind);
    if (err != GEAR_OK) {
        return err;
    }
    return gear_discrete_init_matrices(self, m, s0, &mats, t0);
}

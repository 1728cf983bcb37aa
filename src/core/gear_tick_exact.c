/* gear_tick_exact.c - the tick runtime's EXACT stepper (gear_tick.h): its
 * init from a table and its tick. In a file of its own, reached from
 * gear_tick_step through a weak reference (gear_tick_internal.h): an
 * application that never calls gear_tick_init_table (RK4 only) links none
 * of it. */
#include "gear/gear_tick.h"
#include "gear_compensated.h"
#include "gear_exact_step.h"
#include "gear_tick_internal.h"

/* FNV-1a over the bytes of one double (its object representation). */
static uint32_t fnv_double(uint32_t h, double v)
{
    union {
        double d;
        unsigned char b[sizeof(double)];
    } u;
    size_t i;
    u.d = v;
    for (i = 0; i < sizeof u.b; ++i) {
        h = (h ^ u.b[i]) * 16777619u;
    }
    return h;
}

uint32_t gear_tick_fingerprint(const gear_params *p, uint32_t tick_us)
{
    const double v[11] = {p->Im,  p->Ip,  p->Ig, p->IL, p->kc, p->qc,
                          p->kmb, p->qmb, p->rp, p->rg, p->fc};
    uint32_t h = 2166136261u;
    size_t i;
    for (i = 0; i < sizeof v / sizeof v[0]; ++i) {
        h = fnv_double(h, v[i]);
    }
    for (i = 0; i < 4; ++i) {
        h = (h ^ ((tick_us >> (8u * i)) & 0xffu)) * 16777619u;
    }
    return h;
}

GEAR_NOINLINE int gear_tick_step_far(gear_tick *self, gear_state *s, int far)
{
    if (far) {
        gear_wrap_angle_far(s);
    }
    /* Anything non-finite reaches th1 (through k.dz and h w1) or w1 (the
     * rates) within the step; the angle wrap leaves th1 NaN past the count's
     * range. */
    if (!(s->x[GEAR_X_TH1] >= GEAR_R(0.0)) ||
        !(s->x[GEAR_X_W1] - s->x[GEAR_X_W1] >= GEAR_R(0.0))) {
        return GEAR_ERR_DIVERGED;
    }
    GEAR_COPY_CORE(&self->s, s);
    ++self->n;
    return GEAR_OK;
}

/* One row of the modal step: dm = g2 + g1 tout + b0 ma + b1 mb (F - I on
 * the pair; Tin, whose gain is (1, 0) on each pair, is added to the
 * pair's first row). */
#if GEAR_EXACT_FMA
#define MODAL_ROW(g2, g1, tout, b0, b1, ma, mb)                                \
    GEAR_MAC(GEAR_MAC(GEAR_MAC(g2, g1, tout), b0, ma), b1, mb)
/* acc + a.v over six terms */
#define MODAL_DOT(acc, a, v0, v1, v2, v3, v4, v5)                              \
    GEAR_MAC(GEAR_MAC(GEAR_MAC(GEAR_MAC(GEAR_MAC(GEAR_MAC(acc, (a)[0], v0),    \
                                                 (a)[1], v1),                  \
                                        (a)[2], v2),                           \
                               (a)[3], v3),                                    \
                      (a)[4], v4),                                             \
             (a)[5], v5)
#else
#define MODAL_ROW(g2, g1, tout, b0, b1, ma, mb)                                \
    (((g2) + (g1) * (tout)) + ((b0) * (ma) + (b1) * (mb)))
#define MODAL_DOT(acc, a, v0, v1, v2, v3, v4, v5)                              \
    ((((a)[0] * (v0) + (a)[1] * (v1)) + ((a)[2] * (v2) + (a)[3] * (v3))) +     \
     (((a)[4] * (v4) + (a)[5] * (v5)) + (acc)))
#endif

/* Advance s (its z slots holding the modal coordinates m) by one step of
 * the table's modal form: the three pairs (4 multiply-adds each), then th1
 * and w1 through the momentum identities in modal form, th1 = Th/J +
 * ks.m, w1 = L/J + kv.m, as gear_exact_advance_near does with k.z. u:
 * the torques in force and the rigid-body rows (gear_tick_set_inputs).
 * Returns its far flag. */
GEAR_INLINE int modal_advance_near(gear_state *s, const gear_tick_table *t,
                                   const gear_real *u)
{
    const gear_tick_modal *const mo = &t->mo;
    const gear_real(*const B)[4] = mo->B;
    const gear_real *const g1 = mo->G[1], *const g2 = mo->G[2];
    const gear_real tin = u[0], tout = u[1];
    gear_real *x = s->x;
    const gear_real w1 = x[GEAR_X_W1];
    const gear_real m0 = x[GEAR_X_S1], m1 = x[GEAR_X_D], m2 = x[GEAR_X_S2];
    const gear_real m3 = x[GEAR_X_V1], m4 = x[GEAR_X_VD], m5 = x[GEAR_X_V2];
    const gear_real d0 =
        MODAL_ROW(g2[0], g1[0], tout, B[0][0], B[0][1], m0, m1) + tin;
    const gear_real d1 =
        MODAL_ROW(g2[1], g1[1], tout, B[0][2], B[0][3], m0, m1);
    const gear_real d2 =
        MODAL_ROW(g2[2], g1[2], tout, B[1][0], B[1][1], m2, m3) + tin;
    const gear_real d3 =
        MODAL_ROW(g2[3], g1[3], tout, B[1][2], B[1][3], m2, m3);
    const gear_real d4 =
        MODAL_ROW(g2[4], g1[4], tout, B[2][0], B[2][1], m4, m5) + tin;
    const gear_real d5 =
        MODAL_ROW(g2[5], g1[5], tout, B[2][2], B[2][3], m4, m5);
    const gear_real n0 = m0 + d0, n1 = m1 + d1, n2 = m2 + d2;
    const gear_real n3 = m3 + d3, n4 = m4 + d4, n5 = m5 + d5;
    const gear_real dth =
        MODAL_DOT(u[GEAR_Q_TH1], mo->hkv, m0, m1, m2, m3, m4, m5);
    gear_real inc_th, inc_w;
    x[GEAR_X_S1] = n0;
    x[GEAR_X_D] = n1;
    x[GEAR_X_S2] = n2;
    x[GEAR_X_V1] = n3;
    x[GEAR_X_VD] = n4;
    x[GEAR_X_V2] = n5;
#if GEAR_REAL_IS_FLOAT
    /* the changes as stored (n - m is exact), as in the full step */
    inc_th = MODAL_DOT(dth, mo->ks, n0 - m0, n1 - m1, n2 - m2, n3 - m3, n4 - m4,
                       n5 - m5);
    inc_w = MODAL_DOT(u[GEAR_Q_W1], mo->kv, n0 - m0, n1 - m1, n2 - m2, n3 - m3,
                      n4 - m4, n5 - m5);
#else
    inc_th = MODAL_DOT(dth, mo->ks, d0, d1, d2, d3, d4, d5);
    inc_w = MODAL_DOT(u[GEAR_Q_W1], mo->kv, d0, d1, d2, d3, d4, d5);
#endif
    return gear_exact_rigid(s, &t->c, w1, inc_th, inc_w);
}

/* The vibration block z in gear_x_index order (the slots of m too). */
static const int ZI[GEAR_NZ] = {GEAR_X_S1, GEAR_X_D,  GEAR_X_S2,
                                GEAR_X_V1, GEAR_X_VD, GEAR_X_V2};

void gear_tick_modal_map(const gear_real (*M)[GEAR_NZ], const gear_real *x,
                         gear_real *out)
{
    gear_real v[GEAR_NZ];
    int i, j;
    for (j = 0; j < GEAR_NZ; ++j) {
        v[j] = x[ZI[j]];
    }
    for (i = 0; i < GEAR_NZ; ++i) {
        gear_real s = GEAR_R(0.0);
        for (j = 0; j < GEAR_NZ; ++j) {
            s += M[i][j] * v[j];
        }
        out[ZI[i]] = s;
    }
}

/* The usual tick: the state in registers (a local gear_state whose address
 * never escapes). */
int gear_tick_step_exact(gear_tick *self)
{
    gear_state s;
    int far;
    if (!self->tab->mo.on) {
        return self->tab->mo.full(self); /* gear_tick_step_full */
    }
    GEAR_COPY_CORE(&s, &self->s);
    far = modal_advance_near(&s, self->tab, self->u);
    return gear_tick_step_end(self, &s, far);
}

static void rest(gear_tick *self)
{
    int i;
    for (i = 0; i < GEAR_NX; ++i) {
        self->s.x[i] = GEAR_R(0.0);
        self->u[i] = GEAR_R(0.0);
    }
    self->s.th1_lo = GEAR_R(0.0);
    self->s.w1_lo = GEAR_R(0.0);
    self->s.rev = 0;
    self->n = 0u;
}

int gear_tick_init_table_core(gear_tick *self, const gear_tick_table *tab)
{
    if (self == NULL || tab == NULL) {
        return GEAR_ERR_NULL;
    }
    if (tab->magic != GEAR_TICK_MAGIC) {
        return GEAR_ERR_RANGE; /* the other build's table, or no table */
    }
    if (!tab->mo.on && tab->mo.full == NULL) {
        return GEAR_ERR_RANGE; /* no modal form and no full step named */
    }
    rest(self);
    self->tab = tab;
    self->rk = NULL;
    return GEAR_OK; /* torques 0: rest's zero u (gear_tick_set_inputs) */
}

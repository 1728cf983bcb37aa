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

/* acc + a b: one multiply-add of the modal step (fused with
 * GEAR_EXACT_FMA). */
#if GEAR_EXACT_FMA
#define MODAL_MAC(acc, a, b) GEAR_MAC(acc, a, b)
#else
#define MODAL_MAC(acc, a, b) ((acc) + (a) * (b))
#endif

/* The vibration block z in gear_x_index order (the slots of m too). */
static const unsigned char ZI[GEAR_NZ] = {GEAR_X_S1, GEAR_X_D,  GEAR_X_S2,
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

/* The tick with a modal table: the three pairs in one loop (pair b's
 * coordinates ma, mb in the slots x[1 + b], x[5 + b]; its coefficients
 * contiguous, gear_tick_pair), each adding its terms to theta1's and w1's
 * increments (the momentum identities in modal form, th1 = Th/J + ks.m,
 * w1 = L/J + kv.m, as gear_exact_advance_near does with k.z; in float with
 * the changes as stored, n - m, exact), then the compensated angle and
 * rate. The new coordinates go to a local state, stored back unless w1 is
 * not finite; theta1 out of [0, 2 pi) is wrapped by gear_wrap_angle_far
 * (one revolution or more: NaN past the count's range, refused). */
int gear_tick_step_modal(gear_tick *self)
{
    const gear_tick_table *const t = self->tab;
    const gear_tick_pair *p = t->mo.p;
    const gear_real tin = self->u[0], tout = self->u[1];
    const gear_real *m = &self->s.x[GEAR_X_S1];
    gear_real ath = self->u[GEAR_Q_TH1], aw = self->u[GEAR_Q_W1];
    gear_real th, lo, w, wlo, hi, e;
    gear_state n;
    gear_real *o = &n.x[GEAR_X_S1];
    int b;
    for (b = 0; b < 3; ++b, ++p) {
        const gear_real ma = m[b], mb = m[b + 4];
        const gear_real da =
            MODAL_MAC(MODAL_MAC(MODAL_MAC(p->g[1], p->g[0], tout), p->b[0], ma),
                      p->b[1], mb) +
            tin;
        const gear_real db =
            MODAL_MAC(MODAL_MAC(MODAL_MAC(p->g[3], p->g[2], tout), p->b[2], ma),
                      p->b[3], mb);
        const gear_real na = ma + da, nb = mb + db;
        o[b] = na;
        o[b + 4] = nb;
        ath = MODAL_MAC(MODAL_MAC(ath, p->hkv[0], ma), p->hkv[1], mb);
#if GEAR_REAL_IS_FLOAT
        /* the changes as stored (n - m is exact), as in the full step */
        ath = MODAL_MAC(MODAL_MAC(ath, p->ks[0], na - ma), p->ks[1], nb - mb);
        aw = MODAL_MAC(MODAL_MAC(aw, p->kv[0], na - ma), p->kv[1], nb - mb);
#else
        ath = MODAL_MAC(MODAL_MAC(ath, p->ks[0], da), p->ks[1], db);
        aw = MODAL_MAC(MODAL_MAC(aw, p->kv[0], da), p->kv[1], db);
#endif
    }
    th = self->s.x[GEAR_X_TH1];
    lo = self->s.th1_lo;
    w = self->s.x[GEAR_X_W1];
    wlo = self->s.w1_lo;
    gear_exact_h_w1(&t->c, w, wlo, ath, &hi, &e);
    gear_angle_sum(&th, &lo, hi, e);
    gear_rate_sum(&w, &wlo, aw);
    n.x[GEAR_X_W1] = w;
    if (!gear_tick_usual(th, w)) { /* rare */
        n.x[GEAR_X_TH1] = th;
        n.th1_lo = lo;
        n.w1_lo = wlo;
        n.rev = self->s.rev;
        gear_wrap_angle_far(&n);
        /* (read back: nothing kept in registers across the call) */
        th = n.x[GEAR_X_TH1];
        lo = n.th1_lo;
        wlo = n.w1_lo;
        w = n.x[GEAR_X_W1];
        /* anything non-finite reaches th1 (through k.dz and h w1) or w1
         * (the rates) within the step */
        if (!(th >= GEAR_R(0.0)) || !gear_real_finite(w)) {
            return GEAR_ERR_DIVERGED;
        }
        self->s.rev = n.rev;
    }
    self->s.x[GEAR_X_TH1] = th;
    self->s.th1_lo = lo;
    self->s.w1_lo = wlo;
    GEAR_COPY_X_TAIL(self->s.x, n.x);
    ++self->n;
    return GEAR_OK;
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
    if (tab->mo.step == NULL ||
        (tab->mo.on != 0u) != (tab->mo.step == gear_tick_step_modal)) {
        return GEAR_ERR_RANGE; /* no step named, or not the form's */
    }
    rest(self);
    self->tab = tab;
    self->rk = NULL;
    return GEAR_OK; /* torques 0: rest's zero u (gear_tick_set_inputs) */
}

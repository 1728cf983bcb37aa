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

/* The rare end of a tick: theta1 more than a revolution out of [0, 2 pi)
 * (far), or the state not finite. s is the stepped state. */
GEAR_NOINLINE static int step_exact_far(gear_tick *self, gear_state *s, int far)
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

/* The usual tick: the state in registers (a local gear_state whose address
 * never escapes), stored back when it is finite and theta1 within
 * [0, 2 pi) after at most one revolution's wrap. */
int gear_tick_step_exact(gear_tick *self)
{
    gear_state s;
    int far;
    GEAR_COPY_CORE(&s, &self->s);
    far = gear_exact_advance_near(&s, &self->tab->c, self->u);
    if (far || !gear_real_finite(s.x[GEAR_X_W1])) {
        gear_state t; /* another object: s stays in registers */
        GEAR_COPY_CORE(&t, &s);
        return step_exact_far(self, &t, far);
    }
    GEAR_COPY_CORE(&self->s, &s);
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
    rest(self);
    self->tab = tab;
    self->rk = NULL;
    gear_exact_held_rows(&tab->c, GEAR_R(0.0), GEAR_R(0.0), self->u);
    return GEAR_OK;
}

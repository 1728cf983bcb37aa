/* gear_tick_full.c - the EXACT tick's full 6 x 6 step (gear_discrete's,
 * bit for bit), for a table without a modal form. Reached only through the
 * table (gear_tick_modal.step): an application whose exported table has a
 * modal form links none of it; gear_tick_table_compute names it. */
#include "gear/gear_tick.h"
#include "gear_compensated.h"
#include "gear_exact_step.h"
#include "gear_tick_internal.h"

/* The rare end of a tick: theta1 more than a revolution out of [0, 2 pi)
 * (far), or the state not finite; s is the stepped state. */
static GEAR_NOINLINE int step_far(gear_tick *self, gear_state *s, int far)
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

/* The end of a tick: s stored back when it is finite and theta1 within
 * [0, 2 pi) after at most one revolution's wrap, else the rare path. */
GEAR_INLINE int step_end(gear_tick *self, const gear_state *s, int far)
{
    if (far || !gear_real_finite(s->x[GEAR_X_W1])) {
        gear_state t; /* another object: s stays in registers */
        GEAR_COPY_CORE(&t, s);
        return step_far(self, &t, far);
    }
    GEAR_COPY_CORE(&self->s, s);
    ++self->n;
    return GEAR_OK;
}

int gear_tick_step_full(gear_tick *self)
{
    gear_state s;
    gear_real rows[GEAR_NX];
    int far;
    /* the input rows from the torques in force, as gear_discrete's */
    gear_exact_held_rows(&self->tab->c, self->u[0], self->u[1], rows);
    GEAR_COPY_CORE(&s, &self->s);
    far = gear_exact_advance_near(&s, &self->tab->c, rows);
    return step_end(self, &s, far);
}

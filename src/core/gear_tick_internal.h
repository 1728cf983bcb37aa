/* gear_tick_internal.h - private to the core: the EXACT tick
 * (gear_tick_exact.c), called by gear_tick_step when the tick has a table.
 * Declared weak where the toolchain has weak references (GCC, clang on ELF):
 * gear_tick_exact.c, which only gear_tick_init_table brings in, then stays
 * out of an application that never calls it (an RK4-only app), and the
 * reference, null there, is never followed (only init_table sets tab). */
#ifndef GEAR_TICK_INTERNAL_H
#define GEAR_TICK_INTERNAL_H

#include "gear/gear_tick.h"
#include "gear_compensated.h"

/* The same for the modal form's change of coordinates (gear_tick_exact.c):
 * out's z slots = M times x's z slots (M: V or W of gear_tick_modal); only
 * a tick with a modal table calls it. */
#if (defined(__GNUC__) || defined(__clang__)) && defined(__ELF__)
int gear_tick_step_exact(gear_tick *self) __attribute__((weak));
void gear_tick_modal_map(const gear_real (*M)[GEAR_NZ], const gear_real *x,
                         gear_real *out) __attribute__((weak));
#else
int gear_tick_step_exact(gear_tick *self);
void gear_tick_modal_map(const gear_real (*M)[GEAR_NZ], const gear_real *x,
                         gear_real *out);
#endif

/* The rare end of a tick (gear_tick_exact.c): theta1 more than a
 * revolution out of [0, 2 pi) (far), or the state not finite; s is the
 * stepped state. */
int gear_tick_step_far(gear_tick *self, gear_state *s, int far);

/* The end of a tick: s stored back when it is finite and theta1 within
 * [0, 2 pi) after at most one revolution's wrap, else the rare path. */
GEAR_INLINE int gear_tick_step_end(gear_tick *self, const gear_state *s,
                                   int far)
{
    if (far || !gear_real_finite(s->x[GEAR_X_W1])) {
        gear_state t; /* another object: s stays in registers */
        GEAR_COPY_CORE(&t, s);
        return gear_tick_step_far(self, &t, far);
    }
    GEAR_COPY_CORE(&self->s, s);
    ++self->n;
    return GEAR_OK;
}

/* The modal form of the vibration block's step (gear_modal.c) from E, the
 * 6 x 9 rows of gear_discrete_exact_z (destroyed: work area), with the
 * momentum gains k (gear_discrete_k) and the tick h. Writes mo (mo->on = 1)
 * and returns 0; -1 (mo->on = 0, the rest zero) when the block has no
 * well-conditioned modal form. Stack: about 1.1 KiB. */
int gear_modal_compute(double *E, const double k[3], double h,
                       gear_tick_modal *mo);

#endif /* GEAR_TICK_INTERNAL_H */

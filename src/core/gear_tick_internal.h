/* gear_tick_internal.h - private to the core: what the tick runtime's
 * files share. The EXACT tick is reached through its table
 * (gear_tick_modal.step), so gear_tick.c refers to none of
 * gear_tick_exact.c: an application that never calls gear_tick_init_table
 * (RK4 only) links none of it. */
#ifndef GEAR_TICK_INTERNAL_H
#define GEAR_TICK_INTERNAL_H

#include "gear/gear_tick.h"
#include "gear_compensated.h"

/* The modal form's change of coordinates (gear_tick_exact.c): out's z
 * slots = M times x's z slots (M: V or W of gear_tick_modal; out and x
 * distinct arrays); only a tick
 * with a modal table calls it. Declared weak where the toolchain has weak
 * references (GCC, clang on ELF): gear_tick_exact.c, which only
 * gear_tick_init_table brings in, then stays out of an application that
 * never calls it (an RK4-only app), and the reference, null there, is
 * never followed (only init_table sets tab). */
#if (defined(__GNUC__) || defined(__clang__)) && defined(__ELF__)
void gear_tick_modal_map(const gear_real (*M)[GEAR_NZ], const gear_real *x,
                         gear_real *out) __attribute__((weak));
#else
void gear_tick_modal_map(const gear_real (*M)[GEAR_NZ], const gear_real *x,
                         gear_real *out);
#endif

/* The modal form of the vibration block's step (gear_modal.c) from E, the
 * 6 x 9 rows of gear_discrete_exact_z (destroyed: work area), with the
 * momentum gains k (gear_discrete_k) and the tick h. Writes mo (mo->on = 1)
 * and returns 0; -1 (mo->on = 0, the rest zero) when the block has no
 * well-conditioned modal form. Stack: about 1.1 KiB. */
int gear_modal_compute(double *E, const double k[3], double h,
                       gear_tick_modal *mo);

#endif /* GEAR_TICK_INTERNAL_H */

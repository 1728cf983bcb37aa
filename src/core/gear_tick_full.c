/* gear_tick_full.c - the EXACT tick's full 6 x 6 step (gear_discrete's,
 * bit for bit), for a table without a modal form. Reached only through the
 * table (gear_tick_modal.full): an application whose exported table has a
 * modal form links none of it; gear_tick_table_compute names it. */
#include "gear/gear_tick.h"
#include "gear_compensated.h"
#include "gear_exact_step.h"
#include "gear_tick_internal.h"

int gear_tick_step_full(gear_tick *self)
{
    gear_state s;
    gear_real rows[GEAR_NX];
    int far;
    /* the input rows from the torques in force, as gear_discrete's */
    gear_exact_held_rows(&self->tab->c, self->u[0], self->u[1], rows);
    GEAR_COPY_CORE(&s, &self->s);
    far = gear_exact_advance_near(&s, &self->tab->c, rows);
    return gear_tick_step_end(self, &s, far);
}

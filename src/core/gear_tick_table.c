/* gear_tick_table.c - the tick runtime's EXACT table computed from the
 * parameters (gear_tick.h; the host's gearc --export-discrete writes the
 * same table as a C header). */
#include <math.h>

#include "gear/gear_tick.h"
#include "gear_compensated.h"
#include "gear_discrete_internal.h"
#include "gear_linalg.h"
#include "gear_tick_internal.h"

/* 1 when every value of v[0..n) is finite in gear_real. */
static int finite_reals(const gear_real *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return 1;
}

/* The 9 x 9 exponential's result E, in a frame of its own: the full step
 * (c) and its modal form (mo; mo->on = 0 when it has none). */
static GEAR_NOINLINE int table_coef(gear_discrete_coef *c, gear_tick_modal *mo,
                                    const gear_params *p, double h)
{
    double E[GEAR_NZ * GEAR_NZA], k[3];
    int err = gear_discrete_exact_z(p, h, E);
    if (err == GEAR_OK) {
        err = gear_discrete_coef_init_z(c, p, h, E);
    }
    if (err == GEAR_OK) {
        gear_discrete_k(p, k);
        const size_t nreal =
            (size_t)((const char *)(&mo->W[GEAR_NZ - 1][GEAR_NZ - 1] + 1) -
                     (const char *)&mo->p[0].b[0]) /
            sizeof(gear_real);
        if (gear_modal_compute(E, k, h, mo) == 0 &&
            !finite_reals(&mo->p[0].b[0], nreal)) {
            gear_zero_bytes(mo, sizeof *mo); /* beyond float: the full step */
        }
        mo->step = mo->on ? gear_tick_step_modal : gear_tick_step_full;
    }
    return err;
}

int gear_tick_table_compute(gear_tick_table *tab, const gear_params *p,
                            double tick_s)
{
    double us;
    int err;
    if (tab == NULL || p == NULL) {
        return GEAR_ERR_NULL;
    }
    err = gear_params_validate(p);
    if (err != GEAR_OK) {
        return err;
    }
    if (!(tick_s > 0.0) || !(tick_s < 1e300)) {
        return GEAR_ERR_STEP;
    }
    /* written in place (no copy of the table on the stack); refused by
     * gear_tick_init_table until complete */
    tab->magic = 0u;
    err = table_coef(&tab->c, &tab->mo, p, tick_s);
    if (err != GEAR_OK) {
        return err;
    }
    us = floor(tick_s * 1e6 + 0.5); /* whole microseconds, else 0 */
    tab->tick_us = (us >= 1.0 && us <= 4294967295.0 &&
                    fabs(tick_s * 1e6 - us) <= 1e-9 * us)
                       ? (uint32_t)us
                       : 0u;
    tab->fingerprint = gear_tick_fingerprint(p, tab->tick_us);
    tab->tick_s = (gear_real)tick_s;
    tab->torque_max = (gear_real)GEAR_TICK_TORQUE_MAX;
    tab->rho = (gear_real)(p->rp / p->rg);
    tab->inv_rg = (gear_real)(1.0 / p->rg);
    tab->kmb = (gear_real)p->kmb;
    tab->qmb = (gear_real)p->qmb;
    if (!finite_reals(&tab->c.C[0][0], sizeof tab->c / sizeof(gear_real)) ||
        !isfinite(tab->rho) || !isfinite(tab->inv_rg) || !isfinite(tab->kmb) ||
        !isfinite(tab->qmb)) {
        return GEAR_ERR_OVERFLOW; /* beyond gear_real (float: 3.4e38) */
    }
    tab->magic = GEAR_TICK_MAGIC;
    return GEAR_OK;
}

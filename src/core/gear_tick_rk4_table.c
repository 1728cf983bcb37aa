/* gear_tick_rk4_table.c - the linear RK4 tick's table computed from the
 * parameters (gear_tick.h; the host's gearc --export-discrete writes it as
 * a C header): gear_model_init and gear_tick_init_rk4_linear, copied. Its
 * own file, so that an app that only starts from a table links neither (nor
 * the fingerprint's file, whose weak EXACT step it would then keep). */
#include <math.h>

#include "gear/gear_tick.h"

int gear_tick_rk4_table_compute(gear_tick_rk4_table *tab, const gear_params *p,
                                double tick_s)
{
    gear_model m;
    gear_tick tk;
    gear_tick_rk4 w;
    double us;
    int err;
    if (tab == NULL || p == NULL) {
        return GEAR_ERR_NULL;
    }
    tab->magic = 0u;
    err = gear_model_init(&m, p);
    if (err == GEAR_OK) {
        err = gear_tick_init_rk4_linear(&tk, &w, &m, tick_s, 0.0);
    }
    if (err != GEAR_OK) {
        return err;
    }
    /* whole microseconds, else 0 (as gear_tick_table_compute) */
    us = floor(tick_s * 1e6 + 0.5);
    tab->tick_us = (us >= 1.0 && us <= 4294967295.0 &&
                    fabs(tick_s * 1e6 - us) <= 1e-9 * us)
                       ? (uint32_t)us
                       : 0u;
    tab->fingerprint = gear_tick_fingerprint(p, tab->tick_us);
    tab->substeps = w.substeps;
    tab->h_s = w.rk.h;
    tab->h = w.rk.h_r;
    tab->h_lo = w.rk.h_lo;
    tab->torque_max = w.torque_max;
    tab->rho = w.rho;
    tab->inv_rg = w.inv_rg;
    tab->inv_Im = m.inv_Im;
    tab->inv_Ip = m.inv_Ip;
    tab->inv_Ig = m.inv_Ig;
    tab->inv_IL = m.inv_IL;
    tab->kc = m.kc;
    tab->qc = m.qc;
    tab->kmb = m.kmb;
    tab->qmb = m.qmb;
    tab->rp = m.rp;
    tab->rg = m.rg;
    tab->fc_rp = m.fc_rp;
    tab->fc_rg = m.fc_rg;
    tab->magic = GEAR_TICK_RK4_MAGIC;
    return GEAR_OK;
}

/* gear_params.c - Table 1 of the seed paper and parameter validation. */
#include <math.h>

#include "gear/gear.h"

void gear_params_table1(gear_params *p)
{
    /* one copy of a const table (flash: its 88 bytes, not 11 stores) */
    static const gear_params table1 = {
        .Im = 0.0012,
        .Ip = 0.0012,
        .Ig = 0.0020,
        .IL = 0.0016,
        .kc = 163.33,
        /* Table 1 (the text's 0.006 is a typo: docs/MODEL_NOTES.md item 3) */
        .qc = 0.06,
        .kmb = 485303730.0,
        .qmb = 9429.55,
        .rp = 0.015,
        .rg = 0.03,
        .fc = 2333.33, /* T_in / r_p */
    };
    *p = table1;
}

static int all_finite(const gear_params *p)
{
    const double v[] = {p->Im,  p->Ip,  p->Ig, p->IL, p->kc, p->qc,
                        p->kmb, p->qmb, p->rp, p->rg, p->fc};
    size_t i;
    for (i = 0; i < sizeof v / sizeof v[0]; ++i) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return 1;
}

int gear_params_validate(const gear_params *p)
{
    if (p == NULL) {
        return GEAR_ERR_NULL;
    }
    if (!all_finite(p)) {
        return GEAR_ERR_NONFINITE;
    }
    if (!(p->Im > 0.0 && p->Ip > 0.0 && p->Ig > 0.0 && p->IL > 0.0)) {
        return GEAR_ERR_INERTIA;
    }
    if (!(p->rp > 0.0 && p->rg > 0.0)) {
        return GEAR_ERR_RADIUS;
    }
    if (p->kc < 0.0 || p->kmb < 0.0) {
        return GEAR_ERR_STIFFNESS;
    }
    if (p->qc < 0.0 || p->qmb < 0.0) {
        return GEAR_ERR_DAMPING;
    }
    return GEAR_OK;
}

double gear_rigid_accel(const gear_params *p, double tin_Nm, double tout_Nm)
{
    const double ratio = p->rp / p->rg;
    const double j_eq = p->Im + p->Ip + (p->Ig + p->IL) * ratio * ratio;
    return (tin_Nm - tout_Nm * ratio) / j_eq;
}

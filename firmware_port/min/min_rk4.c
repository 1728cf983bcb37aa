/*
 * min_rk4.c - the smallest RK4 tick application with the linear mesh: the
 * tick runtime over a model initialised on the target (gear_model_init:
 * the stability guard runs there), started with gear_tick_init_rk4_linear.
 * Its image must link no nonlinear-mesh code, no generic RK4 step, no
 * profiles and no initial-state code (nm checks in `make firmware-test`).
 * Output: "min-rk4: ok".
 */
#include <stdint.h>

#include "gear/gear_tick.h"
#include "mps2.h"

static gear_params p;
static gear_model m;
static gear_tick_rk4 work;
static gear_tick tk;

int main(void)
{
    gear_tick_out out;
    uint32_t i;
    gear_params_table1(&p);
    if (gear_model_init(&m, &p) != GEAR_OK ||
        gear_tick_init_rk4_linear(&tk, &work, &m, 1e-3, 0.0) != GEAR_OK ||
        gear_tick_set_inputs(&tk, GEAR_R(35.0), GEAR_R(0.0)) != GEAR_OK) {
        mps2_sh_write0("min-rk4: FAIL init\n");
        mps2_sh_exit(1);
    }
    for (i = 0u; i < 10u; ++i) {
        if (gear_tick_step(&tk) != GEAR_OK) {
            mps2_sh_write0("min-rk4: FAIL step\n");
            mps2_sh_exit(1);
        }
    }
    gear_tick_read(&tk, &out);
    mps2_sh_write0(out.omega[0] > GEAR_R(0.0) ? "min-rk4: ok\n"
                                              : "min-rk4: FAIL\n");
    mps2_sh_exit(out.omega[0] > GEAR_R(0.0) ? 0 : 1);
}

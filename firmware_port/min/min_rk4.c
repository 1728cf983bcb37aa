/*
 * min_rk4.c - the smallest RK4 tick application with the linear mesh: the
 * tick runtime over a model initialised on the target (gear_model_init:
 * the stability guard runs there), started with gear_tick_init_rk4_linear.
 * Its image must link no nonlinear-mesh code, no generic RK4 step, no
 * profiles and no initial-state code (nm checks in `make firmware-test`).
 * `make firmware` measures its boot (model + tick init: instructions,
 * stack) and its 1 ms tick. Output: "min-rk4: ok" and, under -icount, the
 * bench lines.
 */
#include <stdint.h>

#include "gear/gear_tick.h"
#include "mps2.h"

#define MIN_PAINT 4096u

static gear_params p;
static gear_model m;
static gear_tick_rk4 work;
static gear_tick tk;

/* The boot: the model from the parameters, the tick over it. */
static int min_rk4_boot(void)
{
    int err = gear_model_init(&m, &p);
    if (err == GEAR_OK) {
        err = gear_tick_init_rk4_linear(&tk, &work, &m, 1e-3, 0.0);
    }
    return err;
}

int main(void)
{
    gear_tick_out out;
    uint64_t calib, c0;
    uint32_t i, used;
    uintptr_t sp;
    int err;
    mps2_systick_start(MPS2_CORE_HZ, 1000u);
    calib = mps2_icount_calib();
    gear_params_table1(&p);
    c0 = mps2_systick_cycles();
    err = min_rk4_boot();
    mps2_icount_line("min_rk4_init", mps2_systick_cycles() - c0, 1u, calib);
    sp = mps2_sp();
    mps2_stack_paint(sp, MIN_PAINT);
    (void)min_rk4_boot();
    used = mps2_stack_used(sp, MIN_PAINT);
    mps2_bench_line_u32("stack_min_rk4_init", used);
    if (err != GEAR_OK ||
        gear_tick_set_inputs(&tk, GEAR_R(35.0), GEAR_R(0.0)) != GEAR_OK) {
        mps2_sh_write0("min-rk4: FAIL init\n");
        mps2_sh_exit(1);
    }
    for (i = 0u; i < 10u; ++i) {
        c0 = mps2_systick_cycles();
        err = gear_tick_step(&tk);
        if (i == 9u) {
            mps2_icount_line("min_rk4_tick", mps2_systick_cycles() - c0, 1u,
                             calib);
        }
        if (err != GEAR_OK) {
            mps2_sh_write0("min-rk4: FAIL step\n");
            mps2_sh_exit(1);
        }
    }
    sp = mps2_sp();
    mps2_stack_paint(sp, MIN_PAINT);
    (void)gear_tick_step(&tk);
    used = mps2_stack_used(sp, MIN_PAINT);
    mps2_bench_line_u32("stack_min_rk4_tick", used);
    gear_tick_read(&tk, &out);
    mps2_sh_write0(out.omega[0] > GEAR_R(0.0) ? "min-rk4: ok\n"
                                              : "min-rk4: FAIL\n");
    mps2_sh_exit(out.omega[0] > GEAR_R(0.0) ? 0 : 1);
}

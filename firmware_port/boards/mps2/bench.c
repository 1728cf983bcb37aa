/*
 * bench.c - instructions per RK4 step on this CPU, measured under QEMU with
 * -icount shift=0: each guest instruction advances virtual time by 1 ns,
 * and SysTick counts core-clock cycles of virtual time (25 MHz: one count
 * per 40 instructions). The factor is not assumed: a calibration loop of
 * known length (2 instructions per iteration) measures instructions per
 * SysTick count first. Figures include the loop and call overhead (~4
 * instructions per step). Without -icount the numbers are host time.
 */
#include <stdint.h>

#include "gear_app.h"
#include "gear_fmt.h"
#include "mps2.h"

#define MPS2_CALIB_ITERS 1000000u /* x 2 instructions */

static void mps2_calib_loop(uint32_t n)
{
    __asm__ volatile("1: subs %0, %0, #1\n\t"
                     "bne 1b\n\t"
                     : "+r"(n)
                     :
                     : "cc");
}

static uint64_t mps2_elapsed_calib(void)
{
    uint64_t c0 = mps2_systick_cycles();
    mps2_calib_loop(MPS2_CALIB_ITERS);
    return mps2_systick_cycles() - c0;
}

static uint64_t mps2_elapsed_steps(gear_rk4 *rk, uint32_t steps)
{
    uint64_t c0 = mps2_systick_cycles();
    uint32_t i;
    for (i = 0u; i < steps; ++i) {
        gear_rk4_step(rk);
    }
    return mps2_systick_cycles() - c0;
}

static uint64_t mps2_elapsed_tick(gear_app *app, const gear_port *port)
{
    uint64_t c0 = mps2_systick_cycles();
    (void)gear_app_tick(app, port);
    return mps2_systick_cycles() - c0;
}

/* "<label>=<x.y>\n": counts converted to instructions, per `per` units. */
static void mps2_bench_line(const char *label, uint64_t counts, uint64_t per,
                            uint64_t calib_counts)
{
    char line[96];
    char *p = gear_fmt_str(line, "bench: ");
    p = gear_fmt_str(p, label);
    p = gear_fmt_str(p, "=");
    /* instructions = counts * (2 * ITERS / calib_counts) */
    p = gear_fmt_ratio1(p, counts * 2u * MPS2_CALIB_ITERS, calib_counts * per);
    (void)gear_fmt_str(p, "\n");
    mps2_sh_write0(line);
}

static void mps2_bench_sizes(void)
{
    char line[120];
    char *p = gear_fmt_str(line, "bench: real=");
    p = gear_fmt_str(p, GEAR_REAL_IS_FLOAT ? "float" : "double");
    p = gear_fmt_str(p, " sizeof_model=");
    p = gear_fmt_u32(p, (uint32_t)sizeof(gear_model));
    p = gear_fmt_str(p, " sizeof_rk4=");
    p = gear_fmt_u32(p, (uint32_t)sizeof(gear_rk4));
    p = gear_fmt_str(p, " model_ram=");
    p = gear_fmt_u32(p, (uint32_t)(sizeof(gear_model) + sizeof(gear_rk4)));
    (void)gear_fmt_str(p, "\n");
    mps2_sh_write0(line);
}

static int mps2_ignore_cmd(void *ctx, float *tin_Nm, float *tout_Nm)
{
    (void)ctx;
    (void)tin_Nm;
    (void)tout_Nm;
    return 0;
}

static void mps2_bench_tick(uint64_t calib)
{
    static gear_app app; /* ~0.5 KiB: keep it off the stack */
    gear_params p;
    gear_port port = {0};
    port.read_command = mps2_ignore_cmd;
    gear_params_table1(&p);
    if (gear_app_init(&app, &p, 1000u) != GEAR_OK) {
        return;
    }
    gear_model_set_torques(&app.model, GEAR_R(35.0), GEAR_R(0.0));
    mps2_bench_line("instr_per_tick_1ms", mps2_elapsed_tick(&app, &port), 1u,
                    calib);
    {
        char line[64];
        char *q = gear_fmt_str(line, "bench: substeps_per_tick=");
        q = gear_fmt_u32(q, app.substeps);
        (void)gear_fmt_str(q, "\n");
        mps2_sh_write0(line);
    }
}

int mps2_bench(uint32_t steps)
{
    gear_params p;
    gear_model m;
    gear_state s0;
    gear_rk4 rk;
    uint64_t calib = mps2_elapsed_calib();
    mps2_bench_sizes();
    mps2_bench_line("instr_per_systick_count", 1u, 1u, calib);
    gear_params_table1(&p);
    if (gear_model_init(&m, &p) != GEAR_OK ||
        gear_state_init(&s0, &m, GEAR_START_REST, 0.0, 0.0, 0.0) != GEAR_OK) {
        return MPS2_EXIT_FAIL;
    }
    gear_model_set_torques(&m, GEAR_R(35.0), GEAR_R(0.0));
    if (gear_rk4_init(&rk, &m, &s0, 1e-4 / 59.0, 0.0) != GEAR_OK) {
        return MPS2_EXIT_FAIL;
    }
    (void)mps2_elapsed_steps(&rk, 100u); /* warm up: leave the zero state */
    mps2_bench_line("instr_per_rk4_step", mps2_elapsed_steps(&rk, steps), steps,
                    calib);
    mps2_bench_tick(calib);
    return MPS2_EXIT_OK;
}

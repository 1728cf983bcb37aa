/*
 * main.c - the MPS2 image: binds the board to a gear_port and runs one mode
 * chosen on the semihosting command line (QEMU: -append "MODE [N]"):
 *   selftest, selftest-exact, periodic [N], periodic-rk4 [N],
 *   periodic-header [N]   the example's modes (app/gear_app_main.c); the
 *                   periodic ones run on the 1 kHz SysTick, N ticks at most
 *   bench [N]       instructions per RK4 step (N steps, default 1000) and
 *                   per exact tick; run under QEMU -icount shift=0
 *   bench-rk4 [N], bench-exact [N]   one of the two (profile_step.sh)
 *   fault           execute an undefined instruction (tests fault.c)
 * Exit code (semihosting): 0 ok, 1 failure, 2 bad mode, 3 fault.
 */
#include <stdint.h>

#include "gear_app.h"
#include "gear_fmt.h"
#include "gear_port.h"
#include "mps2.h"

#define MPS2_TICK_HZ 1000u /* the example's 1 ms tick */

/* Board context behind the gear_port (owned here, static). */
typedef struct mps2_port_ctx {
    gear_cmd_script script; /* stands in for a CAN mailbox */
    uint32_t seen;          /* last value ticks() returned */
} mps2_port_ctx;

static uint32_t mps2_port_ticks(void *ctx)
{
    mps2_port_ctx *c = (mps2_port_ctx *)ctx;
    c->seen = mps2_systick_ticks();
    return c->seen;
}

static void mps2_port_wait(void *ctx)
{
    mps2_systick_wait(((mps2_port_ctx *)ctx)->seen);
}

static void mps2_port_write(void *ctx, const char *text)
{
    (void)ctx;
    mps2_sh_write0(text);
}

static int mps2_port_read(void *ctx, float *tin_Nm, float *tout_Nm)
{
    return gear_cmd_script_read(&((mps2_port_ctx *)ctx)->script, tin_Nm,
                                tout_Nm);
}

static void mps2_port_publish(void *ctx, const gear_port_sample *s)
{
    char line[GEAR_FMT_ROW_MAX];
    (void)ctx;
    (void)gear_app_format_sample(line, s);
    mps2_sh_write0(line);
}

static mps2_port_ctx mps2_ctx;
static const gear_port mps2_port = {&mps2_ctx,      mps2_port_ticks,
                                    mps2_port_wait, mps2_port_write,
                                    mps2_port_read, mps2_port_publish};

/* ------------------------------------------------- command-line parsing */

static const char *mps2_skip_word(const char *s)
{
    while (*s != '\0' && *s != ' ') {
        ++s;
    }
    while (*s == ' ') {
        ++s;
    }
    return s;
}

static int mps2_word_is(const char *s, const char *word)
{
    while (*word != '\0' && *s == *word) {
        ++s;
        ++word;
    }
    return *word == '\0' && (*s == '\0' || *s == ' ');
}

/* Decimal argument after the mode word, or dflt when absent. */
static uint32_t mps2_arg_u32(const char *mode, uint32_t dflt)
{
    const char *s = mps2_skip_word(mode);
    uint32_t v = 0u;
    if (*s < '0' || *s > '9') {
        return dflt;
    }
    while (*s >= '0' && *s <= '9') {
        v = v * 10u + (uint32_t)(*s++ - '0');
    }
    return v;
}

/* First word of s into out (at most n - 1 chars). */
static void mps2_first_word(const char *s, char *out, uint32_t n)
{
    uint32_t i = 0u;
    while (s[i] != '\0' && s[i] != ' ' && i + 1u < n) {
        out[i] = s[i];
        ++i;
    }
    out[i] = '\0';
}

static int mps2_dispatch(const char *args)
{
    char mode[24];
    int rc;
    mps2_first_word(args, mode, sizeof mode);
    if (mode[0] == '\0') {
        return gear_app_main(&mps2_port, "selftest", 0u);
    }
    if (mps2_word_is(mode, "bench")) {
        return mps2_bench(mps2_arg_u32(args, 1000u),
                          MPS2_BENCH_RK4 | MPS2_BENCH_EXACT);
    }
    if (mps2_word_is(mode, "bench-rk4")) {
        return mps2_bench(mps2_arg_u32(args, 1000u), MPS2_BENCH_RK4);
    }
    if (mps2_word_is(mode, "bench-exact")) {
        return mps2_bench(mps2_arg_u32(args, 1000u), MPS2_BENCH_EXACT);
    }
    if (mps2_word_is(mode, "fault")) {
        __asm__ volatile("udf #0");
    }
    rc = gear_app_main(&mps2_port, mode, mps2_arg_u32(args, UINT32_MAX));
    if (rc == 2) {
        mps2_sh_write0("usage: selftest | selftest-exact | periodic [N] | "
                       "periodic-rk4 [N] | periodic-header [N] | "
                       "bench[-rk4|-exact] [N] | fault\n");
    }
    return rc;
}

int main(void)
{
    static char cmdline[128];
    mps2_faults_enable();
    if (mps2_sh_cmdline(cmdline, sizeof cmdline) != 0) {
        cmdline[0] = '\0';
    }
    gear_cmd_script_demo(&mps2_ctx.script);
    mps2_systick_start(MPS2_CORE_HZ, MPS2_TICK_HZ);
    /* QEMU passes "<image path> <-append text>": skip the image path. */
    return mps2_dispatch(mps2_skip_word(cmdline));
}

/*
 * main.c - the MPS2 image: binds the board to a gear_port and runs one mode
 * chosen on the semihosting command line (QEMU: -append "MODE [N]"):
 *   selftest        Table 1 self-test rows (default)
 *   periodic [N]    1 kHz SysTick task over the scripted demo commands,
 *                   N ticks at most (default: the whole script)
 *   bench [N]       instructions per RK4 step, N steps (default 1000);
 *                   run under QEMU -icount shift=0
 *   fault           execute an undefined instruction (tests fault.c)
 * Exit code (semihosting): 0 ok, 1 failure, 2 bad mode, 3 fault.
 */
#include <stdint.h>

#include "gear_app.h"
#include "gear_fmt.h"
#include "gear_port.h"
#include "mps2.h"

#define MPS2_TICK_HZ 1000u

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
static const gear_port mps2_port = {&mps2_ctx, mps2_port_ticks,
                                    mps2_port_wait, mps2_port_write,
                                    mps2_port_read, mps2_port_publish};

static void mps2_report_periodic(const gear_app *app, int rc)
{
    char line[128];
    char *p = gear_fmt_str(line, rc == 0 ? "periodic: ok" : "periodic: FAIL");
    p = gear_fmt_str(p, " ticks=");
    p = gear_fmt_u32(p, app->done);
    p = gear_fmt_str(p, " substeps=");
    p = gear_fmt_u32(p, app->substeps);
    p = gear_fmt_str(p, " late=");
    p = gear_fmt_u32(p, app->late);
    (void)gear_fmt_str(p, "\n");
    mps2_sh_write0(line);
}

static int mps2_run_periodic(uint32_t n_ticks)
{
    static gear_app app; /* caller-owned task state, ~0.5 KiB */
    gear_params p;
    int rc;
    gear_params_table1(&p);
    gear_cmd_script_demo(&mps2_ctx.script);
    rc = gear_app_init(&app, &p, 1000000u / MPS2_TICK_HZ);
    if (rc == GEAR_OK) {
        mps2_systick_start(MPS2_CORE_HZ, MPS2_TICK_HZ);
        rc = gear_app_run(&app, &mps2_port, n_ticks);
    }
    mps2_report_periodic(&app, rc);
    return rc == GEAR_OK ? MPS2_EXIT_OK : MPS2_EXIT_FAIL;
}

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

static int mps2_dispatch(const char *mode)
{
    if (*mode == '\0' || mps2_word_is(mode, "selftest")) {
        return gear_app_selftest(&mps2_port) == GEAR_OK ? MPS2_EXIT_OK
                                                        : MPS2_EXIT_FAIL;
    }
    if (mps2_word_is(mode, "periodic")) {
        return mps2_run_periodic(mps2_arg_u32(mode, UINT32_MAX));
    }
    if (mps2_word_is(mode, "bench")) {
        mps2_systick_start(MPS2_CORE_HZ, MPS2_TICK_HZ);
        return mps2_bench(mps2_arg_u32(mode, 1000u));
    }
    if (mps2_word_is(mode, "fault")) {
        __asm__ volatile("udf #0");
    }
    mps2_sh_write0("usage: selftest | periodic [N] | bench [N] | fault\n");
    return MPS2_EXIT_USAGE;
}

int main(void)
{
    static char cmdline[128];
    mps2_faults_enable();
    if (mps2_sh_cmdline(cmdline, sizeof cmdline) != 0) {
        cmdline[0] = '\0';
    }
    /* QEMU passes "<image path> <-append text>": skip the image path. */
    return mps2_dispatch(mps2_skip_word(cmdline));
}

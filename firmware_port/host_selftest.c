/*
 * host_selftest.c - the firmware example's modes on the host: the same
 * app/ code and core sources, compiled with the host gcc (-std=c99
 * -ffp-contract=off -O2), behind a host gear_port (stdout, a simulated
 * tick source, the same scripted commands). Its rows must equal the MPS2
 * images' rows bit for bit (test_firmware.sh compares them).
 *
 *   host_selftest [MODE [N]]   MODE as gear_app_main (default selftest)
 * Exit code 0 on success, 1 on failure, 2 on a bad argument.
 */
#include <stdio.h>
#include <stdlib.h>

#include "gear_app.h"
#include "gear_fmt.h"
#include "gear_port.h"

/* Host board context: a tick counter advanced by wait(), the script. */
typedef struct host_ctx {
    uint32_t now; /* ticks elapsed (simulated: one per wait) */
    gear_cmd_script script;
} host_ctx;

static uint32_t host_ticks(void *ctx)
{
    return ((host_ctx *)ctx)->now;
}

static void host_wait(void *ctx)
{
    ((host_ctx *)ctx)->now++;
}

static void host_write(void *ctx, const char *text)
{
    (void)ctx;
    fputs(text, stdout);
}

static int host_read(void *ctx, float *tin_Nm, float *tout_Nm)
{
    return gear_cmd_script_read(&((host_ctx *)ctx)->script, tin_Nm, tout_Nm);
}

static void host_publish(void *ctx, const gear_port_sample *s)
{
    char line[GEAR_FMT_ROW_MAX];
    (void)ctx;
    (void)gear_app_format_sample(line, s);
    fputs(line, stdout);
}

int main(int argc, char **argv)
{
    static host_ctx ctx;
    const gear_port port = {&ctx,       host_ticks, host_wait,
                            host_write, host_read,  host_publish};
    const char *mode = argc > 1 ? argv[1] : "selftest";
    unsigned long n = argc > 2 ? strtoul(argv[2], NULL, 10) : 0xFFFFFFFFul;
    int rc;
    gear_cmd_script_demo(&ctx.script);
    rc = gear_app_main(&port, mode, (uint32_t)n);
    if (rc == 2) {
        fprintf(stderr, "usage: host_selftest [selftest | selftest-exact | "
                        "periodic | periodic-rk4 | periodic-header [N]]\n");
    }
    return rc;
}

/*
 * host_selftest.c - the firmware example's self-test and periodic task on
 * the host: the same app/ code and core sources, compiled with the host gcc
 * (-std=c99 -ffp-contract=off -O2), behind a host gear_port (stdout, a
 * simulated tick source, the same scripted commands). Its rows must equal
 * the MPS2 images' rows bit for bit (test_firmware.sh compares them).
 *
 *   host_selftest [selftest | periodic [N]]
 * Exit code 0 on success, 1 on failure, 2 on a bad argument.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gear_app.h"
#include "gear_fmt.h"
#include "gear_port.h"

/* Host board context: a tick counter advanced by wait(), the script. */
typedef struct host_ctx {
    uint32_t now;           /* ticks elapsed (simulated) */
    gear_cmd_script script;
} host_ctx;

static uint32_t host_ticks(void *ctx) { return ((host_ctx *)ctx)->now; }

static void host_wait(void *ctx) { ((host_ctx *)ctx)->now++; }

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

static int host_periodic(const gear_port *port, host_ctx *ctx, uint32_t n)
{
    static gear_app app;
    gear_params p;
    int rc;
    gear_params_table1(&p);
    gear_cmd_script_demo(&ctx->script);
    rc = gear_app_init(&app, &p, 1000u);
    if (rc == GEAR_OK) {
        rc = gear_app_run(&app, port, n);
    }
    /* Same text as the board; "late" is timing, not a result: left out. */
    printf("periodic: %s ticks=%u substeps=%u\n", rc == 0 ? "ok" : "FAIL",
           (unsigned)app.done, (unsigned)app.substeps);
    return rc == GEAR_OK ? 0 : 1;
}

int main(int argc, char **argv)
{
    static host_ctx ctx;
    const gear_port port = {&ctx, host_ticks, host_wait, host_write,
                            host_read, host_publish};
    const char *mode = argc > 1 ? argv[1] : "selftest";
    if (strcmp(mode, "selftest") == 0) {
        return gear_app_selftest(&port) == GEAR_OK ? 0 : 1;
    }
    if (strcmp(mode, "periodic") == 0) {
        unsigned long n = argc > 2 ? strtoul(argv[2], NULL, 10) : 0xFFFFFFFFul;
        return host_periodic(&port, &ctx, (uint32_t)n);
    }
    fprintf(stderr, "usage: host_selftest [selftest | periodic [N]]\n");
    return 2;
}

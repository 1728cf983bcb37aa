/*
 * gear_hil_options.c - the --hil command-line options, parsed and checked
 * here so the CLI only forwards name/value pairs (see gear_hil.h).
 */
#include "gear_hil.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gear_frames.h"

const gear_hil_option_spec gear_hil_option_specs[] = {
    {"--can", 1,
     "SPEC        socketcan:IFACE | socketcand:HOST:PORT (PORT 0 = any free)"},
    {"--can-base", 1,
     "ID     CAN base ID, default 0x100 (frames at base+0x00..0x17)"},
    {"--period-us", 1, "N     tick period, default 1000"},
    {"--lockstep", 0, "         one tick per valid command frame, no clock"},
    {"--watchdog-ms", 1,
     "N   no valid command for N ms -> torques 0 (default 50, 0 off)"},
    {"--log", 1, "FILE          candump -L log of every frame in and out"},
    {"--duration", 1,
     "S       stop after S s of simulated time (default: on SIGINT/SIGTERM)"},
    {"--rt", 0, "               SCHED_FIFO + mlockall where permitted"},
    {"--rt-priority", 1, "N   SCHED_FIFO priority for --rt (default 50)"},
    {"--spin-us", 1,
     "N       wake N us early and spin to each deadline (less jitter, more "
     "CPU)"},
    {NULL, 0, NULL}};

static int parse_ulong(const char *v, unsigned long lo, unsigned long hi,
                       int base, unsigned long *out)
{
    char *end;
    unsigned long x;
    if (v == NULL || *v == '\0' || *v == '-' || *v == '+' || *v == ' ')
        return -1;
    errno = 0;
    x = strtoul(v, &end, base);
    if (errno != 0 || *end != '\0' || x < lo || x > hi)
        return -1;
    *out = x;
    return 0;
}

int gear_hil_option_set(gear_hil_options *o, const char *name,
                        const char *value, char *msg, size_t msglen)
{
    unsigned long u;
    const char *v = value != NULL ? value : "";
    if (strcmp(name, "--can") == 0) {
        if (*v == '\0') {
            snprintf(msg, msglen,
                     "--can needs socketcan:IFACE or socketcand:HOST:PORT");
            return -1;
        }
        o->can = v;
    } else if (strcmp(name, "--can-base") == 0) {
        if (parse_ulong(v, 0, GEAR_CAN_BASE_MAX, 0, &u) != 0) {
            snprintf(msg, msglen,
                     "--can-base '%s': expected an ID in 0..0x%X (e.g. 0x100)",
                     v, GEAR_CAN_BASE_MAX);
            return -1;
        }
        o->base_id = (uint32_t)u;
    } else if (strcmp(name, "--period-us") == 0) {
        if (parse_ulong(v, 10, 1000000, 10, &u) != 0) {
            snprintf(msg, msglen,
                     "--period-us '%s': expected an integer in 10..1000000", v);
            return -1;
        }
        o->period_us = (uint32_t)u;
    } else if (strcmp(name, "--lockstep") == 0) {
        o->lockstep = 1;
    } else if (strcmp(name, "--watchdog-ms") == 0) {
        if (parse_ulong(v, 0, 3600000, 10, &u) != 0) {
            snprintf(msg, msglen,
                     "--watchdog-ms '%s': expected an integer in 0..3600000",
                     v);
            return -1;
        }
        o->watchdog_ms = (uint32_t)u;
    } else if (strcmp(name, "--log") == 0) {
        if (*v == '\0') {
            snprintf(msg, msglen, "--log needs a file name");
            return -1;
        }
        o->log_path = v;
    } else if (strcmp(name, "--duration") == 0) {
        char *end;
        double d;
        errno = 0;
        d = strtod(v, &end);
        if (*v == '\0' || *end != '\0' || errno != 0 || !isfinite(d) ||
            d < 0.0) {
            snprintf(msg, msglen, "--duration '%s': expected seconds >= 0", v);
            return -1;
        }
        o->duration_s = d;
    } else if (strcmp(name, "--rt") == 0) {
        o->rt = 1;
    } else if (strcmp(name, "--spin-us") == 0) {
        if (parse_ulong(v, 0, 100000, 10, &u) != 0) {
            snprintf(msg, msglen, "--spin-us '%s': expected 0..100000", v);
            return -1;
        }
        o->spin_us = (uint32_t)u;
    } else if (strcmp(name, "--rt-priority") == 0) {
        if (parse_ulong(v, 1, 99, 10, &u) != 0) {
            snprintf(msg, msglen, "--rt-priority '%s': expected 1..99", v);
            return -1;
        }
        o->rt_priority = (int)u;
    } else {
        snprintf(msg, msglen, "unknown HIL option %s", name);
        return -1;
    }
    return 0;
}

/*
 * gear_port.h - the board shims the gearc firmware example needs, bound
 * through one callbacks-plus-context struct (like littlefs's block-device
 * config). The core knows nothing of this header; the application calls
 * the core and talks to the board only through a gear_port.
 *
 * Ownership: the board owns *ctx and the struct; the application borrows
 * both for as long as it runs. Callbacks are called from the application's
 * thread (the main loop), never from an interrupt, and need not be
 * re-entrant.
 */
#ifndef GEAR_PORT_H
#define GEAR_PORT_H

#include <stdint.h>

#include "gear/gear.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a periodic task publishes after each tick. Borrowed for the call. */
typedef struct gear_port_sample {
    uint32_t tick;           /* tick index k: the state is at t = (k+1) T */
    double t_s;              /* time of the state, s, from the RK4 counter */
    uint32_t substeps;       /* RK4 steps taken in this tick */
    float tin_Nm, tout_Nm;   /* torque command held during the tick, N m */
    const gear_state *state; /* state after the tick (relative coordinates) */
    const gear_model *model; /* for gear_state_absolute() */
} gear_port_sample;

typedef struct gear_port {
    void *ctx; /* board driver state, passed to every callback */

    /* Periods elapsed since the tick source started (1 kHz SysTick on
     * MPS2); monotonic, wraps at 2^32. Required for the periodic task. */
    uint32_t (*ticks)(void *ctx);

    /* Idle until an interrupt may have changed something (WFI); may be
     * NULL (busy wait). */
    void (*wait)(void *ctx);

    /* Write a NUL-terminated text line to the console/log. Required. */
    void (*write)(void *ctx, const char *text);

    /* Torque command for the coming tick, N m. Returns 1 when *tin_Nm and
     * *tout_Nm hold a new command, 0 to keep the previous one, negative to
     * stop the task (end of a scripted source). Called once per tick. */
    int (*read_command)(void *ctx, float *tin_Nm, float *tout_Nm);

    /* Publish the state after a tick (CAN frame, log line, ...); may be
     * NULL. Must not keep the sample's pointers. */
    void (*publish)(void *ctx, const gear_port_sample *sample);
} gear_port;

#ifdef __cplusplus
}
#endif

#endif /* GEAR_PORT_H */

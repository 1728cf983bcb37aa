/*
 * gear_cmd_script.c - a scripted torque-command source: replays a table of
 * (tick, T_in, T_out) points, one read per tick. On QEMU and on the host it
 * stands in for the CAN mailbox a real board's read_command would poll.
 */
#include "gear_app.h"

/* Demo scenario (N m): start 35/0, load 10 at tick 8, motor reversed at
 * tick 14, all off at tick 20. Ticks of 1 ms. */
static const gear_cmd_point gear_cmd_demo_points[] = {
    {0u, 35.0f, 0.0f},
    {8u, 35.0f, 10.0f},
    {14u, -35.0f, 10.0f},
    {20u, 0.0f, 0.0f},
};

void gear_cmd_script_demo(gear_cmd_script *self)
{
    self->points = gear_cmd_demo_points;
    self->n = sizeof gear_cmd_demo_points / sizeof gear_cmd_demo_points[0];
    self->next = 0u;
    self->tick = 0u;
    self->end_tick = 24u;
}

int gear_cmd_script_read(void *script, float *tin_Nm, float *tout_Nm)
{
    gear_cmd_script *self = (gear_cmd_script *)script;
    int fresh = 0;
    if (self->tick >= self->end_tick) {
        return -1;
    }
    while (self->next < self->n &&
           self->points[self->next].tick <= self->tick) {
        *tin_Nm = self->points[self->next].tin_Nm;
        *tout_Nm = self->points[self->next].tout_Nm;
        self->next++;
        fresh = 1;
    }
    self->tick++;
    return fresh;
}

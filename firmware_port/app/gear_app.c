/*
 * gear_app.c - the periodic task: one tick of T seconds = `substeps` RK4
 * steps of h = T / substeps with the torque command held over the tick.
 * Time comes from the stepper's integer counter (t = n h), never t += h.
 */
#include "gear_app.h"

#include <math.h>

#include "gear_fmt.h"

/* RK4 steps needed to cover T with steps no longer than h: ceil(T / h),
 * with a relative guard so that T / h = N (1 + tiny) still gives N. */
static uint32_t gear_app_substeps(double period_s, double h)
{
    double n = ceil(period_s / h * (1.0 - 1e-12));
    return n < 1.0 ? 1u : (uint32_t)n;
}

static int gear_app_start(gear_app *self)
{
    gear_state s0;
    double h;
    int err;
    h = gear_auto_step(&self->model, self->period_s);
    if (!(h > 0.0)) {
        return GEAR_ERR_STEP;
    }
    self->substeps = gear_app_substeps(self->period_s, h);
    err = gear_state_init(&s0, &self->model, GEAR_START_REST, 0.0, 0.0, 0.0);
    if (err != GEAR_OK) {
        return err;
    }
    return gear_rk4_init(&self->rk4, &self->model, &s0,
                         self->period_s / (double)self->substeps, 0.0);
}

int gear_app_init(gear_app *self, const gear_params *p, uint32_t period_us)
{
    int err;
    if (self == NULL || p == NULL) {
        return GEAR_ERR_NULL;
    }
    if (period_us == 0u) {
        return GEAR_ERR_STEP;
    }
    self->params = *p;
    err = gear_model_init(&self->model, &self->params);
    if (err != GEAR_OK) {
        return err;
    }
    self->period_s = (double)period_us * 1e-6;
    self->done = 0u;
    self->late = 0u;
    self->tin_Nm = 0.0f;
    self->tout_Nm = 0.0f;
    gear_model_set_torques(&self->model, GEAR_R(0.0), GEAR_R(0.0));
    return gear_app_start(self);
}

static void gear_app_apply(gear_app *self, float tin_Nm, float tout_Nm)
{
    self->tin_Nm = tin_Nm;
    self->tout_Nm = tout_Nm;
    gear_model_set_torques(&self->model, (gear_real)tin_Nm,
                           (gear_real)tout_Nm);
    gear_rk4_inputs_changed(&self->rk4);
}

static void gear_app_publish(const gear_app *self, const gear_port *port)
{
    gear_port_sample s;
    if (port->publish == NULL) {
        return;
    }
    s.tick = self->done;
    s.t_s = (double)gear_rk4_time(&self->rk4);
    s.substeps = self->substeps;
    s.tin_Nm = self->tin_Nm;
    s.tout_Nm = self->tout_Nm;
    s.state = &self->rk4.s;
    s.model = &self->model;
    port->publish(port->ctx, &s);
}

int gear_app_tick(gear_app *self, const gear_port *port)
{
    float tin_Nm = self->tin_Nm, tout_Nm = self->tout_Nm;
    uint32_t i;
    int rc = port->read_command(port->ctx, &tin_Nm, &tout_Nm);
    if (rc < 0) {
        return 1;
    }
    if (rc > 0) {
        gear_app_apply(self, tin_Nm, tout_Nm);
    }
    for (i = 0u; i < self->substeps; ++i) {
        gear_rk4_step(&self->rk4);
    }
    if (!gear_state_finite(&self->rk4.s)) {
        return GEAR_ERR_DIVERGED;
    }
    gear_app_publish(self, port);
    self->done++;
    return 0;
}

int gear_app_run(gear_app *self, const gear_port *port, uint32_t n_ticks)
{
    uint32_t start = port->ticks(port->ctx);
    while (self->done < n_ticks) {
        int rc;
        if (port->ticks(port->ctx) - start <= self->done) {
            if (port->wait != NULL) {
                port->wait(port->ctx);
            }
            continue;
        }
        rc = gear_app_tick(self, port);
        if (rc != 0) {
            return rc > 0 ? 0 : rc;
        }
        if (port->ticks(port->ctx) - start > self->done) {
            self->late++; /* the next tick fired before this one finished */
        }
    }
    return 0;
}

char *gear_app_format_sample(char *out, const gear_port_sample *s)
{
    return gear_fmt_row(out, "P", s->tick, s->t_s, s->state, s->model);
}

/*
 * gear_app.c - the periodic task. One tick of T seconds with the torque
 * command held over it (as a CAN command is), either
 *   EXACT: one step of the exact discretisation, x <- Phi x + Gamma0 u
 *          (gear_discrete_step_torques; the default for the linear model), or
 *   RK4:   `substeps` classic RK4 steps of h = T / substeps.
 * Time comes from the steppers' integer counters (t = n h), never t += h.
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

static int gear_app_start_rk4(gear_app *self, const gear_state *s0)
{
    double h = gear_auto_step(&self->model, self->period_s);
    if (!(h > 0.0)) {
        return GEAR_ERR_STEP;
    }
    self->substeps = gear_app_substeps(self->period_s, h);
    return gear_rk4_init(&self->step.rk4, &self->model, s0,
                         self->period_s / (double)self->substeps, 0.0);
}

static int gear_app_start_exact(gear_app *self, const gear_state *s0,
                                const gear_discrete_matrices *mats)
{
    self->substeps = 1u;
    if (mats == NULL) {
        return gear_discrete_init(&self->step.exact, &self->model, s0,
                                  self->period_s, 0.0, GEAR_DISCRETE_EXACT);
    }
    if (mats->kind != GEAR_DISCRETE_EXACT ||
        !(fabs(mats->h - self->period_s) <= 1e-12 * self->period_s)) {
        return GEAR_ERR_RANGE; /* exported for another tick or kind */
    }
    return gear_discrete_init_matrices(&self->step.exact, &self->model, s0,
                                       mats, 0.0);
}

static int gear_app_start(gear_app *self, const gear_app_config *cfg)
{
    gear_state s0;
    int err =
        gear_state_init(&s0, &self->model, GEAR_START_REST, 0.0, 0.0, 0.0);
    if (err != GEAR_OK) {
        return err;
    }
    self->stepper = cfg->stepper;
    if (self->stepper == GEAR_APP_AUTO) {
        self->stepper =
            gear_model_is_linear(&self->model) ? GEAR_APP_EXACT : GEAR_APP_RK4;
    }
    if (self->stepper == GEAR_APP_EXACT) {
        return gear_app_start_exact(self, &s0, cfg->mats);
    }
    if (self->stepper == GEAR_APP_RK4) {
        return gear_app_start_rk4(self, &s0);
    }
    return GEAR_ERR_RANGE;
}

int gear_app_init(gear_app *self, const gear_params *p,
                  const gear_app_config *cfg)
{
    int err;
    if (self == NULL || p == NULL || cfg == NULL) {
        return GEAR_ERR_NULL;
    }
    if (cfg->period_us == 0u) {
        return GEAR_ERR_STEP;
    }
    self->params = *p;
    err = gear_model_init(&self->model, &self->params);
    if (err != GEAR_OK) {
        return err;
    }
    self->period_s = (double)cfg->period_us * 1e-6;
    self->done = 0u;
    self->late = 0u;
    self->tin_Nm = 0.0f;
    self->tout_Nm = 0.0f;
    gear_model_set_torques(&self->model, GEAR_R(0.0), GEAR_R(0.0));
    return gear_app_start(self, cfg);
}

const gear_state *gear_app_state(const gear_app *self)
{
    return self->stepper == GEAR_APP_EXACT ? &self->step.exact.s
                                           : &self->step.rk4.s;
}

double gear_app_time(const gear_app *self)
{
    return self->stepper == GEAR_APP_EXACT
               ? (double)gear_discrete_time(&self->step.exact)
               : (double)gear_rk4_time(&self->step.rk4);
}

static void gear_app_apply(gear_app *self, float tin_Nm, float tout_Nm)
{
    self->tin_Nm = tin_Nm;
    self->tout_Nm = tout_Nm;
    gear_model_set_torques(&self->model, (gear_real)tin_Nm, (gear_real)tout_Nm);
    if (self->stepper == GEAR_APP_RK4) {
        gear_rk4_inputs_changed(&self->step.rk4);
    }
}

static void gear_app_publish(const gear_app *self, const gear_port *port)
{
    gear_port_sample s;
    if (port->publish == NULL) {
        return;
    }
    s.tick = self->done;
    s.t_s = gear_app_time(self);
    s.substeps = self->substeps;
    s.tin_Nm = self->tin_Nm;
    s.tout_Nm = self->tout_Nm;
    s.state = gear_app_state(self);
    s.model = &self->model;
    port->publish(port->ctx, &s);
}

/* Advance one tick with the command in force. */
static void gear_app_advance(gear_app *self)
{
    uint32_t i;
    if (self->stepper == GEAR_APP_EXACT) {
        gear_discrete_step_torques(&self->step.exact, (gear_real)self->tin_Nm,
                                   (gear_real)self->tout_Nm);
        return;
    }
    for (i = 0u; i < self->substeps; ++i) {
        gear_rk4_step(&self->step.rk4);
    }
}

int gear_app_tick(gear_app *self, const gear_port *port)
{
    float tin_Nm = self->tin_Nm, tout_Nm = self->tout_Nm;
    int rc = port->read_command(port->ctx, &tin_Nm, &tout_Nm);
    if (rc < 0) {
        return 1;
    }
    if (rc > 0) {
        gear_app_apply(self, tin_Nm, tout_Nm);
    }
    gear_app_advance(self);
    if (!gear_state_finite(gear_app_state(self))) {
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

/* gear_solve_fast.c - batch solvers on the fast paths of the linear model
 * (RK4 propagator, exact discretisation), the --check figures and the
 * exporter of the exact step's matrices (gear_solve_fast.h). */
#define _POSIX_C_SOURCE 200809L
#include "gear_solve_fast.h"
#include "gear_fmt.h"
#include "gear_output.h"
#include "gear_solve_energy.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "gear/gear_tick.h"
#include "gear/gear_version.h"

/* Rows at k output_dt, steps_per_row steps of the stepper between them. */
static int run_rows(const gear_run *r, gear_discrete *ds, uint64_t per_row,
                    const char *name, gear_row_sink sink, void *ctx, char *msg)
{
    gear_row row;
    uint64_t k, i;
    for (k = 0; k < r->n_rows; ++k) {
        if (k > 0) {
            for (i = 0; i < per_row; ++i) {
                gear_discrete_step(ds);
            }
            if (!gear_state_finite(&ds->s)) {
                snprintf(msg, GEAR_CASE_MSG,
                         "%s: the solution went non-finite by t = %.6g s", name,
                         gear_run_row_time(r, k));
                return 1;
            }
        }
        gear_run_row(r, &ds->s, gear_run_row_time(r, k), &row);
        if (sink(ctx, &row) != 0) {
            snprintf(msg, GEAR_CASE_MSG, "output failed at t = %.6g s", row.t);
            return 1;
        }
    }
    return 0;
}

int gear_solve_rk4_fast(const gear_run *r, gear_row_sink sink, void *ctx,
                        gear_stats *st, char *msg)
{
    gear_discrete ds;
    int err;
    const int energy = r->model.quad != NULL;
    if (!gear_model_is_linear(&r->model)) {
        /* the stage-wise core (with the energy terms, when attached) */
        return energy ? gear_solve_rk4_energy(r, sink, ctx, st, msg)
                      : gear_solve_rk4(r, sink, ctx, st, msg);
    }
    err = gear_discrete_init(&ds, &r->model, &r->s0, r->h, 0.0,
                             GEAR_DISCRETE_RK4);
    if (err != GEAR_OK) {
        snprintf(msg, GEAR_CASE_MSG, "rk4: %s", gear_strerror(err));
        return 1;
    }
    snprintf(st->desc, sizeof st->desc,
             "rk4 (propagator matrix), h = %.6g s (%llu per output, "
             "h |lambda_max| = %.3g)",
             r->h, (unsigned long long)r->steps_per_row,
             r->h * r->model.lambda_max);
    if (energy) {
        if (gear_energy_rows_propagator(r, &ds, r->steps_per_row, sink, ctx,
                                        msg) != 0) {
            return 1;
        }
        st->steps = (long)ds.n;
        st->rhs_evals = 0;
        return 0;
    }
    if (run_rows(r, &ds, r->steps_per_row, "rk4", sink, ctx, msg) != 0) {
        return 1;
    }
    st->steps = (long)ds.n;
    st->rhs_evals = 0;
    return 0;
}

double gear_exact_step(const gear_run *r)
{
    return r->h_exact; /* dt, or automatic (gear_run_step.c) */
}

int gear_exact_stepper(const gear_run *r, gear_discrete *ds, uint64_t *per_row,
                       gear_stats *st, char *msg)
{
    const double h = gear_exact_step(r);
    int err;
    *per_row = (uint64_t)floor(r->c->output_dt / h + 0.5);
    if (!gear_model_is_linear(&r->model)) {
        snprintf(msg, GEAR_CASE_MSG,
                 "exact: needs the linear model (constant mesh stiffness, no "
                 "backlash); use rk4 or arkode");
        return 1;
    }
    err =
        gear_discrete_init(ds, &r->model, &r->s0, h, 0.0, GEAR_DISCRETE_EXACT);
    if (err != GEAR_OK) {
        snprintf(msg, GEAR_CASE_MSG, "exact: %s", gear_strerror(err));
        return 1;
    }
    snprintf(st->desc, sizeof st->desc,
             "exact (e^{hA}, first-order hold), h = %.6g s (%llu per output)",
             h, (unsigned long long)*per_row);
    return 0;
}

int gear_solve_exact(const gear_run *r, gear_row_sink sink, void *ctx,
                     gear_stats *st, char *msg)
{
    gear_discrete ds;
    uint64_t per_row;
    if (gear_exact_stepper(r, &ds, &per_row, st, msg) != 0) {
        return 1;
    }
    if (run_rows(r, &ds, per_row, "exact", sink, ctx, msg) != 0) {
        return 1;
    }
    st->steps = (long)ds.n;
    st->rhs_evals = 0;
    return 0;
}

void gear_fast_check(const gear_run *r, FILE *f)
{
    gear_discrete_matrices mats;
    const double he = gear_exact_step(r);
    if (!gear_model_is_linear(&r->model)) {
        fprintf(f,
                "  linear model: no (rk4 is stage-wise; exact unavailable)\n");
        return;
    }
    fprintf(f, "  linear model: yes (rk4 uses the propagator matrix R; "
               "rk4-stagewise forces the stage-wise core)\n");
    if (gear_discrete_matrices_compute(&mats, &r->c->p, he,
                                       GEAR_DISCRETE_EXACT) == GEAR_OK) {
        fprintf(f,
                "  exact step h = %.6g s: spectral radius of Phi = e^{hA} "
                "(vibration block) = %.15g\n",
                he, gear_discrete_spectral_radius(&mats));
    }
}

/* ------------------------------------------------------------ exporter */

static void put_matrix(FILE *f, const char *type, const char *name,
                       const double *v, int rows, int cols, int is_float,
                       double diag)
{
    int i, j;
    fprintf(f, "static const %s %s[%d][%d] = {\n", type, name, rows, cols);
    for (i = 0; i < rows; ++i) {
        fputs("    {", f);
        for (j = 0; j < cols; ++j) {
            const double x = v[i * cols + j] + (i == j ? diag : 0.0);
            char b[GEAR_FMT_MAX];
            if (is_float) {
                gear_fmt_float((float)x, b);
                fprintf(f, "%s%sf", j ? ", " : "", b);
            } else {
                gear_fmt_double(x, b);
                fprintf(f, "%s%s", j ? ", " : "", b);
            }
        }
        fprintf(f, "}%s\n", i + 1 < rows ? "," : "");
    }
    fputs("};\n", f);
}

static void put_block(FILE *f, const char *field, const double *v, int rows,
                      int cols, int last)
{
    int i, j;
    fprintf(f, "    .%s = {\n", field);
    for (i = 0; i < rows; ++i) {
        fputs("        {", f);
        for (j = 0; j < cols; ++j) {
            char b[GEAR_FMT_MAX];
            gear_fmt_double(v[i * cols + j], b);
            fprintf(f, "%s%s", j ? ", " : "", b);
        }
        fprintf(f, "}%s\n", i + 1 < rows ? "," : "");
    }
    fprintf(f, "    }%s\n", last ? "" : ",");
}

/* One real of the table: the shortest decimal that reads back to the
 * double, or (float) to the float nearest the double (what the float
 * build's (gear_real) cast gives), as a float literal. */
static void put_real(FILE *f, double v, int is_float, const char *sep)
{
    char b[GEAR_FMT_MAX];
    if (is_float) {
        gear_fmt_float((float)v, b);
        fprintf(f, "%sf%s", b, sep);
    } else {
        gear_fmt_double(v, b);
        fprintf(f, "%s%s", b, sep);
    }
}

static void put_reals(FILE *f, const char *field, const double *v, int n,
                      int is_float)
{
    int i;
    fprintf(f, "        .%s = {", field);
    for (i = 0; i < n; ++i) {
        put_real(f, v[i], is_float, i + 1 < n ? ", " : "");
    }
    fputs("},\n", f);
}

static void put_rows(FILE *f, const char *field, const double *v, int rows,
                     int cols, int is_float)
{
    int i, j;
    fprintf(f, "        .%s = {\n", field);
    for (i = 0; i < rows; ++i) {
        fputs("            {", f);
        for (j = 0; j < cols; ++j) {
            put_real(f, v[i * cols + j], is_float, j + 1 < cols ? ", " : "");
        }
        fprintf(f, "}%s\n", i + 1 < rows ? "," : "");
    }
    fputs("        },\n", f);
}

/* The float build's split of the step h (gear_split_double, then the
 * Dekker split of gear_discrete_coef_init), in float arithmetic. */
static void float_split(double h, float out[4])
{
    volatile float hi = (float)h;
    const float h_r = hi;
    const float split = 4097.0f * h_r;
    const float h_hi = split - (split - h_r);
    out[0] = h_r;
    out[1] = (float)(h - (double)h_r);
    out[2] = h_hi;
    out[3] = h_r - h_hi;
}

/* The table's modal form (gear_tick_modal), double values as put_rows. */
static void put_tick_modal(FILE *f, const gear_tick_modal *mo, int is_float)
{
    int b;
    fprintf(f, "        .on = %uu,\n        .p = {\n", (unsigned)mo->on);
    for (b = 0; b < 3; ++b) {
        const gear_tick_pair *pr = &mo->p[b];
        fputs("            {", f);
        put_reals(f, "b", pr->b, 4, is_float);
        put_reals(f, "g", pr->g, 4, is_float);
        put_reals(f, "hkv", pr->hkv, 2, is_float);
        put_reals(f, "ks", pr->ks, 2, is_float);
        put_reals(f, "kv", pr->kv, 2, is_float);
        fprintf(f, "            }%s\n", b < 2 ? "," : "");
    }
    fputs("        },\n", f);
    put_rows(f, "V", &mo->V[0][0], GEAR_NZ, GEAR_NZ, is_float);
    put_rows(f, "W", &mo->W[0][0], GEAR_NZ, GEAR_NZ, is_float);
    /* the tick's step: the full step's code only for a table that needs it */
    fprintf(f, "        .step = %s}};\n",
            mo->on ? "gear_tick_step_modal" : "gear_tick_step_full");
}

/* The tick runtime's table (gear_tick.h) for one build: the double table's
 * values, rounded to float for the float build, whose split of h is its own. */
static void put_tick_table(FILE *f, const gear_tick_table *t, int is_float)
{
    const gear_discrete_coef *c = &t->c;
    double split[4];
    int i;
    if (is_float) {
        float s[4];
        float_split(c->h_r, s);
        for (i = 0; i < 4; ++i) {
            split[i] = (double)s[i];
        }
    } else {
        split[0] = c->h_r;
        split[1] = c->h_lo;
        split[2] = c->h_hi;
        split[3] = c->h_tail;
    }
    fprintf(f,
            "static const gear_tick_table gearc_tick_table = {\n"
            "    .magic = 0x%08lxu,\n"
            "    .fingerprint = 0x%08lxu,\n"
            "    .tick_us = %luu,\n"
            "    .tick_s = ",
            (unsigned long)((t->magic & ~0xffu) | (is_float ? 4u : 8u)),
            (unsigned long)t->fingerprint, (unsigned long)t->tick_us);
    put_real(f, t->tick_s, is_float, ",\n    .torque_max = ");
    put_real(f, t->torque_max, is_float, ",\n    .c = {\n");
    put_rows(f, "C", &c->C[0][0], GEAR_NZ, GEAR_NX, is_float);
    put_rows(f, "Gu", &c->Gu[0][0], 7, GEAR_NX, is_float);
    put_reals(f, "k", c->k, 3, is_float);
    put_reals(f, "w_q", c->w_q, 3, is_float);
    put_reals(f, "th_q", c->th_q, 3, is_float);
    fputs("        .rho = ", f);
    put_real(f, c->rho, is_float, ",\n        .h_r = ");
    put_real(f, split[0], is_float, ",\n        .h_lo = ");
    put_real(f, split[1], is_float, ",\n        .h_hi = ");
    put_real(f, split[2], is_float, ",\n        .h_tail = ");
    put_real(f, split[3], is_float, "},\n    .rho = ");
    put_real(f, t->rho, is_float, ",\n    .inv_rg = ");
    put_real(f, t->inv_rg, is_float, ",\n    .kmb = ");
    put_real(f, t->kmb, is_float, ",\n    .qmb = ");
    put_real(f, t->qmb, is_float, ",\n    .mo = {\n");
    put_tick_modal(f, &t->mo, is_float);
}

/* The linear RK4 tick's table (gear_tick.h) for one build, as
 * put_tick_table: the double table's values rounded to float for the float
 * build, whose split of the substep is its own. */
static void put_tick_rk4_table(FILE *f, const gear_tick_rk4_table *t,
                               int is_float)
{
    static const char *const names[] = {
        "torque_max", "rho",    "inv_rg", "inv_Im", "inv_Ip",
        "inv_Ig",     "inv_IL", "kc",     "qc",     "kmb",
        "qmb",        "rp",     "rg",     "fc_rp",  "fc_rg"};
    const double v[] = {t->torque_max, t->rho,    t->inv_rg, t->inv_Im,
                        t->inv_Ip,     t->inv_Ig, t->inv_IL, t->kc,
                        t->qc,         t->kmb,    t->qmb,    t->rp,
                        t->rg,         t->fc_rp,  t->fc_rg};
    char b[GEAR_FMT_MAX];
    size_t i;
    float s[4];
    float_split(t->h_s, s);
    gear_fmt_double(t->h_s, b);
    fprintf(f,
            "static const gear_tick_rk4_table gearc_tick_rk4_table = {\n"
            "    .magic = 0x%08lxu,\n"
            "    .fingerprint = 0x%08lxu,\n"
            "    .tick_us = %luu,\n"
            "    .substeps = %luu,\n"
            "    .h_s = %s,\n"
            "    .h = ",
            (unsigned long)((t->magic & ~0xffu) | (is_float ? 4u : 8u)),
            (unsigned long)t->fingerprint, (unsigned long)t->tick_us,
            (unsigned long)t->substeps, b);
    put_real(f, is_float ? (double)s[0] : t->h, is_float, ",\n    .h_lo = ");
    put_real(f, is_float ? (double)s[1] : t->h_lo, is_float, ",\n");
    for (i = 0; i < sizeof v / sizeof v[0]; ++i) {
        fprintf(f, "    .%s = ", names[i]);
        put_real(f, v[i], is_float,
                 i + 1 < sizeof v / sizeof v[0] ? ",\n" : "};\n");
    }
}

/* The header's RK4 part: gearc_tick_rk4_table for both builds, or why not
 * (rtab NULL: rk4_err). */
static void put_rk4_block(FILE *f, const gear_tick_rk4_table *rtab, int rk4_err)
{
    fputs(
        "#endif\n\n/* The linear RK4 tick's table: gear_tick_init_rk4_table(\n"
        " * &tick, &work, &model, &gearc_tick_rk4_table, &params); the\n"
        " * model's coefficients and the guard's substep from the host. */\n"
        "#if GEAR_REAL_IS_FLOAT\n",
        f);
    if (rtab != NULL) {
        put_tick_rk4_table(f, rtab, 1);
        fputs("#else\n", f);
        put_tick_rk4_table(f, rtab, 0);
    } else {
        fprintf(f, "/* none: %s */\n#else\n/* none */\n",
                gear_strerror(rk4_err));
    }
}

static void write_header(FILE *f, const gear_run *r, long tick_us,
                         const gear_discrete_matrices *m,
                         const gear_tick_table *tab,
                         const gear_tick_rk4_table *rtab, int rk4_err)
{
    const gear_params *p = &r->c->p;
    /* every number as the shortest decimal that reads back to it */
    const double nums[] = {m->h,  p->Im,  p->Ip,  p->Ig, p->IL, p->kc,
                           p->qc, p->kmb, p->qmb, p->rp, p->rg, p->fc};
    char b[sizeof nums / sizeof nums[0]][GEAR_FMT_MAX];
    size_t n;
    static const char *const kinds[2] = {"d", "f"};
    static const char *const types[2] = {"double", "float"};
    char name[64];
    int k;
    for (n = 0; n < sizeof nums / sizeof nums[0]; ++n) {
        gear_fmt_double(nums[n], b[n]);
    }
    fprintf(
        f,
        "/*\n"
        " * Generated by gearc %s --export-discrete %s --tick-us %ld.\n"
        " * Exact discretisation of the gear pair (seed eqs. 1-4) for a tick "
        "of\n"
        " * h = %s s:\n"
        " *   x[n+1] = Phi x[n] + Gamma0 u[n] + Gamma1 (u[n+1] - u[n])\n"
        " *            + Gamma2 (u[n] - 2 u[n+1/2] + u[n+1])\n"
        " * Torques held for the tick (a CAN command): x[n+1] = Phi x[n] + "
        "Gamma0 u[n].\n"
        " * x: relative coordinates of gear.h: th1 (rad, within one "
        "revolution),\n"
        " *    s1 = th1 - th2 (rad), d = rp th2 - rg th3 (m), s2 = th3 - th4 "
        "(rad),\n"
        " *    w1 (rad/s), v1 = w1 - w2, vd = rp w2 - rg w3 (m/s), v2 = w3 - "
        "w4.\n"
        " * u: (Tin N m, Tout N m, 1): the last column carries the preload "
        "fc.\n"
        " * gearc_phi_minus_i_* = Phi - I to full relative accuracy (a "
        "delta-form\n"
        " * step x += (Phi - I) x + ... keeps float accurate). Spectral radius "
        "of\n"
        " * Phi's vibration block: %.15g.\n"
        " * Parameters: Im %s, Ip %s, Ig %s, IL %s,\n"
        " *   kc %s, qc %s, kmb %s, qmb %s,\n"
        " *   rp %s, rg %s, fc %s.\n"
        " * With the gearc core, include gear/gear_tick.h first and call\n"
        " *   gear_tick_init_table(&tick, &gearc_tick_table, &params);\n"
        " * (the tick runtime: no math at boot; the fingerprint is checked\n"
        " * when params is given), or include gear/gear_discrete.h and call\n"
        " *   gear_discrete_init_matrices(&stepper, &model, &s0,\n"
        " *                               &gearc_discrete_mats, 0.0);\n"
        " */\n"
        "#ifndef GEARC_DISCRETE_TICK_H\n#define GEARC_DISCRETE_TICK_H\n\n"
        "#define GEARC_DISCRETE_TICK_US %ldL\n"
        "#define GEARC_DISCRETE_H_S %s\n\n",
        GEAR_VERSION_STRING, r->c->path, tick_us, b[0],
        gear_discrete_spectral_radius(m), b[1], b[2], b[3], b[4], b[5], b[6],
        b[7], b[8], b[9], b[10], b[11], tick_us, b[0]);
    for (k = 0; k < 2; ++k) {
        snprintf(name, sizeof name, "gearc_phi_%s", kinds[k]);
        put_matrix(f, types[k], name, &m->Fm[0][0], GEAR_NX, GEAR_NX, k, 1.0);
        snprintf(name, sizeof name, "gearc_phi_minus_i_%s", kinds[k]);
        put_matrix(f, types[k], name, &m->Fm[0][0], GEAR_NX, GEAR_NX, k, 0.0);
        snprintf(name, sizeof name, "gearc_gamma0_%s", kinds[k]);
        put_matrix(f, types[k], name, &m->G0[0][0], GEAR_NX, GEAR_NU, k, 0.0);
        snprintf(name, sizeof name, "gearc_gamma1_%s", kinds[k]);
        put_matrix(f, types[k], name, &m->G1[0][0], GEAR_NX, GEAR_NU, k, 0.0);
        snprintf(name, sizeof name, "gearc_gamma2_%s", kinds[k]);
        put_matrix(f, types[k], name, &m->G2[0][0], GEAR_NX, GEAR_NU, k, 0.0);
        fputc('\n', f);
    }
    fprintf(f,
            "#ifdef GEAR_DISCRETE_H\n"
            "static const gear_discrete_matrices gearc_discrete_mats = {\n"
            "    .kind = GEAR_DISCRETE_EXACT,\n"
            "    .h = %s,\n",
            b[0]);
    put_block(f, "Fm", &m->Fm[0][0], GEAR_NX, GEAR_NX, 0);
    put_block(f, "G0", &m->G0[0][0], GEAR_NX, GEAR_NU, 0);
    put_block(f, "G1", &m->G1[0][0], GEAR_NX, GEAR_NU, 0);
    put_block(f, "G2", &m->G2[0][0], GEAR_NX, GEAR_NU, 1);
    fputs("};\n#endif /* GEAR_DISCRETE_H */\n\n", f);
    fputs(
        "/* The tick runtime's table (gear/gear_tick.h): "
        "gear_tick_init_table(\n"
        " * &tick, &gearc_tick_table, &params) checks the fingerprint of the\n"
        " * parameters and the tick; no math at boot. */\n"
        "#ifdef GEAR_TICK_H\n#if GEAR_REAL_IS_FLOAT\n",
        f);
    put_tick_table(f, tab, 1);
    fputs("#else\n", f);
    put_tick_table(f, tab, 0);
    put_rk4_block(f, rtab, rk4_err);
    fputs("#endif\n#endif /* GEAR_TICK_H */\n\n#endif /* GEARC_DISCRETE_TICK_H "
          "*/\n",
          f);
}

int gear_export_discrete(const gear_run *r, long tick_us, const char *path,
                         char *msg)
{
    gear_discrete_matrices m;
    gear_tick_table tab;
    gear_tick_rk4_table rtab;
    static gear_output out;
    int rk4_err;
    FILE *f = stdout;
    int err;
    if (tick_us <= 0 || tick_us > 1000000000L) {
        snprintf(msg, GEAR_CASE_MSG,
                 "--tick-us: give the tick as a whole number of microseconds "
                 "in [1, 1e9] (got %ld)",
                 tick_us);
        return 2;
    }
    err = gear_discrete_matrices_compute(&m, &r->c->p, 1e-6 * (double)tick_us,
                                         GEAR_DISCRETE_EXACT);
    if (err != GEAR_OK) {
        snprintf(msg, GEAR_CASE_MSG, "--export-discrete: %s",
                 gear_strerror(err));
        return 2;
    }
    err = gear_tick_table_compute(&tab, &r->c->p, 1e-6 * (double)tick_us);
    /* the linear RK4 tick's table, left out (a comment says why) when its
     * substeps are refused (e.g. more than 1e9 a tick) */
    rk4_err =
        gear_tick_rk4_table_compute(&rtab, &r->c->p, 1e-6 * (double)tick_us);
    if (err != GEAR_OK) {
        snprintf(msg, GEAR_CASE_MSG, "--export-discrete: %s",
                 gear_strerror(err));
        return 2;
    }
    if (path != NULL) {
        err = gear_output_open(&out, path, msg, GEAR_CASE_MSG);
        if (err != 0) {
            return err;
        }
        f = out.f;
    }
    write_header(f, r, tick_us, &m, &tab, rk4_err == GEAR_OK ? &rtab : NULL,
                 rk4_err);
    if (path != NULL) {
        if (gear_output_finish(&out, 1) != 0) {
            snprintf(msg, GEAR_CASE_MSG, "%s: write failed: %s", path,
                     strerror(errno));
            return 1;
        }
    } else if (ferror(f) != 0 || fflush(f) != 0) {
        snprintf(msg, GEAR_CASE_MSG, "stdout: write failed: %s",
                 strerror(errno));
        return 1;
    }
    return 0;
}

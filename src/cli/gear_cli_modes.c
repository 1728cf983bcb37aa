/* gear_cli_modes.c - the table of modes and solvers the CLI dispatches to. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gear_cli.h"
#include "gear_solve_fast.h"
#include "gear_solve_energy.h"
#ifdef GEARC_HAVE_SUNDIALS
#include "gear_arkode.h"
#endif
#ifdef GEARC_HAVE_ANALYSIS
#include "gear_analysis.h"
#endif
#ifdef GEARC_HAVE_HIL
#include "gear_hil.h"
#endif

typedef struct mode_entry {
    const char *option;
    gear_cli_mode mode;
} mode_entry;

static const mode_entry modes[] = {
    {"--batch", GEAR_CLI_BATCH},
    {"--check", GEAR_CLI_CHECK},
    {"--export-discrete", GEAR_CLI_EXPORT},
    {"--modes", GEAR_CLI_MODES},
    {"--mesh-stiffness", GEAR_CLI_MESH_STIFFNESS},
    {"--export-mesh-table", GEAR_CLI_EXPORT_MESH},
#ifdef GEARC_HAVE_HIL
    {"--hil", GEAR_CLI_HIL},
#endif
};

int gear_cli_mode_option(const char *a, gear_cli *o)
{
    size_t i;
    for (i = 0; i < sizeof modes / sizeof modes[0]; ++i) {
        if (strcmp(a, modes[i].option) == 0) {
            o->mode = modes[i].mode;
            return 1;
        }
    }
    return 0;
}

/* Extra options: name -> takes a value (the --hil ones come from
 * gear_hil_option_specs). */
typedef struct extra_entry {
    const char *name;
    int has_value;
} extra_entry;

static const extra_entry extras[] = {
    {"--tick-us", 1},
    {"--format", 1}, /* --batch: csv or mat (default: by -o's extension) */
    {"--rpm", 1},
    {"--points", 1},
};

static int find_extra(const char *a, const char **name, int *has_value)
{
    size_t k;
    for (k = 0; k < sizeof extras / sizeof extras[0]; ++k) {
        if (strcmp(a, extras[k].name) == 0) {
            *name = extras[k].name;
            *has_value = extras[k].has_value;
            return 0;
        }
    }
#ifdef GEARC_HAVE_HIL
    for (k = 0; gear_hil_option_specs[k].name != NULL; ++k) {
        if (strcmp(a, gear_hil_option_specs[k].name) == 0) {
            *name = gear_hil_option_specs[k].name;
            *has_value = gear_hil_option_specs[k].value != NULL;
            return 0;
        }
    }
#endif
    return -1;
}

int gear_cli_extra_option(int argc, char **argv, int *i, gear_cli *o)
{
    const char *name;
    int has_value;
    if (find_extra(argv[*i], &name, &has_value) != 0) {
        return 1;
    }
    if (o->n_extra >= GEAR_CLI_MAXEXTRA) {
        fprintf(stderr,
                "gearc: too many options (at most %d of %s and the "
                "like)\n",
                GEAR_CLI_MAXEXTRA, name);
        return -1;
    }
    o->extra_name[o->n_extra] = name;
    o->extra_value[o->n_extra] = "";
    if (has_value) {
        if (*i + 1 >= argc) {
            fprintf(stderr, "gearc: option %s needs a value\n", name);
            return -1;
        }
        o->extra_value[o->n_extra] = argv[++*i];
    }
    ++o->n_extra;
    return 0;
}

const char *gear_cli_extra(const gear_cli *o, const char *name)
{
    size_t k;
    for (k = o->n_extra; k > 0; --k) {
        if (strcmp(o->extra_name[k - 1], name) == 0) {
            return o->extra_value[k - 1];
        }
    }
    return NULL;
}

#ifdef GEARC_HAVE_SUNDIALS
#define ARKODE(fn) fn
#else
#define ARKODE(fn) NULL
#endif

/* The function of each solver of gear_solver.h (NULL: not built in). */
static const gear_solver_fn solver_fns[GEAR_SOLVER_COUNT] = {
    gear_solve_rk4_fast,                /* rk4 */
    gear_solve_rk4,                     /* rk4-stagewise */
    gear_solve_exact,                   /* exact */
    ARKODE(gear_solve_arkode),          /* arkode */
    ARKODE(gear_solve_arkode_implicit), /* arkode-implicit */
    ARKODE(gear_solve_arkode_rk4),      /* arkode-rk4 */
};

gear_solver_fn gear_cli_solver(gear_solver_id id, char *msg)
{
    const gear_solver_fn fn =
        (unsigned)id < GEAR_SOLVER_COUNT ? solver_fns[id] : NULL;
    if (fn == NULL) {
        snprintf(msg, GEAR_CASE_MSG,
                 "solver '%s': this gearc was built without SUNDIALS: install "
                 "libsundials-dev (apt-get install libsundials-dev) and "
                 "rebuild",
                 gear_solver_name(id));
    }
    return fn;
}

gear_solver_fn gear_cli_summary_prepare(gear_run *r, gear_solver_fn solver,
                                        int *one_pass)
{
    *one_pass = 0;
#ifdef GEARC_HAVE_ANALYSIS
    if (solver == gear_solve_rk4_fast || solver == gear_solve_rk4) {
        /* the energy terms ride along the run (gear_solve_energy.h): on
         * its points with constant torques (the propagator for the linear
         * model unless rk4-stagewise is asked for), with time-varying
         * ones the works too */
        gear_energy_attach(&r->model);
        const int propagator =
            solver == gear_solve_rk4_fast && gear_model_is_linear(&r->model);
        const int points = gear_fast_energy_points(&r->model);
        *one_pass = points ? 2 : 4;
        return propagator ? solver : gear_solve_rk4_energy;
    }
#ifdef GEARC_HAVE_SUNDIALS
    if (solver == gear_solve_arkode && GEAR_NQ >= 6) {
        /* the terms at ARKode's own stages (src/offline), the steps
         * untouched */
        gear_energy_attach(&r->model);
        *one_pass = 6;
        return solver;
    }
#endif
    if (solver == gear_solve_exact && gear_exact_energy_ready(r)) {
        /* closed form from the run's own points (gear_solve_energy.h);
         * with time-varying torques step by step */
        *one_pass = gear_fast_energy_points(&r->model) ? 3 : 5;
        return gear_solve_exact_energy;
    }
#else
    (void)r;
#endif
    return solver;
}

void gear_cli_summary_extra(const gear_run *r, const gear_stats *st,
                            const gear_row *last, int one_pass)
{
#ifdef GEARC_HAVE_ANALYSIS
    gear_energy e;
    if (one_pass && !isfinite(last->q[0])) {
        /* the run could not carry its terms (ARKode's stages not found) */
        fprintf(stderr, "energy balance: the terms could not be taken "
                        "alongside the run; a second pass:\n");
        one_pass = 0;
    }
    if (one_pass) {
        gear_energy_from_run(r, last, st->steps, &e);
        e.one_pass = one_pass;
        gear_energy_print(&e, stderr);
    } else if (gear_energy_balance(r, &e) == 0) {
        gear_energy_print(&e, stderr);
    } else {
        fprintf(stderr, "energy balance: the RK4 solution went non-finite\n");
    }
#else
    (void)r;
    (void)st;
    (void)last;
    (void)one_pass;
#endif
}

void gear_cli_check_extra(const gear_run *r)
{
    gear_fast_check(r, stdout);
}

/* --export-discrete PARAMS --tick-us N [-o HEADER]: the exact step's
 * matrices as a C header (gear_solve_fast.h). */
static int gear_cli_export(const gear_cli *o, const gear_run *r)
{
    char msg[GEAR_CASE_MSG], *end;
    const char *tick = gear_cli_extra(o, "--tick-us");
    long us;
    int rc;
    if (tick == NULL) {
        fprintf(stderr, "gearc: --export-discrete needs --tick-us N\n");
        return 2;
    }
    errno = 0;
    us = strtol(tick, &end, 10);
    if (errno != 0 || end == tick || *end != '\0') {
        fprintf(stderr, "gearc: --tick-us '%s': not a whole number\n", tick);
        return 2;
    }
    rc = gear_export_discrete(r, us, o->out_path, msg);
    if (rc != 0) {
        fprintf(stderr, "gearc: %s\n", msg);
    }
    return rc;
}

#ifdef GEARC_HAVE_HIL
/* A --set KEY=... (or --dt, --t-end, ... which are --set in disguise) of
 * the command line, or NULL. */
static const char *cli_set(const gear_cli *o, const char *key)
{
    size_t k, n = strlen(key);
    for (k = 0; k < o->n_set; ++k) {
        if (strncmp(o->set[k], key, n) == 0 && o->set[k][n] == '=')
            return o->set[k] + n + 1;
    }
    return NULL;
}

/* Options of the command line that --hil does not use: refused by name
 * (exit 2), never ignored in silence. */
static int hil_refuse_unused(const gear_cli *o)
{
    static const struct {
        const char *key, *option, *why;
    } keys[] = {
        {"t_end", "--t-end", "--hil runs until --duration S or a signal"},
        {"output_dt", "--output-dt",
         "--hil sends the state every tick (--period-us, --frames)"},
        {"rtol", "--rtol", "--hil runs rk4 or exact, not ARKode"},
        {"atol", "--atol", "--hil runs rk4 or exact, not ARKode"}};
    size_t k;
    if (o->out_path != NULL) {
        fprintf(stderr, "gearc: -o: --hil writes no CSV (the state goes out "
                        "as CAN frames; --log FILE records them)\n");
        return 2;
    }
    if (o->summary) {
        fprintf(stderr, "gearc: --summary: --hil prints its statistics at "
                        "the end anyway\n");
        return 2;
    }
    for (k = 0; k < o->n_extra; ++k) {
        if (gear_hil_option_find(o->extra_name[k]) == NULL) {
            fprintf(stderr, "gearc: %s: not an option of --hil\n",
                    o->extra_name[k]);
            return 2;
        }
    }
    for (k = 0; k < sizeof keys / sizeof keys[0]; ++k) {
        if (cli_set(o, keys[k].key) != NULL) {
            fprintf(stderr, "gearc: %s (--set %s): not used by --hil: %s\n",
                    keys[k].option, keys[k].key, keys[k].why);
            return 2;
        }
    }
    return 0;
}

/* --hil FILE --can SPEC [--lockstep ...]: the HIL loop (src/hil). */
static int gear_cli_hil(const gear_cli *o, gear_run *r)
{
    gear_hil_options h;
    char msg[256], at[300];
    const gear_solver_id solver = r->c->solver;
    size_t k;
    int rc = hil_refuse_unused(o);
    if (rc != 0)
        return rc;
    gear_hil_options_default(&h);
    h.input_path = o->file;
    for (k = 0; k < o->n_extra; ++k) {
        if (gear_hil_option_set(&h, o->extra_name[k], o->extra_value[k], msg,
                                sizeof msg) != 0) {
            fprintf(stderr, "gearc: %s\n", msg);
            return 2;
        }
    }
    if (solver == GEAR_SOLVER_EXACT) {
        h.exact = 1;
    } else if (solver != GEAR_SOLVER_RK4 &&
               solver != GEAR_SOLVER_RK4_STAGEWISE) {
        fprintf(stderr,
                "gearc: solver '%s' (%s): --hil runs a fixed real-time tick: "
                "--solver rk4 (default) or exact\n",
                gear_solver_name(solver),
                gear_case_origin(r->c, "solver", at, sizeof at));
        return 2;
    }
    /* the largest RK4 substep: --dt / the file's dt, 0 = automatic */
    return gear_hil_run(&h, &r->model, &r->s0,
                        h.exact && cli_set(o, "dt") == NULL ? 0.0 : r->c->dt);
}

/* gearc --dbc [--can-base ID] [--fd] [--period-us N] [--frames ...]: the
 * DBC of the frames, from the frame table the codec uses. */
int gear_cli_dbc(const gear_cli *o)
{
    gear_hil_options h;
    char msg[256];
    size_t k;
    gear_hil_options_default(&h);
    for (k = 0; k < o->n_extra; ++k) {
        if (gear_hil_option_find(o->extra_name[k]) == NULL) {
            fprintf(stderr, "gearc: %s: not an option of --dbc\n",
                    o->extra_name[k]);
            return 2;
        }
        if (gear_hil_option_set(&h, o->extra_name[k], o->extra_value[k], msg,
                                sizeof msg) != 0) {
            fprintf(stderr, "gearc: %s\n", msg);
            return 2;
        }
    }
    if (gear_hil_print_dbc(&h, stdout) != 0 || fflush(stdout) != 0) {
        fprintf(stderr, "gearc: --dbc: write failed\n");
        return 1;
    }
    return 0;
}

void gear_cli_help_extra(FILE *f)
{
    fprintf(f, "hil options (README: Testing a real-time loop):\n");
    gear_hil_options_help(f);
    fprintf(f, "  --solver rk4|exact     the tick: RK4 substeps (--dt: the "
               "largest) or the exact step\n"
               "  --set KEY=VALUE        as for --batch (the file's torque "
               "profiles, t_end and\n"
               "                         output_dt are not used)\n");
}
#else
int gear_cli_dbc(const gear_cli *o)
{
    (void)o;
    fprintf(stderr, "gearc: --dbc: this gearc was built without the HIL "
                    "module\n");
    return 2;
}

void gear_cli_help_extra(FILE *f)
{
    (void)f;
}
#endif

int gear_cli_run_mode(const gear_cli *o, gear_run *r)
{
#ifdef GEARC_HAVE_HIL
    if (o->mode == GEAR_CLI_HIL) {
        return gear_cli_hil(o, r);
    }
#endif
    if (o->mode == GEAR_CLI_EXPORT) {
        return gear_cli_export(o, r);
    }
    if (o->mode == GEAR_CLI_MESH_STIFFNESS || o->mode == GEAR_CLI_EXPORT_MESH) {
        return gear_cli_mesh(o, r);
    }
    if (o->mode == GEAR_CLI_MODES) {
#ifdef GEARC_HAVE_ANALYSIS
        return gear_modes_report(r, gear_cli_extra(o, "--rpm"), stdout);
#else
        fprintf(stderr, "gearc: --modes is not in this build (src/analysis: "
                        "configure with -DGEARC_WITH_ANALYSIS=ON)\n");
        return 2;
#endif
    }
    fprintf(stderr, "gearc: mode %d is not available in this build\n",
            (int)o->mode);
    return 2;
}

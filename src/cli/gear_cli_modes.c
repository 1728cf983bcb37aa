/* gear_cli_modes.c - the table of modes and solvers the CLI dispatches to. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gear_cli.h"
#ifdef GEARC_HAVE_SUNDIALS
#include "gear_arkode.h"
#endif

typedef struct mode_entry {
    const char *option;
    gear_cli_mode mode;
} mode_entry;

static const mode_entry modes[] = {
    {"--batch", GEAR_CLI_BATCH},
    {"--check", GEAR_CLI_CHECK},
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

/* Extra options: name -> takes a value. */
typedef struct extra_entry {
    const char *name;
    int has_value;
} extra_entry;

static const extra_entry extras[] = {
    {"--stagewise", 0},
};

int gear_cli_extra_option(int argc, char **argv, int *i, gear_cli *o)
{
    size_t k;
    for (k = 0; k < sizeof extras / sizeof extras[0]; ++k) {
        if (strcmp(argv[*i], extras[k].name) != 0) {
            continue;
        }
        if (o->n_extra >= GEAR_CLI_MAXEXTRA) {
            return -1;
        }
        o->extra_name[o->n_extra] = extras[k].name;
        o->extra_value[o->n_extra] = "";
        if (extras[k].has_value) {
            if (*i + 1 >= argc) {
                return -1;
            }
            o->extra_value[o->n_extra] = argv[++*i];
        }
        ++o->n_extra;
        return 0;
    }
    return -1;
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

typedef struct solver_entry {
    const char *name;
    gear_solver_fn fn; /* NULL: not built into this gearc */
    const char *missing;
} solver_entry;

static const solver_entry solvers[] = {
    {"rk4", gear_solve_rk4, NULL},
    {"rk4-stagewise", gear_solve_rk4, NULL},
    {"exact", NULL, "the exact stepper is not built yet"},
#ifdef GEARC_HAVE_SUNDIALS
    {"arkode", gear_solve_arkode, NULL},
    {"arkode-implicit", gear_solve_arkode_implicit, NULL},
    {"arkode-rk4", gear_solve_arkode_rk4, NULL},
#else
    {"arkode", NULL,
     "this gearc was built without SUNDIALS: install libsundials-dev "
     "(apt-get install libsundials-dev) and rebuild"},
    {"arkode-implicit", NULL,
     "this gearc was built without SUNDIALS: install libsundials-dev "
     "(apt-get install libsundials-dev) and rebuild"},
    {"arkode-rk4", NULL,
     "this gearc was built without SUNDIALS: install libsundials-dev "
     "(apt-get install libsundials-dev) and rebuild"},
#endif
};

gear_solver_fn gear_cli_solver(const char *name, char *msg)
{
    size_t i;
    for (i = 0; i < sizeof solvers / sizeof solvers[0]; ++i) {
        if (strcmp(name, solvers[i].name) == 0) {
            if (solvers[i].fn == NULL) {
                snprintf(msg, GEAR_CASE_MSG, "solver '%s': %s", name,
                         solvers[i].missing);
            }
            return solvers[i].fn;
        }
    }
    snprintf(msg, GEAR_CASE_MSG, "unknown solver '%s'", name);
    return NULL;
}

void gear_cli_summary_extra(const gear_run *r, const gear_stats *st)
{
    (void)r;
    (void)st;
}

void gear_cli_check_extra(const gear_run *r)
{
    (void)r;
}

int gear_cli_run_mode(const gear_cli *o, gear_run *r)
{
    (void)r;
    fprintf(stderr, "gearc: mode %d is not available in this build\n",
            (int)o->mode);
    return 2;
}

void gear_cli_free(gear_cli *o)
{
    o->n_alias = 0;
}

/*
 * gear_run.h - host side: a loaded case turned into a ready-to-run model,
 * initial state, step and output grid, and the solver interface every
 * solver (rk4, exact, ARKode) implements: rows at t_k = k output_dt.
 */
#ifndef GEAR_RUN_H
#define GEAR_RUN_H

#include <stdint.h>

#include "gear/gear.h"
#include "gear_case.h"

/* One output row: absolute angles (rad) and rates (rad/s) of bodies 1..4. */
typedef struct gear_row {
    double t; /* s, exactly k * output_dt (correctly rounded) */
    double theta[4], omega[4];
    double mesh_deflection_m; /* rp th2 - rg th3 */
    double mesh_rate_mps;     /* d' = rp w2 - rg w3 */
    double mesh_force_N;      /* kmb d + qmb d' */
    double dte_m;             /* rp th2 - rg th3 + fc / kmb (gear_model_dte) */
    double tin_Nm, tout_Nm;   /* inputs at t */
    double x[GEAR_NX];        /* the relative state (gear_x_index) */
    double q[GEAR_NQ];        /* the state's quadratures (gear_model.quad;
                                 the RK4 solvers only, else 0) */
} gear_row;

/* Receives each row in time order; non-zero stops the run. */
typedef int (*gear_row_sink)(void *ctx, const gear_row *row);

/* Counters a solver reports for --summary (0 when not applicable). */
typedef struct gear_stats {
    long steps, rhs_evals, err_fails, newton_iters, lin_solves;
    char desc[224]; /* e.g. "rk4, h = 1.69e-06 s (59 per output)" */
} gear_stats;

typedef struct gear_run {
    gear_case *c;
    gear_model model;
    gear_state s0;
    double h;               /* RK4 step, s (auto or dt) */
    double h_exact;         /* the exact solver's step, s (auto or dt) */
    const char *h_key;      /* the key that sets the step: "dt", "kmb" ... */
    uint64_t steps_per_row; /* output_dt / h */
    uint64_t n_rows;        /* rows including t = 0 */
    double rows_per_second; /* 1/output_dt when it is an integer, else 0 */
    double est_steps;       /* solver steps of the whole run (0: adaptive) */
    double est_bytes;       /* CSV bytes of the whole run, at most */
    char warning[1024];     /* "" or a warning for stderr and --check */
} gear_run;

/* Build model, profiles, initial state and step from a loaded case, and
 * estimate the work (rows, steps, bytes) against c->limits. Non-zero with
 * a FILE:LINE message on bad input or work above a limit (exit 2). */
int gear_run_prepare(gear_run *r, gear_case *c, char *msg);

/* Default limits: a run of more is refused up front, naming the option
 * (--max-steps, --max-rows, --max-bytes) that lifts the limit. */
#define GEAR_RUN_MAX_STEPS 2e9
#define GEAR_RUN_MAX_ROWS 1e7
#define GEAR_RUN_MAX_BYTES 1e10
/* Bytes of one CSV row at most: 12 values of %.17g and their commas. */
#define GEAR_RUN_ROW_BYTES 289.0

/* The work of a prepared run against the limits (0 fields: defaults).
 * Called by gear_run_prepare with c->limits. */
int gear_run_check_work(gear_run *r, const gear_limits *lim, char *msg);

/* The run's output fits the free space of the file system it goes to:
 * out_path (or, when NULL, standard output if it is a regular file).
 * Devices, pipes and FIFOs are not checked. 0, or -1 with a message. */
int gear_run_check_space(const gear_run *r, const char *out_path, char *msg);

/* t_k = k output_dt, correctly rounded when 1/output_dt is an integer. */
double gear_run_row_time(const gear_run *r, uint64_t k);

/* Fill a row from a core state at time t. */
void gear_run_row(const gear_run *r, const gear_state *s, double t,
                  gear_row *row);

/* Solver signature. Returns 0, or 1 on a runtime failure (msg set). */
typedef int (*gear_solver_fn)(const gear_run *r, gear_row_sink sink, void *ctx,
                              gear_stats *st, char *msg);

/* The embedded core's fixed-step RK4. */
int gear_solve_rk4(const gear_run *r, gear_row_sink sink, void *ctx,
                   gear_stats *st, char *msg);

#endif /* GEAR_RUN_H */

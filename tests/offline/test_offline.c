/*
 * test_offline.c - the ARKode solvers of src/offline against the exact
 * solutions and against the core's RK4.
 *
 * The model is equations (1)-(4) of the seed paper (gear.h), linear and
 * time-invariant; tests/data/seed.csv and start_reverse.csv hold its exact
 * solution (matrix exponential, tests/data/REFERENCE.md). Error measure
 * (REFERENCE.md): per state column theta1..4, omega1..4,
 * max |x - ref| / max |ref| over the rows, the largest of the eight.
 *
 *   arkode (ERK, Verner 6(5)) at rtol 1e-10       <= 1e-8 of the exact solution
 *   arkode-implicit (DIRK 5(4)) at rtol 1e-8      <= 1e-6
 *   arkode-rk4 (classic RK4 table, fixed h)       <= 1e-12 of the core's rk4
 *                                                  (the same method: round-off)
 * plus corners off the step grid (a ramp and a torque step), a stiff
 * overdamped mesh (where the implicit solver must be cheap), and gearc end
 * to end: --summary counters, and an ARKode failure (exit 1, the flag name
 * and the time in the message, no output file left).
 *
 * The build without SUNDIALS (exit 2 naming libsundials-dev) is checked by
 * check_no_sundials.cmake (CMakeLists.txt here).
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "gear_arkode.h"
#include "gear_case.h"
#include "gear_run.h"
#include "test_gearc_run.h"
#include "test_util.h"

/* arkode (default rtol 1e-8) against the event-split rk4 on the backlash
 * case with contact-only damping (measured 1.1e-10, SUNDIALS 6.4) */
#define ARK_RK4_CONTACT_TOL 1e-9

/* ------------------------------------------------------------ helpers */

static int collect(void *ctx, const gear_row *row)
{
    ref_table *t = (ref_table *)ctx;
    int j;
    if (t->n >= REF_MAX_ROWS) {
        return -1;
    }
    t->t[t->n] = row->t;
    for (j = 0; j < 4; ++j) {
        t->x[t->n][j] = row->theta[j];
        t->x[t->n][4 + j] = row->omega[j];
    }
    ++t->n;
    return 0;
}

/* Run `solver` on the parameter file path with overrides, rows to sink;
 * 0 on success (msg holds the failure otherwise). */
static int run_file(const char *path, gear_solver_fn solver,
                    const char *const *set, size_t n_set, gear_row_sink sink,
                    void *ctx, gear_stats *st, char *msg)
{
    gear_case c;
    gear_run r;
    int rc;
    memset(st, 0, sizeof *st);
    msg[0] = '\0';
    rc = gear_case_load(&c, path, set, n_set, msg);
    if (rc == 0) {
        rc = gear_run_prepare(&r, &c, msg);
    }
    if (rc == 0) {
        rc = solver(&r, sink, ctx, st, msg);
    }
    gear_case_free(&c);
    return rc;
}

/* Run `solver` on tests/data/<name>.params with overrides. */
static int run(const char *name, gear_solver_fn solver, const char *const *set,
               size_t n_set, ref_table *out, gear_stats *st, char *msg)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s.params", GEAR_TEST_DATA, name);
    out->n = 0;
    return run_file(path, solver, set, n_set, collect, out, st, msg);
}

/* The largest over the 8 state columns of max |a - b| / max |b| over n
 * rows (row k's columns at a + k stride). */
static double nerr_cols(size_t n, const double *a, const double *b,
                        size_t stride)
{
    double err[8] = {0}, mag[8] = {0}, worst = 0.0;
    size_t k;
    int j;
    for (k = 0; k < n; ++k) {
        for (j = 0; j < 8; ++j) {
            err[j] = fmax(err[j], fabs(a[k * stride + (size_t)j] -
                                       b[k * stride + (size_t)j]));
            mag[j] = fmax(mag[j], fabs(b[k * stride + (size_t)j]));
        }
    }
    for (j = 0; j < 8; ++j) {
        worst = fmax(worst, mag[j] > 0.0 ? err[j] / mag[j] : err[j]);
    }
    return worst;
}

/* The normalised error of the reference README; +inf if the grids differ. */
static double nerr(const ref_table *x, const ref_table *ref)
{
    size_t k;
    if (x->n != ref->n || ref->n == 0) {
        return INFINITY;
    }
    for (k = 0; k < ref->n; ++k) {
        if (fabs(x->t[k] - ref->t[k]) > 1e-12) {
            return INFINITY;
        }
    }
    return nerr_cols(ref->n, &x->x[0][0], &ref->x[0][0], 8);
}

static ref_table ref, got, other; /* large: static */

static const char *const cases[] = {"seed", "start_reverse"};

static void load_ref(const char *name)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s.csv", GEAR_TEST_DATA, name);
    ck_assert_int_eq(ref_load(&ref, path), 0);
}

/* ------------------------------------------------ against the exact answer */

START_TEST(arkode_rtol_1e10_within_1e8_of_exact)
{
    static const char *const set[] = {"rtol=1e-10"};
    char msg[GEAR_CASE_MSG];
    gear_stats st;
    double e;
    load_ref(cases[_i]);
    ck_assert_msg(run(cases[_i], gear_solve_arkode, set, 1, &got, &st, msg) ==
                      0,
                  "%s", msg);
    e = nerr(&got, &ref);
    printf("arkode rtol 1e-10 %s: normalised error %.3e (%ld steps, %ld RHS)\n",
           cases[_i], e, st.steps, st.rhs_evals);
    ck_assert_msg(e <= 1e-8, "%s: %.3e", cases[_i], e);
    ck_assert(st.steps > 0 && st.rhs_evals > st.steps);
    ck_assert_ptr_nonnull(strstr(st.desc, "VERNER_8_5_6"));
}
END_TEST

START_TEST(arkode_default_tolerances)
{
    char msg[GEAR_CASE_MSG];
    gear_stats st;
    double e;
    load_ref(cases[_i]);
    ck_assert_msg(run(cases[_i], gear_solve_arkode, NULL, 0, &got, &st, msg) ==
                      0,
                  "%s", msg);
    e = nerr(&got, &ref);
    printf("arkode defaults %s: normalised error %.3e\n", cases[_i], e);
    ck_assert_msg(e <= 1e-7, "%s: %.3e", cases[_i], e);
    ck_assert_ptr_nonnull(strstr(st.desc, "rtol 1e-08, atol 1e-12"));
}
END_TEST

START_TEST(arkode_implicit_rtol_1e8_within_1e6_of_exact)
{
    static const char *const set[] = {"rtol=1e-8"};
    char msg[GEAR_CASE_MSG];
    gear_stats st;
    double e;
    load_ref(cases[_i]);
    ck_assert_msg(
        run(cases[_i], gear_solve_arkode_implicit, set, 1, &got, &st, msg) == 0,
        "%s", msg);
    e = nerr(&got, &ref);
    printf("arkode-implicit rtol 1e-8 %s: normalised error %.3e (%ld steps, "
           "%ld Newton iterations)\n",
           cases[_i], e, st.steps, st.newton_iters);
    ck_assert_msg(e <= 1e-6, "%s: %.3e", cases[_i], e);
    ck_assert(st.steps > 0 && st.newton_iters > 0 && st.lin_solves > 0);
}
END_TEST

/* ------------------------------------------------ against the core's RK4 */

/* Same case, core rk4 and arkode-rk4 at the core's step: round-off only. */
static void rk4_pair(const char *name, const char *const *set, size_t n_set)
{
    char msg[GEAR_CASE_MSG];
    gear_stats st_core, st_ark;
    double e;
    ck_assert_msg(
        run(name, gear_solve_rk4, set, n_set, &other, &st_core, msg) == 0, "%s",
        msg);
    ck_assert_msg(
        run(name, gear_solve_arkode_rk4, set, n_set, &got, &st_ark, msg) == 0,
        "%s", msg);
    e = nerr(&got, &other);
    printf("arkode-rk4 vs rk4 %s%s%s: normalised difference %.3e (%ld steps)\n",
           name, n_set ? " " : "", n_set ? set[0] : "", e, st_ark.steps);
    ck_assert_msg(e <= 1e-12, "%s: %.3e", name, e);
    ck_assert_int_ge(st_ark.steps, st_core.steps);
}

START_TEST(arkode_rk4_matches_core_rk4)
{
    rk4_pair(cases[_i], NULL, 0);
}
END_TEST

START_TEST(arkode_rk4_matches_core_rk4_long_fast)
{
    /* 3000 rpm for 0.3 s, with the reversal: theta1 reaches ~100 rad. */
    static const char *const set[] = {"omega0=314.159", "t_end=0.3",
                                      "output_dt=0.0002", "start=steady"};
    rk4_pair("start_reverse", set, 4);
}
END_TEST

/* Corners off the step grid: a ramp end, a torque step (repeated time) and a
 * load ramp, none at a multiple of the step. */
static const char *const off_grid[] = {
    "Tin_profile=pwl 0 10 0.00123457 35 0.004321 35 0.004321 -20 0.0066 -20",
    "Tout_profile=pwl 0 0 0.0029 0 0.0051 8", "t_end=0.01"};

START_TEST(corners_off_grid)
{
    static const char *const fine[] = {off_grid[0], off_grid[1], off_grid[2],
                                       "dt=1e-7"};
    static const char *const tight[] = {off_grid[0], off_grid[1], off_grid[2],
                                        "rtol=1e-10"};
    char msg[GEAR_CASE_MSG];
    gear_stats st;
    double e;
    rk4_pair("seed", off_grid, 3);
    /* rk4 at dt = 1e-7 (error ~1e-15) stands in for the exact solution */
    ck_assert_msg(run("seed", gear_solve_rk4, fine, 4, &ref, &st, msg) == 0,
                  "%s", msg);
    ck_assert_msg(run("seed", gear_solve_arkode, tight, 4, &got, &st, msg) == 0,
                  "%s", msg);
    e = nerr(&got, &ref);
    printf("arkode rtol 1e-10, corners off grid: %.3e against rk4 dt 1e-7\n",
           e);
    ck_assert_msg(e <= 1e-8, "%.3e", e);
    ck_assert_msg(run("seed", gear_solve_arkode_implicit, off_grid, 3, &got,
                      &st, msg) == 0,
                  "%s", msg);
    e = nerr(&got, &ref);
    printf("arkode-implicit rtol 1e-8, corners off grid: %.3e\n", e);
    ck_assert_msg(e <= 1e-6, "%.3e", e);
}
END_TEST

/* A stiff, overdamped mesh (kmb 1e12 N/m, qmb 1e8 N s/m: a decay rate of
 * ~6e7 1/s beside the 1e4 1/s of the rest): the implicit solver agrees with
 * the explicit one and needs a small fraction of its steps. */
START_TEST(stiff_mesh_implicit_is_cheap)
{
    static const char *const set[] = {"kmb=1e12", "qmb=1e8", "t_end=0.003",
                                      "rtol=1e-9"};
    char msg[GEAR_CASE_MSG];
    gear_stats st_erk, st_dirk;
    double e;
    ck_assert_msg(
        run("seed", gear_solve_arkode, set, 4, &other, &st_erk, msg) == 0, "%s",
        msg);
    ck_assert_msg(run("seed", gear_solve_arkode_implicit, set, 4, &got,
                      &st_dirk, msg) == 0,
                  "%s", msg);
    e = nerr(&got, &other);
    printf("stiff mesh: implicit vs explicit %.3e; steps %ld vs %ld\n", e,
           st_dirk.steps, st_erk.steps);
    ck_assert_msg(e <= 1e-6, "%.3e", e);
    ck_assert_msg(st_dirk.steps * 20 < st_erk.steps, "%ld vs %ld",
                  st_dirk.steps, st_erk.steps);
}
END_TEST

/* --------------------------------------- the mesh's contact changes */

/* Rows of any length (the backlash runs have more than ref_table holds). */
typedef struct big_rows {
    size_t n, cap;
    double (*x)[9]; /* t, theta1..4, omega1..4 */
} big_rows;

static int big_collect(void *ctx, const gear_row *row)
{
    big_rows *b = (big_rows *)ctx;
    int j;
    if (b->n == b->cap) {
        const size_t cap = b->cap ? 2 * b->cap : 4096;
        double(*x)[9] = realloc(b->x, cap * sizeof *x);
        if (x == NULL) {
            return -1;
        }
        b->x = x;
        b->cap = cap;
    }
    b->x[b->n][0] = row->t;
    for (j = 0; j < 4; ++j) {
        b->x[b->n][1 + j] = row->theta[j];
        b->x[b->n][5 + j] = row->omega[j];
    }
    ++b->n;
    return 0;
}

/* The normalised difference of two runs (as nerr); +inf if the grids
 * differ. */
static double big_nerr(const big_rows *x, const big_rows *ref)
{
    size_t k;
    if (x->n != ref->n || ref->n == 0) {
        return INFINITY;
    }
    for (k = 0; k < ref->n; ++k) {
        if (!(x->x[k][0] == ref->x[k][0])) {
            return INFINITY;
        }
    }
    return nerr_cols(ref->n, &x->x[0][1], &ref->x[0][1], 9);
}

/* examples/backlash_ks.params with overrides, solved by `solver`. */
static int ks_run(gear_solver_fn solver, const char *const *set, size_t n_set,
                  big_rows *out, gear_stats *st, char *msg)
{
    char path[512];
    snprintf(path, sizeof path, "%s/examples/backlash_ks.params",
             GEAR_SOURCE_DIR);
    out->n = 0;
    return run_file(path, solver, set, n_set, big_collect, out, st, msg);
}

/* rk4 on set[0 .. n_rk4-1] and arkode on set[0 .. n_ark-1] (rk4 may take
 * a step of its own at the end): their normalised difference, the rows
 * counted, arkode's counters in *st. */
static double ks_pair(const char *const *set, size_t n_rk4, size_t n_ark,
                      size_t *rows, gear_stats *st)
{
    char msg[GEAR_CASE_MSG];
    gear_stats st_rk4;
    big_rows a = {0, 0, NULL}, b = {0, 0, NULL};
    double e;
    ck_assert_msg(ks_run(gear_solve_rk4, set, n_rk4, &a, &st_rk4, msg) == 0,
                  "%s", msg);
    ck_assert_msg(ks_run(gear_solve_arkode, set, n_ark, &b, st, msg) == 0, "%s",
                  msg);
    e = big_nerr(&b, &a);
    *rows = a.n;
    free(a.x);
    free(b.x);
    return e;
}

/* Issue 18's reproducer: the rattling backlash case with the mesh damped in
 * contact only, 0.2 s at rows of 1e-4 s. The damping force jumps at every
 * contact change; ARKode stepping across them failed (ARK_ERR_FAILURE at
 * t = 0.089106214 s). It runs now (ARKode stops at every change: root
 * finding, src/offline/gear_arkode_events.c), and agrees with the core's
 * event-split RK4 (its own steps, split at the located changes). */
START_TEST(backlash_contact_damping_runs)
{
    static const char *const set[] = {"t_end=0.2", "output_dt=1e-4",
                                      "backlash_damping=contact"};
    gear_stats st;
    size_t rows = 0;
    const double e = ks_pair(set, 3, 3, &rows, &st);
    printf("arkode vs event-split rk4, backlash_ks contact damping 0.2 s: "
           "normalised difference %.3e (%ld steps, %ld RHS, %ld error-test "
           "failures)\n",
           e, st.steps, st.rhs_evals, st.err_fails);
    ck_assert_uint_eq(rows, 2001);
    ck_assert_msg(e <= ARK_RK4_CONTACT_TOL, "%.3e", e);
}
END_TEST

/* Phase changes too: square-wave stiffness (eps 1.6) and a cracked tooth
 * on the rattling case, whose boundaries meet at the cracked tooth's entry
 * and exit (two indicators at one time). 5 ms against the core's rk4 at
 * dt = 1e-7 s (its own error ~1e-9 here). Measured 6.6e-10; before the
 * root finding 4.8e-8. */
START_TEST(phase_and_contact_changes)
{
    static const char *const set[] = {
        "kmb_single=4e8",  "kmb_double=6e8", "contact_ratio=1.6",
        "crack_depth=0.3", "crack_tooth=3",  "backlash_damping=contact",
        "t_end=0.005",     "output_dt=1e-5", "dt=1e-7"};
    gear_stats st;
    size_t rows = 0;
    const double e = ks_pair(set, 9, 8, &rows, &st);
    printf("arkode vs rk4 dt 1e-7, square wave + crack + clearance: %.3e "
           "(%s)\n",
           e, st.desc);
    ck_assert_msg(e <= 1e-8, "%.3e", e);
    ck_assert_ptr_nonnull(strstr(st.desc, "restarted at "));
}
END_TEST

/* mesh_damping = relative (the damping on d' - e', e' read from
 * w2 = w1 - v1): the RHS handed the core w1 less its base (the state
 * mapping), so the damping force was off; 4.5e-3 from rk4 before, 6.2e-10
 * now (5 ms, rk4 at dt = 1e-7 s). */
START_TEST(relative_damping_sees_w1)
{
    static const char *const set[] = {"mesh_damping=relative",
                                      "backlash_damping=contact", "t_end=0.005",
                                      "output_dt=1e-5", "dt=1e-7"};
    gear_stats st;
    size_t rows = 0;
    const double e = ks_pair(set, 5, 4, &rows, &st);
    printf("arkode vs rk4 dt 1e-7, relative mesh damping: %.3e\n", e);
    ck_assert_msg(e <= 1e-8, "%.3e", e);
}
END_TEST

/* separation = force (a flank in contact while its force is compressive:
 * two more indicators, the flanks' forces), with the square wave, the
 * crack and the relative damping: 9.9e-12 from rk4 at dt = 1e-7 s; at
 * rtol 1e-11, where boundaries that meet at one time once made the piece
 * go back and forth at one point (ARK_TOO_MUCH_WORK), 1.1e-11 (without
 * the relative damping). */
START_TEST(force_separation_changes)
{
    static const char *const set[] = {
        "separation=force",      "kmb_single=4e8",
        "kmb_double=6e8",        "contact_ratio=1.6",
        "crack_depth=0.3",       "crack_tooth=3",
        "t_end=0.005",           "output_dt=1e-5",
        "mesh_damping=relative", "dt=1e-7"};
    static const char *const tight[] = {"separation=force", "kmb_single=4e8",
                                        "kmb_double=6e8",   "contact_ratio=1.6",
                                        "crack_depth=0.3",  "crack_tooth=3",
                                        "t_end=0.005",      "output_dt=1e-5",
                                        "rtol=1e-11",       "dt=1e-7"};
    gear_stats st;
    size_t rows = 0;
    double e = ks_pair(set, 10, 9, &rows, &st);
    printf("arkode vs rk4 dt 1e-7, separation = force: %.3e (%s)\n", e,
           st.desc);
    ck_assert_msg(e <= 1e-9, "%.3e", e);
    ck_assert_ptr_nonnull(strstr(st.desc, "restarted at "));
    e = ks_pair(tight, 10, 9, &rows, &st);
    printf("arkode rtol 1e-11 vs rk4 dt 1e-7, separation = force: %.3e\n", e);
    ck_assert_msg(e <= 1e-9, "%.3e", e);
}
END_TEST

/* ------------------------------------------------------- gearc end to end */

static char dir[256];

static void setup(void)
{
    gearc_dir_make(dir, sizeof dir, "gearc_offline");
}

static void teardown(void)
{
    gearc_dir_remove(dir);
}

static int gearc(const char *args, char *out, size_t out_len, char *err,
                 size_t err_len)
{
    return gearc_run(dir, args, out, out_len, err, err_len);
}

static int count_lines(const char *s)
{
    int n = 0;
    for (; *s; ++s) {
        n += *s == '\n';
    }
    return n;
}

START_TEST(cli_solvers_and_summary)
{
    static char out[1 << 20];
    char err[8192], args[1024];
    /* arkode: same grid and columns as rk4, ARKode counters in --summary */
    snprintf(args, sizeof args,
             "--batch %s/seed.params --solver arkode --rtol 1e-10 "
             "--summary",
             GEAR_TEST_DATA);
    ck_assert_int_eq(gearc(args, out, sizeof out, err, sizeof err), 0);
    ck_assert(strncmp(out,
                      "t,theta1,theta2,theta3,theta4,omega1,omega2,omega3,"
                      "omega4,mesh_deflection,mesh_force,dte\n",
                      89) == 0);
    ck_assert_int_eq(count_lines(out), 502);
    ck_assert_ptr_nonnull(strstr(out, "\n0.0003,"));
    ck_assert_ptr_nonnull(strstr(out, "\n0.05,"));
    ck_assert_msg(
        strstr(err, "solver: arkode: ERKStep VERNER_8_5_6, rtol 1e-10") != NULL,
        "%s", err);
    ck_assert_msg(strstr(err, "rhs evaluations: ") != NULL, "%s", err);
    ck_assert_msg(strstr(err, "error-test failures: ") != NULL, "%s", err);
    /* arkode-implicit: Newton iterations and linear solves */
    snprintf(args, sizeof args,
             "--batch %s/start_reverse.params --solver "
             "arkode-implicit --summary",
             GEAR_TEST_DATA);
    ck_assert_int_eq(gearc(args, out, sizeof out, err, sizeof err), 0);
    ck_assert_int_eq(count_lines(out), 302);
    ck_assert_msg(strstr(err, "newton iterations: ") != NULL &&
                      strstr(err, "newton iterations: 0 ") == NULL,
                  "%s", err);
    /* solver = NAME in the file (here through --set) */
    snprintf(args, sizeof args,
             "--batch %s/seed.params --set solver=arkode-rk4 "
             "--t-end 0.001 --summary",
             GEAR_TEST_DATA);
    ck_assert_int_eq(gearc(args, out, sizeof out, err, sizeof err), 0);
    ck_assert_int_eq(count_lines(out), 12);
    ck_assert_msg(strstr(err, "arkode-rk4: ERKStep, classic RK4") != NULL, "%s",
                  err);
    ck_assert_msg(strstr(err, "steps: 590 ") != NULL, "%s", err);
    /* --help says how atol is scaled */
    ck_assert_int_eq(gearc("--help", out, sizeof out, err, sizeof err), 0);
    ck_assert_ptr_nonnull(strstr(out, "x1e-6 for the mesh deflection (m)"));
}
END_TEST

START_TEST(cli_arkode_failure_exit_1_no_file)
{
    static char out[1 << 16];
    char err[8192], args[1024];
    /* kmb = 1e24 N/m: an explicit method needs ~1e7 steps per output row */
    snprintf(args, sizeof args,
             "--batch %s/seed.params --solver arkode "
             "--set kmb=1e24 -o result.csv",
             GEAR_TEST_DATA);
    ck_assert_int_eq(gearc(args, out, sizeof out, err, sizeof err), 1);
    ck_assert_msg(strstr(err, "gearc: arkode: ARKode Evolve failed with "
                              "ARK_TOO_MUCH_WORK (flag -1) at t = ") != NULL,
                  "%s", err);
    ck_assert_msg(strstr(err, "try --solver arkode-implicit") != NULL, "%s",
                  err);
    ck_assert_str_eq(out, "");
    /* no output file, no temporary left beside it */
    {
        char cmd[600];
        snprintf(cmd, sizeof cmd,
                 "test -z \"$(ls '%s' | grep -v -e '^out.txt$' "
                 "-e '^err.txt$')\"",
                 dir);
        ck_assert_int_eq(system(cmd), 0);
    }
}
END_TEST

/* The balance's residual relative to the input work in --summary's text
 * ("residual ... J = R of the input work"); 1 when missing. */
static double input_work_residual(const char *err)
{
    const char *res = strstr(err, " of the input work");
    if (res == NULL) {
        return 1.0;
    }
    while (res > err && res[-1] != '=') {
        --res;
    }
    return atof(res);
}

/* --summary of arkode in one pass (issue 18): the energy terms at ARKode's
 * own stages, found after each accepted step by their times; checked here
 * so that every SUNDIALS the build takes (6.4 and make test-sundials7's
 * 7.9) runs it: the stages are found (the summary says so, no second
 * pass), the balance closes, the CSV is the run's without --summary, and
 * the per-output step limit still holds (the driver takes one step an
 * Evolve call then). */
START_TEST(cli_arkode_summary_in_one_pass)
{
    static char with[1 << 20], plain[1 << 20];
    char err[8192], args[1024];
    double resid = 1.0;
    snprintf(args, sizeof args,
             "--batch %s/seed.params --solver arkode --summary",
             GEAR_TEST_DATA);
    ck_assert_int_eq(gearc(args, with, sizeof with, err, sizeof err), 0);
    if (strstr(err, "energy balance") == NULL) {
        return; /* a build without src/analysis: no balance at all */
    }
    ck_assert_msg(strstr(err, "(arkode, ") != NULL &&
                      strstr(err, "integrated alongside the run through "
                                  "ARKode's own steps") != NULL &&
                      strstr(err, "second pass") == NULL,
                  "%s", err);
    resid = input_work_residual(err);
    ck_assert_msg(fabs(resid) < 1e-10, "residual %g: %s", resid, err);
    snprintf(args, sizeof args, "--batch %s/seed.params --solver arkode",
             GEAR_TEST_DATA);
    ck_assert_int_eq(gearc(args, plain, sizeof plain, err, sizeof err), 0);
    ck_assert_str_eq(with, plain);
    snprintf(args, sizeof args,
             "--batch %s/seed.params --solver arkode --set kmb=1e24 "
             "--summary",
             GEAR_TEST_DATA);
    ck_assert_int_eq(gearc(args, plain, sizeof plain, err, sizeof err), 1);
    ck_assert_msg(strstr(err, "ARK_TOO_MUCH_WORK (flag -1) at t = ") != NULL,
                  "%s", err);
}
END_TEST

/* Issue 18's reproducer as given, end to end: exit 0 and every row in the
 * file (it was exit 1, "ARKode Evolve failed with ARK_ERR_FAILURE (flag -3)
 * at t = 0.089106214 s", no file). A model without piece changes takes
 * no root finding (its CSVs are those of before, byte for byte). */
START_TEST(cli_backlash_contact_reproducer)
{
    static char out[1 << 16], csv[1 << 16];
    char err[8192], args[1024], path[512];
    FILE *f;
    size_t n;
    snprintf(args, sizeof args,
             "--batch %s/examples/backlash_ks.params --solver arkode "
             "--t-end 0.2 --output-dt 1e-4 --set backlash_damping=contact "
             "-o r.csv --summary",
             GEAR_SOURCE_DIR);
    ck_assert_msg(gearc(args, out, sizeof out, err, sizeof err) == 0, "%s",
                  err);
    ck_assert_msg(strstr(err, "restarted at ") != NULL, "%s", err);
    if (strstr(err, "energy balance") != NULL) {
        /* the stages found across the restarts (SUNDIALS 6.4 and 7.9):
         * one pass, and the balance closes (measured 4.3e-13) */
        ck_assert_msg(strstr(err, "ARKode's own steps") != NULL &&
                          strstr(err, "second pass") == NULL,
                      "%s", err);
        ck_assert_msg(fabs(input_work_residual(err)) < 1e-10, "%s", err);
    }
    snprintf(path, sizeof path, "%s/r.csv", dir);
    f = fopen(path, "r");
    ck_assert_ptr_nonnull(f);
    n = 0;
    while (fgets(csv, sizeof csv, f) != NULL) {
        ++n;
    }
    fclose(f);
    ck_assert_uint_eq(n, 2002); /* the header and 2001 rows */
    snprintf(args, sizeof args,
             "--batch %s/seed.params --solver arkode --summary",
             GEAR_TEST_DATA);
    ck_assert_int_eq(gearc(args, out, sizeof out, err, sizeof err), 0);
    ck_assert_msg(strstr(err, "restarted at ") == NULL, "%s", err);
}
END_TEST

static Suite *offline_suite(void)
{
    Suite *s = suite_create("offline");
    TCase *tc = tcase_create("arkode");
    TCase *cli = tcase_create("cli");
    tcase_set_timeout(tc, 300);
    tcase_add_loop_test(tc, arkode_rtol_1e10_within_1e8_of_exact, 0, 2);
    tcase_add_loop_test(tc, arkode_default_tolerances, 0, 2);
    tcase_add_loop_test(tc, arkode_implicit_rtol_1e8_within_1e6_of_exact, 0, 2);
    tcase_add_loop_test(tc, arkode_rk4_matches_core_rk4, 0, 2);
    tcase_add_test(tc, arkode_rk4_matches_core_rk4_long_fast);
    tcase_add_test(tc, corners_off_grid);
    tcase_add_test(tc, stiff_mesh_implicit_is_cheap);
    tcase_add_test(tc, backlash_contact_damping_runs);
    tcase_add_test(tc, phase_and_contact_changes);
    tcase_add_test(tc, relative_damping_sees_w1);
    tcase_add_test(tc, force_separation_changes);
    suite_add_tcase(s, tc);
    tcase_add_checked_fixture(cli, setup, teardown);
    tcase_set_timeout(cli, 300);
    tcase_add_test(cli, cli_solvers_and_summary);
    tcase_add_test(cli, cli_arkode_failure_exit_1_no_file);
    tcase_add_test(cli, cli_arkode_summary_in_one_pass);
    tcase_add_test(cli, cli_backlash_contact_reproducer);
    suite_add_tcase(s, cli);
    return s;
}

int main(void)
{
    SRunner *sr = srunner_create(offline_suite());
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

/*
 * output_bench.c - issue 18's figures, each measured side by side
 * (interleaved runs, medians; CPU time of the child, user + system, so
 * that other load on the machine counts less than wall time would; the
 * ratios are medians of each round's ratio, side_by_side):
 *   1. formatting alone, ns per value: gear_fmt_double against
 *      snprintf("%.17g") and against memcpy of a fixed 20-byte string (the
 *      floor), on the values of a Table 1 run;
 *   2. whole process: `gearc --batch PARAMS --solver exact` (501 rows) over
 *      `gearc --version` (target <= 1.6);
 *   3. 10 s of PARAMS with rk4 to a file: rows every 1e-4 s (100,001 rows)
 *      over rows every 1e-2 s (1,001 rows) (target <= 1.5);
 *   4. --summary over the same run without it (target <= 1.15): 1 s of
 *      PARAMS (the linear model: the propagator), and 0.2 s of the
 *      rattling backlash case beside it (BACKLASH, default
 *      examples/backlash_ks.params next to PARAMS; backlash_damping =
 *      contact: the nonlinear mesh and its event steps); and --solver
 *      exact (its terms in closed form), 1 s to a file and the whole
 *      process of the 0.05 s case; and 1 s of PARAMS with Tin_profile a
 *      ramp and a sine (the propagator with time-varying torques; and
 *      --solver exact, its terms in closed form step by step); --solver
 *      arkode, 1 s of PARAMS (the terms at ARKode's own stages); the
 *      backlash case with a sine Tin (the nonlinear mesh with a
 *      time-varying torque).
 * Usage: output_bench GEARC PARAMS [RUNS [BACKLASH]]
 */
#define _POSIX_C_SOURCE 200809L
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "gear_fmt.h"

extern char **environ;

static double cpu_s(const struct rusage *u)
{
    return (double)u->ru_utime.tv_sec + 1e-6 * (double)u->ru_utime.tv_usec +
           (double)u->ru_stime.tv_sec + 1e-6 * (double)u->ru_stime.tv_usec;
}

/* CPU seconds of one run of argv (stdout to /dev/null); -1 on failure. */
static double run_once(char *const argv[])
{
    posix_spawn_file_actions_t fa;
    struct rusage before, after;
    pid_t pid;
    int status;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    getrusage(RUSAGE_CHILDREN, &before);
    if (posix_spawn(&pid, argv[0], &fa, NULL, argv, environ) != 0) {
        posix_spawn_file_actions_destroy(&fa);
        return -1.0;
    }
    posix_spawn_file_actions_destroy(&fa);
    if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) ||
        WEXITSTATUS(status) != 0) {
        return -1.0;
    }
    getrusage(RUSAGE_CHILDREN, &after);
    return cpu_s(&after) - cpu_s(&before);
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median CPU time of a and of b over runs rounds, and the median of the
 * rounds' ratios a/b; 0, or -1 on failure. The two run one after the other
 * in each round, the order alternating from round to round (a drift of the
 * machine's load within a round then favours neither), after one round
 * not counted (the binary and the files in the page cache). A burst of
 * other load moves the ratio of the one round it hits, and a median of
 * rounds' ratios is not moved by a few (medians of two separately sorted
 * lists can pair a's quiet runs with b's busy ones). */
static int side_by_side(char *const a[], char *const b[], int runs, double *ma,
                        double *mb, double *ratio)
{
    double *ta = malloc((size_t)runs * sizeof *ta);
    double *tb = malloc((size_t)runs * sizeof *tb);
    double *tr = malloc((size_t)runs * sizeof *tr);
    int i, ok = ta != NULL && tb != NULL && tr != NULL;
    ok = ok && run_once(a) >= 0.0 && run_once(b) >= 0.0;
    for (i = 0; ok && i < runs; ++i) {
        if (i % 2 == 0) {
            ta[i] = run_once(a);
            tb[i] = run_once(b);
        } else {
            tb[i] = run_once(b);
            ta[i] = run_once(a);
        }
        ok = ta[i] >= 0.0 && tb[i] > 0.0;
        tr[i] = ok ? ta[i] / tb[i] : 0.0;
    }
    if (ok) {
        qsort(ta, (size_t)runs, sizeof *ta, cmp_double);
        qsort(tb, (size_t)runs, sizeof *tb, cmp_double);
        qsort(tr, (size_t)runs, sizeof *tr, cmp_double);
        *ma = ta[runs / 2];
        *mb = tb[runs / 2];
        *ratio = tr[runs / 2];
    }
    free(ta);
    free(tb);
    free(tr);
    return ok ? 0 : -1;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Values of a gearc CSV (the whole file's numbers), or NULL. */
static double *read_values(const char *gearc, const char *params, size_t *n)
{
    char cmd[4096], tok[64];
    size_t cap = 1 << 16, k = 0;
    double *v = malloc(cap * sizeof *v);
    FILE *p;
    int c, len = 0;
    snprintf(cmd, sizeof cmd, "'%s' --batch '%s'", gearc, params);
    p = popen(cmd, "r");
    if (p == NULL || v == NULL) {
        free(v);
        return NULL;
    }
    while ((c = fgetc(p)) != '\n' && c != EOF) {
    } /* header */
    while ((c = fgetc(p)) != EOF) {
        if (c == ',' || c == '\n') {
            tok[len] = '\0';
            if (k == cap) {
                double *w = realloc(v, 2 * cap * sizeof *v);
                if (w == NULL) {
                    break;
                }
                v = w;
                cap *= 2;
            }
            v[k++] = strtod(tok, NULL);
            len = 0;
        } else if (len < 63) {
            tok[len++] = (char)c;
        }
    }
    pclose(p);
    *n = k;
    return v;
}

static void bench_format(const char *gearc, const char *params)
{
    size_t n = 0, i, rep;
    double *v = read_values(gearc, params, &n);
    double best[3] = {1e9, 1e9, 1e9};
    static const char fixed[21] = "-1.2345678901234567,";
    char buf[64];
    volatile size_t sink = 0;
    if (v == NULL || n == 0) {
        printf("formatting: could not read the values of %s\n", params);
        free(v);
        return;
    }
    for (rep = 0; rep < 15; ++rep) {
        double t0 = now_s(), t1, t2, t3;
        size_t reps = 200000 / n + 1, r;
        for (r = 0; r < reps; ++r) {
            for (i = 0; i < n; ++i) {
                sink += gear_fmt_double(v[i], buf);
            }
        }
        t1 = now_s();
        for (r = 0; r < reps; ++r) {
            for (i = 0; i < n; ++i) {
                sink += (size_t)snprintf(buf, sizeof buf, "%.17g", v[i]);
            }
        }
        t2 = now_s();
        for (r = 0; r < reps; ++r) {
            for (i = 0; i < n; ++i) {
                memcpy(buf + (i & 7), fixed, 20);
                sink += (size_t)buf[i & 15];
            }
        }
        t3 = now_s();
        best[0] = (t1 - t0) < best[0] ? (t1 - t0) : best[0];
        best[1] = (t2 - t1) < best[1] ? (t2 - t1) : best[1];
        best[2] = (t3 - t2) < best[2] ? (t3 - t2) : best[2];
        (void)reps;
        if (rep == 14) {
            const double per = 1e9 / ((double)reps * (double)n);
            printf("formatting %zu values of %s (best of 15): shortest "
                   "(gear_fmt) %.1f ns, %%.17g %.1f ns, memcpy of 20 bytes "
                   "%.1f ns per value (target <= 30 ns)\n",
                   n, params, best[0] * per, best[1] * per, best[2] * per);
        }
    }
    (void)sink;
    free(v);
}

/* The run argv (NULL-terminated) with --summary appended against itself,
 * side by side. */
static void with_summary(const char *what, char **plain, int runs)
{
    char *sum[32], flag[] = "--summary";
    double a, b, ratio;
    int n = 0;
    while (plain[n] != NULL && n < 30) {
        sum[n] = plain[n];
        ++n;
    }
    sum[n] = flag;
    sum[n + 1] = NULL;
    if (side_by_side(sum, plain, runs, &a, &b, &ratio) == 0) {
        printf("%s with --summary / without: %.3f ms / %.3f ms = %.2f "
               "(target <= 1.15)\n",
               what, 1e3 * a, 1e3 * b, ratio);
    }
}

/* PARAMS without its Tin line (and its Tout line unless keep_tout), with
 * Tin_profile = tin, at path (the time-varying torques of the --summary
 * lines). 0, or -1. */
static int profile_params(const char *params, const char *path, const char *tin,
                          int keep_tout)
{
    FILE *in = fopen(params, "r"), *out = fopen(path, "w");
    char line[4096];
    int rc = in != NULL && out != NULL ? 0 : -1;
    while (rc == 0 && fgets(line, sizeof line, in) != NULL) {
        const char *k = line + strspn(line, " \t");
        const size_t n = strcspn(k, " \t=");
        if (!((n == 3 && strncmp(k, "Tin", 3) == 0) ||
              (!keep_tout && n == 4 && strncmp(k, "Tout", 4) == 0))) {
            fputs(line, out);
        }
    }
    if (out != NULL) {
        fprintf(out, "Tin_profile = %s\n", tin);
        rc = fclose(out) == 0 ? rc : -1;
    }
    if (in != NULL) {
        fclose(in);
    }
    return rc;
}

/* --summary with time-varying torques: PARAMS with Tin_profile a ramp,
 * then a sine (the propagator's points, the works on them too). */
static void bench_profiles(char *gearc, const char *params, const char *tmp,
                           char *out, int runs)
{
    static const char *const tins[2][2] = {{"ramp", "pwl 0 0 0.1 35"},
                                           {"sine", "sine 20 10 300"}};
    char prof[96], what[160];
    int i;
    snprintf(prof, sizeof prof, "%s/profile.params", tmp);
    for (i = 0; i < 2; ++i) {
        char *plain[] = {gearc, "--batch", prof, "--t-end",
                         "1",   "-o",      out,  NULL};
        if (profile_params(params, prof, tins[i][1], 0) != 0) {
            break;
        }
        snprintf(what, sizeof what, "1 s to a file, Tin_profile = %s (%s)",
                 tins[i][1], tins[i][0]);
        with_summary(what, plain, runs);
        {
            /* the exact solver: its terms in closed form step by step */
            char *plain_x[] = {gearc,     "--batch", prof, "--solver", "exact",
                               "--t-end", "1",       "-o", out,        NULL};
            snprintf(what, sizeof what,
                     "--solver exact, 1 s to a file, Tin_profile = %s (%s)",
                     tins[i][1], tins[i][0]);
            with_summary(what, plain_x, runs);
        }
    }
    unlink(prof);
}

/* --summary on the nonlinear mesh with a time-varying torque: the
 * backlash case (contact damping) with Tin_profile = sine (its Tin, a
 * fifth of it, 400 Hz; Tout kept): the works as T(t) w on the points. */
static void bench_backlash_profile(char *gearc, const char *backlash,
                                   const char *tmp, char *out, int runs)
{
    char prof[96], what[4200];
    char *plain[] = {gearc,     "--batch", prof,
                     "--t-end", "0.2",     "--output-dt",
                     "1e-4",    "--set",   "backlash_damping=contact",
                     "-o",      out,       NULL};
    snprintf(prof, sizeof prof, "%s/backlash_sine.params", tmp);
    if (profile_params(backlash, prof, "sine 5 1 400", 1) == 0) {
        snprintf(what, sizeof what,
                 "0.2 s of %s (contact damping), Tin_profile = sine 5 1 400",
                 backlash);
        with_summary(what, plain, runs);
    }
    unlink(prof);
}

/* --summary on the rattling backlash case (BACKLASH, or backlash_ks.params
 * next to PARAMS), contact damping: rk4 (the event steps) and arkode. */
static void bench_backlash(char *gearc, const char *params, const char *given,
                           const char *tmp, char *out, int runs)
{
    double a, b, ratio;
    {
        char backlash[4096];
        const char *slash = strrchr(params, '/');
        if (given != NULL) {
            snprintf(backlash, sizeof backlash, "%s", given);
        } else {
            snprintf(backlash, sizeof backlash, "%.*sbacklash_ks.params",
                     slash != NULL ? (int)(slash - params) + 1 : 0, params);
        }
        if (access(backlash, R_OK) == 0) {
            char *sum[] = {gearc,     "--batch", backlash,
                           "--t-end", "0.2",     "--output-dt",
                           "1e-4",    "--set",   "backlash_damping=contact",
                           "-o",      out,       "--summary",
                           NULL};
            char *plain[] = {gearc,     "--batch", backlash,
                             "--t-end", "0.2",     "--output-dt",
                             "1e-4",    "--set",   "backlash_damping=contact",
                             "-o",      out,       NULL};
            if (side_by_side(sum, plain, runs, &a, &b, &ratio) == 0) {
                printf("0.2 s of %s (contact damping) with --summary / "
                       "without: %.1f ms / %.1f ms = %.2f (target <= 1.15)\n",
                       backlash, 1e3 * a, 1e3 * b, ratio);
            }
            bench_backlash_profile(gearc, backlash, tmp, out, runs);
            {
                /* at the file's rows (1e-6 s), and at rows of 1e-4 s
                 * (issue 18's reproducer: ARK_ERR_FAILURE at 0.089 s
                 * before ARKode stopped at the contact changes) */
                char *rows_a[] = {
                    gearc,      "--batch", backlash,
                    "--t-end",  "0.2",     "--output-dt",
                    "1e-4",     "--set",   "backlash_damping=contact",
                    "--solver", "arkode",  "-o",
                    out,        NULL};
                char *plain_a[] = {gearc,
                                   "--batch",
                                   backlash,
                                   "--t-end",
                                   "0.2",
                                   "--set",
                                   "backlash_damping=contact",
                                   "--solver",
                                   "arkode",
                                   "-o",
                                   out,
                                   NULL};
                with_summary("--solver arkode, 0.2 s of the backlash case "
                             "(contact damping)",
                             plain_a, runs);
                with_summary("--solver arkode, 0.2 s of the backlash case "
                             "(contact damping), rows every 1e-4 s",
                             rows_a, runs);
            }
        }
    }
}

int main(int argc, char **argv)
{
    const int runs = argc > 3 ? atoi(argv[3]) : 21;
    const int sruns = runs > 15 ? 15 : runs; /* the --summary lines' rounds */
    char *gearc, *params, tmp[] = "/tmp/gearc_bench_XXXXXX", out[64];
    double a, b, ratio;
    if (argc < 3) {
        fprintf(stderr, "usage: output_bench GEARC PARAMS [RUNS]\n");
        return 2;
    }
    gearc = argv[1];
    params = argv[2];
    if (mkdtemp(tmp) == NULL) {
        return 1;
    }
    snprintf(out, sizeof out, "%s/out.csv", tmp);
    printf("side by side: CPU times are medians over rounds of the two runs "
           "(order alternating, %d rounds for --summary, %d for the whole "
           "process), a ratio the median of the rounds' ratios\n",
           sruns, runs * 3);
    bench_format(gearc, params);
    {
        char *exact[] = {gearc, "--batch", params, "--solver", "exact", NULL};
        char *version[] = {gearc, "--version", NULL};
        if (side_by_side(exact, version, runs * 3, &a, &b, &ratio) == 0) {
            printf("whole process, --solver exact (501 rows of Table 1) / "
                   "--version: %.3f ms / %.3f ms = %.2f (target <= 1.6)\n",
                   1e3 * a, 1e3 * b, ratio);
        }
    }
    {
        char *fine[] = {gearc,         "--batch", params, "--t-end", "10",
                        "--output-dt", "1e-4",    "-o",   out,       NULL};
        char *coarse[] = {gearc,         "--batch", params, "--t-end", "10",
                          "--output-dt", "1e-2",    "-o",   out,       NULL};
        if (side_by_side(fine, coarse, runs > 7 ? 7 : runs, &a, &b, &ratio) ==
            0) {
            printf("10 s rk4 to a file, rows every 1e-4 s / every 1e-2 s: "
                   "%.1f ms / %.1f ms = %.2f (target <= 1.5)\n",
                   1e3 * a, 1e3 * b, ratio);
        }
    }
    {
        char *sum[] = {gearc, "--batch", params,      "--t-end", "1",
                       "-o",  out,       "--summary", NULL};
        char *plain[] = {gearc, "--batch", params, "--t-end",
                         "1",   "-o",      out,    NULL};
        if (side_by_side(sum, plain, sruns, &a, &b, &ratio) == 0) {
            printf("1 s to a file with --summary / without: %.1f ms / %.1f "
                   "ms = %.2f (target <= 1.15)\n",
                   1e3 * a, 1e3 * b, ratio);
        }
    }
    {
        char *plain[] = {gearc,     "--batch", params, "--solver", "exact",
                         "--t-end", "1",       "-o",   out,        NULL};
        char *plain05[] = {gearc,   "--batch", params, "--solver",
                           "exact", "-o",      out,    NULL};
        with_summary("--solver exact, 1 s to a file", plain, sruns);
        with_summary("--solver exact, whole process (501 rows)", plain05,
                     runs * 3);
    }
    {
        /* ARKode (no line when not built in: the runs fail): the terms at
         * its own stages */
        char *plain_a[] = {gearc,     "--batch", params, "--solver", "arkode",
                           "--t-end", "1",       "-o",   out,        NULL};
        with_summary("--solver arkode, 1 s to a file", plain_a, sruns);
    }
    bench_profiles(gearc, params, tmp, out, sruns);
    bench_backlash(gearc, params, argc > 4 ? argv[4] : NULL, tmp, out, sruns);
    unlink(out);
    rmdir(tmp);
    return 0;
}

/*
 * fw_compare.c - host tool of test_firmware.sh: compares the row output of
 * the firmware images (gear_fmt_row: "<tag> <idx> <t> <8 values>", values
 * as hex bit patterns of doubles) with the host's or with a reference CSV.
 *
 *   fw_compare bits A B        every row and value bit-identical
 *   fw_compare norm A REF TOL  normalised error of A against REF <= TOL
 *
 * REF is a row file or a CSV "t,theta1..4,omega1..4" with a header
 * (tests/data/seed.csv). Normalised error, as tests/data/REFERENCE.md: for
 * each of the 8 columns the largest |a - ref| over the rows divided by the
 * largest |ref|; the result is the largest of the 8. Rows pair up in order;
 * their times must agree to 1e-12 s. Exit 0 pass, 1 fail, 2 usage/input.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FW_MAX_ROWS 20000
#define FW_NCOL 9 /* t + 8 values */

typedef struct fw_rows {
    size_t n;
    double v[FW_MAX_ROWS][FW_NCOL];
    uint64_t bits[FW_MAX_ROWS][FW_NCOL];
} fw_rows;

static const char *const fw_col_names[FW_NCOL] = {"t",      "theta1", "theta2",
                                                  "theta3", "theta4", "omega1",
                                                  "omega2", "omega3", "omega4"};

static double fw_from_bits(uint64_t b)
{
    double d;
    memcpy(&d, &b, sizeof d);
    return d;
}

/* "R 12 <hex> x9" or "P 3 ...": returns 1 and fills the next row. */
static int fw_parse_hex_row(const char *line, fw_rows *r)
{
    const char *p = line + 1;
    char *end;
    int j;
    if ((line[0] != 'R' && line[0] != 'P') || line[1] != ' ') {
        return 0;
    }
    (void)strtoul(p, &end, 10); /* the row index */
    if (end == p) {
        return 0;
    }
    for (j = 0; j < FW_NCOL; ++j) {
        p = end;
        r->bits[r->n][j] = (uint64_t)strtoull(p, &end, 16);
        if (end == p) {
            return 0;
        }
        r->v[r->n][j] = fw_from_bits(r->bits[r->n][j]);
    }
    return 1;
}

/* "t,theta1,...,omega4" with %.17g values (a header line fails). */
static int fw_parse_csv_row(const char *line, fw_rows *r)
{
    const char *p = line;
    char *end;
    int j;
    for (j = 0; j < FW_NCOL; ++j) {
        r->v[r->n][j] = strtod(p, &end);
        if (end == p || (j + 1 < FW_NCOL && *end != ',')) {
            return 0;
        }
        memcpy(&r->bits[r->n][j], &r->v[r->n][j], sizeof(double));
        p = end + 1;
    }
    return 1;
}

static int fw_load(const char *path, fw_rows *r)
{
    char line[512];
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        fprintf(stderr, "fw_compare: cannot open %s\n", path);
        return -1;
    }
    r->n = 0;
    while (fgets(line, sizeof line, f) != NULL && r->n < FW_MAX_ROWS) {
        if (fw_parse_hex_row(line, r) || fw_parse_csv_row(line, r)) {
            r->n++;
        }
    }
    fclose(f);
    if (r->n == 0) {
        fprintf(stderr, "fw_compare: no rows in %s\n", path);
        return -1;
    }
    return 0;
}

static int fw_bits(const fw_rows *a, const fw_rows *b)
{
    size_t i, differing = 0, first = 0;
    int j;
    size_t n = a->n < b->n ? a->n : b->n;
    for (i = 0; i < n; ++i) {
        for (j = 0; j < FW_NCOL; ++j) {
            if (a->bits[i][j] != b->bits[i][j]) {
                if (differing++ == 0) {
                    first = i;
                }
            }
        }
    }
    printf("bits: rows %zu/%zu, values compared %zu, differing %zu", a->n, b->n,
           n * FW_NCOL, differing);
    if (differing > 0) {
        printf(" (first in row %zu)", first);
    }
    printf("\n");
    return (differing == 0 && a->n == b->n) ? 0 : 1;
}

static int fw_norm(const fw_rows *a, const fw_rows *ref, double tol)
{
    double err[FW_NCOL] = {0}, mag[FW_NCOL] = {0}, worst = 0.0;
    size_t i;
    int j, jw = 1;
    if (a->n != ref->n) {
        printf("norm: row count %zu, reference %zu\n", a->n, ref->n);
        return 1;
    }
    for (i = 0; i < a->n; ++i) {
        if (fabs(a->v[i][0] - ref->v[i][0]) > 1e-12) {
            printf("norm: time mismatch in row %zu\n", i);
            return 1;
        }
        for (j = 1; j < FW_NCOL; ++j) {
            err[j] = fmax(err[j], fabs(a->v[i][j] - ref->v[i][j]));
            mag[j] = fmax(mag[j], fabs(ref->v[i][j]));
        }
    }
    for (j = 1; j < FW_NCOL; ++j) {
        double e = mag[j] > 0.0 ? err[j] / mag[j] : err[j];
        if (!(e <= worst)) { /* NaN counts as worst */
            worst = e;
            jw = j;
        }
    }
    printf(
        "norm: rows %zu, max normalised error %.3e (%s), tolerance %.1e: %s\n",
        a->n, worst, fw_col_names[jw], tol, worst <= tol ? "ok" : "FAIL");
    return worst <= tol ? 0 : 1;
}

int main(int argc, char **argv)
{
    static fw_rows a, b;
    if (argc < 4 ||
        (strcmp(argv[1], "bits") != 0 && strcmp(argv[1], "norm") != 0) ||
        (strcmp(argv[1], "norm") == 0 && argc < 5)) {
        fprintf(stderr,
                "usage: fw_compare bits A B | fw_compare norm A REF TOL\n");
        return 2;
    }
    if (fw_load(argv[2], &a) != 0 || fw_load(argv[3], &b) != 0) {
        return 2;
    }
    if (strcmp(argv[1], "bits") == 0) {
        return fw_bits(&a, &b);
    }
    return fw_norm(&a, &b, strtod(argv[4], NULL));
}

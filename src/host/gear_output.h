/*
 * gear_output.h - host side: output files that appear whole or not at all.
 * Written under a temporary name beside the final one, then renamed.
 */
#ifndef GEAR_OUTPUT_H
#define GEAR_OUTPUT_H

#include <stddef.h>
#include <stdio.h>

/* Open a temporary file beside `path`; its name goes to tmp (len bytes,
 * at least strlen(path) + 12). NULL with errno set on failure. */
FILE *gear_output_open(const char *path, char *tmp, size_t len);

/* Flush, sync and close f; rename tmp to path when ok and every write
 * succeeded, else remove tmp. 0, or -1 with errno set when a write, the
 * sync or the rename failed. */
int gear_output_finish(FILE *f, const char *tmp, const char *path, int ok);

#endif /* GEAR_OUTPUT_H */

/*
 * gear_candump.h - can-utils' candump -L log format:
 *
 *   (1700000000.123456) vcan0 110#0102030405060708
 *
 * "(%010llu.%06llu) IFACE ID#DATA": standard IDs as 3 uppercase hex digits,
 * extended as 8, data bytes as uppercase hex run together, remote frames as
 * ID#R. canplayer, log2asc and log2long read it.
 */
#ifndef GEAR_CANDUMP_H
#define GEAR_CANDUMP_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "gear_frames.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Longest line gear_candump_format writes for an iface name of n bytes. */
#define GEAR_CANDUMP_LINE_MAX(n) (48u + (n))

/* Pure formatter (no stdio): one line with its '\n' into buf; returns its
 * length (a NUL follows), or 0 when cap is too small. */
size_t gear_candump_format(char *buf, size_t cap, uint64_t sec, uint32_t usec,
                           const char *iface, const gear_can_frame *f);

/* A log file written to a temporary name beside the final one and renamed
 * into place by gear_candump_close, so a failed run never leaves a
 * truncated log under the final name. Host only. */
typedef struct gear_candump_log {
    FILE *fh;
    char *path;     /* final name */
    char *tmp_path; /* name written while open */
    uint64_t lines;
    int failed; /* a write failed (errno kept in err_no) */
    int err_no;
} gear_candump_log;

/* 0, or -1 with a message in err. */
int gear_candump_open(gear_candump_log *log, const char *path, char *err,
                      size_t errlen);

/* Append one frame, timestamped with CLOCK_REALTIME now. Cheap: buffered. */
void gear_candump_write(gear_candump_log *log, const char *iface,
                        const gear_can_frame *f);

/* Same with a given timestamp. */
void gear_candump_write_at(gear_candump_log *log, uint64_t sec, uint32_t usec,
                           const char *iface, const gear_can_frame *f);

/* Flush, close and rename into place: 0, or -1 (message in err; the
 * temporary file is removed) when any write failed. */
int gear_candump_close(gear_candump_log *log, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif /* GEAR_CANDUMP_H */

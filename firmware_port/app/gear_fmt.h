/*
 * gear_fmt.h - tiny exact text formatters for the firmware example: no
 * stdio, no locale, no floating-point arithmetic. Reals go out as the hex
 * bit pattern of the IEEE value, so the host compares them bit for bit.
 *
 * Every function writes at out (a caller-owned buffer with room for the
 * result), NUL-terminates, and returns the new end (the NUL) for chaining.
 */
#ifndef GEAR_FMT_H
#define GEAR_FMT_H

#include <stdint.h>

#include "gear/gear.h"

char *gear_fmt_str(char *out, const char *s);
char *gear_fmt_u32(char *out, uint32_t v);   /* decimal, <= 10 chars */
char *gear_fmt_i32(char *out, int32_t v);    /* decimal, <= 11 chars */
char *gear_fmt_hex32(char *out, uint32_t v); /* 8 hex digits */
char *gear_fmt_hex64(char *out, uint64_t v); /* 16 hex digits */
char *gear_fmt_f64(char *out, double v);     /* bits of v, 16 hex digits */

/* Fixed-point decimal num/den with one decimal, rounded: "612.4". */
char *gear_fmt_ratio1(char *out, uint64_t num, uint64_t den);

/* Buffer size for gear_fmt_row, NUL included. */
#define GEAR_FMT_ROW_MAX 200

/* One state row, the format every self-test and periodic-task output uses:
 *   "<tag> <idx> <t> <theta1> .. <theta4> <omega1> .. <omega4>\n"
 * idx decimal; t (s), theta (rad), omega (rad/s) as 16 hex digits of the
 * double bit pattern; angles and rates from gear_state_absolute(). */
char *gear_fmt_row(char *out, const char *tag, uint32_t idx, double t_s,
                   const gear_state *s, const gear_model *m);

#endif /* GEAR_FMT_H */

/*
 * gear_fmt.c - exact formatters (see gear_fmt.h). Integer arithmetic only.
 */
#include "gear_fmt.h"

#include <string.h>

static const char gear_hex_digits[16] = {'0', '1', '2', '3', '4', '5',
                                         '6', '7', '8', '9', 'a', 'b',
                                         'c', 'd', 'e', 'f'};

char *gear_fmt_str(char *out, const char *s)
{
    while (*s != '\0') {
        *out++ = *s++;
    }
    *out = '\0';
    return out;
}

char *gear_fmt_u32(char *out, uint32_t v)
{
    char tmp[10];
    int n = 0;
    do {
        tmp[n++] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v != 0u);
    while (n > 0) {
        *out++ = tmp[--n];
    }
    *out = '\0';
    return out;
}

char *gear_fmt_i32(char *out, int32_t v)
{
    uint32_t mag = (uint32_t)v;
    if (v < 0) {
        *out++ = '-';
        mag = 0u - mag; /* well defined also for INT32_MIN */
    }
    return gear_fmt_u32(out, mag);
}

static char *gear_fmt_hex(char *out, uint64_t v, int digits)
{
    int i;
    for (i = digits - 1; i >= 0; --i) {
        out[i] = gear_hex_digits[(unsigned)(v & 0xFu)];
        v >>= 4;
    }
    out[digits] = '\0';
    return out + digits;
}

char *gear_fmt_hex32(char *out, uint32_t v)
{
    return gear_fmt_hex(out, v, 8);
}

char *gear_fmt_hex64(char *out, uint64_t v)
{
    return gear_fmt_hex(out, v, 16);
}

char *gear_fmt_f64(char *out, double v)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    return gear_fmt_hex64(out, bits);
}

char *gear_fmt_ratio1(char *out, uint64_t num, uint64_t den)
{
    uint64_t tenths;
    if (den == 0u) {
        return gear_fmt_str(out, "inf");
    }
    tenths = (num * 10u + den / 2u) / den;
    out = gear_fmt_u32(out, (uint32_t)(tenths / 10u));
    *out++ = '.';
    return gear_fmt_u32(out, (uint32_t)(tenths % 10u));
}

char *gear_fmt_row(char *out, const char *tag, uint32_t idx, double t_s,
                   const gear_state *s, const gear_model *m)
{
    double theta[4], omega[4];
    int i;
    gear_state_absolute(s, m, theta, omega);
    out = gear_fmt_str(out, tag);
    *out++ = ' ';
    out = gear_fmt_u32(out, idx);
    *out++ = ' ';
    out = gear_fmt_f64(out, t_s);
    for (i = 0; i < 4; ++i) {
        *out++ = ' ';
        out = gear_fmt_f64(out, theta[i]);
    }
    for (i = 0; i < 4; ++i) {
        *out++ = ' ';
        out = gear_fmt_f64(out, omega[i]);
    }
    return gear_fmt_str(out, "\n");
}

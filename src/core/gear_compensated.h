/* gear_compensated.h - private: error-free transformations (Knuth's two-sum,
 * Dekker's two-product) that keep the input-shaft angle and rate to about
 * twice gear_real's precision over long runs. Needs -ffp-contract=off and no
 * -ffast-math (the build sets both). */
#ifndef GEAR_COMPENSATED_H
#define GEAR_COMPENSATED_H

#include "gear/gear.h"

#include <math.h>

/* fabs and fma as compiler builtins where the compiler has them, so that
 * -ffreestanding (which turns off the implicit ones) keeps them inline:
 * one instruction each on an FPU that has them, never a libm call. */
#if defined(__GNUC__) || defined(__clang__)
#define GEAR_BUILTIN_FABSF(x) __builtin_fabsf(x)
#define GEAR_BUILTIN_FABS(x) __builtin_fabs(x)
#define GEAR_BUILTIN_FMAF(a, b, c) __builtin_fmaf(a, b, c)
#define GEAR_BUILTIN_FMA(a, b, c) __builtin_fma(a, b, c)
#else
#define GEAR_BUILTIN_FABSF(x) fabsf(x)
#define GEAR_BUILTIN_FABS(x) fabs(x)
#define GEAR_BUILTIN_FMAF(a, b, c) fmaf(a, b, c)
#define GEAR_BUILTIN_FMA(a, b, c) fma(a, b, c)
#endif

/* The step's inline pieces must be inlined (their state then stays in
 * registers); the rare paths must not be (they would spill the usual one). */
#if defined(__GNUC__) || defined(__clang__)
#define GEAR_INLINE static inline __attribute__((always_inline))
#define GEAR_NOINLINE __attribute__((noinline))
#else
#define GEAR_INLINE static inline
#define GEAR_NOINLINE
#endif

#if GEAR_REAL_IS_FLOAT
#define GEAR_FABS(x) GEAR_BUILTIN_FABSF(x)
#define GEAR_SPLITTER GEAR_R(4097.0) /* 2^12 + 1 */
#define GEAR_TWO_PI_HI GEAR_R(6.28318548203)
#define GEAR_TWO_PI_LO GEAR_R(-1.74845553e-07)
#else
#define GEAR_FABS(x) GEAR_BUILTIN_FABS(x)
#define GEAR_SPLITTER GEAR_R(134217729.0) /* 2^27 + 1 */
#define GEAR_TWO_PI_HI GEAR_R(6.283185307179586)
#define GEAR_TWO_PI_LO GEAR_R(2.4492935982947064e-16)
#endif

/* Where a fused multiply-add is fast (C99's FP_FAST_FMA[F], or GCC's
 * __FP_FAST_FMA[F]: Cortex-M4F, x86 with -mfma) it gives a product's
 * rounding error in one operation, the same exact value as Dekker's split. */
#if GEAR_REAL_IS_FLOAT && (defined(FP_FAST_FMAF) || defined(__FP_FAST_FMAF))
#define GEAR_FMA(a, b, c) GEAR_BUILTIN_FMAF(a, b, c)
#elif !GEAR_REAL_IS_FLOAT && (defined(FP_FAST_FMA) || defined(__FP_FAST_FMA))
#define GEAR_FMA(a, b, c) GEAR_BUILTIN_FMA(a, b, c)
#endif

/* The exact step's products as fused multiply-adds (one rounding each):
 * on by default in a float build whose FPU has a fast fma (Cortex-M4F/M33:
 * vfma.f32, half the instructions of the product); -DGEAR_EXACT_FMA=0 or 1
 * overrides. Results then differ in the last bits from a build without it
 * (a host reproducing such a target bit for bit builds with
 * -DGEAR_EXACT_FMA=1: its software fma is exact too). */
#ifndef GEAR_EXACT_FMA
#if GEAR_REAL_IS_FLOAT && (defined(FP_FAST_FMAF) || defined(__FP_FAST_FMAF))
#define GEAR_EXACT_FMA 1
#else
#define GEAR_EXACT_FMA 0
#endif
#endif
#if GEAR_EXACT_FMA
#if GEAR_REAL_IS_FLOAT
#define GEAR_MAC(acc, a, b) GEAR_BUILTIN_FMAF(a, b, acc)
#else
#define GEAR_MAC(acc, a, b) GEAR_BUILTIN_FMA(a, b, acc)
#endif
#endif

/* s + e = a + b exactly. */
GEAR_INLINE void gear_two_sum(gear_real a, gear_real b, gear_real *s,
                              gear_real *e)
{
    const gear_real sum = a + b;
    const gear_real bb = sum - a;
    *e = (a - (sum - bb)) + (b - bb);
    *s = sum;
}

/* s + e = a + b exactly, for |a| >= |b| (or a == 0). */
GEAR_INLINE void gear_fast_two_sum(gear_real a, gear_real b, gear_real *s,
                                   gear_real *e)
{
    const gear_real sum = a + b;
    *e = b - (sum - a);
    *s = sum;
}

/* p + e = a * b exactly (no overflow assumed). */
GEAR_INLINE void gear_two_prod(gear_real a, gear_real b, gear_real *p,
                               gear_real *e)
{
#ifdef GEAR_FMA
    const gear_real prod = a * b;
    *e = GEAR_FMA(a, b, -prod);
    *p = prod;
#else
    const gear_real ca = GEAR_SPLITTER * a, cb = GEAR_SPLITTER * b;
    const gear_real ah = ca - (ca - a), al = a - ah;
    const gear_real bh = cb - (cb - b), bl = b - bh;
    const gear_real prod = a * b;
    *e = ((ah * bh - prod) + ah * bl + al * bh) + al * bl;
    *p = prod;
#endif
}

/* p + e = a * b exactly, with a split beforehand as ah + al (ah = a's upper
 * half, as gear_two_prod splits it): the same result, 4 flops fewer. */
GEAR_INLINE void gear_two_prod_split(gear_real a, gear_real ah, gear_real al,
                                     gear_real b, gear_real *p, gear_real *e)
{
#ifdef GEAR_FMA
    (void)ah;
    (void)al;
    gear_two_prod(a, b, p, e);
#else
    const gear_real cb = GEAR_SPLITTER * b;
    const gear_real bh = cb - (cb - b), bl = b - bh;
    const gear_real prod = a * b;
    *e = ((ah * bh - prod) + ah * bl + al * bh) + al * bl;
    *p = prod;
#endif
}

/* d = s for the integrated part of a state (x, compensations, revolutions;
 * not the RK4 quadratures) between gear_state and gear_tick_state, field by
 * field: a block copy would keep a local state in memory, not registers. */
#define GEAR_COPY_CORE(d, s)                                                   \
    do {                                                                       \
        (d)->x[0] = (s)->x[0];                                                 \
        (d)->x[1] = (s)->x[1];                                                 \
        (d)->x[2] = (s)->x[2];                                                 \
        (d)->x[3] = (s)->x[3];                                                 \
        (d)->x[4] = (s)->x[4];                                                 \
        (d)->x[5] = (s)->x[5];                                                 \
        (d)->x[6] = (s)->x[6];                                                 \
        (d)->x[7] = (s)->x[7];                                                 \
        (d)->th1_lo = (s)->th1_lo;                                             \
        (d)->w1_lo = (s)->w1_lo;                                               \
        (d)->rev = (s)->rev;                                                   \
    } while (0)

/* d[1..7] = s[1..7] (a state's x without theta1) as one block copy: an
 * lvalue of a struct whose members are gear_real may access gear_real
 * objects (C99 6.5p7); the compiler copies it with load/store-multiple. */
typedef struct gear_x_tail {
    gear_real v[GEAR_NX - 1];
} gear_x_tail;
#define GEAR_COPY_X_TAIL(d, s)                                                 \
    (*(gear_x_tail *)(void *)&(d)[1] =                                         \
         *(const gear_x_tail *)(const void *)&(s)[1])

/* Soft float (no FPU: Cortex-M0+/M3 float builds): a float compare is a
 * library call, integer tests on the bits are a few instructions. The
 * tests below give the same answers either way, so results do not depend
 * on the choice. */
#if GEAR_REAL_IS_FLOAT && defined(__SOFTFP__)
#define GEAR_BITS_TESTS 1
#else
#define GEAR_BITS_TESTS 0
#endif

#if GEAR_REAL_IS_FLOAT
GEAR_INLINE uint32_t gear_bits(gear_real v)
{
    union {
        gear_real f;
        uint32_t u;
    } b;
    b.f = v;
    return b.u;
}
#endif

/* s + e = a + b exactly: on soft float a fast two-sum after an integer
 * |a| >= |b| test (3 float operations, not 6), else the plain two-sum (the
 * test costs more than it saves on an FPU). The same exact result. */
GEAR_INLINE void gear_two_sum_cheap(gear_real a, gear_real b, gear_real *s,
                                    gear_real *e)
{
#if GEAR_BITS_TESTS
    /* magnitudes as integers (finite a and b: NaN and inf take either
     * branch, both give NaN) */
    if ((gear_bits(a) & 0x7fffffffu) >= (gear_bits(b) & 0x7fffffffu)) {
        gear_fast_two_sum(a, b, s, e);
    } else {
        gear_two_sum(a, b, s, e);
    }
#else
    gear_two_sum(a, b, s, e);
#endif
}

/* 1 when 0 <= th < 2 pi (GEAR_TWO_PI_HI); 0 for NaN. */
GEAR_INLINE int gear_angle_in_range(gear_real th)
{
#if GEAR_BITS_TESTS
    const uint32_t u = gear_bits(th);
    return u < 0x40c90fdbu || u == 0x80000000u; /* +0 .. 2 pi, or -0 */
#else
    return th >= GEAR_R(0.0) && th < GEAR_TWO_PI_HI;
#endif
}

/* 1 in a tick's usual case: 0 <= th < 2 pi (not -0) and w finite, in one
 * test where a float compare costs more than integer ones (w - w is 0 for
 * a finite w, NaN else; on soft float the two integer tests). 0 sends the
 * tick to its rare path, which tests both exactly. */
GEAR_INLINE int gear_tick_usual(gear_real th, gear_real w)
{
#if GEAR_BITS_TESTS
    return (gear_bits(th) < 0x40c90fdbu) &
           ((gear_bits(w) & 0x7f800000u) != 0x7f800000u);
#elif GEAR_REAL_IS_FLOAT
    return gear_bits(th + (w - w)) < 0x40c90fdbu; /* +0 .. 2 pi */
#else
    const gear_real t = th + (w - w);
    return t >= GEAR_R(0.0) && t < GEAR_TWO_PI_HI;
#endif
}

/* 1 when v is finite. */
GEAR_INLINE int gear_real_finite(gear_real v)
{
#if GEAR_BITS_TESTS
    return (gear_bits(v) & 0x7f800000u) != 0x7f800000u;
#else
    return v - v >= GEAR_R(0.0);
#endif
}

/* (gear_real)v for |v| <= 2^62 in float without libgcc's int64 -> float
 * routine (__aeabi_l2f: software double on ARMv6-M): two 31-bit hardware
 * (or soft-float) conversions of the magnitude. Exact, and equal to the
 * direct conversion, when |v| < 2^31 or v is a float's value; beyond, at
 * most one ulp from it (2^31 revolutions: 1.4 years at 3000 rpm). */
static inline gear_real gear_i64_to_real(int64_t v)
{
#if GEAR_REAL_IS_FLOAT
    const uint64_t a = v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
    const gear_real m = (gear_real)(int32_t)(a >> 31) * GEAR_R(2147483648.0) +
                        (gear_real)(int32_t)(a & 0x7fffffffu);
    /* (-1) m is -m exactly: one conversion for both signs */
    return (v < 0 ? GEAR_R(-1.0) : GEAR_R(1.0)) * m;
#else
    return (gear_real)v;
#endif
}

/* The far wrap (gear_state.c): x[0] outside [0, 2 pi) by more than one
 * revolution (or not finite). O(1): whole revolutions taken off at once. */
void gear_wrap_angle_far(gear_state *s);

/* theta1 += inc_hi + inc_lo, kept as rev 2pi + x[0] + th1_lo (gear_state).
 * One revolution on or off is the usual case (a step turns less than one):
 * gear_add_angle_near does that and returns 1 when x[0] is still outside
 * [0, 2 pi) (or not finite): the caller then calls gear_wrap_angle_far,
 * in constant time, as gear_add_angle does. */
/* (th, lo) += inc_hi + inc_lo without a wrap: the sum of
 * gear_add_angle_near, on values (the caller's registers). */
GEAR_INLINE void gear_angle_sum(gear_real *th, gear_real *lo, gear_real inc_hi,
                                gear_real inc_lo)
{
    gear_real sum, err;
    gear_two_sum_cheap(*th, inc_hi, &sum, &err);
    gear_fast_two_sum(sum, *lo + err + inc_lo, th, lo);
}

GEAR_INLINE int gear_add_angle_near(gear_state *s, gear_real inc_hi,
                                    gear_real inc_lo)
{
    gear_real sum, err, th = s->x[GEAR_X_TH1], lo = s->th1_lo;
    gear_angle_sum(&th, &lo, inc_hi, inc_lo);
    if (gear_angle_in_range(th)) { /* the usual case */
        s->x[GEAR_X_TH1] = th;
        s->th1_lo = lo;
        return 0;
    }
    if (th >= GEAR_TWO_PI_HI) {
        gear_two_sum(th, -GEAR_TWO_PI_HI, &sum, &err);
        gear_fast_two_sum(sum, lo + err - GEAR_TWO_PI_LO, &th, &lo);
        ++s->rev;
    } else if (th < GEAR_R(0.0)) {
        gear_two_sum(th, GEAR_TWO_PI_HI, &sum, &err);
        gear_fast_two_sum(sum, lo + err + GEAR_TWO_PI_LO, &th, &lo);
        --s->rev;
    }
    s->x[GEAR_X_TH1] = th;
    s->th1_lo = lo;
    return !gear_angle_in_range(th);
}

static inline void gear_add_angle(gear_state *s, gear_real inc_hi,
                                  gear_real inc_lo)
{
    if (gear_add_angle_near(s, inc_hi, inc_lo)) {
        gear_wrap_angle_far(s);
    }
}

/* (w, lo) += inc: gear_add_rate on values. */
GEAR_INLINE void gear_rate_sum(gear_real *w, gear_real *lo, gear_real inc)
{
    gear_real sum, err;
    gear_two_sum_cheap(*w, inc, &sum, &err);
    gear_fast_two_sum(sum, *lo + err, w, lo);
}

/* w1 += inc, kept as x[4] + w1_lo (gear_state). */
GEAR_INLINE void gear_add_rate(gear_state *s, gear_real inc)
{
    gear_rate_sum(&s->x[GEAR_X_W1], &s->w1_lo, inc);
}

#endif /* GEAR_COMPENSATED_H */

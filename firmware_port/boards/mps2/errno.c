/*
 * errno.c - errno for newlib's libm without newlib's reentrancy struct.
 * libm's wrappers (exp, log, ...) set errno through __errno(); newlib's own
 * __errno drags in _impure_ptr, a ~1 KiB struct _reent with stdio FILE
 * slots. This definition, linked before libc, replaces it: one int.
 * Single-threaded firmware only (no RTOS tasks calling libm concurrently).
 */
int *__errno(void);

static int mps2_errno; /* written by libm on domain/range errors */

int *__errno(void)
{
    return &mps2_errno;
}

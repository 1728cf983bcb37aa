/* gear_linalg.h - private to the core: small dense double helpers for the
 * init-time matrix work (stability guard, propagators). */
#ifndef GEAR_LINALG_H
#define GEAR_LINALG_H

#include <stddef.h>

/* v[0..n) = 0 (the core includes no <string.h>: C99 freestanding). */
void gear_zero(double *v, int n);

/* Every byte of the n-byte object at p set to 0 (struct reset). */
void gear_zero_bytes(void *p, size_t n);

/* C = A B for n x n row-major matrices; C may not alias A or B. */
void gear_mat_mul(const double *A, const double *B, double *C, int n);

#endif /* GEAR_LINALG_H */

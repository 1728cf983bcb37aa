/* gear_discrete_internal.h - private to the core: the exact held-input step
 * of the vibration block alone (z' = A_zz z + B_z u is closed: th1 and w1
 * do not enter it), shared by the exact stepper (gear_discrete.c) and the
 * tick runtime's table (gear_tick_table.c), so that both take the same
 * steps. A 9 x 9 exponential instead of the 17 x 17 of all hold terms: what
 * makes the table cheap enough to compute on a target. */
#ifndef GEAR_DISCRETE_INTERNAL_H
#define GEAR_DISCRETE_INTERNAL_H

#include "gear/gear.h"
#include "gear/gear_discrete.h"

/* M <- e^M - I for an n x n M whose rows from nr on are zero (nr x n
 * stored, row-major; nr = n: a full matrix); T, U (nr x n) and d (n) are
 * work areas (gear_expm.c). */
void gear_expm_minus_identity(double *M, int n, int nr, double *T, double *U,
                              double *d);

/* Parlett-Reinsch balancing with exact powers of two, M <- D^-1 M D
 * (d: D's diagonal), for an n x n M whose rows from nr on are zero (nr x n
 * stored). */
void gear_balance(double *M, double *d, int n, int nr);

/* ||M||_1 of an n x n matrix whose rows from nr on are zero (nr rows stored,
 * row-major with row stride ld; nr = n: a full matrix). */
double gear_norm1(const double *M, int n, int nr, int ld);

/* The momentum identities' gains (gear_discrete.h): w1 = L/J + k.(v1, vd,
 * v2), th1 = Th/J + k.(s1, d, s2). */
void gear_discrete_k(const gear_params *p, double k[3]);

/* 1 when every s v[i] is finite. */
int gear_all_finite(const double *v, int n, double s);

/* z and the held inputs: the columns of the vibration block's system */
#define GEAR_NZA (GEAR_NZ + GEAR_NU)

/* E = e^{h [A_zz B_z; 0 0]} - I, its 6 x 9 top rows (row-major): F_zz - I
 * then Gamma0's z rows (z in the order s1, d, s2, v1, vd, v2; inputs Tin,
 * Tout, 1), for step h of the model with parameters p (validated by the
 * caller). GEAR_OK or GEAR_ERR_OVERFLOW. Stack: E (the caller's, 432
 * bytes) and about 1.1 KiB at the deepest. */
int gear_discrete_exact_z(const gear_params *p, double h, double *E);

/* The step coefficients of a held-input exact step from E (the hold terms
 * of ramps and curvature zero), as gear_discrete_coef_init makes them from
 * matrices. GEAR_OK or GEAR_ERR_NULL. */
int gear_discrete_coef_init_z(gear_discrete_coef *self, const gear_params *p,
                              double h, const double *E);

#endif /* GEAR_DISCRETE_INTERNAL_H */

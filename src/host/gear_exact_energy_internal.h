/*
 * gear_exact_energy_internal.h - private to gear_solve_exact_energy.c and
 * gear_solve_exact_profile.c: the exact solver's one-pass --summary. The
 * Lyapunov matrices P_i of the vibration block z = (s1, d, s2, v1, vd, v2)
 * (gear_solve_exact_energy.c) serve both the constant-torque path (w =
 * z - z*, the equilibrium) and the time-varying one (w = z - p(t), the
 * polynomial particular solution of each step's input polynomial,
 * gear_solve_exact_profile.c).
 */
#ifndef GEAR_EXACT_ENERGY_INTERNAL_H
#define GEAR_EXACT_ENERGY_INTERNAL_H

#include "gear/gear_discrete.h"
#include "gear_run.h"

#define GEAR_EX_NZ 6
/* y of a block (gear_solve_exact_block.c): z, r, 1, two per varying torque */
#define GEAR_EX_NY (GEAR_EX_NZ + 2 + 4)
/* The profile's own 2 pi (gear_profile.c) */
#define GEAR_TWO_PI 6.283185307179586476925286766559

/* The block's variables in gear_x_index order, the rates last three. */
extern const int gear_ex_z_of[GEAR_EX_NZ];

/* The three forms of the P_i (i = 0, 1, 2: v1, vd, v2) side by side: per
 * pair a <= b of w (21) the three coefficients (off the diagonal doubled)
 * and a zero, so that they go two by two (SSE2). gear_ex_quad_forms: q_i =
 * w^T P_i w; gear_ex_diff_forms: q_i = a^T P_i a - b^T P_i b as
 * (a - b)^T P_i (a + b) (no difference of two large forms, for a and b
 * close); q[3] = 0. */
#define GEAR_EX_NPZ (GEAR_EX_NZ * (GEAR_EX_NZ + 1) / 2)
typedef double gear_ex_forms3[GEAR_EX_NPZ][4];
void gear_ex_pack3(double P[3][GEAR_EX_NZ][GEAR_EX_NZ], gear_ex_forms3 out);
void gear_ex_quad_forms(const gear_ex_forms3 f, const double w[GEAR_EX_NZ],
                        double q[4]);
void gear_ex_diff_forms(const gear_ex_forms3 f, const double a[GEAR_EX_NZ],
                        const double b[GEAR_EX_NZ], double q[4]);

typedef struct exact_energy {
    double P[3][GEAR_EX_NZ][GEAR_EX_NZ]; /* for v1, vd, v2, on w / scale */
    double scale[GEAR_EX_NZ];            /* balancing: z = scale . zhat */
    double zstar[GEAR_EX_NZ];            /* equilibrium (constant torques) */
    double Ah[GEAR_EX_NZ][GEAR_EX_NZ];   /* S^-1 A S / sigma, balanced */
    double sigma;                        /* the largest entry of S^-1 A S */
    gear_ex_forms3 Pz; /* the P_i on z - z* itself (unscaled), packed */
} exact_energy;

/* e for run r's linear model: 0, or -1 when the Lyapunov equations have no
 * well-conditioned solution (an undamped mode) or the model is not the
 * closed linear block this needs. */
int gear_ex_init(const gear_run *r, exact_energy *e);

/* x = m^-1 rhs (m 3 x 3 row-major; Cramer's rule): 0, or -1 when m is
 * singular. */
int gear_ex_solve3(const double *m, const double rhs[3], double x[3]);

/* Inputs linear between the profiles' corners (no sine): the piece from
 * ta, u = al + be s (s = t - ta; Tin, Tout, 1); the particular solution
 * p0 + p1 s (its rates constant: p1's are 0); w = z - p at ta; r = ra + r1 s +
 * r2 s^2 (r = w1 - k.v). */
typedef struct ex_piece {
    gear_time ta;
    double al[3], be[3];
    double p0[GEAR_EX_NZ], p1[GEAR_EX_NZ], wa[GEAR_EX_NZ];
    double qa[4], ra, r1, r2;
} ex_piece;

/* The moments of e^{As} over [0, tau]: E = e^{tau A}, N[k] = int s^k e^{As}
 * (k = 0, 1, 2), unscaled. */
typedef struct ex_moments {
    double tau;
    double E[GEAR_EX_NZ][GEAR_EX_NZ], N[3][GEAR_EX_NZ][GEAR_EX_NZ];
} ex_moments;

/* What a step needs besides the moments. */
typedef struct ex_model {
    const gear_model *m;
    const exact_energy *e;
    double Ainv[GEAR_EX_NZ][GEAR_EX_NZ]; /* the block's A^-1 */
    double Bz[GEAR_EX_NZ][3];   /* the block's input columns (Tin, Tout, 1) */
    double G[3][GEAR_EX_NZ][3]; /* A^-(k+1) B_z: the particular solutions */
    double k[3];                /* w1 = r + k.(v1, vd, v2) */
    double rr[3];               /* r' = rr . u */
    double c4[3];               /* w4 = R w1 + c4 . v */
    double R;
    int sine; /* a sine profile: the midpoint sample (profile_step) */
    double Pu[3][GEAR_EX_NZ][GEAR_EX_NZ]; /* the P_i on w itself (e->Pz) */
    int ramps;              /* no sine: the inputs linear between corners */
    ex_moments mh;          /* for the whole step */
    ex_moments mc;          /* for the last corner piece */
    double sum[5], comp[5]; /* the terms, compensated (Neumaier) */
    ex_piece pc;            /* ramps: the open piece */
} ex_model;

/* A block of steps' five forms in y, as pairs i <= j (the nonzero ones),
 * coef[pair][term], the sixth zero (gear_solve_exact_block.c). */
#define GEAR_EX_NT 6
typedef struct ex_block {
    int np;
    unsigned char pi[GEAR_EX_NY * (GEAR_EX_NY + 1) / 2];
    unsigned char pj[GEAR_EX_NY * (GEAR_EX_NY + 1) / 2];
    double coef[GEAR_EX_NY * (GEAR_EX_NY + 1) / 2][GEAR_EX_NT];
} ex_block;

/* The run block by block: y's layout, the blocks (len[0] steps, and the
 * rest of a row, len[1]), the sines' phases. */
typedef struct ex_rows {
    int on, ny, r, one, at[2], kind[2], anchor;
    long double omega[2];
    double pc[GEAR_EX_NZ][GEAR_EX_NY]; /* w = z - pc y (the centre) */
    uint64_t len[2];
    ex_block b[2];
    double rot[2][2][2];  /* [block][channel]: cos, sin of omega len h */
    double sc[2][2];      /* [channel]: sin, cos of the phase */
    double q[GEAR_EX_NT]; /* the last block's terms */
} ex_rows;

/* Shared by gear_solve_exact_profile.c (the set-up, the run) and
 * gear_solve_exact_pieces.c (the terms). */
int gear_ex_model_init(ex_model *x, const gear_run *r, const exact_energy *e);
/* Torque c's forced response to amp sin(w t) on the block (A = its A):
 * z = X sin + Y cos; 0, or -1 (w = 0, or A^2 + w^2 I singular). */
int gear_ex_forced(const ex_model *x, double A[GEAR_EX_NZ][GEAR_EX_NZ], int c,
                   double w, double amp, double X[GEAR_EX_NZ],
                   double Y[GEAR_EX_NZ]);
void gear_ex_moments(const exact_energy *e, double tau, ex_moments *o);
/* out = A^-1 (Gauss-Jordan in long double): 0, or -1 when singular */
int gear_ex_invert(double A[GEAR_EX_NZ][GEAR_EX_NZ],
                   double out[GEAR_EX_NZ][GEAR_EX_NZ]);
void gear_ex_moments_ld(const exact_energy *e, double tau,
                        long double E[GEAR_EX_NZ][GEAR_EX_NZ],
                        long double N[3][GEAR_EX_NZ][GEAR_EX_NZ]);
/* int_0^S a(s) b(s) ds, coefficients by power; tq[n] = S^(n+1) / (n+1) */
double gear_ex_pint(const double *a, int na, const double *b, int nb,
                    const double *tq);
void gear_ex_mat_vec(const double *M, const double *v, double *out);
void gear_ex_add_term(ex_model *x, int i, double v);
/* z of a state, and r = w1 - k.v */
double gear_ex_state_z(const ex_model *x, const gear_state *s,
                       double z[GEAR_EX_NZ]);
/* One step of the run (gear_discrete_step) with its terms: curved inputs
 * (sine) step by step; linear ones piece by piece (start first). */
void gear_ex_step_curved(ex_model *x, gear_discrete *ds);
void gear_ex_ramps_start(ex_model *x, const gear_discrete *ds);
void gear_ex_step_ramps(ex_model *x, gear_discrete *ds);
/* steps steps of linear inputs (a row): step by step when a corner comes
 * by its end, else the run's own steps. */
void gear_ex_ramps_row(ex_model *x, gear_discrete *ds, uint64_t steps);
/* The block path (a sine among the torques): rw for steps of h, rows of
 * per_row steps (0, or -1: the step-by-step path), and one row's steps
 * with their terms. */
int gear_ex_rows_init(ex_rows *rw, const ex_model *x, double h,
                      uint64_t per_row);
void gear_ex_rows_advance(ex_model *x, ex_rows *rw, gear_discrete *ds,
                          uint64_t per_row);
/* One step of length h as xi' = F xi, xi = (z, r, 1, per torque that is
 * not constant (u, h u', h^2 u'') from u_at) (gear_solve_exact_vanloan.c):
 * Phi = e^{F h} and each term's form W_t = int_0^h e^{F^T s} Q_t e^{F s}
 * ds (t in gear_ex_add_term's order), in long double; the first n of xi
 * are used, a constant torque (val) is part of the 1. */
#define GEAR_EX_NXI (GEAR_EX_NZ + 8)
#define GEAR_EX_XI_R GEAR_EX_NZ
#define GEAR_EX_XI_ONE (GEAR_EX_NZ + 1)
typedef struct ex_vl {
    int n, u_at[2];
    long double val[2];
    long double Phi[GEAR_EX_NXI][GEAR_EX_NXI];
    long double W[5][GEAR_EX_NXI][GEAR_EX_NXI];
} ex_vl;
void gear_ex_vanloan(const ex_model *x, double h, ex_vl *o);

/* The terms from 0 to the stepper's current point (q[0..4]). */
void gear_ex_terms_now(const ex_model *x, const gear_discrete *ds, double q[5]);

/* Time-varying torques (profiles): 1 when the path applies (e set up,
 * the block's A invertible), and the run with the terms. */
int gear_ex_profile_ready(const gear_run *r, const exact_energy *e);
int gear_ex_solve_profiles(const gear_run *r, const exact_energy *e,
                           gear_row_sink sink, void *ctx, gear_stats *st,
                           char *msg);
/* The same; blocks = 0: a sine step by step (tests/host/test_exact_blocks.c
 * holds the blocks against it). */
int gear_ex_solve_profiles_by(const gear_run *r, const exact_energy *e,
                              int blocks, gear_row_sink sink, void *ctx,
                              gear_stats *st, char *msg);

#endif /* GEAR_EXACT_ENERGY_INTERNAL_H */

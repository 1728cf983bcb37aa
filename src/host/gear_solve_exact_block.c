/*
 * gear_solve_exact_block.c - the exact solver's --summary with a sine
 * torque (or sines, ramps and constants mixed), block by block
 * (gear_exact_energy_internal.h; the step-by-step terms are in
 * gear_solve_exact_pieces.c, the run in gear_solve_exact_profile.c).
 *
 * Over a step the terms (those of step_piece, gear_solve_exact_pieces.c)
 * are quadratic forms in y = (w, r, 1, channels): w = z - zc at the block's
 * start (z the vibration block, zc linear in the channels: the inputs' own
 * particular solution, a sine's its forced response, so that w is what is
 * left of the transient and nothing large cancels in the forms; the
 * step's polynomial particular solution would be (w / w_mode)^2 too large
 * for a sine above the modes, which is what costs step_piece 1e-8 at
 * 3 kHz), r = w1 - k.v, and per time-varying torque two numbers that
 * fix it over the block: a sine's (sin, cos) of its phase at the block's start
 * (T = offset + amp (S cos ws + C sin ws)), a ramp's value and slope there
 * (T = U + B s); a constant torque is part of the 1. The step's start
 * xi(0) = H y (z, r and its input polynomials) is linear in y, so each
 * term is y^T H^T W_i H y with the step's W_i from Van Loan's exponential
 * (gear_solve_exact_vanloan.c: no particular solution), its end xi(h) =
 * Phi H y, and the
 * next step's y is L y (the sine's pair rotated, the ramp's value moved
 * on). A block of K steps then has the forms W_i = sum_n (L^n)^T Q_i L^n
 * (doubling: W_(a+b) = W_a + L_a^T W_b L_a), built once in long double
 * from the step's forms in long double: a block of the run costs five
 * quadratic forms in y from the run's own point at its start (the sines'
 * phases by rotation, anchored every 16 blocks with the profile's own
 * formula), nothing a step. Each block starts again from the run's point,
 * so its terms are those of the exact solution through the stepper's
 * sample polynomials (a quadratic through start, midpoint and end for a
 * sine) from that point, as step_piece's, to rounding (its balance closes
 * within 1e-14 of the input work, step_piece's within 1e-12 at 300 Hz). Blocks
 * are at most 64 steps and end on the rows; a block with a profile corner
 * inside (or a part of a step) goes step by step (gear_ex_step_curved).
 */
#include "gear_exact_energy_internal.h"

#include <math.h>
#include <string.h>

#if GEAR_NQ >= 6

#define NZ GEAR_EX_NZ
#define NY GEAR_EX_NY
#define NX GEAR_EX_NXI
#define BLOCK_MAX 64u
#define ANCHOR_EVERY 16

typedef long double ld;

/* A run of steps: its map y -> y and its forms (not symmetric). */
typedef struct blk {
    ld L[NY][NY];
    ld W[5][NY][NY];
} blk;

/* One step's set-up: the step's moments, D_j = P_j - E^T P_j E. */
typedef struct step_set {
    const ex_model *x;
    const ex_rows *rw;
    ld h;
    ex_vl vl;      /* the step's map and forms in xi */
    ld pc[NZ][NY]; /* z = y_w + pc y: the centre */
} step_set;

/* Torque channel c at local time s of a block, as a form in y. */
static void chan_at(const ex_rows *rw, const gear_profile *p, int c, ld s,
                    ld *out)
{
    const int at = rw->at[c];
    memset(out, 0, sizeof(ld) * NY);
    switch (rw->kind[c]) {
    case GEAR_PROFILE_SINE:
        out[rw->one] = (ld)p->offset;
        out[at] = (ld)p->amp * cosl(rw->omega[c] * s);
        out[at + 1] = (ld)p->amp * sinl(rw->omega[c] * s);
        break;
    case GEAR_PROFILE_PWL:
        out[at] = 1.0L;
        out[at + 1] = s;
        break;
    default: out[rw->one] = (ld)p->value; break;
    }
}

/* The step's input polynomials u = a + b s + c s^2 (Tin, Tout, 1) from its
 * three samples, as profile_step and piece_inputs take them. */
static void step_inputs(const step_set *ss, ld a[3][NY], ld b[3][NY],
                        ld c[3][NY])
{
    const ex_rows *rw = ss->rw;
    const gear_profile *pr[2] = {&ss->x->m->tin, &ss->x->m->tout};
    const ld h = ss->h, ih = 1.0L / h;
    ld u0[NY], um[NY], u1[NY];
    int k, i;
    for (k = 0; k < 2; ++k) {
        chan_at(rw, pr[k], k, 0.0L, u0);
        chan_at(rw, pr[k], k, 0.5L * h, um);
        chan_at(rw, pr[k], k, h, u1);
        for (i = 0; i < NY; ++i) {
            const ld dd = ss->x->sine ? (u0[i] - 2.0L * um[i]) + u1[i] : 0.0L;
            a[k][i] = u0[i];
            b[k][i] = ((u1[i] - u0[i]) - 2.0L * dd) * ih;
            c[k][i] = 2.0L * dd * ih * ih;
        }
    }
    memset(a[2], 0, sizeof a[2]);
    memset(b[2], 0, sizeof b[2]);
    memset(c[2], 0, sizeof c[2]);
    a[2][rw->one] = 1.0L;
}

/* p_k (z rows) = - A^-(k+1) sums, as step_piece */
static void step_particular(const step_set *ss, ld a[3][NY], ld b[3][NY],
                            ld c[3][NY], ld p[3][NZ][NY])
{
    const ex_model *x = ss->x;
    int i, l;
    for (i = 0; i < NZ; ++i) {
        const double *G0 = x->G[0][i], *G1 = x->G[1][i], *G2 = x->G[2][i];
        for (l = 0; l < NY; ++l) {
            const ld c1 = (ld)G0[0] * c[0][l] + (ld)G0[1] * c[1][l];
            const ld c2 = (ld)G1[0] * c[0][l] + (ld)G1[1] * c[1][l];
            const ld c3 = (ld)G2[0] * c[0][l] + (ld)G2[1] * c[1][l];
            const ld b1 = (ld)G0[0] * b[0][l] + (ld)G0[1] * b[1][l];
            const ld b2 = (ld)G1[0] * b[0][l] + (ld)G1[1] * b[1][l];
            const ld a1 =
                (ld)G0[0] * a[0][l] + (ld)G0[1] * a[1][l] + (ld)G0[2] * a[2][l];
            p[2][i][l] = -c1;
            p[1][i][l] = -2.0L * c2 - b1;
            p[0][i][l] = (-2.0L * c3 - b2) - a1;
        }
    }
}

/* The map to the next step's y from xi(h) = X y. */
static void step_map(const step_set *ss, blk *o, ld X[NX][NY])
{
    const ex_rows *rw = ss->rw;
    const ld h = ss->h;
    int i, l, c, m;
    memset(o->L, 0, sizeof o->L);
    for (l = 0; l < rw->ny; ++l) {
        o->L[rw->r][l] = X[GEAR_EX_XI_R][l];
    }
    o->L[rw->one][rw->one] = 1.0L;
    for (c = 0; c < 2; ++c) {
        const int at = rw->at[c];
        if (rw->kind[c] == GEAR_PROFILE_SINE) {
            const ld co = cosl(rw->omega[c] * h), si = sinl(rw->omega[c] * h);
            o->L[at][at] = co;
            o->L[at][at + 1] = si;
            o->L[at + 1][at] = -si;
            o->L[at + 1][at + 1] = co;
        } else if (rw->kind[c] == GEAR_PROFILE_PWL) {
            o->L[at][at] = 1.0L;
            o->L[at][at + 1] = h;
            o->L[at + 1][at + 1] = 1.0L;
        }
    }
    for (i = 0; i < NZ; ++i) { /* w' = z' - pc y' */
        for (l = 0; l < rw->ny; ++l) {
            ld s = X[i][l];
            for (m = NZ + 1; m < rw->ny; ++m) {
                s -= ss->pc[i][m] * o->L[m][l];
            }
            o->L[i][l] = s;
        }
    }
}

/* y -> xi(0) = H y: z = y_w + pc y, r, the torques' (u, h u', h^2 u''). */
static void step_start(const step_set *ss, ld H[NX][NY])
{
    const ex_rows *rw = ss->rw;
    const ld h = ss->h;
    ld a[3][NY], b[3][NY], c[3][NY];
    int i, l, ch;
    step_inputs(ss, a, b, c);
    memset(H, 0, sizeof(ld) * NX * NY);
    for (i = 0; i < NZ; ++i) {
        for (l = 0; l < NY; ++l) {
            H[i][l] = ss->pc[i][l];
        }
        H[i][i] += 1.0L;
    }
    H[GEAR_EX_XI_R][rw->r] = 1.0L;
    H[GEAR_EX_XI_ONE][rw->one] = 1.0L;
    for (ch = 0; ch < 2; ++ch) {
        const int u = ss->vl.u_at[ch];
        for (l = 0; l < NY && u >= 0; ++l) {
            H[u][l] = a[ch][l];
            H[u + 1][l] = h * b[ch][l];
            H[u + 2][l] = 2.0L * h * h * c[ch][l];
        }
    }
}

/* out = M H (NX x NX times NX x NY) */
static void times_h(const ld M[NX][NX], ld H[NX][NY], ld out[NX][NY])
{
    int i, j, l;
    for (i = 0; i < NX; ++i) {
        for (l = 0; l < NY; ++l) {
            ld s = 0.0L;
            for (j = 0; j < NX; ++j) {
                s += M[i][j] * H[j][l];
            }
            out[i][l] = s;
        }
    }
}

/* One whole step from y: its forms H^T W_t H and its map, with xi(0) =
 * H y (gear_solve_exact_vanloan.c: no particular solution). */
static void one_step(const step_set *ss, blk *o)
{
    ld H[NX][NY], X[NX][NY];
    int i, j, l, t;
    memset(o, 0, sizeof *o);
    step_start(ss, H);
    for (t = 0; t < 5; ++t) {
        times_h(ss->vl.W[t], H, X);
        for (i = 0; i < NY; ++i) {
            for (l = 0; l < NY; ++l) {
                ld s = 0.0L;
                for (j = 0; j < NX; ++j) {
                    s += H[j][i] * X[j][l];
                }
                o->W[t][i][l] = s;
            }
        }
    }
    times_h(ss->vl.Phi, H, X);
    step_map(ss, o, X);
}

/* o = a then b: W = W_a + L_a^T W_b L_a, L = L_b L_a */
static void compose(const blk *a, const blk *b, blk *o, int ny)
{
    ld T[NY][NY];
    int t, i, j, k;
    for (t = 0; t < 5; ++t) {
        for (i = 0; i < ny; ++i) { /* T = W_b L_a */
            for (j = 0; j < ny; ++j) {
                ld s = 0.0L;
                for (k = 0; k < ny; ++k) {
                    s += b->W[t][i][k] * a->L[k][j];
                }
                T[i][j] = s;
            }
        }
        for (i = 0; i < ny; ++i) {
            for (j = 0; j < ny; ++j) {
                ld s = a->W[t][i][j];
                for (k = 0; k < ny; ++k) {
                    s += a->L[k][i] * T[k][j];
                }
                o->W[t][i][j] = s;
            }
        }
    }
    for (i = 0; i < ny; ++i) {
        for (j = 0; j < ny; ++j) {
            ld s = 0.0L;
            for (k = 0; k < ny; ++k) {
                s += b->L[i][k] * a->L[k][j];
            }
            o->L[i][j] = s;
        }
    }
}

/* The block of n steps from one (binary powers), as pairs i <= j. */
static void block_of(const blk *one, uint64_t n, int ny, ex_block *out)
{
    blk base, res, tmp;
    int i, j, t, first = 1;
    memcpy(&base, one, sizeof base);
    memset(&res, 0, sizeof res);
    while (n > 0u) {
        if (n & 1u) {
            if (first) {
                memcpy(&res, &base, sizeof res);
                first = 0;
            } else {
                compose(&res, &base, &tmp, ny);
                memcpy(&res, &tmp, sizeof res);
            }
        }
        n >>= 1u;
        if (n > 0u) {
            compose(&base, &base, &tmp, ny);
            memcpy(&base, &tmp, sizeof base);
        }
    }
    out->np = 0;
    for (i = 0; i < ny; ++i) {
        for (j = i; j < ny; ++j) {
            double cf[5];
            int any = 0;
            for (t = 0; t < 5; ++t) {
                const ld v =
                    i == j ? res.W[t][i][i] : res.W[t][i][j] + res.W[t][j][i];
                cf[t] = (double)v;
                any |= cf[t] != 0.0;
            }
            if (any) {
                out->pi[out->np] = (unsigned char)i;
                out->pj[out->np] = (unsigned char)j;
                for (t = 0; t < 5; ++t) {
                    out->coef[out->np][t] = cf[t];
                }
                ++out->np;
            }
        }
    }
}

/* The step's map and forms in xi (Van Loan's exponential). */
static void step_set_init(step_set *ss, const ex_model *x, const ex_rows *rw,
                          double h)
{
    ss->x = x;
    ss->rw = rw;
    ss->h = (ld)h;
    gear_ex_vanloan(x, h, &ss->vl);
}

/* The channels' places in y; 0, or -1 when a torque is of a kind this
 * does not take. */
static int rows_layout(const ex_model *x, ex_rows *rw)
{
    const gear_profile *pr[2] = {&x->m->tin, &x->m->tout};
    int c;
    rw->r = NZ;
    rw->one = NZ + 1;
    rw->ny = NZ + 2;
    for (c = 0; c < 2; ++c) {
        const gear_profile *p = pr[c];
        rw->kind[c] = (int)p->kind;
        rw->at[c] = 0;
        rw->omega[c] = 0.0L;
        if (p->kind == GEAR_PROFILE_SINE) {
            rw->omega[c] = (ld)(GEAR_TWO_PI * (double)p->freq_hz);
        } else if (p->kind == GEAR_PROFILE_CONST) {
            continue;
        } else if (p->kind != GEAR_PROFILE_PWL || p->n == 0u) {
            return -1;
        }
        rw->at[c] = rw->ny;
        rw->ny += 2;
    }
    return 0;
}

/* The centre (z = y_w + pc y): the inputs' own particular solution, a
 * sine's by its forced response (the step's polynomial one would leave a
 * w that cancels against it, (w / w_mode)^2 over the modes), a ramp's and
 * a constant's exactly; in double (y is formed with it), the same values
 * in the builder. Without a forced response: the first step's p0. */
static void rows_centre(step_set *ss, ex_rows *rw)
{
    const ex_model *x = ss->x;
    const gear_profile *pr[2] = {&x->m->tin, &x->m->tout};
    double A[NZ][NZ], X[NZ], Y[NZ];
    ld a[3][NY], b[3][NY], c[3][NY], p[3][NZ][NY];
    int i, l, ch, ok = 1;
    step_inputs(ss, a, b, c);
    step_particular(ss, a, b, c, p);
    for (i = 0; i < NZ; ++i) {
        for (l = 0; l < NY; ++l) {
            rw->pc[i][l] = l > NZ ? (double)p[0][i][l] : 0.0;
        }
    }
    memcpy(A, x->Ainv, sizeof A);
    ok = gear_ex_invert(A, A) == 0;
    for (ch = 0; ch < 2 && ok; ++ch) {
        if (rw->kind[ch] == GEAR_PROFILE_SINE) {
            const int at = rw->at[ch];
            ok = gear_ex_forced(x, A, ch, (double)rw->omega[ch],
                                (double)pr[ch]->amp, X, Y) == 0;
            for (i = 0; i < NZ && ok; ++i) {
                rw->pc[i][at] = X[i];
                rw->pc[i][at + 1] = Y[i];
            }
        }
    }
    for (i = 0; i < NZ; ++i) {
        for (l = 0; l < NY; ++l) {
            if (!ok) { /* back to the step's own p0 */
                rw->pc[i][l] = l > NZ ? (double)p[0][i][l] : 0.0;
            }
            ss->pc[i][l] = (ld)rw->pc[i][l];
        }
    }
}

int gear_ex_rows_init(ex_rows *rw, const ex_model *x, double h,
                      uint64_t per_row)
{
    step_set ss;
    blk one;
    int b, c;
    memset(rw, 0, sizeof *rw);
    if (per_row == 0u || rows_layout(x, rw) != 0) {
        return -1;
    }
    rw->len[0] = per_row < BLOCK_MAX ? per_row : BLOCK_MAX;
    rw->len[1] = per_row % rw->len[0];
    step_set_init(&ss, x, rw, h);
    rows_centre(&ss, rw);
    one_step(&ss, &one);
    for (b = 0; b < 2; ++b) {
        if (rw->len[b] > 0u) {
            block_of(&one, rw->len[b], rw->ny, &rw->b[b]);
        }
        for (c = 0; c < 2; ++c) {
            const ld ang = rw->omega[c] * (ld)h * (ld)rw->len[b];
            rw->rot[b][c][0] = (double)cosl(ang);
            rw->rot[b][c][1] = (double)sinl(ang);
        }
    }
    rw->on = 1;
    return 0;
}

/* (U, B) of a ramp at t on the piece of t_seg: gear_profile_eval's. */
static void pwl_at(const gear_profile *p, gear_time t, gear_time t_seg,
                   double *U, double *B)
{
    size_t lo = 0, hi = p->n;
    while (hi - lo > 1) {
        const size_t mid = lo + (hi - lo) / 2;
        if (p->t[mid] <= t_seg) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    if (t_seg < p->t[0] || lo + 1 >= p->n) {
        *U = (double)(t_seg < p->t[0] ? p->v[0] : p->v[p->n - 1]);
        *B = 0.0;
        return;
    }
    *U = (double)(p->v[lo] + p->slope[lo] * (gear_real)(t - p->t[lo]));
    *B = (double)p->slope[lo];
}

/* y at the block's start t (the run's point; the channels). */
static void block_y(ex_model *x, ex_rows *rw, const gear_discrete *ds,
                    gear_time t, int bi, double *y)
{
    const gear_profile *pr[2] = {&x->m->tin, &x->m->tout};
    double z[NZ];
    int i, c, m;
    y[rw->r] = gear_ex_state_z(x, &ds->s, z);
    y[rw->one] = 1.0;
    for (c = 0; c < 2; ++c) {
        const int at = rw->at[c];
        if (rw->kind[c] == GEAR_PROFILE_SINE) {
            if (rw->anchor == 0) {
                const double arg =
                    GEAR_TWO_PI * (double)pr[c]->freq_hz * (double)t +
                    (double)pr[c]->phase_rad;
                rw->sc[c][0] = sin(arg);
                rw->sc[c][1] = cos(arg);
            }
            y[at] = rw->sc[c][0];
            y[at + 1] = rw->sc[c][1];
            { /* on to the block's end */
                const double co = rw->rot[bi][c][0], si = rw->rot[bi][c][1];
                const double s = rw->sc[c][0], k = rw->sc[c][1];
                rw->sc[c][0] = s * co + k * si;
                rw->sc[c][1] = k * co - s * si;
            }
        } else if (rw->kind[c] == GEAR_PROFILE_PWL) {
            pwl_at(pr[c], t, t + (gear_time)(0.5 * (double)ds->c.h_r), &y[at],
                   &y[at + 1]);
        }
    }
    for (i = 0; i < NZ; ++i) { /* w = z - pc y */
        double s = z[i];
        for (m = NZ + 1; m < rw->ny; ++m) {
            s -= rw->pc[i][m] * y[m];
        }
        y[i] = s;
    }
    rw->anchor = rw->anchor + 1 < ANCHOR_EVERY ? rw->anchor + 1 : 0;
}

/* The five forms of block b at y, added to the terms: the pairs' products
 * once, the terms side by side (coef[pair][term], a sixth term zero). */
static void block_terms(ex_model *x, const ex_block *b, const double *y,
                        double q[GEAR_EX_NT])
{
    double acc[GEAR_EX_NT] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    int p;
    for (p = 0; p < b->np; ++p) { /* unrolled: the terms in pairs (SSE2) */
        const double yy = y[b->pi[p]] * y[b->pj[p]];
        const double *cf = b->coef[p];
        acc[0] += cf[0] * yy;
        acc[1] += cf[1] * yy;
        acc[2] += cf[2] * yy;
        acc[3] += cf[3] * yy;
        acc[4] += cf[4] * yy;
        acc[5] += cf[5] * yy;
    }
    for (p = 0; p < GEAR_EX_NT; ++p) {
        q[p] = acc[p];
    }
    for (p = 0; p < 5; ++p) {
        gear_ex_add_term(x, p, q[p]);
    }
}

void gear_ex_rows_advance(ex_model *x, ex_rows *rw, gear_discrete *ds,
                          uint64_t per_row)
{
    uint64_t left = per_row, i;
    while (left > 0u) {
        const int bi = left >= rw->len[0] ? 0 : 1;
        const uint64_t len = rw->len[bi];
        const gear_time t = gear_discrete_time(ds);
        const gear_time t_b =
            ds->t0 + (gear_time)(ds->n + len) * (gear_time)ds->h;
        const gear_time nc = ds->next_corner; /* > t, or < 0: none */
        if (nc > t && nc < t_b) {
            for (i = 0; i < len; ++i) {
                gear_ex_step_curved(x, ds);
            }
            rw->anchor = 0;
        } else {
            double y[NY];
            block_y(x, rw, ds, t, bi, y);
            block_terms(x, &rw->b[bi], y, rw->q); /* q[5]: 0 */
            for (i = 0; i < len; ++i) {
                gear_discrete_step(ds);
            }
        }
        left -= len;
    }
}

#endif

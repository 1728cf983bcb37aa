/*
 * gear_solve_acc.h - private to gear_solve_energy.c and _nl.c: the terms of
 * a --summary run as they are integrated alongside it: the totals of the
 * finished stretches and event steps, the open stretch (Gregory's rule,
 * gear_solve_greg.h), and the terms of a row.
 */
#ifndef GEAR_SOLVE_ACC_H
#define GEAR_SOLVE_ACC_H

#include <string.h>

#include "gear_run.h"
#include "gear_solve_energy.h"
#include "gear_solve_greg.h"

/* The q of each channel (gear_model.quad's order: the works first). */
static const int q_of[GREG_F] = {2, 3, 4, 5, 0, 1};

/* The energy terms of a run: the totals of the finished stretches and
 * event steps, and the open stretch. */
typedef struct energy_acc {
    greg_sum open;
    double done[GREG_F], done_comp[GREG_F]; /* J */
    double scale[GREG_F];                   /* qc h, qc h, h, h, h, h */
    double tin, tout, th1_0, th4_0;
    int works_points;    /* the works on the points (time-varying torques) */
    double pend[GREG_F]; /* points not yet in open's sums */
    uint64_t n_pend;
    greg_weights_t w;
} energy_acc;

static inline void acc_init(energy_acc *a, const gear_run *r)
{
    const double h = r->h;
    memset(a, 0, sizeof *a);
    greg_weights(a->w);
    a->scale[0] = r->model.p->qc * h;
    a->scale[1] = r->model.p->qc * h;
    a->scale[2] = h;
    a->scale[3] = h;
    a->scale[4] = h;
    a->scale[5] = h;
    a->works_points = !gear_fast_energy_points(&r->model);
    a->tin = (double)r->model.tin.value;
    a->tout = (double)r->model.tout.value;
}

/* A point of the open stretch, summed plainly until acc_flush. */
static inline void acc_point(energy_acc *a, const double f[GREG_F])
{
    int j;
    greg_keep(&a->open, f, a->open.n + a->n_pend);
    for (j = 0; j < GREG_F; ++j) {
        a->pend[j] += f[j];
    }
    ++a->n_pend;
}

static inline void acc_flush(energy_acc *a)
{
    greg_add(&a->open, a->pend, a->n_pend);
    memset(a->pend, 0, sizeof a->pend);
    a->n_pend = 0;
}

/* Close the open stretch into the totals. */
static inline void acc_close(energy_acc *a)
{
    double v[GREG_F];
    int j;
    acc_flush(a);
    greg_value(&a->open, &a->w[0][0], v);
    for (j = 0; j < GREG_F; ++j) {
        add_comp(&a->done[j], &a->done_comp[j], a->scale[j] * v[j]);
    }
    memset(&a->open, 0, sizeof a->open);
}

/* Terms computed elsewhere (an event step's stage quadrature), J. */
static inline void acc_add(energy_acc *a, const double d[GREG_F])
{
    int j;
    for (j = 0; j < GREG_F; ++j) {
        add_comp(&a->done[j], &a->done_comp[j], d[j]);
    }
}

/* The terms at row (its q), from the totals and the open stretch. */
static inline void acc_row(energy_acc *a, gear_row *row, int first,
                           int mesh_exact, double kmb, double d_0)
{
    double v[GREG_F];
    int j;
    if (first) {
        a->th1_0 = row->theta[0];
        a->th4_0 = row->theta[3];
    }
    greg_value(&a->open, &a->w[0][0], v);
    for (j = 0; j < GREG_F; ++j) {
        row->q[q_of[j]] = (a->done[j] + a->done_comp[j]) + a->scale[j] * v[j];
    }
    if (!a->works_points) {
        row->q[0] = a->tin * (row->theta[0] - a->th1_0);
        row->q[1] = 0.0 - a->tout * (row->theta[3] - a->th4_0); /* no -0 */
    }
    if (mesh_exact) {
        /* the linear mesh: the integral of kmb d d', exactly */
        row->q[5] = 0.5 * kmb * (row->mesh_deflection_m - d_0) *
                    (row->mesh_deflection_m + d_0);
    }
}

#endif /* GEAR_SOLVE_ACC_H */

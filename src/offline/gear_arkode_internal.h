/* gear_arkode_internal.h - private to src/offline: the ARKode solver
 * object shared by its set-up (gear_arkode_setup.c: the RHS and Jacobian,
 * the state mapping, messages, the integrator built and torn down) and its
 * driver (gear_arkode.c: the output grid, restarts at corners, the
 * counters, the public solvers). */
#ifndef GEAR_ARKODE_INTERNAL_H
#define GEAR_ARKODE_INTERNAL_H

#include "gear_arkode.h"
#include "gear_sundials_compat.h"

#if GEAR_REAL_IS_FLOAT
#error "the ARKode solvers integrate in double: link the double core"
#endif

typedef enum ark_kind {
    ARK_KIND_ERK = 0,  /* arkode */
    ARK_KIND_DIRK = 1, /* arkode-implicit */
    ARK_KIND_RK4 = 2   /* arkode-rk4 */
} ark_kind;

/* --summary with `arkode` (the model's quad attached, GEAR_NQ >= 6): the
 * energy terms integrated alongside the run through ARKode's own steps
 * (gear_arkode_energy.c). The RHS records each call's (t, y); after each
 * accepted step the stages of that step are found among the recent calls
 * (their times t_n + c_i h, in order) and the integrands at them summed
 * with the method's weights b_i, as ARKode would integrate them as extra
 * components of y, without changing y, its error norm, or the steps. */
#define ARK_RING 32 /* recent RHS calls kept (a step: 8 + interpolation) */
#define ARK_NQ 6    /* the terms, gear_model.quad's order */
typedef struct ark_energy {
    int on;   /* capturing */
    int lost; /* a step whose stages were not found: the terms are void */
    unsigned n;
    double t[ARK_RING], y[ARK_RING][GEAR_NX];
    double t_n;         /* the last accepted point */
    double g_n[ARK_NQ]; /* the integrands there (stage 0 of the next step) */
    double sum[ARK_NQ], comp[ARK_NQ];
    long steps_interval; /* steps since the last stop (max-steps check) */
} ark_energy;

/* The mesh's piece changes (arkode, arkode-implicit; a mesh with a
 * clearance, square-wave stiffness or a crack: gear_mesh_coef.events;
 * gear_arkode_events.c). The RHS is the model with its piece frozen (the
 * core's event stepper's frozen model: each piece's force law, smooth, and
 * continued across its boundaries), ARKode's root finding watches the
 * piece's boundaries (the core's gear_mesh_indicators, each times its sign
 * inside the piece: a root is leaving it), and at a root the step that
 * found it is taken again from its start to the root, the piece switched
 * there and ARKode reset: no step has stages of two pieces. */
#define ARK_EVENT_N (GEAR_MESH_N_INDICATORS + 2) /* + the flanks' forces */
typedef struct ark_events {
    int on;
    int muted; /* the root functions held positive (the step redone) */
    int n_g;   /* root functions handed to ARKode */
    int idx[ARK_EVENT_N];  /* the indicator of each */
    int sign[ARK_EVENT_N]; /* by indicator: its sign in the piece */
    int piece;             /* the frozen piece (GEAR_PIECE_*) */
    int outside;           /* at t_g a root function was negative */
    double t_g;            /* the last time the root functions were evaluated */
    double t_n;            /* the start of ARKode's last step */
    double y_n[GEAR_NX];
    long roots, guards; /* piece changes at roots; found at a step's end */
} ark_events;

/* user_data of the RHS: the model and the time that picks the torque
 * profiles' pieces for the current interval between corners. */
typedef struct seg_data {
    const gear_model *m;
    gear_time t_seg;
    double w1_hi, w1_lo;        /* the rate base: w1 = w1_hi + w1_lo + y[4] */
    double th1_hi, th1_lo;      /* the angle base within one revolution:
                                   the mesh phase (gear_mesh) reads theta1 */
    double J[GEAR_NX][GEAR_NX]; /* arkode-implicit: the constant Jacobian */
    ark_energy *en;             /* --summary: recording (else NULL) */
    ark_events *ev;             /* piece changes watched (else NULL) */
} seg_data;

/* The input shaft's angle and rate at the last stop, in the core's
 * compensated form (theta1 = rev 2 pi + a_hi + a_lo, w1 = w_hi + w_lo). */
typedef struct base_state {
    double rev, a_hi, a_lo;
    double w_hi, w_lo;
} base_state;

/* Counters, summed over resets (some versions zero them on a reset). */
enum { C_STEPS, C_RHS, C_NETF, C_NNI, C_N };

typedef struct ark_solver {
    ark_kind kind;
    gear_stepper stepper;
    const char *name;
    double rtol, atol;
    SUNContext ctx;
    N_Vector y, abstol;
    SUNMatrix A;
    SUNLinearSolver LS;
    ARKodeButcherTable B;
    void *mem;
    seg_data d;
    base_state base;
    long acc[C_N];
    long max_steps; /* ARKode's limit per Evolve call (set_max_steps) */
    ark_energy en;
    ark_events ev;
    gear_model mf; /* ev.on: the run's model, its mesh piece frozen */
} ark_solver;

/* msg (GEAR_CASE_MSG bytes) = "NAME: ARKode CALL failed with FLAG at t",
 * with a hint for the flags a user can act on; returns 1. */
int gear_ark_fail(const ark_solver *a, const char *call, int flag, double t,
                  char *msg);

/* Return gear_ark_fail(...) from the calling function when expr < 0. */
#define ARK_CHECK(a, call, expr, t, msg)                                       \
    do {                                                                       \
        const int flag_ = (expr);                                              \
        if (flag_ < 0) {                                                       \
            return gear_ark_fail((a), (call), flag_, (t), (msg));              \
        }                                                                      \
    } while (0)

/* The context, vectors, integrator and method of a->kind for run r,
 * started at r's initial state; 0, or 1 with msg (GEAR_CASE_MSG bytes). */
int gear_ark_setup(ark_solver *a, const gear_run *r, char *msg);

/* Everything gear_ark_setup made, freed (any part may be missing). */
void gear_ark_teardown(ark_solver *a);

/* The angle and rate base moved to the current state, y[0] and y[4] back
 * to zero (before every restart). */
void gear_ark_fold(ark_solver *a);

/* *s = the core state of a's current solution (the base plus ARKode's y,
 * theta1 as the core keeps it): 1, or 0 when it is not finite or out of
 * the core's range. */
int gear_ark_current_state(const ark_solver *a, gear_state *s);

/* ARKode reset at (t, a->y), its counters kept; h0 > 0: the first step
 * tried, else the step ARKode would have tried next (gear_arkode.c). */
int gear_ark_reset(ark_solver *a, double t, double h0, char *msg);

/* gear_arkode_events.c: set up (after gear_ark_setup; a->ev.on when the
 * model's mesh switches piece and the kind is adaptive), and the run from
 * ARKode's current point t to target (the caller's stop time), one step an
 * Evolve call, restarting at every piece change; on return *t = target. */
int gear_ark_events_init(ark_solver *a, char *msg);
int gear_ark_events_advance(ark_solver *a, double target, double tiny,
                            double *t, char *msg);

/* gear_arkode_energy.c: the terms' capture for a (arkode, the model's
 * quad attached: on); at a (re)start from a's current y at t; after an
 * accepted step ending at t (the stages summed; 1 when they could not be
 * found: the terms are then lost, reported by ark_energy_row as NaN); the
 * row's q from the sums. */
void gear_ark_energy_init(ark_solver *a);
void gear_ark_energy_restart(ark_solver *a, double t);
int gear_ark_energy_step(ark_solver *a, double t);
void gear_ark_energy_row(const ark_solver *a, double *q);

#endif /* GEAR_ARKODE_INTERNAL_H */

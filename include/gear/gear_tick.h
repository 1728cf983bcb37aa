/*
 * gear_tick.h - the real-time tick runtime of the gearc core: one periodic
 * step of T seconds with the torques held over it (a CAN command, a control
 * loop's output). Every real-time caller (firmware, the HIL loop, an FMU
 * co-simulation step) uses these calls; they never allocate, never block and
 * never call the C library in the tick.
 *
 *   static gear_tick tk;                        caller-owned, 96 B (float)
 *   gear_tick_init_table(&tk, &gearc_tick_table, NULL);  boot: pointers only
 *   every T:  gear_tick_set_inputs(&tk, tin, tout);      (only when changed)
 *             if (gear_tick_step(&tk) != GEAR_OK) ...     one tick
 *             gear_tick_read(&tk, &out);                  float outputs
 *
 * Two steppers behind the same calls:
 *   EXACT  the linear model (constant mesh stiffness, no backlash): one step
 *          of the exact zero-order-hold discretisation x <- Phi x + Gamma0 u
 *          from a gear_tick_table (const, in flash): exported on the host by
 *          `gearc --export-discrete PARAMS --tick-us N` (no math at boot) or
 *          computed on the target by gear_tick_table_compute().
 *   RK4    any model (nonlinear mesh included): ceil(T / h) classic RK4
 *          substeps of the core's stepper (events located and split as in
 *          gear_rk4_step), over a caller-owned gear_model.
 * An application that calls only the EXACT functions links no RK4, no
 * nonlinear mesh and no stability guard; one that starts its RK4 tick with
 * gear_tick_init_rk4_linear links only the linear-mesh RK4 step (function
 * and data sections with --gc-sections, as every embedded toolchain
 * links).
 *
 * Units: SI. Torques N m; angles rad; rates rad/s; mesh deflection m (the
 * line of action, rp th2 - rg th3); mesh force N (k_mb d + q_mb d', the
 * preload fc apart, as gear_model_mesh_force). Time t = n T from the integer
 * tick counter.
 *
 * Ownership: every struct is the caller's. A gear_tick keeps a pointer to its
 * table (EXACT) or to its gear_tick_rk4 work area (RK4); those must outlive
 * it and must not move. Do not copy an initialised gear_tick_rk4.
 *
 * Concurrency and interrupts: the functions keep no global state, so
 * different gear_tick objects may run in different threads or interrupts.
 * One gear_tick is not thread-safe: gear_tick_set_inputs, gear_tick_step,
 * gear_tick_set_state and gear_tick_read of the same object must not run
 * concurrently (call them from one context, or mask the tick's interrupt
 * around the others). gear_tick_set_inputs, gear_tick_step and gear_tick_read
 * are bounded in time (no loop that depends on the data; RK4: `substeps`
 * substeps, each with at most a fixed number of event splits) and may run
 * in an interrupt handler; the init calls may not (the table computation
 * and RK4 init take milliseconds: see the README's firmware table).
 *
 * Errors: every call returns GEAR_OK or a negative gear_error and, on error,
 * leaves the gear_tick as it was.
 */
#ifndef GEAR_TICK_H
#define GEAR_TICK_H

#include <stdint.h>

#include "gear/gear.h"
#include "gear/gear_discrete.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Torques accepted by gear_tick_set_inputs unless the table or the RK4 init
 * says otherwise: |T| <= 1e6 N m (far beyond any gear this model fits, and
 * far from float's overflow in a tick's products). */
#define GEAR_TICK_TORQUE_MAX 1e6

/* Table format: version and the build's real type, in one word, so that a
 * table made for the other build (float vs double) is refused. */
#define GEAR_TICK_TABLE_VERSION 3u
#define GEAR_TICK_MAGIC                                                        \
    (0x47540000u | (GEAR_TICK_TABLE_VERSION << 8) | (uint32_t)sizeof(gear_real))

struct gear_tick;

/* One pair of the modal form (gear_tick_modal): its coordinates (ma, mb)
 * step by dm = B m + (g0 Tout + g1, g2 Tout + g3) + (Tin, 0); th1 and w1
 * take hkv.m + ks.dm and kv.dm. Contiguous, in the order the tick reads
 * them (one pointer walks the three pairs). (ro) */
typedef struct gear_tick_pair {
    gear_real b[4];   /* [b0 b1; b2 b3]: F - I on the pair */
    gear_real g[4];   /* row 0: Tout's gain, constant; row 1: the same */
    gear_real hkv[2]; /* -h kv: the rates' gains on th1 */
    gear_real ks[2];  /* k.(s1, d, s2) = ks.m */
    gear_real kv[2];  /* k.(v1, vd, v2) = kv.m */
} gear_tick_pair;

/* The EXACT tick's vibration block in modal coordinates: z = V m, with
 * m = W z (W = V^-1) in three decoupled pairs, each stepped by its own 2 x 2
 * block of F - I (12 multiply-adds instead of the 36 of the 6 x 6 block),
 * Tin's gain turned to (1, 0) on each pair. z in the order s1, d, s2, v1,
 * vd, v2; pair b's coordinates are kept in the state's slots of s_b and
 * v_b (x[1 + b], x[5 + b]): V's columns and W's rows are in that slot
 * order (s1, d, s2, v1, vd, v2 = pair 0a, 1a, 2a, 0b, 1b, 2b), and
 * gear_tick_read and gear_tick_get_state turn m back into z. on = 0 (no
 * well-conditioned real block-diagonal form: e.g. a defective eigenvalue
 * shared by two planes) keeps the full 6 x 6 step. (ro) */
typedef struct gear_tick_modal {
    uint32_t on;                   /* 1: the tick steps m */
    gear_tick_pair p[3];           /* the pairs, in the tick's order */
    gear_real V[GEAR_NZ][GEAR_NZ]; /* z = V m (m in slot order) */
    gear_real W[GEAR_NZ][GEAR_NZ]; /* m = W z */
    /* the tick gear_tick_step calls: gear_tick_step_modal (on = 1) or the
     * full 6 x 6 step gear_tick_step_full (on = 0; an exported table with
     * a modal form names the modal step and links none of the full one) */
    int (*step)(struct gear_tick *self);
} gear_tick_modal;

/* The EXACT stepper's coefficients for one tick: const, made once. Read by
 * the tick; (ro) for the caller. */
typedef struct gear_tick_table {
    uint32_t magic;       /* GEAR_TICK_MAGIC of the build that made it */
    uint32_t fingerprint; /* gear_tick_fingerprint(params, tick_us) */
    uint32_t tick_us;     /* tick T in microseconds (0: not whole) */
    gear_real tick_s;     /* T, s */
    gear_real torque_max; /* |Tin|, |Tout| accepted, N m */
    gear_discrete_coef c; /* the step: gear_discrete.h's coefficients */
    /* outputs: body angles/rates from the relative state, mesh force */
    gear_real rho;      /* rp / rg */
    gear_real inv_rg;   /* 1 / rg, 1/m */
    gear_real kmb;      /* mesh stiffness, N/m */
    gear_real qmb;      /* mesh damping, N s/m */
    gear_tick_modal mo; /* the tick's modal form (c: the full step) */
} gear_tick_table;

/* The RK4 stepper's work area: the caller's model (gear_model_init, and
 * gear_model_set_mesh for a nonlinear mesh) and its stepper. (ro) */
typedef struct gear_tick_rk4 {
    gear_model *model; /* caller-owned; its torques are set by the tick */
    gear_rk4 rk;       /* the substep stepper */
    uint32_t substeps; /* RK4 steps per tick */
    gear_real torque_max, rho, inv_rg; /* N m, -, 1/m */
    /* hooks that keep the RK4 code out of EXACT-only applications */
    gear_real (*mesh_force)(const gear_model *m, const gear_real *y);
    void (*set_torques)(struct gear_tick_rk4 *w, gear_real tin, gear_real tout);
    int (*step)(struct gear_tick *self);
} gear_tick_rk4;

/* The integrated state of a tick: gear_state's fields without the RK4
 * quadratures (which an RK4 tick keeps in its work area). Read it as a
 * gear_state with gear_tick_get_state; replace it with
 * gear_tick_set_state. */
typedef struct gear_tick_state {
    gear_real x[GEAR_NX]; /* relative coordinates, gear_x_index */
    gear_real th1_lo;     /* compensation: th1 = rev 2pi + x[0] + th1_lo */
    gear_real w1_lo;      /* compensation: w1 = x[4] + w1_lo */
    int64_t rev;          /* whole revolutions of th1 */
} gear_tick_state;

/* One tick runtime. All fields (ro): use the calls below. */
typedef struct gear_tick {
    gear_tick_state s;    /* the state (gear.h's relative coordinates; with a
                             modal table the z slots hold m: gear_tick_modal) */
    gear_real u[GEAR_NX]; /* EXACT: the torques in force (u[0], u[1])
                             and their rigid-body rows (u[6], u[7]) */
    const gear_tick_table *tab; /* EXACT, else NULL */
    gear_tick_rk4 *rk;          /* RK4, else NULL */
    uint64_t n;                 /* ticks taken: t = n T */
} gear_tick;

/* Outputs of a tick, in the build's real type (float in a float build: no
 * double in the read path). Body i = 0..3: motor shaft, pinion, gear, load
 * shaft. theta are absolute angles rounded to gear_real (in float they lose
 * resolution as they grow: 1e-7 relative); theta1_rev + theta1_in_rev is
 * body 1's angle exactly at any speed. */
typedef struct gear_tick_out {
    gear_real theta[4];        /* rad */
    gear_real omega[4];        /* rad/s */
    gear_real mesh_deflection; /* m */
    gear_real mesh_force;      /* N, k_mb d + q_mb d' (nonlinear: F - fc) */
    int64_t theta1_rev;        /* whole revolutions of body 1 */
    gear_real theta1_in_rev;   /* body 1 within the revolution, [0, 2 pi) */
} gear_tick_out;

/* 32-bit FNV-1a of the eleven parameters' IEEE bit patterns and the tick
 * (us): what an exported table was made for. No floating point. */
uint32_t gear_tick_fingerprint(const gear_params *p, uint32_t tick_us);

/* Compute a table on the target (or host) for a tick of tick_s seconds:
 * the vibration block's exponential (9 x 9, in double; the rigid-body rows
 * in closed form) and its modal form (gear_tick_modal: Hessenberg QR of
 * F - I, the invariant planes, in double). Cost on a Cortex-M4F: see the
 * README's firmware table. Written in place: on error tab is left refused by
 * gear_tick_init_table. GEAR_OK; GEAR_ERR_NULL; the errors of
 * gear_params_validate; GEAR_ERR_STEP (tick not > 0); GEAR_ERR_OVERFLOW (a
 * coefficient overflows gear_real: e.g. Im = 1e-40 in float). */
int gear_tick_table_compute(gear_tick_table *tab, const gear_params *p,
                            double tick_s);

/* EXACT without the fingerprint check: what gear_tick_init_table calls
 * (out of line) once the check has passed or was not asked for. */
int gear_tick_init_table_core(gear_tick *self, const gear_tick_table *tab);

/* EXACT: start from tab at rest (zero angles, rates and twists; torques 0).
 * Only checks and pointers: no floating point beyond a few multiply-adds.
 * p, when given, must be the parameters the table was made for (its
 * fingerprint): GEAR_ERR_RANGE otherwise. GEAR_ERR_NULL; GEAR_ERR_RANGE
 * (magic: a table of the other build or format). Inline, so that an
 * application that passes p = NULL links no fingerprint code. */
static inline int gear_tick_init_table(gear_tick *self,
                                       const gear_tick_table *tab,
                                       const gear_params *p)
{
    if (p != NULL && self != NULL && tab != NULL &&
        tab->magic == GEAR_TICK_MAGIC &&
        gear_tick_fingerprint(p, tab->tick_us) != tab->fingerprint) {
        return GEAR_ERR_RANGE; /* made for other parameters or another tick */
    }
    return gear_tick_init_table_core(self, tab);
}

/* RK4: start over the caller's model m (initialised; mesh installed) with
 * ticks of tick_s seconds split into ceil(tick_s / h) substeps, h =
 * h_substep when > 0, else gear_auto_step(m, tick_s). At rest, torques 0.
 * GEAR_ERR_NULL; GEAR_ERR_STEP (tick_s not > 0, or h too small: more than
 * 1e9 substeps); GEAR_ERR_UNSTABLE_STEP (h above m->h_max). */
int gear_tick_init_rk4(gear_tick *self, gear_tick_rk4 *work, gear_model *m,
                       double tick_s, double h_substep);

/* RK4 for the linear mesh only (no gear_model_set_mesh, no quadratures):
 * as gear_tick_init_rk4, bit for bit, but an application that starts its
 * RK4 tick only this way links none of the generic RK4 step (profiles,
 * corners, nonlinear mesh, quadratures): its substeps are
 * gear_rk4_advance_linear's. GEAR_ERR_RANGE for a model with a mesh or
 * quadratures (and from gear_tick_step, nothing changed, if the model has
 * been given one since); else as gear_tick_init_rk4. */
int gear_tick_init_rk4_linear(gear_tick *self, gear_tick_rk4 *work,
                              gear_model *m, double tick_s, double h_substep);

/* RK4 table format (the linear mesh's RK4 tick from the host): a magic of
 * its own, so that an EXACT table is never taken for it. */
#define GEAR_TICK_RK4_MAGIC                                                    \
    (0x52340000u | (GEAR_TICK_TABLE_VERSION << 8) | (uint32_t)sizeof(gear_real))

/* The linear RK4 tick's coefficients for one tick: const, made once on the
 * host by `gearc --export-discrete PARAMS --tick-us N` (gearc_tick_rk4_table
 * in the same header) or by gear_tick_rk4_table_compute: the model's derived
 * coefficients (validated, finite) and the substep already checked by the
 * stability guard (h <= h_max, h = T / substeps). (ro) for the caller. */
typedef struct gear_tick_rk4_table {
    uint32_t magic;       /* GEAR_TICK_RK4_MAGIC of the build that made it */
    uint32_t fingerprint; /* gear_tick_fingerprint(params, tick_us) */
    uint32_t tick_us;     /* tick T in microseconds (0: not whole) */
    uint32_t substeps;    /* RK4 substeps per tick */
    double h_s;           /* substep T / substeps, s (gear_rk4's h) */
    gear_real h, h_lo;    /* substep T / substeps, compensated (h + h_lo) */
    gear_real torque_max, rho, inv_rg; /* as gear_tick_table's */
    /* gear_model's coefficients of eqs. (1)-(4) */
    gear_real inv_Im, inv_Ip, inv_Ig, inv_IL;
    gear_real kc, qc, kmb, qmb, rp, rg, fc_rp, fc_rg;
} gear_tick_rk4_table;

/* The table of gear_tick_init_rk4_linear(.., tick_s, 0.0) over
 * gear_model_init(p) (the host's export calls it; on a target it costs
 * what that boot costs). GEAR_OK; GEAR_ERR_NULL; the errors of
 * gear_model_init and gear_tick_init_rk4_linear. On error tab->magic is 0. */
int gear_tick_rk4_table_compute(gear_tick_rk4_table *tab, const gear_params *p,
                                double tick_s);

/* RK4 from tab without the fingerprint check (what gear_tick_init_rk4_table
 * calls, out of line). */
int gear_tick_init_rk4_table_core(gear_tick *self, gear_tick_rk4 *work,
                                  gear_model *m,
                                  const gear_tick_rk4_table *tab);

/* RK4 for the linear mesh from a table: no math at boot (copies only: no
 * gear_model_init, no stability guard, no validation, no libm, no double).
 * m is storage for the model the tick steps over, filled from tab (not a
 * gear_model_init'ed model: its p is NULL and its double figures 0; do not
 * pass it to other gear_model calls). The ticks are bit for bit those of
 * gear_tick_init_rk4_linear(self, work, m0, T, 0.0) over gear_model_init(m0,
 * params). p, when given, must be the parameters tab was made for (its
 * fingerprint): GEAR_ERR_RANGE otherwise. GEAR_ERR_NULL; GEAR_ERR_RANGE
 * (magic: an EXACT table, another build or format; substeps 0). Inline, so
 * that p = NULL links no fingerprint code. */
static inline int gear_tick_init_rk4_table(gear_tick *self, gear_tick_rk4 *work,
                                           gear_model *m,
                                           const gear_tick_rk4_table *tab,
                                           const gear_params *p)
{
    if (p != NULL && self != NULL && tab != NULL &&
        tab->magic == GEAR_TICK_RK4_MAGIC &&
        gear_tick_fingerprint(p, tab->tick_us) != tab->fingerprint) {
        return GEAR_ERR_RANGE; /* made for other parameters or another tick */
    }
    return gear_tick_init_rk4_table_core(self, work, m, tab);
}

/* The state as a gear_state (its quadratures: an RK4 tick's, else 0). */
void gear_tick_get_state(const gear_tick *self, gear_state *out);

/* Replace the state (e.g. gear_state_init's omega0, theta0, steady start;
 * an RK4 tick also takes its quadratures).
 * GEAR_ERR_NONFINITE (a component not finite) or GEAR_ERR_RANGE (x[0] not
 * in [0, 2 pi) or |rev| > GEAR_REV_MAX): refused, nothing changed. */
int gear_tick_set_state(gear_tick *self, const gear_state *s);

/* The torques for the following ticks, N m. GEAR_ERR_NONFINITE (NaN or
 * inf) or GEAR_ERR_RANGE (|T| above the table's torque_max): refused, the
 * torques in force stay (also for the first command after init). EXACT:
 * the torques are kept and the tick takes their terms (with a modal table,
 * Tin is one addition per pair and Tout one multiply-add per row), so that
 * a new torque every tick costs set_inputs alone: three multiplies. */
int gear_tick_set_inputs(gear_tick *self, gear_real tin_Nm, gear_real tout_Nm);

/* The EXACT ticks, named by the table (gear_tick_modal.step) and called by
 * gear_tick_step, not directly: the modal step (a table with a modal form)
 * and the full 6 x 6 step (a table without one). */
int gear_tick_step_modal(gear_tick *self);
int gear_tick_step_full(gear_tick *self);

/* One tick with the torques in force. GEAR_OK, or GEAR_ERR_DIVERGED when the
 * state would go non-finite (or past GEAR_REV_MAX revolutions): the state is
 * then left as it was and the counter not advanced. */
int gear_tick_step(gear_tick *self);

/* The outputs of the current state (with a modal table: z = V m first, a
 * 6 x 6 product). */
void gear_tick_read(const gear_tick *self, gear_tick_out *out);

#ifdef __cplusplus
}
#endif

#endif /* GEAR_TICK_H */

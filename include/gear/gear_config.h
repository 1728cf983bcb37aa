/*
 * gear_config.h - compile-time configuration of the gearc core.
 *
 * Every macro here may be overridden on the compiler command line or in a
 * user header named by GEAR_USER_CONFIG (included first), as in libcanard.
 */
#ifndef GEAR_CONFIG_H
#define GEAR_CONFIG_H

#ifdef GEAR_USER_CONFIG
#include GEAR_USER_CONFIG
#endif

/* Real type of the state and of the step arithmetic. Default double;
 * define GEAR_USE_FLOAT for single precision (Cortex-M4F, ...). */
#ifdef GEAR_USE_FLOAT
typedef float gear_real;
#define GEAR_R(x) (x##f)
#define GEAR_REAL_IS_FLOAT 1
#else
typedef double gear_real;
#define GEAR_R(x) (x)
#define GEAR_REAL_IS_FLOAT 0
#endif

/* Float and double builds export different names for the calls that start
 * a model or a stepper, so that an application compiled for one build and
 * linked against the other build's library fails at link time (undefined
 * reference to gear_model_init_flt, or to gear_model_init) instead of
 * running with the wrong struct layouts. */
#if GEAR_REAL_IS_FLOAT
#define gear_model_init gear_model_init_flt
#define gear_state_init gear_state_init_flt
#define gear_rk4_init gear_rk4_init_flt
#define gear_discrete_init gear_discrete_init_flt
#define gear_discrete_init_matrices gear_discrete_init_matrices_flt
#define gear_tick_init_table_core gear_tick_init_table_flt
#define gear_tick_init_rk4 gear_tick_init_rk4_flt
#define gear_tick_init_rk4_linear gear_tick_init_rk4_linear_flt
#define gear_tick_table_compute gear_tick_table_compute_flt
#endif

/* Time type: step counter times step. Double by default even in the float
 * build, so that profile evaluation keeps its resolution over long runs. */
#ifndef GEAR_TIME_TYPE
#define GEAR_TIME_TYPE double
#endif
typedef GEAR_TIME_TYPE gear_time;

/* Spectral-radius estimate: number of repeated squarings (Gelfand's
 * formula with k = 2^N). 40 gives ~1e-10 relative accuracy. */
#ifndef GEAR_SPECTRAL_SQUARINGS
#define GEAR_SPECTRAL_SQUARINGS 40
#endif
#if GEAR_SPECTRAL_SQUARINGS < 8 || GEAR_SPECTRAL_SQUARINGS > 60
#error "GEAR_SPECTRAL_SQUARINGS must lie in [8, 60]"
#endif

/* Automatic step: h * |lambda_max| at or below this value
 * (docs/MODEL_NOTES.md item 12: 0.03 keeps Table 1's normalised error near
 * 1e-10). */
#ifndef GEAR_AUTO_H_LAMBDA
#define GEAR_AUTO_H_LAMBDA 0.03
#endif

/* Periods (radians of phase, |lambda| t) the fastest mode may ring before
 * the automatic step shrinks: Table 1's mesh mode (zeta 0.172) rings for
 * 1/zeta = 5.8. */
#ifndef GEAR_AUTO_RING_REF
#define GEAR_AUTO_RING_REF 6.0
#endif

/* Harmonics of the Fourier mesh stiffness and of the transmission error
 * (gear_mesh arrays). */
#ifndef GEAR_MESH_MAX_HARMONICS
#define GEAR_MESH_MAX_HARMONICS 8
#endif
#if GEAR_MESH_MAX_HARMONICS < 1 || GEAR_MESH_MAX_HARMONICS > 64
#error "GEAR_MESH_MAX_HARMONICS must lie in [1, 64]"
#endif

/* Quadratures carried with the state (gear_state.q, gear_model.quad): the
 * host integrates the energy terms of --summary through the run's own RK4
 * steps and event substeps. 0 removes them (no RAM, no code). */
#ifndef GEAR_NQ
#define GEAR_NQ 6
#endif
#if GEAR_NQ < 0 || GEAR_NQ > 16
#error "GEAR_NQ must lie in [0, 16]"
#endif

/* Cells of the tabulated single-pair mesh stiffness (gear_mesh_table):
 * a cubic spline over one pair's contact, 0 <= s <= eps mesh periods. */
#ifndef GEAR_MESH_TABLE_N
#define GEAR_MESH_TABLE_N 64
#endif
#if GEAR_MESH_TABLE_N < 8 || GEAR_MESH_TABLE_N > 1024
#error "GEAR_MESH_TABLE_N must lie in [8, 1024]"
#endif

#endif /* GEAR_CONFIG_H */

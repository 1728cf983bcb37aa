/* gearc_py_run.c - the C extension's functions check, run, time_c and
 * modes (gearc_py.h; the Python layer in gearc/__init__.py wraps them). */
#include "gearc_py.h"

/* --------------------------------------------------------- run figures */

PyObject *gpy_check(PyObject *self, PyObject *args)
{
    PyObject *path, *text, *sets, *d;
    gear_case c;
    gear_run r;
    (void)self;
    if (!PyArg_ParseTuple(args, "UOO", &path, &text, &sets) ||
        gpy_open_case(path, text, sets, &c, &r) != 0) {
        return NULL;
    }
    d = PyDict_New();
    if (d != NULL && gpy_run_info(d, &r) != 0) {
        Py_CLEAR(d);
    }
    gear_case_free(&c);
    return d;
}

#ifdef GEARC_HAVE_ANALYSIS
static PyObject *energy_dict(const gear_energy *e)
{
    const struct {
        const char *key;
        double v;
    } f[] = {{"t_end", e->t_end},
             {"work_Tin", e->w_tin},
             {"work_Tout", e->w_tout},
             {"work_fc", e->w_fc},
             {"kinetic_0", e->ke0},
             {"kinetic_1", e->ke1},
             {"elastic_shafts_0", e->pe_shafts0},
             {"elastic_shafts_1", e->pe_shafts1},
             {"elastic_mesh_0", e->e_mesh0},
             {"elastic_mesh_1", e->e_mesh1},
             {"dissipated_qc1", e->d_qc1},
             {"dissipated_qc2", e->d_qc2},
             {"dissipated_qmb", e->d_qmb},
             {"residual", e->residual},
             {"input_work", e->input_work}};
    PyObject *d = PyDict_New();
    size_t i;
    int bad = d == NULL;
    for (i = 0; !bad && i < sizeof f / sizeof f[0]; ++i) {
        bad = gpy_dict_double(d, f[i].key, f[i].v) != 0;
    }
    if (bad || gpy_dict_long(d, "steps", e->steps) != 0 ||
        gpy_dict_set(d, "mesh_quadrature",
                     PyBool_FromLong(e->mesh_quadrature)) != 0) {
        Py_XDECREF(d);
        return NULL;
    }
    return d;
}
#endif

static PyObject *summary_dict(const gear_run *r, const gear_stats *st,
                              uint64_t rows, double wall_s)
{
    PyObject *d = PyDict_New();
    if (d == NULL) {
        return NULL;
    }
    if (gpy_run_info(d, r) != 0 || gpy_dict_str(d, "desc", st->desc) != 0 ||
        gpy_dict_long(d, "steps", st->steps) != 0 ||
        gpy_dict_long(d, "rhs_evals", st->rhs_evals) != 0 ||
        gpy_dict_long(d, "err_fails", st->err_fails) != 0 ||
        gpy_dict_long(d, "newton_iters", st->newton_iters) != 0 ||
        gpy_dict_long(d, "lin_solves", st->lin_solves) != 0 ||
        gpy_dict_long(d, "rows", (long long)rows) != 0 ||
        gpy_dict_double(d, "wall_time_s", wall_s) != 0) {
        Py_DECREF(d);
        return NULL;
    }
    return d;
}

/* The rows into the arrays, the last one kept (its q: the energy terms
 * integrated alongside the run, as the CLI's --summary). */
typedef struct rows_last {
    arrays *arr;
    gear_row last;
} rows_last;

static int row_keep_last(void *ctx, const gear_row *row)
{
    rows_last *c = (rows_last *)ctx;
    c->last = *row;
    return gpy_arrays_row(c->arr, row);
}

/* run(path, text, sets, energy, state) -> (arrays, summary); state: None
 * (the case's initial state) or a tuple of Model.get_state(). With energy,
 * the terms ride along the run when the solver can carry them (one pass,
 * gear_cli_summary_prepare), else a second RK4 pass. */
PyObject *gpy_run(PyObject *self, PyObject *args)
{
    PyObject *path, *text, *sets, *state = Py_None, *out = NULL, *arr_d, *sum_d;
    int want_energy = 0, rc, stage = 0, energy_rc = 1, one_pass = 0;
    rows_last rl;
    gear_state s0;
    gear_case c;
    gear_run r;
    gear_stats st;
    gear_solver_fn solver;
    arrays arr;
    char msg[GEAR_CASE_MSG];
    double wall = 0.0, t0;
    PyThreadState *ts;
#ifdef GEARC_HAVE_ANALYSIS
    gear_energy e;
#endif
    (void)self;
    if (!PyArg_ParseTuple(args, "UOO|pO", &path, &text, &sets, &want_energy,
                          &state) ||
        (state != Py_None && gpy_state_from_tuple(state, &s0) != 0) ||
        gpy_open_case(path, text, sets, &c, &r) != 0) {
        return NULL;
    }
    if (state != Py_None) {
        r.s0 = s0;
    }
    memset(&st, 0, sizeof st);
    msg[0] = '\0';
    solver = gear_cli_solver(r.c->solver, msg);
    if (solver == NULL) {
        gpy_set_param_error(msg); /* the CLI's exit 2 */
        goto done;
    }
    if (gpy_arrays_alloc(&arr, r.n_rows) != 0) {
        goto done;
    }
    stage = 1;
    memset(&rl, 0, sizeof rl);
    rl.arr = &arr;
    if (want_energy) {
        solver = gear_cli_summary_prepare(&r, solver, &one_pass);
    }
    ts = PyEval_SaveThread();
    t0 = gpy_now_s();
    rc = solver(&r, row_keep_last, &rl, &st, msg);
    wall = gpy_now_s() - t0;
#ifdef GEARC_HAVE_ANALYSIS
    if (rc == 0 && want_energy) {
        if (one_pass && isfinite(rl.last.q[0])) {
            gear_energy_from_run(&r, &rl.last, st.steps, &e);
            e.one_pass = one_pass;
            energy_rc = 0;
        } else {
            one_pass = 0;
            energy_rc = gear_energy_balance(&r, &e);
        }
    }
#endif
    PyEval_RestoreThread(ts);
    if (rc != 0) {
        PyErr_SetString(gpy_solver_error, msg);
        goto done;
    }
    arr_d = gpy_arrays_dict(&arr);
    sum_d = arr_d != NULL ? summary_dict(&r, &st, arr.n, wall) : NULL;
    if (sum_d != NULL && want_energy) {
#ifdef GEARC_HAVE_ANALYSIS
        if (energy_rc == 0) {
            PyObject *ed = energy_dict(&e);
            if (ed != NULL) {
                gpy_dict_set(ed, "one_pass", PyBool_FromLong(one_pass != 0));
            }
            gpy_dict_set(sum_d, "energy", ed);
        } else {
            gpy_dict_str(sum_d, "energy", "the RK4 solution went non-finite");
        }
#else
        (void)energy_rc;
        gpy_dict_str(sum_d, "energy", "not built (src/analysis missing)");
#endif
    }
    if (arr_d != NULL && sum_d != NULL) {
        out = PyTuple_Pack(2, arr_d, sum_d);
    }
    Py_XDECREF(arr_d);
    Py_XDECREF(sum_d);
done:
    if (stage >= 1) {
        gpy_arrays_release(&arr);
    }
    gear_case_free(&c);
    return out;
}

/* time_c(path, text, sets, reps) -> s per run: the same work as run()
 * (load, prepare, solve into arrays) in C alone, malloc'd arrays. */
PyObject *gpy_time_c(PyObject *self, PyObject *args)
{
    PyObject *path, *text, *sets;
    int reps, i, rc = 0;
    case_args a;
    char msg[GEAR_CASE_MSG];
    double t0, t1 = 0.0;
    PyThreadState *ts;
    (void)self;
    if (!PyArg_ParseTuple(args, "UOOi", &path, &text, &sets, &reps) ||
        gpy_case_args_parse(&a, path, text, sets) != 0) {
        return NULL;
    }
    ts = PyEval_SaveThread();
    t0 = gpy_now_s();
    for (i = 0; i < reps && rc == 0; ++i) {
        gear_case c;
        gear_run r;
        gear_stats st;
        gear_solver_fn solver;
        arrays arr;
        int j;
        memset(&st, 0, sizeof st);
        memset(&arr, 0, sizeof arr);
        rc = gpy_load_prepare(&a, &c, &r, msg);
        solver = rc == 0 ? gear_cli_solver(r.c->solver, msg) : NULL;
        if (solver != NULL) {
            arr.cap = r.n_rows;
            for (j = 0; j < A_N; ++j) {
                const size_t w = (j == A_THETA || j == A_OMEGA) ? 4u : 1u;
                arr.p[j] = malloc(sizeof(double) * w * (size_t)r.n_rows);
                rc |= arr.p[j] == NULL;
            }
            rc = rc != 0 ? -1 : solver(&r, gpy_arrays_row, &arr, &st, msg);
            for (j = 0; j < A_N; ++j) {
                free(arr.p[j]);
            }
        } else {
            rc = -1;
        }
        gear_case_free(&c);
    }
    t1 = gpy_now_s();
    PyEval_RestoreThread(ts);
    gpy_case_args_free(&a);
    if (rc != 0) {
        PyErr_SetString(gpy_solver_error, msg);
        return NULL;
    }
    return PyFloat_FromDouble((t1 - t0) / (double)(reps > 0 ? reps : 1));
}

/* modes(path, text, sets) -> [ {f_damped_hz, f_natural_hz, zeta, re, im,
 * shape_mag, shape_phase_deg}, ... ] by ascending frequency */
PyObject *gpy_modes(PyObject *self, PyObject *args)
{
    PyObject *path, *text, *sets, *out = NULL;
    gear_case c;
    (void)self;
    if (!PyArg_ParseTuple(args, "UOO", &path, &text, &sets) ||
        gpy_open_case(path, text, sets, &c, NULL) != 0) {
        return NULL;
    }
#ifdef GEARC_HAVE_ANALYSIS
    {
        gear_modes md;
        int i, j;
        if (gear_modes_compute(&c.p, &md) != 0) {
            PyErr_SetString(gpy_solver_error,
                            "modes: LAPACK (liblapack.so.3) not found or "
                            "dgeev failed; apt-get install liblapack-dev");
            goto done;
        }
        out = PyList_New(0);
        for (i = 0; out != NULL && i < md.n_modes; ++i) {
            const gear_mode *m = &md.mode[i];
            PyObject *d = PyDict_New(), *mag = PyList_New(4),
                     *ph = PyList_New(4);
            int bad = d == NULL || mag == NULL || ph == NULL;
            for (j = 0; !bad && j < 4; ++j) {
                PyList_SET_ITEM(mag, j, PyFloat_FromDouble(m->shape_mag[j]));
                PyList_SET_ITEM(ph, j,
                                PyFloat_FromDouble(m->shape_phase_deg[j]));
            }
            if (bad || gpy_dict_double(d, "re", m->re) != 0 ||
                gpy_dict_double(d, "im", m->im) != 0 ||
                gpy_dict_double(d, "f_damped_hz", m->f_damped_hz) != 0 ||
                gpy_dict_double(d, "f_natural_hz", m->f_natural_hz) != 0 ||
                gpy_dict_double(d, "zeta", m->zeta) != 0 ||
                gpy_dict_set(d, "shape_mag", mag) != 0 ||
                gpy_dict_set(d, "shape_phase_deg", ph) != 0 ||
                gpy_dict_double(d, "shape_d_m_per_rad", m->shape_d_m_per_rad) !=
                    0 ||
                PyList_Append(out, d) != 0) {
                if (bad) {
                    Py_XDECREF(mag);
                    Py_XDECREF(ph);
                }
                Py_XDECREF(d);
                Py_CLEAR(out);
                break;
            }
            Py_DECREF(d);
        }
    }
#else
    PyErr_SetString(gpy_solver_error,
                    "modes: gearc was built without src/analysis");
#endif
done:
    gear_case_free(&c);
    return out;
}

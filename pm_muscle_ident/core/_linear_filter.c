/*
 * The recursive linear filter of the prediction-error fits, in C (pm_muscle_ident.core.linear_filter).
 *
 * The transposed direct form II that scipy.signal.lfilter runs, with its order of operations,
 * so that the fits give the same doubles without importing scipy.signal (which takes longer
 * to import than a whole fit of a lab's bag takes to run).  Built without fused multiply-add.
 *
 * filter_rows(b, a, x, state, y, rows, samples): b and a are the coefficients, normalized by
 * a[0] and padded to one length; x, y are rows x samples doubles; state is rows x (length - 1)
 * doubles, the initial state on entry and the final state on return.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

static PyObject *filter_rows(PyObject *self, PyObject *args)
{
    Py_buffer b, a, x, state, y;
    Py_ssize_t rows, samples;
    (void)self;
    if (!PyArg_ParseTuple(args, "y*y*y*w*w*nn", &b, &a, &x, &state, &y, &rows, &samples)) {
        return NULL;
    }
    Py_ssize_t length = b.len / (Py_ssize_t)sizeof(double);
    PyObject *result = NULL;
    if (length < 1 || a.len != b.len || rows < 0 || samples < 0
        || x.len != (Py_ssize_t)sizeof(double) * rows * samples || y.len != x.len
        || state.len != (Py_ssize_t)sizeof(double) * rows * (length - 1)) {
        PyErr_SetString(PyExc_ValueError, "filter_rows: buffers of inconsistent sizes");
        goto done;
    }
    const double *coefficients_b = (const double *)b.buf;
    const double *coefficients_a = (const double *)a.buf;
    for (Py_ssize_t row = 0; row < rows; row++) {
        const double *input = (const double *)x.buf + row * samples;
        double *output = (double *)y.buf + row * samples;
        double *delays = (double *)state.buf + row * (length - 1);
        for (Py_ssize_t k = 0; k < samples; k++) {
            const double xn = input[k];
            if (length > 1) {
                const double yn = delays[0] + coefficients_b[0] * xn;
                Py_ssize_t n;
                for (n = 0; n < length - 2; n++) {
                    delays[n] = delays[n + 1] + xn * coefficients_b[n + 1]
                                - yn * coefficients_a[n + 1];
                }
                delays[n] = xn * coefficients_b[n + 1] - yn * coefficients_a[n + 1];
                output[k] = yn;
            } else {
                output[k] = xn * coefficients_b[0];
            }
        }
    }
    Py_INCREF(Py_None);
    result = Py_None;
done:
    PyBuffer_Release(&b);
    PyBuffer_Release(&a);
    PyBuffer_Release(&x);
    PyBuffer_Release(&state);
    PyBuffer_Release(&y);
    return result;
}

static PyMethodDef methods[] = {
    {"filter_rows", filter_rows, METH_VARARGS,
     "Filter each row of x by b/a in transposed direct form II, updating state."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_linear_filter",
    "The prediction-error fits' recursive linear filter.", -1, methods,
    NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__linear_filter(void)
{
    return PyModule_Create(&module);
}

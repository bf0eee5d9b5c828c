/*
 * The plant core's integration steps, compiled: pm_muscle_sim.model.plant._python_run_steps
 * written out in C, operation for operation, so that both give the same doubles (the tests
 * compare them bit for bit).  Build with -ffp-contract=off: a fused multiply-add would round
 * differently from Python's separate multiply and add.
 *
 * run_steps(constants, segments, h, y, velocity, p, supply_drop, valve_input, deflections,
 *           sliding) -> (y, velocity, p, rate, supply_drop, valve_input)
 * constants: the tuple of plant._integration_constants; segments: a sequence of
 * (voltage [V], steps) pairs; deflections and sliding: the friction elements' lists, updated
 * in place.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>

#define CONSTANTS 37
#define MAX_ELEMENTS 32

static int read_doubles(PyObject *constants, double *out)
{
    for (Py_ssize_t i = 0; i < CONSTANTS - 1; ++i) {
        out[i] = PyFloat_AsDouble(PyTuple_GET_ITEM(constants, i));
        if (out[i] == -1.0 && PyErr_Occurred()) {
            return -1;
        }
    }
    return 0;
}

static PyObject *run_steps(PyObject *self, PyObject *args)
{
    PyObject *constants, *segment_sequence, *deflection_list, *sliding_list;
    double h, y, velocity, p, supply_drop, valve_input;
    double c[CONSTANTS - 1];
    double inverse_limit[MAX_ELEMENTS], deflections[MAX_ELEMENTS];
    int sliding[MAX_ELEMENTS];
    Py_ssize_t elements = 0;

    (void)self;
    if (!PyArg_ParseTuple(args, "O!OddddddO!O!", &PyTuple_Type, &constants,
                          &segment_sequence, &h, &y, &velocity, &p, &supply_drop, &valve_input,
                          &PyList_Type, &deflection_list, &PyList_Type, &sliding_list)) {
        return NULL;
    }
    if (PyTuple_GET_SIZE(constants) != CONSTANTS) {
        PyErr_SetString(PyExc_ValueError, "run_steps: constants of another plant version");
        return NULL;
    }
    if (read_doubles(constants, c) < 0) {
        return NULL;
    }
    const double band = c[0], dead_band = c[1], fill_conductance = c[2];
    const double exhaust_conductance = c[3], density = c[4], critical = c[5], span = c[6];
    const double laminar = c[7], laminar_root = c[8], supply = c[9], atmosphere = c[10];
    const double droop = c[11], flow_gain = c[12], expansion_gain = c[13];
    const double dead_volume = c[14], volume_per_contraction = c[15], fc_linear = c[16];
    const double fc_quadratic = c[17], k_constant = c[18], k_slope = c[19];
    const double b_inflate = c[20], b_inflate_slope = c[21], b_deflate = c[22];
    const double b_deflate_slope = c[23], mass = c[24], weight = c[25];
    const double min_pressure = c[26];
    const int friction = c[27] != 0.0;
    const double friction_force = c[28], friction_slope = c[29], sliding_ratio = c[30];
    const double share = c[31], supply_pressure = c[32], exponent = c[33];
    const double max_voltage = c[34], play = c[35];

    if (friction) {
        PyObject *pairs = PyTuple_GET_ITEM(constants, CONSTANTS - 1);
        if (!PyTuple_Check(pairs)) {
            PyErr_SetString(PyExc_TypeError, "run_steps: friction pairs must be a tuple");
            return NULL;
        }
        elements = PyTuple_GET_SIZE(pairs);
        if (elements < 1 || elements > MAX_ELEMENTS
                || PyList_GET_SIZE(deflection_list) != elements
                || PyList_GET_SIZE(sliding_list) != elements) {
            PyErr_SetString(PyExc_ValueError, "run_steps: friction elements do not match");
            return NULL;
        }
        for (Py_ssize_t i = 0; i < elements; ++i) {
            PyObject *pair = PyTuple_GET_ITEM(pairs, i);
            if (!PyTuple_Check(pair) || PyTuple_GET_SIZE(pair) != 2) {
                PyErr_SetString(PyExc_TypeError, "run_steps: a friction pair is not a pair");
                return NULL;
            }
            inverse_limit[i] = PyFloat_AsDouble(PyTuple_GET_ITEM(pair, 1));
            deflections[i] = PyFloat_AsDouble(PyList_GET_ITEM(deflection_list, i));
            sliding[i] = PyObject_IsTrue(PyList_GET_ITEM(sliding_list, i));
            if (PyErr_Occurred() || sliding[i] < 0) {
                return NULL;
            }
        }
    }

    const double half = 0.5 * h;
    double gross = 0.0, gross_total = 0.0;
    if (friction) {
        int all = 1;
        for (Py_ssize_t i = 0; i < elements; ++i) {
            all = all && sliding[i];
        }
        gross = all ? (deflections[0] > 0.0 ? 1.0 : -1.0) : 0.0;
        gross_total = sliding_ratio * (double)elements;
    }
    double rate = 0.0;
    PyObject *segments = PySequence_Fast(segment_sequence, "run_steps: segments must be a sequence");
    if (segments == NULL) {
        return NULL;
    }
    const Py_ssize_t count = PySequence_Fast_GET_SIZE(segments);
    for (Py_ssize_t segment = 0; segment < count; ++segment) {
        PyObject *item = PySequence_Fast_GET_ITEM(segments, segment);
        double voltage;
        Py_ssize_t steps;
        if (!PyTuple_Check(item) || !PyArg_ParseTuple(item, "dn", &voltage, &steps)) {
            if (!PyErr_Occurred()) {
                PyErr_SetString(PyExc_TypeError, "run_steps: a segment is not a pair");
            }
            Py_DECREF(segments);
            return NULL;
        }
        /* The valve's play, then its setpoint (valve.pressure_setpoint). */
        if (play != 0.0) {
            double held = valve_input;
            if (voltage - play > held) {
                held = voltage - play;
            }
            if (voltage + play < held) {
                held = voltage + play;
            }
            valve_input = held;
        } else {
            valve_input = voltage;
        }
        double fraction = valve_input / max_voltage;
        if (0.0 > fraction) {
            fraction = 0.0;
        }
        if (1.0 < fraction) {
            fraction = 1.0;
        }
        const double setpoint = supply_pressure * pow(fraction, exponent);
        for (Py_ssize_t step = 0; step < steps; ++step) {
            const double absolute = p + atmosphere;
            double error = setpoint - p;
            if (dead_band != 0.0) {
                error = error > dead_band ? error - dead_band
                        : (error < -dead_band ? error + dead_band : 0.0);
            }
            double opening, upstream = 0.0, downstream = 0.0, gain, sign = 0.0;
            if (error > 0.0) {
                opening = error / band;
                if (opening > 1.0) {
                    opening = 1.0;
                }
                upstream = supply - supply_drop;
                downstream = absolute;
                gain = opening * fill_conductance;
                sign = 1.0;
            } else if (error < 0.0) {
                opening = -error / band;
                if (opening > 1.0) {
                    opening = 1.0;
                }
                upstream = absolute;
                downstream = atmosphere;
                gain = opening * exhaust_conductance;
                sign = -1.0;
            } else {
                gain = 0.0;
            }
            double net_flow;
            if (gain != 0.0) {
                if (upstream < downstream) {
                    const double swap = upstream;
                    upstream = downstream;
                    downstream = swap;
                    sign = -sign;
                }
                const double ratio = downstream / upstream;
                double phi;
                if (ratio <= critical) {
                    phi = 1.0;
                } else if (ratio < laminar) {
                    const double x = (ratio - critical) / span;
                    phi = sqrt(1.0 - x * x);
                } else {
                    phi = laminar_root * (1.0 - ratio) / (1.0 - laminar);
                }
                net_flow = sign * (gain * density * upstream * phi);
            } else {
                net_flow = 0.0;
            }
            if (droop != 0.0) {
                supply_drop = net_flow > 0.0 ? droop * net_flow : 0.0;
            }
            const double volume = dead_volume + volume_per_contraction * y;
            const double expansion = expansion_gain * velocity / volume;
            double p_new, p_mean;
            if (expansion > 0.0) {
                /* The air expanding as the muscle contracts, implicit: stable at any step,
                   and the absolute pressure stays positive however fast the volume grows. */
                p_new = ((absolute + h * flow_gain * net_flow / volume) / (1.0 + h * expansion)
                         - atmosphere);
                rate = (p_new - p) / h;
                p_mean = 0.5 * (p + p_new);
            } else {
                rate = (flow_gain * net_flow - expansion_gain * absolute * velocity) / volume;
                p_new = p + h * rate;
                p_mean = p + half * rate;
            }
            double b;
            if (rate >= 0.0) {
                b = b_inflate + b_inflate_slope * p_mean;
            } else {
                b = b_deflate + b_deflate_slope * p_mean;
            }
            const double k_half = (k_constant + k_slope * p_mean) * half;
            double force = fc_linear * p_mean + fc_quadratic * p_mean * p_mean - weight;
            double stiffness_half = k_half;
            if (friction) {
                const double breakaway = share * (friction_force
                                                  + friction_slope * (p_mean > 0.0 ? p_mean : 0.0));
                if (gross != 0.0 && gross * velocity > 0.0) {
                    force -= breakaway * gross * gross_total;
                } else {
                    double held = 0.0, total = 0.0;
                    for (Py_ssize_t i = 0; i < elements; ++i) {
                        const double d = deflections[i];
                        total += d;
                        if (!(sliding[i] && d * velocity > 0.0)) {
                            held += inverse_limit[i];
                        }
                    }
                    force -= breakaway * total;
                    stiffness_half = k_half + breakaway * held * half;
                }
            }
            const double kk = stiffness_half * half;
            const double v_new = ((h * force - 2.0 * k_half * y + (mass - half * b - kk) * velocity)
                                  / (mass + half * b + kk));
            const double y_old = y;
            y += half * (velocity + v_new);
            velocity = v_new;
            if (y <= 0.0) {
                y = 0.0;
                if (velocity < 0.0) {
                    velocity = 0.0;
                }
            }
            if (friction) {
                const double moved = y - y_old;
                if (!(gross != 0.0 && gross * moved >= 0.0)) {
                    int all = 1;
                    for (Py_ssize_t i = 0; i < elements; ++i) {
                        double d = deflections[i] + moved * inverse_limit[i];
                        if (sliding[i]) {
                            if (d > sliding_ratio) {
                                d = sliding_ratio;
                            } else if (d < -sliding_ratio) {
                                d = -sliding_ratio;
                            } else {
                                sliding[i] = 0;
                            }
                        } else if (d > 1.0) {
                            d = sliding_ratio;
                            sliding[i] = 1;
                        } else if (d < -1.0) {
                            d = -sliding_ratio;
                            sliding[i] = 1;
                        }
                        deflections[i] = d;
                        all = all && sliding[i];
                    }
                    gross = all ? (deflections[0] > 0.0 ? 1.0 : -1.0) : 0.0;
                }
            }
            p = p_new;
            if (p < min_pressure) {
                p = min_pressure;
            }
        }
    }
    Py_DECREF(segments);
    for (Py_ssize_t i = 0; i < elements; ++i) {
        PyObject *value = PyFloat_FromDouble(deflections[i]);
        if (value == NULL) {
            return NULL;
        }
        PyList_SetItem(deflection_list, i, value);   /* steals the reference */
        PyObject *flag = sliding[i] ? Py_True : Py_False;
        Py_INCREF(flag);
        PyList_SetItem(sliding_list, i, flag);
    }
    return Py_BuildValue("(dddddd)", y, velocity, p, rate, supply_drop, valve_input);
}

static PyMethodDef methods[] = {
    {"run_steps", run_steps, METH_VARARGS,
     "run_steps(constants, segments, h, y, velocity, p, supply_drop, valve_input, deflections,"
     " sliding)\n--\n\n"
     "Integrate the plant over ``segments`` of (voltage [V], steps); return\n"
     "(y, velocity, p, rate, supply_drop, valve_input), the friction lists updated in place."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_plant_steps",
    "The plant core's integration steps, compiled (see plant._python_run_steps).", -1, methods,
    NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__plant_steps(void)
{
    return PyModule_Create(&module);
}

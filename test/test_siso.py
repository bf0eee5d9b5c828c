"""The numpy path from a transfer function to a law's matrices, against python-control."""

import subprocess
import sys

import control
import numpy as np
import pytest

from pm_muscle_control.core import siso
from pm_muscle_control.core.laws import LtiLaw

TS = 0.01
s = control.tf('s')
CONTROLLERS = [
    5.0 / (s + 0.0) + 0.0 * s,                                  # an integrator
    (2 * s + 3) / (s ** 2 + 4 * s + 1),
    (-110.8 * s - 144.0) / (s ** 2 + 6.383 * s),               # eq. (14)'s shape
    (0.077 * s ** 2 - 110.7 * s - 136.0) / (s ** 2 + 6.062 * s),   # biproper, as designed
    (s + 3) * (s + 0.5) * (s + 7) / ((s + 1) * (s + 2) * (s ** 2 + 0.4 * s + 9) * s),
    control.tf([4.2], [1.0]),                                   # a static gain
]


def matrices_response(A, B, C, D, dt, omega):
    values = []
    for w in omega:
        z = np.exp(1j * w * dt)
        values.append(C @ np.linalg.solve(z * np.eye(A.shape[0]) - A, B) + D if A.size else D)
    return np.array(values)


def simulate(A, B, C, D, inputs):
    x, outputs = np.zeros(A.shape[0]), []
    for u in inputs:
        outputs.append(float(C @ x) + D * u)
        x = A @ x + B * u
    return np.array(outputs)


INPUTS = np.random.default_rng(3).standard_normal(400)


@pytest.mark.parametrize('index', range(len(CONTROLLERS)))
def test_tustin_is_the_bilinear_substitution_exactly(index):
    # At z = e^{jωT} Tustin's K(z) is K(s) at s = j·(2/T)·tan(ωT/2), whatever the realization.
    controller = CONTROLLERS[index]
    A, B, C, D = siso.realize(siso.from_lti(controller), TS, 'tustin')
    omega = np.logspace(-2, np.log10(np.pi / TS) - 0.01, 60)
    exact = [complex(control.evalfr(controller, 2j / TS * np.tan(w * TS / 2))) for w in omega]
    assert np.allclose(matrices_response(A, B, C, D, TS, omega), exact, rtol=1e-10)


@pytest.mark.parametrize('index', range(len(CONTROLLERS)))
@pytest.mark.parametrize('method', ['tustin', 'zoh'])
def test_the_realization_runs_as_python_controls_c2d(index, method):
    controller = CONTROLLERS[index]
    ours = simulate(*siso.realize(siso.from_lti(controller), TS, method), INPUTS)
    # Discretized as a state space: c2d of a transfer function returns one, whose
    # coefficients lose the poles near z = 1 (six digits at the fifth order here).
    theirs = control.forced_response(control.c2d(control.ss(controller), TS, method),
                                     U=INPUTS).outputs
    assert np.allclose(ours, theirs, rtol=1e-9, atol=1e-9 * np.abs(theirs).max())


@pytest.mark.parametrize('index', range(len(CONTROLLERS)))
def test_the_observer_form_realizes_a_discrete_transfer_function(index):
    discrete = control.c2d(CONTROLLERS[index], TS)
    ours = simulate(*siso.realize(siso.from_lti(discrete), TS), INPUTS)
    theirs = control.forced_response(discrete, U=INPUTS).outputs
    # A fifth-order polynomial in z at this sample rate holds its poles to about seven
    # digits (python-control's own realizations of it differ by 1e-7): so does the law.
    assert np.allclose(ours, theirs, rtol=1e-6, atol=1e-6 * np.abs(theirs).max())


@pytest.mark.parametrize('index', range(len(CONTROLLERS)))
def test_the_anti_windup_observer_gets_its_poles(index):
    A, B, C, D = siso.realize(siso.from_lti(CONTROLLERS[index]), TS)
    order = A.shape[0]
    poles = np.linspace(0.1, 0.3, order)
    L = siso.observer_gain(A, C, poles)
    assert np.allclose(np.sort(np.linalg.eigvals(A - np.outer(L, C)).real), poles, atol=1e-9)


def test_an_unobservable_mode_is_refused():
    A = np.diag([0.5, 0.9])
    with pytest.raises(ValueError, match='cannot be placed'):
        siso.observer_gain(A, np.array([1.0, 0.0]), [0.1, 0.2])


def test_common_roots_cancel_and_distinct_ones_stay():
    tf = siso.from_lti((s + 1) * (s + 3) / ((s + 1) * (s + 2) * s))
    reduced = siso.cancel_common_roots(tf)
    assert np.allclose(reduced.numerator, [1.0, 3.0]) and np.allclose(reduced.denominator,
                                                                      [1.0, 2.0, 0.0])
    distinct = siso.from_lti((s + 1.001) / ((s + 1) * (s + 2)))
    assert siso.cancel_common_roots(distinct) is distinct
    # A cancelled integrator would be a mode the anti-windup observer cannot move.
    law = LtiLaw(s / (s * (s + 1)), TS)
    assert law.A.shape == (1, 1)


def test_state_space_and_discrete_systems_are_taken():
    K = (2 * s + 3) / (s ** 2 + 4 * s + 1)
    from_ss = siso.from_lti(control.ss(K))
    assert np.allclose(from_ss.numerator, [2.0, 3.0]) and from_ss.dt == 0.0
    discrete = siso.from_lti(control.c2d(K, TS))
    assert discrete.dt == TS


@pytest.mark.parametrize('make, error, message', [
    (lambda: siso.transfer_function([1, 2, 3], [1, 1]), ValueError, 'not proper'),
    (lambda: siso.transfer_function([1], [0, 0]), ValueError, 'denominator is zero'),
    (lambda: siso.transfer_function([np.nan], [1, 1]), ValueError, 'non-finite'),
    (lambda: siso.transfer_function([1], [1, 1], dt=-0.1), ValueError, 'sample time'),
    (lambda: siso.transfer_function([[1, 2]], [1, 1]), ValueError, 'SISO'),
    (lambda: siso.from_lti(control.tf([1], [1, 1], True)), ValueError, 'unspecified'),
    (lambda: siso.from_lti(control.ss(np.eye(2), np.eye(2), np.eye(2), np.zeros((2, 2)))),
     ValueError, 'SISO'),
    (lambda: siso.from_lti([1, 2]), TypeError, 'transfer function'),
    (lambda: siso.realize(siso.transfer_function([1], [1, 1]), TS, 'foh'), ValueError,
     'method'),
    (lambda: siso.realize(siso.transfer_function([1], [1, 1], 0.02), TS), ValueError,
     'not at the sample time'),
])
def test_bad_transfer_functions_name_the_problem(make, error, message):
    with pytest.raises(error, match=message):
        make()


def test_the_nodes_load_neither_python_control_nor_the_bag_library(tmp_path):
    # python-control (with scipy.signal and matplotlib) took 2.5 s of the controller's
    # start-up, rosbags a quarter of a second of the simulator's.
    path = tmp_path / 'k.yaml'
    path.write_text('format: pm_muscle_controller/1\nfeedback: negative\ninput_unit: m\n'
                    'output_unit: V\nsample_time_s: 0\nnumerator: [110.8, 144.0]\n'
                    'denominator: [1.0, 6.383, 0.0]\n')
    script = (
        'import sys\n'
        'import pm_muscle_control.ros.controller_node as c\n'
        'import pm_muscle_sim.ros.simulator_node\n'
        'values = {p.name: p.default for p in c.PARAMETERS}\n'
        f'for law in ("hinf", "pid", {str(path)!r}):\n'
        '    c.build_law(dict(values, law=law), 0.01)\n'
        'print(" ".join(m for m in ("control", "scipy.signal", "matplotlib", "rosbags")\n'
        '               if m in sys.modules))\n')
    done = subprocess.run([sys.executable, '-c', script], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == ''

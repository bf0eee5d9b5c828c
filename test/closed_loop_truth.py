"""Closed-loop records of a known linear plant under the paper's laws, for the tests.

The plant is Table 1's 4 kg, 5 bar model b/(s + a) in SI, sampled with a zero-order hold at
Ts = 0.01 s; its output carries coloured noise v = (1 + 0.5·q⁻¹)/(1 − 0.9·q⁻¹)·e (the
Box–Jenkins truth) and the law reads y = x + v, tracking a 20 ± 5 mm square wave of 20 s.
"""

import math

import numpy as np
import scipy.signal

from pm_muscle_control.core.laws import make_law

TS = 0.01
B_CM, A = 0.1439, 0.3260
POLE = -math.exp(-A * TS)
GAIN = B_CM * 1e-2 / A * (1.0 + POLE)
TRUTH = np.array([POLE, GAIN])
"""(f1, b1) of the discrete plant, as FitResult.plant_parameters orders them."""


def closed_loop_record(law, seed, samples=6000, noise_std=5e-5, square=True):
    """Return (u [V], y [m], r [m]) of one closed-loop record under ``law`` ('pid', 'hinf').

    Without ``square`` the reference is held at 20 mm: only the noise drives the loop.
    """
    rng = np.random.default_rng(seed)
    controller = make_law(law, TS)
    v = scipy.signal.lfilter([1.0, 0.5], [1.0, -0.9], rng.normal(0.0, noise_std, samples))
    t = np.arange(samples) * TS
    r = 0.02 + 0.005 * np.sign(np.sin(2.0 * np.pi * t / 20.0 + 1e-9)) * square
    x = 0.0
    u = np.zeros(samples)
    y = np.zeros(samples)
    for k in range(samples):
        y[k] = x + v[k]
        u[k] = controller.update(r[k], y[k])
        x = -POLE * x + GAIN * u[k]
    return u, y, r

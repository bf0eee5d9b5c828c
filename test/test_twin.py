"""The twin core: replays, initial states, the fit's recovery of a rig, σ and its refusals."""

import dataclasses
import math

import numpy as np
import pytest

from pm_muscle_ident.core import twin, twin_fit
from pm_muscle_ident.core.calibration import simulate_experiment
from pm_muscle_ident.core.errors import FitError
from pm_muscle_ident.core.experiment import CAMPAIGN, PrbsExperiment
from pm_muscle_ident.reproduction import twin_checks
from pm_muscle_sim.model import effects as effects_model, muscle as muscle_model, units
from pm_muscle_sim.model.plant import MusclePlant, Rig
from pm_muscle_sim.model.sensor import PotentiometerParameters

REALISTIC = effects_model.REALISTIC
EXACT = PotentiometerParameters(noise_stddev=0.0, adc_bits=0)


def records_of(rig, duration_s=60.0, conditions=CAMPAIGN, sensor=None):
    """Return the recorder's PRBS experiment at each condition on ``rig``, as twin records."""
    records = []
    for number, (load, bar) in enumerate(conditions):
        experiment = PrbsExperiment(duration_s=duration_s, seed=1 + number)
        u, y = simulate_experiment(rig.at(load, units.bar_to_pa(bar)), experiment,
                                   sensor or PotentiometerParameters(seed=number))
        records.append(twin.TwinRecord(f'G{number + 1}', u, y, load, units.bar_to_pa(bar),
                                       0.01))
    return records


def truth_value(rig, name):
    """Return a twin parameter's value in ``rig``; a muscle gain relative to the paper's."""
    if twin.PARAMETERS[name].group != twin.MUSCLE:
        return twin.base_value(rig, name)
    paper = muscle_model.PAPER
    return {'force_gain': rig.muscle.fc_linear / paper.fc_linear,
            'stiffness_gain': rig.muscle.k_constant / paper.k_constant,
            'damping_gain': rig.muscle.b_inflate_constant / paper.b_inflate_constant}[name]


def test_a_replay_of_a_record_from_rest_is_the_plant_itself():
    # The recorder's experiment settles at its low level first: the muscle on its end stop,
    # vented; the replay starts there and, the sensor exact, follows the record exactly.
    rig = twin.rig_with(Rig(), {'transport_delay': 0.002, 'stiffness_gain': 1.2})
    (record,) = records_of(rig, 20.0, [(4.0, 5.0)], EXACT)
    assert twin.simulate(rig, record) == pytest.approx(record.y, abs=1e-12)
    assert np.max(np.abs(twin.simulate(Rig(), record) - record.y)) > 1e-3


def test_the_initial_state_off_the_end_stop_holds_the_contraction_statically():
    params = Rig(effects=effects_model.IDEAL).at(4.0, units.bar_to_pa(5.0))
    u = np.r_[np.full(50, 6.0), np.full(50, 1.0)]
    record = twin.TwinRecord('r', u, np.full(100, 0.02), 4.0, units.bar_to_pa(5.0), 0.01)
    state = twin.initial_state(record, params)
    assert state.contraction == pytest.approx(0.02)
    assert muscle_model.static_contraction(state.pressure, 4.0) == pytest.approx(0.02, rel=1e-9)
    assert state.valve_command == 6.0
    on_stop = dataclasses.replace(record, y=np.zeros(100))
    # on the end stop: the setpoint of the lowest command (1 V: 5 kPa)…
    assert twin.initial_state(on_stop, params).pressure == pytest.approx(5e3)
    assert twin.initial_state(on_stop, params).valve_command == 1.0
    lifted = dataclasses.replace(record, y=np.zeros(100), u=np.r_[np.full(50, 9.0),
                                                                  np.full(50, 8.0)])
    pressure = twin.initial_state(lifted, params).pressure     # …at most the lift-off one
    assert muscle_model.contractile_force(pressure) == pytest.approx(4.0 * 9.80665, rel=1e-9)


def test_rig_with_scales_the_muscle_and_refuses_unknown_names():
    rig = twin.rig_with(Rig(), {'stiffness_gain': 1.3, 'friction_force': 2.0,
                                'fill_conductance': 1e-10})
    assert rig.muscle.k_constant == pytest.approx(1.3 * muscle_model.PAPER.k_constant)
    assert rig.muscle.k_slope == pytest.approx(1.3 * muscle_model.PAPER.k_slope)
    assert rig.muscle.fc_linear == muscle_model.PAPER.fc_linear
    assert (rig.effects.friction_force, rig.valve.fill_conductance) == (2.0, 1e-10)
    with pytest.raises(ValueError, match="unknown twin parameter 'stifness_gain'"):
        twin.rig_with(Rig(), {'stifness_gain': 1.0})
    assert twin.value_bounds(Rig(), 'fill_conductance') == pytest.approx(
        (0.1 * Rig().valve.fill_conductance, 10.0 * Rig().valve.fill_conductance))


@pytest.mark.parametrize('options, message', [
    ({'free': ('friction_force',), 'fixed': {'friction_force': 1.0}}, 'both free and fixed'),
    ({'free': ('friction_force',), 'bounds': {'supply_droop': (0.0, 1.0)}},
     'which the fit does not free'),
    ({'free': ('friction_force',), 'bounds': {'friction_force': (8.0, 9.0)}},
     'exclude its start 7.6'),
    ({'free': ('friction_force',), 'bounds': {'friction_force': (0.0, 5000.0)}},
     'leave the range'),
    ({'free': ('friction_force',), 'fixed': {'friction_sliding_ratio': 0.0}}, 'fixed values'),
    ({'free': ()}, 'no parameter is free'),
    ({'free': ('grip',)}, "unknown twin parameter 'grip'"),
])
def test_options_that_cannot_make_a_fit_are_refused_before_any_replay(options, message):
    with pytest.raises(ValueError, match=message):
        twin_fit.check_options(Rig(), twin.TwinOptions(**options))


def test_a_record_without_excitation_is_refused():
    with pytest.raises(ValueError, match='no excitation'):
        twin.TwinRecord('flat', np.full(500, 3.0), np.zeros(500), 4.0, 5e5, 0.01)


def test_a_fit_that_does_not_converge_says_so():
    records = records_of(Rig(), 20.0, CAMPAIGN[:2])
    with pytest.raises(FitError, match='did not converge in 1 iterations'):
        twin_fit.fit_twin(records, Rig(effects=effects_model.IDEAL),
                          twin.TwinOptions(starts=1, max_iterations=1), processes=1)


def test_the_sandwich_is_the_classical_covariance_for_white_errors():
    rng = np.random.default_rng(4)
    jacobian = rng.normal(size=(20000, 3))
    errors = rng.normal(0.0, 0.5, size=20000)
    classical = 0.25 * np.linalg.inv(jacobian.T @ jacobian)
    sandwich = twin_fit._covariance(jacobian, errors, [(0, 10000), (10000, 20000)])
    assert np.sqrt(np.diag(sandwich)) == pytest.approx(np.sqrt(np.diag(classical)), rel=0.05)
    # Smooth errors and a smooth Jacobian, as a simulation's: the scores Jᵀε are correlated
    # over the smoothing length, and the sandwich is several times the classical σ².

    def smooth(x):
        return np.convolve(x, np.ones(200) / 200, mode='same')
    slow_jacobian = np.column_stack([smooth(rng.normal(size=20000)) for _ in range(3)])
    slow = smooth(rng.normal(size=20000))
    wide = twin_fit._covariance(slow_jacobian, slow, [(0, 20000)])
    narrow = np.var(slow) * np.linalg.inv(slow_jacobian.T @ slow_jacobian)
    assert np.all(np.diag(wide) > 3.0 * np.diag(narrow))
    # a column that does not move the errors has no σ
    blind = np.column_stack([jacobian[:, :2], np.zeros(20000)])
    assert math.isinf(twin_fit._covariance(blind, errors, [(0, 20000)])[2, 2])


def test_a_twin_recovers_a_rig_chosen_at_random():
    # The goal: effects at ×0.5 and ×2 of the defaults (which one, the seed says) and
    # a muscle 1.3 times as stiff; every identifiable parameter within 10 % of its truth or
    # inside its 99 % interval, and the twin's held-out fit beats the linear one by 10 points.
    rng = np.random.default_rng(20261220)
    names = ('friction_force', 'friction_per_pressure', 'valve_dead_band', 'supply_droop')
    values = {name: getattr(REALISTIC, name) * float(rng.choice((0.5, 2.0)))
              for name in names}
    truth = twin.rig_with(Rig(), {**values, 'stiffness_gain': 1.3})
    records = records_of(truth, 60.0)
    fit = twin_fit.fit_twin(records, Rig(), twin.TwinOptions(starts=2))
    identifiable = [e for e in fit.parameters if e.identifiable]
    assert {'friction_force', 'valve_dead_band', 'stiffness_gain'} <= {
        e.name for e in identifiable}
    for estimate in identifiable:
        true = truth_value(truth, estimate.name)
        assert (abs(estimate.value - true) <= 0.1 * abs(true)
                or estimate.low <= true <= estimate.high), estimate
    for estimate in fit.parameters:
        if estimate.status == 'not identifiable' and twin.PARAMETERS[estimate.name].is_effect:
            assert estimate.value in (0.0, twin.base_value(Rig(), estimate.name))
    checks = [twin_checks.estimation_check(fit.rig, r) for r in records]
    assert all(c.gain_points >= 10.0 for c in checks), checks
    assert fit.rms_error < 0.07e-3      # the potentiometer's 0.05 mm and its counts


def test_a_twin_of_the_ideal_model_finds_no_effect():
    records = records_of(Rig(effects=effects_model.IDEAL), 40.0, CAMPAIGN[::2])
    fit = twin_fit.fit_twin(records, Rig(), twin.TwinOptions(starts=1))
    for name in ('friction_force', 'friction_per_pressure', 'valve_dead_band',
                 'valve_hysteresis', 'supply_droop', 'transport_delay'):
        estimate = fit.estimate(name)
        scale = twin.PARAMETERS[name].typical
        assert estimate.value <= 0.05 * scale, estimate
    assert fit.rig.effects.friction_force <= 0.05 * REALISTIC.friction_force


def test_a_fit_round_trips_through_its_document():
    records = records_of(Rig(), 20.0, CAMPAIGN[:2])
    fit = twin_fit.fit_twin(records, Rig(), twin.TwinOptions(
        free=('valve_dead_band', 'stiffness_gain'), starts=1), processes=1)
    again = twin.TwinFit.from_document(fit.to_document())
    assert again.rig == fit.rig and again.parameters == fit.parameters
    assert np.array_equal(again.correlation, fit.correlation)
    assert fit.estimate('valve_dead_band').value == pytest.approx(REALISTIC.valve_dead_band,
                                                                  rel=0.1)


def test_a_refused_combination_is_an_error_of_every_sample_not_a_crash():
    (record,) = records_of(Rig(), 10.0, [(4.0, 5.0)])
    errors = twin.simulation_errors(None, record, 200)
    assert errors.shape == (199,) and np.all(errors == twin.INVALID_ERROR_M)
    # a rig inside every parameter's range whose valve the plant cannot integrate
    too_fast = twin.rig_with(Rig(), {'fill_conductance': 1e-7, 'exhaust_conductance': 1e-7,
                                     'dead_volume': 1e-6})
    with pytest.raises(ValueError, match='too fast to integrate'):
        MusclePlant(too_fast.at(4.0, 5e5))
    errors = twin.simulation_errors(too_fast, record, 200)
    assert np.all(errors == twin.INVALID_ERROR_M)


def test_a_twin_fits_a_closed_loop_record_beside_a_prbs_one():
    # A run of the paper's PID holding a square wave: the replay takes its commands as a
    # PRBS's, so the two kinds of record fit together.
    from pm_muscle_control.core.closed_loop import simulate_loop
    from pm_muscle_control.core.reference import ReferenceGenerator
    from pm_muscle_control.files.controller_file import law_from_spec
    truth = twin.rig_with(Rig(), {'valve_dead_band': 9000.0, 'stiffness_gain': 1.2})
    params = truth.at(4.0, units.bar_to_pa(5.0))
    reference = ReferenceGenerator('square', 0.005, 0.02, 20.0, 0.0)
    run = simulate_loop(law_from_spec('pid', 0.01), reference, 4000, params,
                        sensor=PotentiometerParameters(seed=3))
    closed = twin.TwinRecord('closed', run.voltage, run.contraction, 4.0, params.supply_pressure,
                             0.01)
    (prbs,) = records_of(truth, 40.0, [(4.0, 5.0)])
    fit = twin_fit.fit_twin([prbs, closed], Rig(), twin.TwinOptions(
        free=('valve_dead_band', 'stiffness_gain', 'friction_force')), processes=1)
    assert fit.estimate('valve_dead_band').value == pytest.approx(9000.0, rel=0.1)
    assert fit.estimate('stiffness_gain').value == pytest.approx(1.2, rel=0.05)
    check = twin_checks.estimation_check(fit.rig, closed)
    assert check.twin_fit_percent > 95.0

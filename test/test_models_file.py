"""The models file: how a model was identified, written and read back, and bad entries refused."""

import math

import numpy as np
import pytest

from helpers import pm_muscle
from pm_muscle_control.core.rational import Rational
from pm_muscle_control.core.robust import gapmetric
from pm_muscle_ident.core.residuals import ResidualVerdicts
from pm_muscle_ident.files.models_file import (DiscreteEstimate, load_models_file, Model,
                                               ModelsFileError, NoiseModel,
                                               PADE_ORDER, save_models_file)

HEADER = 'format: pm_muscle_models/1\ninput_unit: V\noutput_unit: cm\nmodels:\n'
ENTRY = ('  - {name: A, load_kg: 4, supply_pressure_bar: 5, sample_time_s: 0, '
         'numerator: [0.15], denominator: [1, 0.34]')
RESIDUALS = ResidualVerdicts(whiteness_passed=True, cross_correlation_passed=False,
                             whiteness_p=0.41, cross_correlation_p=0.002,
                             worst_autocorrelation=0.03, worst_cross_correlation=0.09)


ESTIMATE = DiscreteEstimate(0.01, (-0.99663,), (0.0014609,),
                            ((1.1e-09, -4.6e-12), (-4.6e-12, 2.2e-14)))


def identified(delay_s=0.03):
    return Model('G2', 4.0, 5.0, Rational((0.1464,), (1.0, 0.3376)), 87.5, structure='bj',
                 numerator_std=(0.0012,), denominator_std=(0.0, 0.0031), delay_samples=4,
                 delay_s=delay_s, residuals=RESIDUALS, records=3, closed_loop=True,
                 estimate=ESTIMATE, noise=NoiseModel((-0.41,), (0.02,), (-0.97,), (0.004,)))


def test_how_a_model_was_identified_is_written_and_read_back(tmp_path):
    path = tmp_path / 'm.yaml'
    save_models_file(path, [identified()], 'cm', 'a test')
    (model,), unit, _ = load_models_file(path)
    expected = identified()
    for key in ('name', 'load_kg', 'supply_pressure_bar', 'fit_percent', 'structure',
                'numerator_std', 'denominator_std', 'delay_samples', 'delay_s', 'residuals',
                'records', 'closed_loop', 'estimate', 'noise'):
        assert getattr(model, key) == getattr(expected, key), key
    assert unit == 'cm'
    region = model.region_estimate
    assert region.parameters.tolist() == [-0.99663, 0.0014609]
    assert region.covariance.tolist() == [list(row) for row in ESTIMATE.covariance]
    assert (region.sample_time, region.delay_s) == (0.01, 0.03)


def test_a_file_without_them_is_read_as_before(tmp_path):
    path = tmp_path / 'plain.yaml'
    path.write_text(HEADER + ENTRY + '}\n')
    (model,), _, _ = load_models_file(path)
    assert (model.structure, model.numerator_std, model.delay_s, model.residuals) == \
        ('', (), 0.0, None)
    assert (model.records, model.closed_loop, model.estimate, model.region_estimate) == \
        (1, False, None, None)
    assert Rational.of(model.with_pade_delay) == model.system      # no delay: no Padé


def test_a_delay_enters_gap_and_design_as_its_pade_approximation():
    model = identified(delay_s=0.5)
    rational = model.with_pade_delay
    assert PADE_ORDER == 2
    # exp(−sT) ≈ (1 − sT/2 + (sT)²/12)/(1 + sT/2 + (sT)²/12), T = 0.5 s: s² − 12 s + 48 over
    # s² + 12 s + 48, monic.
    numerator = np.ravel(rational.num[0][0])
    assert np.allclose(numerator / numerator[0], [1.0, -12.0, 48.0])
    assert np.allclose(np.sort_complex(np.roots(np.ravel(rational.den[0][0]))),
                       np.sort_complex(np.r_[np.roots([1.0, 12.0, 48.0]), -0.3376]))
    for omega in (0.1, 1.0, 4.0):
        exact = 0.1464 / (1j * omega + 0.3376) * np.exp(-0.5j * omega)
        approximated = complex(rational(1j * omega))
        assert abs(approximated - exact) < 2e-3 * abs(exact) * (1 + omega ** 4)
        assert abs(approximated) == pytest.approx(abs(exact), rel=1e-12)   # all-pass


@pytest.mark.parametrize('extra, message', [
    (', structure: ssest', "structure must be one of armax, arx, oe, bj, got 'ssest'"),
    (', numerator_std: [0.1, 0.2]', 'numerator_std must be 1 standard deviations'),
    (', denominator_std: [0.0, -0.1]', 'denominator_std must be 2 standard deviations'),
    (', delay_s: -0.01', 'delay_s must be a number in'),
    (', delay_s: 11', 'delay_s must be a number in'),
    (', delay_samples: 0', 'delay_samples'),
    (', delay_s: 0.03, sample_time_s: 0.01', "the key 'sample_time_s' is given twice"),
    (', delay_samples: 2.5', 'delay_samples'),
    (', residuals: {whiteness_passed: true}', 'residuals must be a mapping of'),
    (', residuals: {whiteness_passed: yes-ish, cross_correlation_passed: true, whiteness_p: 0.4,'
     ' cross_correlation_p: 0.1, worst_autocorrelation: 0.1, worst_cross_correlation: 0.1}',
     'residuals.whiteness_passed must be true or false'),
    (', residuals: {whiteness_passed: true, cross_correlation_passed: true, whiteness_p: 1.4,'
     ' cross_correlation_p: 0.1, worst_autocorrelation: 0.1, worst_cross_correlation: 0.1}',
     'residuals.whiteness_p'),
    (', records: 0', 'records'),
    (', closed_loop: 1', 'closed_loop must be true or false'),
    (', estimate: {sample_time_s: 0.01}', 'estimate must be a mapping of'),
    (', estimate: {sample_time_s: 0, denominator: [-0.9], numerator: [0.1], covariance: '
     '[[1, 0], [0, 1]]}', 'estimate.sample_time_s'),
    (', estimate: {sample_time_s: 0.01, denominator: [-0.9, 0.1], numerator: [0.1], '
     'covariance: [[1, 0], [0, 1]]}', 'estimate.denominator must have 1 coefficients'),
    (', estimate: {sample_time_s: 0.01, denominator: [-0.9], numerator: [0.1], covariance: '
     '[[1, 0.5], [0, 1]]}', 'covariance must be a symmetric positive definite 2 x 2'),
    (', estimate: {sample_time_s: 0.01, denominator: [-0.9], numerator: [0.1], covariance: '
     '[[1, 2], [2, 1]]}', 'covariance must be a symmetric positive definite'),
    (', estimate: {sample_time_s: 0.01, denominator: [-0.9], numerator: [0.1], covariance: '
     '[[1, 0, 0], [0, 1, 0]]}', 'covariance must be a symmetric positive definite'),
    (', estimate: {sample_time_s: 0.01, denominator: [-0.9], numerator: [0.1], covariance: '
     '[[1, x], [0, 1]]}', 'covariance must be a symmetric positive definite'),
    (', noise: {c: [-0.4]}', 'noise must be a mapping of c and c_std'),
    (', noise: {c: [-0.4], c_std: [0.1], d: [-0.9]}', 'noise must be a mapping of c and c_std'),
    (', noise: {c: [-0.4, 0.1], c_std: [0.1, 0.1]}', 'noise.c must have 1 coefficients'),
    (', noise: {c: [-0.4], c_std: [-0.1]}', 'noise.c_std must have 1 standard deviations'),
    # A semidefinite covariance: its region cannot be sampled through a Cholesky factor.
    (', estimate: {sample_time_s: 0.01, denominator: [-0.99660576], numerator: [0.0014975], '
     'covariance: [[1, 1], [1, 1]]}', 'estimate.covariance must be a symmetric positive '
                                      'definite'),
    # Estimates that are not the model 0.15/(s + 0.34), or not a model at all.
    (', estimate: {sample_time_s: 0.01, denominator: [-0.9], numerator: [0.1], covariance: '
     '[[1, 0], [0, 1]]}', 'estimate.denominator: the estimate is not this model: its poles '
                          '[-10.5361], the model has [-0.34]'),
    (', estimate: {sample_time_s: 0.01, denominator: [-0.99660576], numerator: [0.003], '
     'covariance: [[1, 0], [0, 1]]}', 'estimate.numerator: the estimate is not this model: '
                                      'its static gain 0.88385, the model has 0.441176'),
    (', estimate: {sample_time_s: 0.01, denominator: [-1.01], numerator: [0.1], covariance: '
     '[[1, 0], [0, 1]]}', 'estimate.denominator: the estimate is unstable (a pole at z = 1.01'),
    (', estimate: {sample_time_s: 0.01, denominator: [0.5], numerator: [0.1], covariance: '
     '[[1, 0], [0, 1]]}', 'estimate.denominator: the estimate has a pole at z = -0.5, on the '
                          'negative real axis'),
])
def test_a_bad_identification_entry_is_refused_naming_it(tmp_path, extra, message):
    path = tmp_path / 'bad.yaml'
    path.write_text(HEADER + ENTRY + extra + '}\n')
    with pytest.raises(ModelsFileError) as raised:
        load_models_file(path)
    prefix = f'{path}: not valid YAML' if 'given twice' in message else f"{path}: model 'A': "
    assert str(raised.value).startswith(prefix) and message in str(raised.value)


def test_a_delay_of_a_discrete_model_is_refused():
    from pm_muscle_ident.files.models_file import _identification
    with pytest.raises(ModelsFileError, match='delay_s is the transport delay of a continuous'):
        _identification({'delay_s': 0.03}, 'where', 1, 2, 0.01)


def test_an_estimate_of_the_model_is_accepted_and_a_key_given_twice_is_not(tmp_path):
    path = tmp_path / 'm.yaml'
    path.write_text(HEADER + ENTRY + ', estimate: {sample_time_s: 0.01, denominator: '
                    '[-0.99660576], numerator: [0.0014975], covariance: [[1e-9, 0], '
                    '[0, 1e-14]]}}\n')
    (model,), _, _ = load_models_file(path)
    assert model.estimate.numerator == (0.0014975,)
    path.write_text(HEADER + ENTRY + ', load_kg: 8}\n')
    with pytest.raises(ModelsFileError, match=r'not valid YAML: line 5, column 112: the key '
                                              r"'load_kg' is given twice \(first at line 5, "
                                              r'column 15\)'):
        load_models_file(path)


def test_gap_and_design_say_how_they_take_a_delay(tmp_path):
    # One plant beside itself delayed by 0.2 s: the gap is the delay's alone.
    path = tmp_path / 'm.yaml'
    delayed = identified(delay_s=0.2)
    undelayed = Model('G5', 4.0, 4.0, delayed.system, math.nan)
    save_models_file(path, [delayed, undelayed], 'cm', 'a test')
    note = 'delays as Padé approximations of order 2'
    gap = pm_muscle('gap', path)
    assert gap.returncode == 0, gap.stderr
    assert note in gap.stdout and 'G2 0.2 s' in gap.stdout
    expected = gapmetric(delayed.with_pade_delay, undelayed.system.lti())[0]
    assert expected > 0.02
    assert gap_value(gap.stdout) == pytest.approx(expected, abs=1e-4)
    design = pm_muscle('design', path, '--nominal', 'G5', '--output', tmp_path / 'k.yaml')
    assert design.returncode == 0, design.stderr
    assert note in design.stdout
    plain = tmp_path / 'plain.yaml'
    save_models_file(plain, [identified(delay_s=0.0), undelayed], 'cm', 'a test')
    without = pm_muscle('gap', plain)
    assert note not in without.stdout and gap_value(without.stdout) == 0.0


def gap_value(output):
    """Return the first gap between G2 and G5 that ``pm-muscle gap`` printed."""
    rows = [line.split() for line in output.splitlines() if line.startswith('G2')]
    return float(rows[0][2])

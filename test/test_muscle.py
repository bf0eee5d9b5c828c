"""The muscle's equations (2)-(4) and the brief's static contraction."""

import dataclasses

import pytest

from pm_muscle_sim.model import effects, muscle, plant, units


def test_paper_coefficients_in_si():
    # Eq. (2)-(4) at 500 kPa in the paper's units, against the SI functions.
    p = 500.0 * units.PA_PER_KPA
    assert muscle.contractile_force(p) == pytest.approx(2.43 * 500 - 1.29e-3 * 500 ** 2)
    assert muscle.stiffness(p) == pytest.approx((5.71 + 0.0307 * 500) * 1e3)
    assert muscle.damping(p, True) == pytest.approx((1.01 + 0.00691 * 500) * 1e3)
    assert muscle.damping(p, False) == pytest.approx((0.6 - 0.000803 * 500) * 1e3)


def test_brief_static_contraction_at_5_bar_4_kg():
    # The brief: (Fc − Mg)/K ≈ 40 mm at 5 bar and 4 kg, the paper's 0-45 mm stroke.
    y = muscle.static_contraction(units.bar_to_pa(5.0), 4.0)
    assert units.m_to_mm(y) == pytest.approx(40.52, abs=0.01)


def test_the_default_coefficients_are_the_papers_in_si():
    c = muscle.PAPER
    assert c.fc_linear == muscle.FC_LINEAR and c.k_slope == muscle.K_SLOPE
    assert c.b_deflate_slope == muscle.B_DEFLATE_SLOPE
    assert muscle.stiffness(2e5, c) == muscle.stiffness(2e5)


def test_another_muscle_settles_where_its_own_coefficients_say():
    # A stiffer muscle (K × 1.3): the plant settles at (Fc − Mg)/(1.3·K), the twin's case.
    stiffer = muscle.PAPER.scaled(stiffness=1.3)
    params = plant.PlantParameters(load_kg=4.0, effects=effects.IDEAL, muscle=stiffer)
    model = plant.MusclePlant(params)
    for _ in range(1500):
        model.advance(7.0, 0.01)
    pressure = plant.equilibrium_pressure(7.0, params)
    expected = ((muscle.contractile_force(pressure) - 4.0 * units.STANDARD_GRAVITY)
                / (1.3 * muscle.stiffness(pressure)))
    assert model.state.contraction == pytest.approx(expected, rel=2e-3)
    assert plant.static_contraction(7.0, params) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize('change, message', [
    ({'k_constant': 0.5}, 'k_constant must be'),
    ({'fc_linear': float('nan')}, 'fc_linear must be'),
    ({'b_deflate_slope': 1.0}, 'b_deflate_slope must be'),
])
def test_a_coefficient_out_of_its_range_is_refused(change, message):
    with pytest.raises(ValueError, match=message):
        dataclasses.replace(muscle.PAPER, **change)


@pytest.mark.parametrize('change, what', [
    ({'b_inflate_constant': 1000.0, 'b_inflate_slope': -0.004}, 'the inflation damping B'),
    ({'k_constant': 5000.0, 'k_slope': -0.02}, 'the stiffness K'),
])
def test_a_muscle_unphysical_below_the_supply_pressure_is_refused_there(change, what):
    # Positive at 0 Pa, zero at 2.5 bar: a 1 bar supply takes it, 5 bar does not.
    coefficients = dataclasses.replace(muscle.PAPER, **change)
    with pytest.raises(ValueError, match=f'{what} of the muscle is .* at 5 bar gauge: it must '
                                         'stay positive up to the supply pressure'):
        plant.PlantParameters(muscle=coefficients)
    assert plant.PlantParameters(supply_pressure=1e5, muscle=coefficients).muscle == coefficients

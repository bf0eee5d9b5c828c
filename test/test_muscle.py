"""The muscle's equations (2)-(4) and the brief's static contraction."""


import pytest

from pm_muscle_sim.model import muscle, units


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

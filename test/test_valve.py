"""The valve: its parameters and its orifice flow."""

import math

import pytest

from pm_muscle_sim.model.valve import orifice_mass_flow, ValveParameters


@pytest.mark.parametrize('field, value', [
    ('fill_conductance', 0.0), ('exhaust_conductance', -1e-9), ('dead_volume', math.nan),
    ('critical_pressure_ratio', 1.0), ('polytropic_index', 2.0),
    ('volume_per_contraction', -1.0)])
def test_valve_parameters_reject_bad_values(field, value):
    with pytest.raises(ValueError):
        ValveParameters(**{field: value})


def test_orifice_flow_chokes_reverses_and_vanishes():
    c, b = 1e-9, 0.3
    choked = orifice_mass_flow(c, 6e5, 1e5, b)
    assert choked == pytest.approx(c * 1.185 * 6e5)
    assert orifice_mass_flow(c, 6e5, 0.5e5, b) == choked     # below b the flow is choked
    assert 0.0 < orifice_mass_flow(c, 6e5, 4e5, b) < choked
    assert orifice_mass_flow(c, 4e5, 6e5, b) == -orifice_mass_flow(c, 6e5, 4e5, b)
    assert orifice_mass_flow(c, 6e5, 6e5, b) == 0.0
    # Continuous at the laminar transition.
    edge = 6e5 * 0.999
    assert orifice_mass_flow(c, 6e5, edge * (1 - 1e-9), b) == pytest.approx(
        orifice_mass_flow(c, 6e5, edge * (1 + 1e-9), b), rel=1e-5)

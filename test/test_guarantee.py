"""The gap-metric guarantee of the sweep: shaped ν-gaps, margins, the guaranteed ball."""

import math

import control
import pytest

from pm_muscle_control.core.robust import gapmetric
from pm_muscle_ident.reproduction import guarantee, sweep
from pm_muscle_sim.model import effects, paper


@pytest.mark.parametrize('first, second', [
    ((0.1464, 0.3376), (0.1691, 0.3641)), ((0.1464, 0.3376), (0.05, 1.2)),
    ((0.1464, 0.3376), (0.4, 0.05)), ((0.1, 0.0), (0.2, 0.5)),
    ((0.1464, 0.3376), (-0.1, 0.3)), ((0.1464, 0.3376), (0.1464, 0.3376))])
def test_shaped_first_order_nu_gap_is_the_general_algorithms(first, second):
    weight = control.tf([49.86], [1.0, 0.0])

    def shaped(model):
        return control.minreal(control.tf([model[0]], [1.0, model[1]]) * weight, verbose=False)
    general = gapmetric(shaped(first), shaped(second))[1]
    assert guarantee.shaped_first_order_nu_gap(first, second, 49.86) == pytest.approx(
        general, abs=1e-9)


def _paper_hinf_guarantee(conditions):
    """Return (conditions inside the guaranteed ball, the rest) for the paper's H∞ on G2."""
    nominal = control.tf([paper.TABLE_1[4.0, 4.5][0]], [1.0, paper.TABLE_1[4.0, 4.5][1]])
    controller = control.tf(*paper.HINF_CONTROLLER)
    weight = control.tf(*paper.W1)
    margin = guarantee.controller_margin(nominal, controller, +1)
    shaped_plant = control.minreal(nominal * weight, verbose=False)
    inner = control.minreal(controller / weight, verbose=False)
    shaped_margin = guarantee.controller_margin(shaped_plant, inner, +1)
    assert shaped_margin == pytest.approx(paper.B_MAX, abs=2e-3)   # the paper's 0.4112
    models = [[sweep.local_model(load, bar)] for load, bar in conditions]
    _, _, inside = guarantee.guarantee(models, nominal, {'hinf': margin}, paper.W1,
                                       {'hinf': shaped_margin})
    promised = [c for c, yes in zip(conditions, inside['hinf'][:, 0]) if yes]
    return promised, [c for c in conditions if c not in promised]


def test_every_point_inside_the_guaranteed_ball_is_stable_where_the_rig_was_calibrated():
    # The paper's H∞ law on the paper's nominal plant G2: the local models of the realistic
    # rig, their ν-gaps against b(G0, K) (unweighted and on the shaped plants), and the loop
    # run wherever the theorem promises stability, at the paper's loads and pressures.
    conditions = [(2.0, 4.5), (4.0, 5.0), (8.0, 5.5), (4.0, 3.0), (2.0, 3.0), (8.0, 3.0),
                  (30.0, 2.0)]
    promised, refused = _paper_hinf_guarantee(conditions)
    assert len(promised) >= 5 and (30.0, 2.0) in refused     # the test is not vacuous
    for load, bar in promised:
        point = sweep.run_point('hinf', load, bar, sweep.SweepTest(samples=4000))
        assert point.status == sweep.STABLE, (load, bar)


def test_friction_breaks_the_linear_guarantee_at_heavy_load_and_high_pressure():
    # At 15 kg and 6.5 bar the local model lies inside the ball and the linear loop (the ideal
    # model) is stable, but the rig's friction, growing with the pressure, drives a stick-slip
    # limit cycle above the criterion's 1.5 mm: what the report's black cells show.
    promised, _ = _paper_hinf_guarantee([(15.0, 6.5)])
    assert promised == [(15.0, 6.5)]
    test = sweep.SweepTest(samples=4000)
    rig = sweep.run_point('hinf', 15.0, 6.5, test)
    ideal = sweep.run_point('hinf', 15.0, 6.5, test, effects.IDEAL)
    assert rig.status == sweep.UNSTABLE and rig.hunting >= sweep.OSCILLATION_LIMIT_M
    assert ideal.status == sweep.STABLE and ideal.hunting < 0.5 * rig.hunting


def test_the_guarantee_is_strict_at_its_edge_and_an_unfitted_point_is_never_inside():
    nominal = control.tf([paper.TABLE_1[4.0, 4.5][0]], [1.0, paper.TABLE_1[4.0, 4.5][1]])
    models = [[paper.TABLE_1[2.0, 5.5], None]]
    gaps = guarantee.nu_gaps(models, nominal)
    assert gaps[0, 1] == 1.0                     # nothing fitted there: the largest ν-gap
    edge = float(gaps[0, 0])
    _, _, at = guarantee.guarantee(models, nominal, {'law': edge})
    _, _, beyond = guarantee.guarantee(models, nominal, {'law': math.nextafter(edge, 2.0)})
    assert not at['law'][0, 0] and beyond['law'][0, 0]      # δν < b, strictly
    _, _, everything = guarantee.guarantee(models, nominal, {'law': 0.999999})
    assert not everything['law'][0, 1]
    # The same on the shaped plants, the second condition: strict at its own edge.
    shaped = guarantee.nu_gaps(models, nominal, paper.W1)
    shaped_edge = float(shaped[0, 0])
    for margin, inside in ((shaped_edge, False), (math.nextafter(shaped_edge, 2.0), True)):
        _, _, by_shape = guarantee.guarantee(models, nominal, {'law': 0.0}, paper.W1,
                                             {'law': margin})
        assert by_shape['law'][0, 0] == inside and not by_shape['law'][0, 1]

"""The report's verdicts at their edges (pm_muscle_ident.reproduction.paper_sections)."""

import numpy as np
import pytest

from pm_muscle_control.core.robust import nominal_of
from pm_muscle_ident.reproduction.documents import RmsTable, RunRms
from pm_muscle_ident.reproduction.paper_sections import hinf_vs_pid_tally
from pm_muscle_ident.reproduction.pipeline import inside_ball


def rms(hinf, designed, pid):
    """Return collect_rms's table for one case and one run: (whole, settled) per law."""
    return RmsTable({'case': {law: {'run': RunRms(*values)} for law, values in
                              (('hinf', hinf), ('designed', designed), ('pid', pid))}})


@pytest.mark.parametrize('hinf, designed, pid, wins', [
    ((1.0, 0.5), (1.0, 0.5), (1.0, 0.5), 0),            # equal: no law beat the PID
    ((0.999, 0.5), (1.0, 0.499), (1.0, 0.5), 2),        # one unit below: a win each
    ((1.001, 0.501), (1.0, 0.5), (1.0, 0.5), 0),        # one unit above: none
    ((0.4, 2.0), (0.4, 2.0), (1.0, 0.5), 2),            # whole beats, settled does not
    ((2.0, 0.4), (2.0, 0.4), (1.0, 0.5), 2),            # settled beats, whole does not
])
def test_an_h_infinity_law_wins_only_strictly_below_the_pid(hinf, designed, pid, wins):
    assert hinf_vs_pid_tally(rms(hinf, designed, pid)) == (wins, 4)


def test_the_whole_run_is_compared_with_the_whole_run():
    # An H∞ whole run below the PID's settled RMS but above its whole: swapping the two
    # comparisons would count wins.
    assert hinf_vs_pid_tally(rms((0.8, 0.3), (0.8, 0.3), (0.7, 0.9))) == (2, 4)
    assert hinf_vs_pid_tally(rms((0.8, 0.95), (0.8, 0.95), (0.7, 0.9))) == (0, 4)


@pytest.mark.parametrize('gap, margin, inside', [
    (0.3, 0.1, False),              # on the boundary 1/γ = 0.3: not covered
    (0.3 - 1e-9, 0.1, True),        # one unit inside
    (0.3 + 1e-9, 0.1, False),       # one unit outside
    (0.1, 0.0, False),              # a loop on its stability boundary
    (0.1, 1e-9, True),
])
def test_a_plant_is_inside_the_ball_only_strictly(gap, margin, inside):
    assert inside_ball(gap, 0.3, margin) is inside


@pytest.mark.parametrize('second_row, nominal', [
    ((0.02, 0.0, 0.03), 0),         # equal worst gaps: the first of them (Table 2's order)
    ((0.02, 0.0, 0.03 - 1e-9), 1),  # one unit below: the second
    ((0.02, 0.0, 0.03 + 1e-9), 0),  # one unit above: the first
])
def test_the_nominal_is_the_smallest_largest_gap_at_its_edges(second_row, nominal):
    distances = np.array([(0.0, 0.02, 0.03), second_row, (0.03, 0.04, 0.0)])
    index, worst = nominal_of(distances)
    assert index == nominal and worst == max(distances[nominal])

"""The report's verdicts at their edges (pm_muscle_ident.reproduction.paper_sections)."""

import pytest

from pm_muscle_ident.reproduction.paper_sections import hinf_vs_pid_tally


def rms(hinf, designed, pid):
    """Return collect_rms's shape for one case and one run: (whole, settled) per law."""
    return {'case': {'hinf': {'run': hinf}, 'designed': {'run': designed},
                     'pid': {'run': pid}}}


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

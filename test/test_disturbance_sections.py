"""Case 4's report section: computed from the bags, and the study's file read back."""

import math

import control
import numpy as np
import pytest

from helpers import disturbed_bag
from pm_muscle_control.core.closed_loop import DisturbanceResponse
from pm_muscle_control.core.robust import loopsens
from pm_muscle_ident.files.case_file import load_case
from pm_muscle_ident.files.records import closed_loop_data
from pm_muscle_ident.reproduction import disturbance_sections
from pm_muscle_ident.reproduction.disturbance_sections import DisturbanceStudy, SensitivityPeaks

SAMPLES = 600

LAWS = ('hinf', 'pid')


def study_for(case):
    response = DisturbanceResponse('force 20 N', 2.0, 1e-3, 0.5, 1e-4, 2.0)
    return DisturbanceStudy(case.name, {(law, run.label): (response, response)
                                        for law in LAWS for run in case.runs},
                            (SensitivityPeaks('hinf', 'G1', 1.4, 1.3),
                             SensitivityPeaks('pid', 'G1', math.inf, math.inf)))


def section(tmp_path, bump_m, name):
    case = load_case('case4').shortened(SAMPLES, 1)
    data = {(law, case.runs[0].label): closed_loop_data(
        disturbed_bag(tmp_path / f'{name}_{law}', bump_m, SAMPLES), SAMPLES) for law in LAWS}
    return data, disturbance_sections.disturbance_section(case, LAWS, data, study_for(case))


def test_the_table_is_the_bags_and_changes_with_them(tmp_path):
    data, lines = section(tmp_path, 0.002, 'small')
    record = data[('hinf', load_case('case4').runs[0].label)]
    assert [c.period for c in record.changes] == [200, 400]
    assert [c.label for c in record.changes] == ['force 20 N', 'load 6 kg']
    force, load = record.responses()
    assert force.peak_deviation == pytest.approx(0.002)
    assert force.recovery_s == pytest.approx(0.51)      # back at period 251, 0.51 s after t_200
    assert force.iae == pytest.approx(50 * 0.002 * 0.01)
    assert load.peak_deviation == pytest.approx(0.001)
    text = '\n'.join(lines)
    assert "| force 20 N | H∞, paper's | 2.00 (2.00–2.00) | 0.51 (0.51–0.51) |" in text
    _, bigger = section(tmp_path, 0.004, 'big')
    assert "| force 20 N | H∞, paper's | 4.00 (4.00–4.00) | 0.51 (0.51–0.51) |" in \
        '\n'.join(bigger)
    assert '| G1 | 1.40 | 1.30 | inf | inf |' in text


def test_the_study_file_reads_back_what_it_wrote():
    case = load_case('case4').shortened(SAMPLES, 2)
    study = study_for(case)
    document = study.to_document()
    assert DisturbanceStudy.from_document(document) == study
    nan = DisturbanceResponse('load 6 kg', 4.0, 1e-3, math.nan, 1e-4, 2.0)
    back = DisturbanceStudy.from_document(
        DisturbanceStudy(case.name, {('pid', 'x'): (nan,)}, ()).to_document())
    assert math.isnan(back.ideal[('pid', 'x')][0].recovery_s)


def test_the_ideal_core_job_measures_the_scheduled_changes():
    case = load_case('case4').shortened(SAMPLES, 1)
    law, label, responses = disturbance_sections.ideal_responses_job(
        disturbance_sections.IdealRunJob(case, case.runs[0], 'pid', 'pid'))
    assert (law, label) == ('pid', case.runs[0].label)
    assert [r.label for r in responses] == ['force 20 N', 'force released', 'load 4 kg']
    assert [r.at_s for r in responses] == [2.0, 3.0, 4.0]


def test_loopsens_is_the_textbook_loop_and_says_when_it_is_unstable():
    plant = control.tf([1.0], [1.0, 1.0])
    sensitivities = loopsens(plant, control.tf([2.0], [1.0]))
    # S = (s + 1)/(s + 3), T = 2/(s + 3): Ms = 1 (at high frequency), Mt = 2/3 (at 0).
    assert sensitivities.stable
    assert sensitivities.peak_sensitivity == pytest.approx(1.0)
    assert sensitivities.peak_complementary == pytest.approx(2.0 / 3.0)
    omega = np.array([0.3, 3.0])
    s = 1j * omega
    response = sensitivities.sensitivity(s)
    assert np.allclose(np.ravel(response), (s + 1) / (s + 3))
    unstable = loopsens(plant, control.tf([2.0], [1.0]), sign=+1)    # 1 − P·C: a pole at +1
    assert not unstable.stable and unstable.peak_sensitivity == math.inf
    with pytest.raises(ValueError, match='sign'):
        loopsens(plant, plant, sign=0)

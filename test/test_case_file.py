"""Case files: the built-in cases are the paper's, bad files are refused with the reason."""

import pytest

from pm_muscle_ident.files.case_file import CaseError, load_case


def test_builtin_cases_are_the_papers():
    case1, case2, case3 = (load_case(name) for name in ('case1', 'case2', 'case3'))
    assert case1.samples == 1200 and case2.samples == case3.samples == 12000
    assert [r.reference.amplitude_m for r in case1.runs] == [0.010, 0.020, 0.030]
    assert {(r.load_kg, r.supply_pressure_bar) for r in case1.runs} == {(4.0, 5.0)}
    assert [r.load_kg for r in case2.runs] == [2.0, 4.0, 8.0]
    assert [r.supply_pressure_bar for r in case3.runs] == [3.0, 4.5, 5.5]
    assert [r.paper_rms_mm['hinf'] for r in case3.runs] == [0.20, 0.18, 0.17]
    assert case2.runs[0].controller_parameters() == {
        'reference.mode': 'square', 'reference.offset_m': 0.02,
        'reference.amplitude_m': 0.005, 'reference.period_s': 20.0, 'reference.start_s': 0.0}


def write_case(tmp_path, text):
    path = tmp_path / 'case.yaml'
    path.write_text(text)
    return path


GOOD = """format: pm_muscle_case/1
name: mine
title: mine
samples: 500
sample_time_s: 0.01
settle_s: 1.0
runs:
  - label: a
    load_kg: 4.0
    supply_pressure_bar: 5.0
    reference: {mode: step, offset_m: 0.0, amplitude_m: 0.01, period_s: 1.0, start_s: 0.0}
"""


@pytest.mark.parametrize('change, message', [
    (('pm_muscle_case/1', 'pm_muscle_case/9'), 'format must be'),
    (('samples: 500', 'samples: 5.5'), 'samples must be an integer'),
    (('load_kg: 4.0', 'load_kg: 90.0'), 'load_kg must be a number in'),
    (('mode: step', 'mode: ramp'), 'reference.mode must be one of'),
    (('period_s: 1.0', 'period_s: 0.0'), 'period_s must be positive'),
    ((', start_s: 0.0', ''), 'must have exactly the keys'),
    (('settle_s: 1.0\n', ''), "missing field 'settle_s'"),
    (('runs:', 'runs: []\nunused:'), 'runs must be a non-empty list'),
    (('amplitude_m: 0.01', 'amplitude_m: 5.0'), 'outside the controller range'),
    (('settle_s: 1.0\nruns:', 'settle_s: 1.0\nruns:\n  - ' + GOOD.split('  - ')[1].strip()
      + '\n'), 'run labels must be unique'),
    # Names from the file's content end up in paths: none may leave the output folder.
    (('name: mine', 'name: ../../escname'), "name: '../../escname' cannot name a file"),
    (('name: mine', 'name: /elsewhere/x'), "name: '/elsewhere/x' cannot name a file"),
    (('name: mine', 'name: ..'), 'cannot name a file'),
    (('name: mine', 'name: .hidden'), 'cannot name a file'),
    (('name: mine', 'name: ..'), 'cannot name a file'),
    (('label: a', 'label: "///"'), 'one has no letter or digit'),
    (('label: a', 'label: "..."'), 'one has no letter or digit'),      # not the bag pid_ppp
    # Disturbances: a typo, a time outside the run, a value out of range, one line each.
    (('load_kg: 4.0', 'load_kg: 4.0\n    disturbance: []'), r'runs\[0\]: unknown key'),
    (('load_kg: 4.0', 'load_kg: 4.0\n    disturbances: {at_s: 1}'), 'must be a list'),
    (('load_kg: 4.0', 'load_kg: 4.0\n    disturbances: [{at_s: 6.0, force_n: 20}]'),
     r'disturbances\[0\] \(force 20 N at 6 s\): at_s must be inside the run'),
    (('load_kg: 4.0', 'load_kg: 4.0\n    disturbances: [{at_s: 2, force_n: 20, '
      'duration_s: 3}]'), 'the pulse must end before the run does'),
    (('load_kg: 4.0', 'load_kg: 4.0\n    disturbances: [{at_s: 2, force_n: .nan}]'),
     r'disturbances\[0\]\.force_n must be a number'),
    (('load_kg: 4.0', 'load_kg: 4.0\n    disturbances: [{at_s: 2, force_n: 900}]'),
     r'force_n must be a number in \[-500, 500\]'),
    (('load_kg: 4.0', 'load_kg: 4.0\n    disturbances: [{at_s: 2, load_kg: 0}]'),
     'load_kg must be a number in'),
    (('load_kg: 4.0', 'load_kg: 4.0\n    disturbances: [{at_s: 3, load_kg: 6}, '
      '{at_s: 2, force_n: 5}]'), 'in time order'),
    (('load_kg: 4.0', 'load_kg: 4.0\n    disturbances: [{at_s: 2, forces_n: 5}]'),
     'unknown key'),
])
def test_bad_case_files_are_refused_with_the_reason(tmp_path, change, message):
    assert load_case(str(write_case(tmp_path, GOOD))).runs[0].label == 'a'
    with pytest.raises(CaseError, match=message):
        load_case(str(write_case(tmp_path, GOOD.replace(*change))))


def test_yaml_numbers_in_any_notation(tmp_path):
    case = load_case(str(write_case(tmp_path, GOOD.replace('load_kg: 4.0', 'load_kg: 4e0')
                                    .replace('amplitude_m: 0.01', 'amplitude_m: 1e-2'))))
    assert case.runs[0].load_kg == 4.0 and case.runs[0].reference.amplitude_m == 0.01


def test_missing_and_invalid_case_files(tmp_path):
    with pytest.raises(CaseError, match='no such case file'):
        load_case(str(tmp_path / 'none.yaml'))
    with pytest.raises(CaseError, match='not valid YAML'):
        load_case(str(write_case(tmp_path, 'a: [')))


def test_run_labels_that_name_the_same_bag_are_refused(tmp_path):
    # '4.5 bar' and '4p5 bar' are distinct labels but the same bag name, 4p5bar.
    twice = GOOD.replace('settle_s: 1.0\nruns:', 'settle_s: 1.0\nruns:\n  - '
                         + GOOD.split('  - ')[1].strip().replace('label: a', 'label: 4p5 bar')
                         + '\n').replace('label: a', 'label: 4.5 bar')
    with pytest.raises(CaseError, match="'4.5 bar' repeated|'4p5 bar' repeated"):
        load_case(str(write_case(tmp_path, twice)))
    assert load_case('case3').runs[1].label == '4.5 bar'       # a dot is fine on its own


def test_disturbances_are_read_and_keep_their_place_in_a_shorter_run(tmp_path):
    text = GOOD.replace('load_kg: 4.0', 'load_kg: 4.0\n    disturbances: [{at_s: 2.0, '
                        'force_n: 20, duration_s: 1.0}, {at_s: 4.0, load_kg: 6}]')
    case = load_case(str(write_case(tmp_path, text)))
    first, second = case.runs[0].disturbances
    assert (first.at_s, first.force_n, first.duration_s, first.load_kg) == (2.0, 20.0, 1.0, None)
    assert (second.at_s, second.load_kg) == (4.0, 6.0)
    half = case.shortened(250)
    assert [d.at_s for d in half.runs[0].disturbances] == [1.0, 2.0]
    assert half.runs[0].disturbances[0].duration_s == 0.5


def test_case4_holds_20_mm_at_the_nine_conditions_against_a_force_and_a_load():
    case = load_case('case4')
    assert len(case.runs) == 9 and case.duration_s == pytest.approx(60.0)
    for run in case.runs:
        assert run.reference.offset_m + run.reference.amplitude_m == 0.02
        force, load = run.disturbances
        assert (force.force_n, force.duration_s) == (20.0, 10.0)
        assert load.load_kg == pytest.approx(run.load_kg + 2.0)

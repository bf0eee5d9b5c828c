"""Controller files: the round trip, and bad files refused with the reason."""


import control
import numpy as np
import pytest

from pm_muscle_control.core.laws import paper_hinf_controller
from pm_muscle_control.files.controller_file import (ControllerFileError, load_controller_file,
                                                     save_controller_file)


def test_controller_file_round_trip(tmp_path):
    path = tmp_path / 'k.yaml'
    # Positive-feedback K in V/cm, as ncfsyn and the paper give it.
    save_controller_file(path, -paper_hinf_controller() * 0.01, 'eq14', feedback='positive',
                         input_unit='cm', margins={'b_max': 0.4112})
    controller, document = load_controller_file(path)
    assert document['margins'] == {'b_max': 0.4112}
    w = np.logspace(-1, 2, 10)
    assert np.allclose(control.frequency_response(controller, w).complex,
                       control.frequency_response(paper_hinf_controller(), w).complex)


@pytest.mark.parametrize('text, message', [
    ('format: other/1', 'format'),
    (': :', 'YAML'),
    ('- 1', 'mapping'),
    ('format: pm_muscle_controller/1\nfeedback: negative', 'missing'),
    ('format: pm_muscle_controller/1\nfeedback: sideways\ninput_unit: m\noutput_unit: V\n'
     'sample_time_s: 0\nnumerator: [1]\ndenominator: [1, 1]', 'feedback'),
    ('format: pm_muscle_controller/1\nfeedback: negative\ninput_unit: m\noutput_unit: V\n'
     'sample_time_s: 0\nnumerator: [1, 2, 3]\ndenominator: [1, 1]', 'not proper'),
    ('format: pm_muscle_controller/1\nfeedback: negative\ninput_unit: m\noutput_unit: V\n'
     'sample_time_s: 0\nnumerator: [.nan]\ndenominator: [1, 1]', 'finite'),
])
def test_bad_controller_files_name_the_problem(tmp_path, text, message):
    path = tmp_path / 'bad.yaml'
    path.write_text(text)
    with pytest.raises(ControllerFileError, match=message):
        load_controller_file(path)
    with pytest.raises(ControllerFileError, match='cannot read'):
        load_controller_file(tmp_path / 'missing.yaml')


def test_a_coefficient_left_at_round_off_is_written_as_zero_and_warns_of_nothing(tmp_path):
    # The report's reduced controller: an integrator whose s^0 coefficient came out 3.6e-15.
    from pm_muscle_control.files.controller_file import controller_warnings, read_controller_file
    path = tmp_path / 'k.yaml'
    reduced = control.tf([0.0767, -110.58, -136.70], [1.0, 6.086, 3.552713678800501e-15])
    save_controller_file(path, reduced, 'reduced')
    controller, document = read_controller_file(str(path))
    assert document['denominator'] == [1.0, 6.086, 0.0]
    assert document['numerator'] == [0.0767, -110.58, -136.70]
    assert controller_warnings(controller) == []
    # A small coefficient that is not round-off stays.
    save_controller_file(tmp_path / 'small.yaml', control.tf([1.0], [1.0, 6.0, 1e-9]), 'small')
    assert read_controller_file(str(tmp_path / 'small.yaml'))[1]['denominator'][2] == 1e-9

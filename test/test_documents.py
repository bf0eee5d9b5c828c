"""The stages' typed documents against the committed report's files, byte for byte."""

import math
import pathlib

import pytest
import yaml

from pm_muscle_ident.reproduction import documents
from pm_muscle_ident.reproduction.documents import (CoreReplays, DesignSummary, GapTable,
                                                    PlantCheck, RmsTable, RunRms,
                                                    SpectralChecks, SpectralSummary,
                                                    StageTime, StageTimes, WeightStudy)

REPORT = pathlib.Path(__file__).resolve().parent.parent / 'docs' / 'report'


@pytest.mark.parametrize('name, kind', [
    ('gaps.yaml', GapTable), ('design.yaml', DesignSummary), ('spectral.yaml', SpectralChecks),
    ('closed_loop_spectral.yaml', SpectralChecks), ('ideal.yaml', CoreReplays),
    ('weights.yaml', WeightStudy), ('rms.yaml', RmsTable), ('state.yaml', StageTimes)])
def test_each_committed_file_loads_and_is_written_again_byte_for_byte(name, kind):
    # The YAML's shape stays: what a stage writes from a document is the file it read.
    path = REPORT / name
    assert kind.load(path).yaml_text() == path.read_text()


def test_the_documents_hold_what_the_sections_read():
    gaps = GapTable.load(REPORT / 'gaps.yaml')
    assert gaps.names[gaps.nominal_index] == gaps.nominal and len(gaps.gap) == len(gaps.names)
    design = DesignSummary.load(REPORT / 'design.yaml')
    assert design.reduced_order == len(design.reduced_denominator) - 1
    assert {check.name for check in design.checks} == set(gaps.names)
    weights = WeightStudy.load(REPORT / 'weights.yaml')
    rms = RmsTable.load(REPORT / 'rms.yaml')
    assert set(weights.rms.runs) == set(rms.runs)
    case, law, label, first = next(iter(rms))
    assert rms.of(case, law, label) == first and isinstance(first, RunRms)
    assert first.settled_mm <= first.whole_mm


def test_a_design_file_from_before_the_regions_loads():
    # design.yaml written before the 99 % regions had no worst_* keys.
    check = PlantCheck.from_document({'name': 'G1', 'gap': 0.1, 'shaped_gap': 0.2,
                                      'margin': 0.3, 'inside': True})
    assert math.isnan(check.worst_shaped_gap) and check.worst_inside is None


def test_a_fit_without_a_model_and_one_without_an_estimate_keep_their_reasons():
    failed = SpectralSummary(None, None, reason='no model', fit_error='too short')
    assert failed.to_document() == {'crossover_rad_s': None, 'checked_rad_s': None,
                                    'reason': 'no model', 'fit_error': 'too short'}
    assert SpectralSummary.from_document(failed.to_document()) == failed


def test_a_state_file_keeps_unfinished_stages_and_reads_an_empty_file():
    state = StageTimes('pm_muscle_reproduce/1', 'quick',
                       {'fits': StageTime(1.5, False), 'gaps': StageTime(0.2, True, 'then')})
    again = StageTimes.from_document(yaml.safe_load(state.yaml_text()))
    assert again == state
    assert 'finished' not in again.to_document()['stages']['fits']
    assert StageTimes.from_document(None) == StageTimes(None, None)


def test_every_document_class_has_both_directions():
    for value in vars(documents).values():
        if isinstance(value, type) and issubclass(value, documents.YamlDocument) \
                and value is not documents.YamlDocument:
            assert 'to_document' in vars(value) and 'from_document' in vars(value), value

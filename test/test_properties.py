"""Property-based tests of every parser of outside input (hypothesis).

The case, models, controller and simulator parameters files (mutated valid files and random
YAML trees), the bag reader (random stamps, gaps, duplicates, second sources and cuts, as
MCAP and sqlite3), the parameter callbacks of the three nodes (random values and types) and
the ``pm-muscle`` arguments.  The property of each: a valid result, or one line naming the
problem (exit status 2 on the command line); never a traceback, and never a silently
different answer: the fit of a mutated bag is refused or agrees with the clean bag's within
its σ.

The examples are seeded (the same every run, a fixed budget each) and the database of the
examples that once failed, ``test/hypothesis-examples``, is replayed first; the failures a
search found are also explicit ``@example``s.
"""

import contextlib
import io
import math
import os

from hypothesis import example, given, HealthCheck, seed, settings, strategies as st
from hypothesis.database import DirectoryBasedExampleDatabase, ReadOnlyDatabase
import numpy as np
import pytest
import yaml

from helpers import float64, joint_state, lab_bag, PERIOD_NS, REPO, write_bag
from pm_muscle_control.files.controller_file import ControllerFileError, read_controller_file
from pm_muscle_ident.files.bags import BagError
from pm_muscle_ident.files.case_file import CaseError, load_case
from pm_muscle_ident.files.models_file import load_models_file, ModelsFileError
from pm_muscle_ident.files.records import identification_data
from pm_muscle_ident.files.twin_file import read_rig, TwinFileError
from pm_muscle_ident.reproduction.fitting import fit_bags
from pm_muscle_ident.tool import cli
from pm_muscle_sim.model import disturbances

EXAMPLES = REPO / 'test' / 'hypothesis-examples'
"""The examples that once failed, replayed first by every run (read-only in the suite)."""
DISCOVERY = os.environ.get('PM_MUSCLE_EXAMPLES')
"""A larger budget to search with (``PM_MUSCLE_EXAMPLES=600``): its failures are saved."""
SEED = int(os.environ.get('PM_MUSCLE_SEED', '20261220'))
"""The seed of the examples generated: the same every run unless it is changed."""


class _KeepingDatabase(DirectoryBasedExampleDatabase):
    """The examples database of a search: it adds what fails and forgets nothing.

    Hypothesis deletes the examples that pass again, which would empty the committed set.
    """

    def delete(self, key, value):
        """Keep the example."""

    def move(self, src, dest, value):
        """Keep the example where it is, and save it where it goes."""
        self.save(dest, value)


FILES = settings(max_examples=int(DISCOVERY or 60), deadline=None,
                 database=(_KeepingDatabase(EXAMPLES) if DISCOVERY
                           else ReadOnlyDatabase(DirectoryBasedExampleDatabase(EXAMPLES))),
                 suppress_health_check=[HealthCheck.function_scoped_fixture,
                                        HealthCheck.too_slow])
SLOW = settings(FILES, max_examples=max(25, FILES.max_examples // 3))

SCALARS = st.one_of(st.none(), st.booleans(), st.integers(-10 ** 20, 10 ** 20),
                    st.floats(allow_nan=True, allow_infinity=True),
                    st.text(max_size=12), st.sampled_from(['1e-3', '0x10', '.inf', '~', '']))
TREES = st.recursive(SCALARS, lambda children: st.one_of(
    st.lists(children, max_size=4), st.dictionaries(st.text(max_size=8), children,
                                                    max_size=4)), max_leaves=12)


def _paths(tree, prefix=()):
    """Yield the paths of every node of a YAML tree (keys and indexes)."""
    yield prefix
    if isinstance(tree, dict):
        for key, value in tree.items():
            yield from _paths(value, prefix + (key,))
    elif isinstance(tree, list):
        for index, value in enumerate(tree):
            yield from _paths(value, prefix + (index,))


def _mutated(document, data):
    """Return ``document`` with one node replaced by a random tree, or deleted."""
    document = yaml.safe_load(yaml.safe_dump(document))
    paths = [path for path in _paths(document) if path]
    path = data.draw(st.sampled_from(paths))
    parent = document
    for key in path[:-1]:
        parent = parent[key]
    if data.draw(st.booleans()) and isinstance(parent, dict):
        del parent[path[-1]]
    else:
        parent[path[-1]] = data.draw(TREES)
    return document


def _one_line(error):
    text = str(error)
    assert text and '\n' not in text and 'Traceback' not in text, text
    return text


def _parses_or_refuses(load, error_type, path, text):
    path.write_text(text)
    try:
        load(str(path))
    except error_type as error:
        _one_line(error)


CASE = yaml.safe_load((REPO / 'pm_muscle_ident/files/cases/case2_square.yaml').read_text())
DISTURBED = yaml.safe_load(
    (REPO / 'pm_muscle_ident/files/cases/case4_disturbance.yaml').read_text())
MODELS = yaml.safe_load((REPO / 'config/paper_table1_models.yaml').read_text())
CONTROLLER = yaml.safe_load((REPO / 'docs/report/controller_designed.yaml').read_text())
RIG = yaml.safe_load((REPO / 'config/simulator.yaml').read_text())


@FILES
@seed(SEED)      # below the settings, which keep the database
@given(data=st.data())
def test_a_mutated_case_file_is_a_case_or_one_line(tmp_path, data):
    _parses_or_refuses(load_case, CaseError, tmp_path / 'case.yaml',
                       yaml.safe_dump(_mutated(CASE, data)))


@FILES
@seed(SEED)      # below the settings, which keep the database
@given(data=st.data())
def test_a_mutated_disturbance_case_is_a_schedule_inside_its_runs_or_one_line(tmp_path, data):
    path = tmp_path / 'case.yaml'
    path.write_text(yaml.safe_dump(_mutated(DISTURBED, data)))
    try:
        case = load_case(str(path))
    except CaseError as error:
        _one_line(error)
        return
    # What loads is a schedule the runs can carry out: every change inside the run, after
    # its first period, in order, one per period.
    for run in case.runs:
        periods = [c.period for c in disturbances.changes(run.disturbances,
                                                          case.sample_time_s)]
        assert periods == sorted(periods) and len(set(periods)) == len(periods)
        assert all(1 <= period < case.samples for period in periods)


@FILES
@seed(SEED)      # below the settings, which keep the database
@given(data=st.data())
@example(data=None)
def test_a_mutated_models_file_is_models_or_one_line(tmp_path, data):
    document = MODELS if data is None else _mutated(MODELS, data)
    _parses_or_refuses(load_models_file, ModelsFileError, tmp_path / 'models.yaml',
                       yaml.safe_dump(document))


@FILES
@seed(SEED)      # below the settings, which keep the database
@given(data=st.data())
def test_a_mutated_controller_file_is_a_controller_or_one_line(tmp_path, data):
    _parses_or_refuses(read_controller_file, ControllerFileError, tmp_path / 'k.yaml',
                       yaml.safe_dump(_mutated(CONTROLLER, data)))


@FILES
@seed(SEED)      # below the settings, which keep the database
@given(data=st.data())
@example(data=None)
def test_a_mutated_simulator_parameters_file_is_a_rig_or_one_line(tmp_path, data):
    # what ``pm-muscle design --verify-on`` and ``twin --base`` read
    document = RIG if data is None else _mutated(RIG, data)
    _parses_or_refuses(read_rig, TwinFileError, tmp_path / 'rig.yaml', yaml.safe_dump(document))


@FILES
@seed(SEED)      # below the settings, which keep the database
@given(tree=TREES, text=st.text(max_size=200))
def test_any_yaml_tree_or_text_is_refused_in_one_line(tmp_path, tree, text):
    for content in (yaml.safe_dump(tree), text):
        for load, error_type in ((load_case, CaseError), (load_models_file, ModelsFileError),
                                 (read_controller_file, ControllerFileError),
                                 (read_rig, TwinFileError)):
            _parses_or_refuses(load, error_type, tmp_path / 'file.yaml', content)


# Bags ------------------------------------------------------------------------------------

@pytest.fixture(scope='module')
def clean_fit(tmp_path_factory, lab_record):
    """Return (u, y, the clean bag's (b, a), their σ) on the first 4000 samples."""
    u, y, _ = lab_record
    u, y = u[:4000], y[:4000]
    bag = lab_bag(tmp_path_factory.mktemp('clean') / 'bag', u, y)
    item = fit_bags([bag], load_kg=4.0, supply_bar=5.0)[0]
    return u, y, item.first_order, item.first_order_std


MUTATIONS = st.lists(st.one_of(
    st.tuples(st.just('gap'), st.integers(0, 3999), st.integers(1, 30)),
    st.tuples(st.just('duplicate'), st.integers(0, 3999), st.integers(1, 5)),
    st.tuples(st.just('step'), st.integers(1, 3999), st.integers(-2 * 10 ** 9, 2 * 10 ** 9)),
    st.tuples(st.just('jitter'), st.integers(0, 3999), st.integers(-8_000_000, 8_000_000)),
    st.tuples(st.just('source'), st.integers(0, 3999), st.integers(1, 4000)),
    st.tuples(st.just('swap'), st.integers(1, 3999), st.just(0))), min_size=1, max_size=3)


def _mutated_records(u, y, mutations):
    """Return the bag records of a lab's (u, y), mutated: what a rig's faults do to a bag."""
    start = 1_700_000_000 * 10 ** 9
    stamps = start + np.arange(u.size, dtype=np.int64) * PERIOD_NS
    keep = np.ones(u.size, dtype=bool)
    copies = np.ones(u.size, dtype=int)
    second = np.zeros(u.size, dtype=bool)
    order = np.arange(u.size)
    for kind, where, size in mutations:
        if kind == 'gap':
            keep[where:where + size] = False
        elif kind == 'duplicate':
            copies[where] += size
        elif kind == 'step':
            stamps[where:] += size
        elif kind == 'jitter':
            stamps[where] += size
        elif kind == 'source':
            second[where:where + size] = True
        else:
            order[where - 1], order[where] = order[where], order[where - 1]
    records = []
    for k in order:
        if keep[k]:
            for _ in range(copies[k]):
                records.append(('muscle_state', int(stamps[k]),
                                joint_state(int(stamps[k]), y[k], frame_id='daq')))
            if second[k]:
                records.append(('muscle_state', int(stamps[k]) - 1_000_000,
                                joint_state(int(stamps[k]) - 1_000_000, 0.0,
                                            frame_id='other')))
        records.append(('valve_voltage', int(stamps[k]) + 1_000_000, float64(u[k])))
    return records


@SLOW
@seed(SEED)      # below the settings, which keep the database
@given(mutations=MUTATIONS, storage=st.sampled_from(['mcap', 'sqlite3']),
       cut=st.one_of(st.none(), st.integers(1, 2000)))
# What searches found: 2.5 % of a second source (b 14 % off, exit 0); a sqlite3 file cut
# short (a row without its message: a TypeError; stamps of pages read as garbage: a 1 TiB
# allocation).
@example(mutations=[('source', 0, 101)], storage='mcap', cut=None)
@example(mutations=[('gap', 1, 1)], storage='sqlite3', cut=354)
@example(mutations=[('swap', 442, 0)], storage='sqlite3', cut=77)
def test_a_mutated_bag_is_refused_or_fits_as_the_clean_one(tmp_path, clean_fit, mutations,
                                                           storage, cut):
    u, y, clean, clean_std = clean_fit
    bag = tmp_path / f'bag{len(list(tmp_path.iterdir()))}'
    write_bag(bag, _mutated_records(u, y, mutations), storage=storage)
    if cut is not None:        # the end of the file lost (a disk that filled, a copy cut)
        (file,) = [path for path in bag.iterdir() if path.suffix in ('.mcap', '.db3')]
        data = file.read_bytes()
        file.write_bytes(data[:max(0, len(data) - cut)])
    try:
        item = fit_bags([bag], load_kg=4.0, supply_bar=5.0)[0]
    except (BagError, ValueError) as error:
        _one_line(error)
        return
    for value, reference, std in zip(item.first_order, clean, clean_std):
        assert abs(value - reference) <= 3.0 * std, (mutations, item.first_order, clean)


@SLOW
@seed(SEED)      # below the settings, which keep the database
@given(stamps=st.lists(st.integers(0, 10 ** 12), min_size=0, max_size=300),
       names=st.lists(st.sampled_from(['pm_muscle', 'knee', '']), min_size=1, max_size=3),
       frame=st.sampled_from(['', 'daq', 'other']))
def test_random_stamps_and_joints_are_a_record_or_one_line(tmp_path, stamps, names, frame):
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState
    records = []
    for k, stamp in enumerate(stamps):
        message = JointState(name=names, position=[0.001 * k] * len(names))
        message.header.frame_id = frame
        message.header.stamp.sec, message.header.stamp.nanosec = divmod(stamp, 10 ** 9)
        records.append(('muscle_state', stamp, serialize_message(message)))
        records.append(('valve_voltage', stamp + 1000, float64(k % 2 * 10.0)))
    bag = write_bag(tmp_path / f'b{len(list(tmp_path.iterdir()))}', records)
    try:
        data = identification_data(bag)
    except BagError as error:
        _one_line(error)
        return
    assert data.u.size == data.y.size and np.all(np.isfinite(data.y))


# Node parameters -------------------------------------------------------------------------

VALUES = st.one_of(st.booleans(), st.integers(-10 ** 12, 10 ** 12),
                   st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=10),
                   st.lists(st.floats(allow_nan=False, allow_infinity=False), max_size=3),
                   st.lists(st.integers(-5, 5), max_size=3),
                   st.lists(st.booleans(), max_size=2), st.lists(st.text(max_size=4),
                                                                 max_size=2))


@pytest.fixture(scope='module')
def nodes(tmp_path_factory):
    """Yield the three nodes in this process, on a domain of their own (not spun)."""
    from rclpy.parameter import Parameter

    from pm_muscle_control.ros.controller_node import ControllerNode
    from pm_muscle_ident.ros.recorder_node import RecorderNode
    from pm_muscle_ident.session.isolation import claim_domain_id
    from pm_muscle_ident.session.ros_session import RosSession
    from pm_muscle_sim.ros.simulator_node import SimulatorNode
    folder = tmp_path_factory.mktemp('nodes')
    with claim_domain_id() as claim, RosSession(folder, claim=claim) as session:
        yield [session.add_node(SimulatorNode),
               session.add_node(ControllerNode),
               session.add_node(RecorderNode, parameter_overrides=[
                   Parameter('output', value=str(folder / 'bag'))])]


@SLOW
@seed(SEED)      # below the settings, which keep the database
@given(data=st.data())
def test_random_parameter_values_are_taken_or_refused_with_a_reason(nodes, data):
    from rclpy.exceptions import ParameterException
    from rclpy.parameter import Parameter
    node = data.draw(st.sampled_from(nodes))
    names = sorted(node._parameters)
    changes = data.draw(st.lists(st.tuples(st.sampled_from(names), VALUES), min_size=1,
                                 max_size=3, unique_by=lambda change: change[0]))
    before = {name: node.get_parameter(name).value for name, _ in changes}
    try:
        parameters = [Parameter(name, value=value) for name, value in changes]
        results = node.set_parameters(parameters)
    except (ParameterException, TypeError, ValueError) as error:   # rclpy's own refusals
        _one_line(error)
        results = []
    for (name, value), result in zip(changes, results):
        now = node.get_parameter(name).value
        if result.successful:
            assert now == value or (isinstance(value, int) and now == float(value)) or \
                (isinstance(value, float) and math.isnan(value) and math.isnan(now)) or \
                isinstance(value, list), (name, value, now)
        else:
            assert result.reason and now == before[name], (name, value, result.reason)


# The command line ------------------------------------------------------------------------

WORDS = st.sampled_from(['--order', '--delay', '--structure', '--criterion', '--merge',
                         '--sample-time', '--joint', '--source', '--time', '--load-kg',
                         '--supply-bar', '--w1-num', '--w1-den', '--nominal', '--tol',
                         '--output', '--metric', 'auto', 'armax', 'bj', 'oe', 'x', '-1', '0',
                         '1', '3', '2.5', 'nan', '1e400', '--', '-h'])


@pytest.fixture(scope='module')
def inputs(tmp_path_factory, lab_record):
    """Return a bag and a models file for the command line to read."""
    folder = tmp_path_factory.mktemp('inputs')
    u, y, _ = lab_record
    return lab_bag(folder / 'bag', u[:3000], y[:3000]), REPO / 'config/paper_table1_models.yaml'


@SLOW
@seed(SEED)      # below the settings, which keep the database
@given(command=st.sampled_from(['fit', 'gap', 'design', 'recover']),
       words=st.lists(WORDS, max_size=6))
def test_random_arguments_are_a_result_or_one_line_and_exit_2(tmp_path, inputs, command,
                                                              words):
    bag, models = inputs
    target = {'fit': [str(bag)], 'gap': [str(models)], 'design': [str(models)],
              'recover': [str(tmp_path / 'none')]}[command]
    words = [str(tmp_path / f'out{len(list(tmp_path.iterdir()))}.yaml') if word == 'x'
             and previous == '--output' else word
             for previous, word in zip([''] + words, words)]
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = cli.main([command, *target, *words])
        except SystemExit as stopped:        # argparse's, and --help
            status = stopped.code
    lines = err.getvalue().strip().splitlines()
    assert status in (0, 1, 2), (words, status, lines)
    if status == 2:
        assert len(lines) == 1 and 'Traceback' not in lines[0], (words, lines)
    assert 'Traceback' not in err.getvalue()

"""Jobs side by side in spawned workers: results, errors, and an interruption passed on."""

import pathlib
import time

import pytest

from pm_muscle_ident.experiments.side_by_side import run_side_by_side

SLOW_S = 20.0


def _job(folder, name, seconds):
    """Mark the job's start, then its interruption or its end, in ``folder``."""
    folder = pathlib.Path(folder)
    (folder / f'{name}.started').touch()
    try:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            time.sleep(0.01)
    except KeyboardInterrupt:
        (folder / f'{name}.interrupted').touch()
        raise
    (folder / f'{name}.finished').touch()
    if name == 'failing':
        raise ValueError('the job failed')
    return name.upper()


@pytest.fixture
def side_by_side(monkeypatch):
    # On the user's ROS_DOMAIN_ID (the test run's) jobs would run one at a time.
    monkeypatch.delenv('ROS_DOMAIN_ID')


def test_every_result_comes_back_side_by_side(side_by_side, tmp_path):
    results = {}
    jobs = {name: (tmp_path, name, 0.0) for name in ('a', 'b', 'c')}
    run_side_by_side(_job, jobs, 2, lambda key, result: results.update({key: result}))
    assert results == {'a': 'A', 'b': 'B', 'c': 'C'}


def test_an_error_is_raised_and_stops_what_has_not_started(side_by_side, tmp_path):
    jobs = {'failing': (tmp_path, 'failing', 0.0)}
    jobs.update({f'later{i}': (tmp_path, f'later{i}', 0.5) for i in range(6)})
    with pytest.raises(ValueError, match='the job failed'):
        run_side_by_side(_job, jobs, 2)
    assert len(list(tmp_path.glob('later*.started'))) < 6


def test_an_interruption_stops_the_running_jobs_and_starts_no_other(side_by_side, tmp_path):
    # The caller is interrupted while two slow jobs run (the quick one's result comes back
    # first): each running job gets the interruption and unwinds, none runs to its end, and
    # the jobs still queued never start.
    jobs = {'quick': (tmp_path, 'quick', 0.0)}
    jobs.update({f'slow{i}': (tmp_path, f'slow{i}', SLOW_S) for i in range(4)})

    def finished(key, result):
        end = time.monotonic() + 30.0
        while len(list(tmp_path.glob('slow*.started'))) < 2 and time.monotonic() < end:
            time.sleep(0.01)
        raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        run_side_by_side(_job, jobs, 2, finished)
    started = {path.stem for path in tmp_path.glob('slow*.started')}
    assert len(started) == 2
    assert {path.stem for path in tmp_path.glob('slow*.interrupted')} == started
    assert not list(tmp_path.glob('slow*.finished'))

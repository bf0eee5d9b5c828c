"""The controller's real-time option: what the OS grants is what it reports, never an error."""

import json
import os
import subprocess
import sys

import pytest

from pm_muscle_control.ros.realtime import enable_realtime

PROBE = """
import json, os, threading
from pm_muscle_control.ros.realtime import enable_realtime
release, ids = threading.Event(), []
other = threading.Thread(target=lambda: (ids.append(threading.get_native_id()), release.wait()))
other.start()
while not ids:
    pass
status = enable_realtime(42)
other_policy = os.sched_getscheduler(ids[0]), os.sched_getparam(ids[0]).sched_priority
release.set()
other.join()
print(json.dumps({'priority': status.priority, 'locked': status.memory_locked,
                  'other': other_policy, 'others': status.other_threads,
                  'problems': list(status.problems), 'text': str(status),
                  'policy': os.sched_getscheduler(0), 'fifo': os.SCHED_FIFO,
                  'param': os.sched_getparam(0).sched_priority}))
"""


def test_the_status_is_what_the_os_granted():
    # In a process of its own: the test runner must not end up SCHED_FIFO.
    done = subprocess.run([sys.executable, '-c', PROBE], capture_output=True, text=True,
                          timeout=60, env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    granted = result['policy'] == result['fifo']
    assert (result['priority'] == 42) == granted
    if granted:
        assert result['param'] == 42 and 'SCHED_FIFO 42' in result['text']
        # The other thread (as the middleware's) one below, not left at normal priority.
        assert result['other'] == [result['fifo'], 41] and result['others'] >= 1
        assert 'other threads at 41' in result['text']
    else:
        assert any('SCHED_FIFO 42 not permitted' in p for p in result['problems'])
        assert 'normal scheduling' in result['text']
        assert result['others'] == 0 and result['other'][0] != result['fifo']
    assert result['locked'] == (not any('mlockall' in p for p in result['problems']))


@pytest.mark.parametrize('priority', [0, 1, 99, 5.0, True])
def test_a_priority_outside_1_to_98_is_refused(priority):
    with pytest.raises(ValueError, match=r'\[2, 98\]'):
        enable_realtime(priority)

"""The real-time option of a node: a SCHED_FIFO priority and locked memory, as control PCs run.

A control loop on a general-purpose kernel misses its period when the scheduler hands its core
to something else or when a page of its memory has to be faulted back in.  Where the OS
permits it (root, ``CAP_SYS_NICE`` and ``CAP_IPC_LOCK``, or ``rtprio`` and ``memlock`` limits
in ``/etc/security/limits.conf`` for the user, as on a PREEMPT_RT control PC) the calling
thread — the node's executor — is put in the ``SCHED_FIFO`` class and the process's memory is
locked (``mlockall``); the objects allocated so far are also moved out of reach of the cyclic
garbage collector (``gc.freeze``), which would otherwise walk them at unpredictable ticks.
Where it does not, nothing changes and the reason comes back, for the node to warn about.

The process's other threads — the middleware's, which receive the measurements and wake the
executor — get ``SCHED_FIFO`` one step below: left at normal priority, one preempted while it
holds a lock that the executor's wait needs stalls the loop behind whatever preempted it (a
priority inversion).  They exist once the node's context does, so the node calls this after
creating itself.
"""

import ctypes
import dataclasses
import gc
import os
import threading

_MCL_CURRENT, _MCL_FUTURE = 1, 2


@dataclasses.dataclass(frozen=True)
class RealtimeStatus:
    """What :func:`enable_realtime` obtained, and why not where it did not."""

    priority: int = 0           # the SCHED_FIFO priority, 0 if not obtained
    memory_locked: bool = False
    problems: tuple[str, ...] = ()
    other_threads: int = 0      # the process's other threads put at priority - 1

    def __str__(self):
        """Describe the status in one line, for a log or the diagnostics."""
        parts = [f'SCHED_FIFO {self.priority}' if self.priority else 'normal scheduling',
                 'memory locked' if self.memory_locked else 'memory not locked']
        if self.other_threads:
            parts.insert(1, f'{self.other_threads} other threads at {self.priority - 1}')
        return ', '.join(parts) + (f' ({"; ".join(self.problems)})' if self.problems else '')


def enable_realtime(priority: int) -> RealtimeStatus:
    """Give this thread SCHED_FIFO ``priority``, the others one less; lock the memory.

    Returns a :class:`RealtimeStatus`; never raises for what the OS refuses.
    """
    if isinstance(priority, bool) or not isinstance(priority, int) or not 2 <= priority <= 98:
        raise ValueError(f'the real-time priority must be an integer in [2, 98], got '
                         f'{priority!r}')
    problems = []
    obtained = 0
    others = 0
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
        obtained = priority
        others = _raise_other_threads(priority - 1)
    except (OSError, AttributeError) as error:
        problems.append(f'SCHED_FIFO {priority} not permitted: {_reason(error)} (needs '
                        'CAP_SYS_NICE or an rtprio limit)')
    locked = False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        locked = libc.mlockall(_MCL_CURRENT | _MCL_FUTURE) == 0
        if not locked:
            problems.append(f'mlockall failed: {os.strerror(ctypes.get_errno())} (needs '
                            'CAP_IPC_LOCK or a memlock limit)')
    except (OSError, AttributeError) as error:
        problems.append(f'mlockall unavailable: {error}')
    gc.freeze()
    return RealtimeStatus(obtained, locked, tuple(problems), others)


def _raise_other_threads(priority):
    own = threading.get_native_id()
    raised = 0
    for entry in os.listdir('/proc/self/task'):
        thread = int(entry)
        if thread == own:
            continue
        try:
            os.sched_setscheduler(thread, os.SCHED_FIFO, os.sched_param(priority))
            raised += 1
        except ProcessLookupError:          # it ended meanwhile
            pass
    return raised


def _reason(error):
    return os.strerror(error.errno) if getattr(error, 'errno', None) else str(error)

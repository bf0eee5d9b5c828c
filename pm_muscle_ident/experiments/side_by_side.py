"""Runs through the nodes side by side: each in a spawned process, on a domain of its own."""

import concurrent.futures
import multiprocessing
import os
import signal
from typing import Any, Callable, Mapping, Optional, Sequence

from pm_muscle_ident.session.isolation import side_by_side

# A worker's state, for its SIGINT handler: whether a job is running, whether it was told to
# stop (after which it starts no other).
_running = False
_interrupted = False


def run_side_by_side(function: Callable[..., Any], jobs: Mapping[Any, Sequence[Any]],
                     workers: Optional[int] = None,
                     finished: Optional[Callable[[Any, Any], None]] = None) -> None:
    """Call ``function(*arguments)`` for each of ``jobs`` ({key: arguments}), ``workers`` at once.

    ``workers`` as :func:`~pm_muscle_ident.session.isolation.side_by_side` allows (``None``:
    one per core; one at a time on the user's ``ROS_DOMAIN_ID``).  One at a time the jobs run
    in this process, in order; else each in a spawned process (the caller may hold ROS
    contexts and their threads).  ``finished(key, result)`` is told each job's result as it
    ends.  The first error stops what has not started and is raised.  An interruption
    (KeyboardInterrupt: SIGINT, or SIGTERM where the caller turns it into one) is passed on
    to the running jobs as SIGINT, so that they unwind as they would in this process (their
    nodes stopped, an unfinished bag left to be discarded) instead of running to their end.
    """
    finished = finished or (lambda key, result: None)
    workers = min(side_by_side(workers), len(jobs))
    if workers <= 1:
        for key, arguments in jobs.items():
            finished(key, function(*arguments))
        return
    context = multiprocessing.get_context('spawn')
    started = context.SimpleQueue()
    with concurrent.futures.ProcessPoolExecutor(workers, mp_context=context,
                                                initializer=_start_worker,
                                                initargs=(started,)) as pool:
        futures = {pool.submit(_run_job, function, *arguments): key
                   for key, arguments in jobs.items()}
        try:
            for future in concurrent.futures.as_completed(futures):
                finished(futures[future], future.result())
        except BaseException as error:
            for future in futures:
                future.cancel()
            if isinstance(error, KeyboardInterrupt):
                _interrupt_workers(started)
            raise


def _start_worker(started):
    signal.signal(signal.SIGINT, _on_interrupt)
    started.put(os.getpid())


def _on_interrupt(signum, frame):
    global _interrupted
    first = not _interrupted
    _interrupted = True
    # Only into a job, and once: a second SIGINT (the terminal's, then the caller's) must not
    # cut short the job's own clean-up, nor one between jobs kill the worker's loop.
    if first and _running:
        raise KeyboardInterrupt


def _run_job(function, *arguments):
    global _running
    if _interrupted:
        raise KeyboardInterrupt('interrupted before it started')
    _running = True
    try:
        return function(*arguments)
    finally:
        _running = False


def _interrupt_workers(started):
    while not started.empty():
        try:
            os.kill(started.get(), signal.SIGINT)
        except ProcessLookupError:      # it has exited
            pass

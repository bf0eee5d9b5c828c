"""Runs through the nodes side by side: each in a spawned process, on a domain of its own."""

import concurrent.futures
import multiprocessing

from pm_muscle_ident.runtime.isolation import side_by_side


def run_side_by_side(function, jobs, workers=None, finished=None):
    """Call ``function(*arguments)`` for each of ``jobs`` ({key: arguments}), ``workers`` at once.

    ``workers`` as :func:`~pm_muscle_ident.runtime.isolation.side_by_side` allows (``None``:
    one per core; one at a time on the user's ``ROS_DOMAIN_ID``).  One at a time the jobs run
    in this process, in order; else each in a spawned process (the caller may hold ROS
    contexts and their threads).  ``finished(key, result)`` is told each job's result as it
    ends.  The first error stops what has not started and is raised.
    """
    finished = finished or (lambda key, result: None)
    workers = min(side_by_side(workers), len(jobs))
    if workers <= 1:
        for key, arguments in jobs.items():
            finished(key, function(*arguments))
        return
    context = multiprocessing.get_context('spawn')
    with concurrent.futures.ProcessPoolExecutor(workers, mp_context=context) as pool:
        futures = {pool.submit(function, *arguments): key for key, arguments in jobs.items()}
        try:
            for future in concurrent.futures.as_completed(futures):
                finished(futures[future], future.result())
        except BaseException:
            for future in futures:
                future.cancel()
            raise

"""Benchmark: wall time of the identification campaign in lockstep (nine conditions).

The simulator (lockstep) and ident_recorder (campaign, defaults: 10 s settling and 120 s of
PRBS per condition) run in their own processes; one run.
"""

import os
import tempfile
import time

from pm_muscle_sim import isolation, processes


def run():
    folder = tempfile.mkdtemp(prefix='pm_muscle-campaign-')
    with isolation.claim_domain_id() as claim:
        env = claim.environment()
        simulator = processes.start_node('simulator', env, os.path.join(folder, 'sim.log'),
                                         {'publish_clock': True, 'lockstep': True})
        start = time.monotonic()
        recorder = processes.start_node('ident_recorder', env, os.path.join(folder, 'rec.log'),
                                        {'use_sim_time': True, 'campaign': True,
                                         'output': os.path.join(folder, 'bags')})
        try:
            status = recorder.wait(timeout=1800)
            wall = time.monotonic() - start
        finally:
            processes.stop_process(recorder)
            processes.stop_process(simulator)
    if status != 0:
        raise RuntimeError(f'the campaign failed; see {folder}')
    simulated = 9 * (10.0 + 120.0)
    return ('Identification campaign in lockstep', ('conditions', 'simulated', 'wall time',
                                                    'real-time factor'),
            [('9', f'{simulated:g} s', f'{wall:.1f} s', f'{simulated / wall:.1f}')])


if __name__ == '__main__':
    from run_all import print_table
    print_table(*run())

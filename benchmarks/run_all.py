"""Run every benchmark and print its table in Markdown, with the machine it ran on.

Usage: make bench (or .venv/bin/python benchmarks/run_all.py [NAME ...]).
The tables are also written to benchmarks/RESULTS.md; the README quotes them.
"""

import os
import pathlib
import platform
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path[:0] = [str(HERE), str(HERE.parent)]

import bench_campaign  # noqa: E402
import bench_control  # noqa: E402
import bench_controller_dds  # noqa: E402
import bench_fit  # noqa: E402
import bench_identification  # noqa: E402
import bench_lockstep_loop  # noqa: E402
import bench_node_startup  # noqa: E402
import bench_plant_core  # noqa: E402
import bench_startup  # noqa: E402
import bench_twin  # noqa: E402

BENCHMARKS = {'plant_core': bench_plant_core, 'lockstep_loop': bench_lockstep_loop,
              'control': bench_control, 'controller_dds': bench_controller_dds,
              'fit': bench_fit, 'identification': bench_identification,
              'campaign': bench_campaign, 'startup': bench_startup,
              'node_startup': bench_node_startup, 'twin': bench_twin}


def machine():
    cpu = platform.processor() or platform.machine()
    try:
        with open('/proc/cpuinfo') as handle:
            for line in handle:
                if line.startswith('model name'):
                    cpu = line.split(':', 1)[1].strip()
                    break
    except OSError:
        pass
    return (f'{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, '
            f'{platform.system()} {platform.release()}')


def table(title, header, rows):
    lines = [f'**{title}**', '', '| ' + ' | '.join(header) + ' |',
             '|' + '|'.join('---' for _ in header) + '|']
    lines += ['| ' + ' | '.join(row) + ' |' for row in rows]
    return '\n'.join(lines) + '\n'


def print_table(title, header, rows):
    print(table(title, header, rows))


def main(names):
    unknown = set(names) - set(BENCHMARKS)
    if unknown:
        print(f'unknown benchmarks: {", ".join(sorted(unknown))}; '
              f'choose from {", ".join(BENCHMARKS)}', file=sys.stderr)
        return 2
    parts = [f'Machine: {machine()}\n']
    for name in names or BENCHMARKS:
        text = table(*BENCHMARKS[name].run())
        print(text, flush=True)
        parts.append(text)
    if not names:
        (HERE / 'RESULTS.md').write_text('\n'.join(parts))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))

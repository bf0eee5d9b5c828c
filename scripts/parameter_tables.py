"""Write the nodes' parameter tables into the docs from their ParameterSpec tables, or check them.

Usage: ``.venv/bin/python scripts/parameter_tables.py [--check]``.  Each table sits in its page
between ``<!-- parameters: EXECUTABLE -->`` and ``<!-- end of parameters -->``; the script
rewrites what lies between from the node's table (what the node declares, and what
``ros2 param describe`` shows), and with ``--check`` only says which pages differ (exit 1).
test/test_readme.py runs the check, so a table cannot drift from the code.
"""

from __future__ import annotations

import argparse
import math
import pathlib
import re
import sys
from typing import Sequence

REPO = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from pm_muscle_control.ros import controller_parameters  # noqa: E402
from pm_muscle_ident.ros import recorder_node  # noqa: E402
from pm_muscle_sim.ros import simulator_parameters  # noqa: E402
from pm_muscle_sim.ros.parameters import ParameterSpec  # noqa: E402

PAGES = {
    'simulator': ('docs/simulator.md', simulator_parameters.PARAMETERS),
    'controller': ('docs/controller.md', controller_parameters.PARAMETERS),
    'ident_recorder': ('docs/identification.md', recorder_node.PARAMETERS),
}
"""Each executable's page and its node's parameter table."""
END = '<!-- end of parameters -->'
HEADER = ('parameter', 'default', 'range', 'unit', 'at run time', 'description')


def _value(value: object) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, str):
        return f'`{value}`' if value else "`''`"
    if isinstance(value, float):
        text = f'{value:.6g}' if math.isfinite(value) else str(value)
        # a double shows as one (4.0, not 4): ros2 param set takes either
        return text if any(c in text for c in '.ein') else text + '.0'
    return str(value)


def _cell(text: str) -> str:
    return text.replace('|', '\\|')


def table(rows: Sequence[ParameterSpec]) -> list[str]:
    """Return the Markdown lines of the table of ``rows``, in their order."""
    lines = ['| ' + ' | '.join(HEADER) + ' |', '|' + '---|' * len(HEADER)]
    for row in rows:
        span = (f'{row.low:g}–{row.high:g}'
                if row.low is not None and row.high is not None else '')
        cells = (f'`{row.name}`', _value(row.default), span, _cell(row.unit or ''),
                 'no' if row.read_only else 'yes', _cell(row.description))
        lines.append('| ' + ' | '.join(cells) + ' |')
    return lines


def rewritten(text: str, executable: str, rows: Sequence[ParameterSpec]) -> str:
    """Return the page ``text`` with its table of ``executable`` written from ``rows``.

    Raises ValueError if the page has no such table, or more than one.
    """
    begin = f'<!-- parameters: {executable} -->'
    pattern = re.compile(re.escape(begin) + r'\n.*?' + re.escape(END), re.DOTALL)
    if len(pattern.findall(text)) != 1:
        raise ValueError(f'the page needs one {begin} ... {END} block')
    block = '\n'.join([begin, *table(rows), END])
    return pattern.sub(lambda _: block, text)


def main(argv: Sequence[str] | None = None) -> int:
    """Rewrite (or with ``--check``, compare) every page's table; return the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--check', action='store_true',
                        help='only say which pages differ from the code (exit status 1)')
    args = parser.parse_args(argv)
    stale = []
    for executable, (page, rows) in PAGES.items():
        path = REPO / page
        text = path.read_text()
        new = rewritten(text, executable, rows)
        if new != text:
            stale.append(page)
            if not args.check:
                path.write_text(new)
    if args.check and stale:
        print(f'parameter tables differ from the code: {", ".join(stale)}; run '
              'scripts/parameter_tables.py', file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())

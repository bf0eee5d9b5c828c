"""Mutation runner: does a test fail when one line of the package changes? (``make mutation``).

Each mutant of ``scripts/mutants.yaml`` is a file, a piece of one of its lines (found exactly
once) and its replacement, with the test files that should notice.  The runner copies the
checkout's tracked files to a scratch folder, applies one mutant at a time there, runs its
test files (``pytest -x``; the C steps rebuilt for a mutant of ``_plant_steps.c``) and
records it killed (a test failed) or survived; the checkout itself is never touched.

Usage: ``python scripts/mutation.py [MUTANT_ID ...]`` (default: every mutant); prints a
Markdown table and ends with the kill rate.  Every ROS process it starts runs on loopback
discovery, on a domain of the tests' own claims (``test/conftest.py``).
"""

import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

import yaml

REPO = pathlib.Path(__file__).resolve().parent.parent
MUTANTS = REPO / 'scripts' / 'mutants.yaml'
TIMEOUT_S = 900
"""The longest a mutant's test files may run; a mutant that hangs them is killed by it."""


def load_mutants(path=MUTANTS):
    """Return the mutants of ``path``, each checked to name a file, a piece and tests."""
    document = yaml.safe_load(pathlib.Path(path).read_text())
    mutants = document.get('mutants') if isinstance(document, dict) else None
    if not isinstance(mutants, list) or not mutants:
        raise SystemExit(f'{path}: expected a non-empty list under "mutants"')
    for number, mutant in enumerate(mutants):
        missing = {'id', 'file', 'find', 'replace', 'tests'} - set(mutant or {})
        if missing:
            raise SystemExit(f'{path}: mutant {number} lacks {", ".join(sorted(missing))}')
    return mutants


def _copy_checkout(destination):
    """Copy the tracked files of the checkout to ``destination`` and build the C steps."""
    listed = subprocess.run(['git', 'ls-files'], cwd=REPO, capture_output=True, text=True,
                            check=True).stdout.split('\n')
    for name in filter(None, listed):
        source = REPO / name
        if source.is_file():
            target = destination / name
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target)
    _build(destination)


def _build(folder):
    subprocess.run([sys.executable, 'setup.py', '--quiet', 'build_ext', '--inplace'],
                   cwd=folder, check=True, capture_output=True)


def _environment(folder):
    env = dict(os.environ, PYTHONPATH=str(folder), PYTHONDONTWRITEBYTECODE='1',
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    env.pop('ROS_DOMAIN_ID', None)        # the tests claim their own
    return env


def run_mutant(folder, mutant):
    """Apply ``mutant`` in ``folder``, run its tests, restore; return (verdict, seconds)."""
    path = folder / mutant['file']
    original = path.read_text()
    if original.count(mutant['find']) != 1:
        return f'not applied: found {original.count(mutant["find"])} times', 0.0
    path.write_text(original.replace(mutant['find'], mutant['replace']))
    native = path.suffix == '.c'
    started = time.monotonic()
    try:
        if native:
            _build(folder)
        result = subprocess.run([sys.executable, '-m', 'pytest', '-x', '-q', '-p',
                                 'no:cacheprovider', *mutant['tests']], cwd=folder,
                                env=_environment(folder), capture_output=True, text=True,
                                timeout=TIMEOUT_S)
        verdict = _verdict(result)
    except subprocess.TimeoutExpired:
        verdict = 'killed (the tests hung)'
    finally:
        path.write_text(original)
        if native:
            _build(folder)
    return verdict, time.monotonic() - started


def _verdict(result):
    """Return 'survived', or 'killed by' the first failing test, from a pytest run."""
    if result.returncode == 0:
        return 'survived'
    failed = [line.split()[1] for line in result.stdout.splitlines()
              if line.startswith(('FAILED ', 'ERROR ')) and len(line.split()) > 1]
    if result.returncode == 1 and failed:
        return f'killed by {failed[0].split("/")[-1]}'
    # Not a failing test: a collection error or an interrupted run is no kill to report.
    return f'not decided: pytest exited {result.returncode}'


def _one_line(text):
    return ' '.join(text.split()).replace('|', '\\|')


def main(ids):
    """Run the mutants named by ``ids`` (all by default); print the table; return 0."""
    mutants = load_mutants()
    unknown = set(ids) - {mutant['id'] for mutant in mutants}
    if unknown:
        raise SystemExit(f'unknown mutants: {", ".join(sorted(unknown))}')
    chosen = [mutant for mutant in mutants if not ids or mutant['id'] in ids]
    print('| mutant | file | change | verdict | s |\n|---|---|---|---|---|', flush=True)
    killed = 0
    with tempfile.TemporaryDirectory(prefix='pm_muscle-mutation-') as scratch:
        folder = pathlib.Path(scratch)
        _copy_checkout(folder)
        for mutant in chosen:
            verdict, seconds = run_mutant(folder, mutant)
            killed += verdict.startswith('killed')
            change = f"`{_one_line(mutant['find'])}` → `{_one_line(mutant['replace'])}`"
            print(f"| {mutant['id']} | {mutant['file']} | {change} | {verdict} | "
                  f'{seconds:.0f} |', flush=True)
    print(f'\n{killed} of {len(chosen)} killed')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))

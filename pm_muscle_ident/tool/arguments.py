"""The checks of ``pm-muscle``'s arguments, made before any work (no ROS).

Option values are parsed here (numbers in their ranges, ``auto``), its errors are one line,
and output files and folders are checked to be writable before a command starts.
"""

import argparse
from typing import Callable, NoReturn, Union

from pm_muscle_control.files.yaml_file import FilePath
from pm_muscle_sim.model.checks import check_number

EXIT_USAGE = 2
"""The exit status of bad input."""


class UsageError(ValueError):
    """Bad input found before any work: one line on stderr, exit status 2."""


def finite(kind: Union[type[int], type[float]], low: float,
           high: float) -> Callable[[str], float]:
    """Return an argparse type: a ``kind`` (int or float) from ``low`` to ``high``."""
    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f'not a number: {text!r}') from None
        return check_number('the value', value, low, high, integer=kind is int,
                            error=argparse.ArgumentTypeError)
    return parse


def number_or_auto(low: int, high: int) -> Callable[[str], Union[int, str]]:
    """Return an argparse type: a whole number from ``low`` to ``high``, or ``auto``."""
    integer = finite(int, low, high)

    def parse(text):
        if text == 'auto':
            return text
        try:
            return integer(text)
        except argparse.ArgumentTypeError:
            raise argparse.ArgumentTypeError(
                f"must be {low} to {high} or 'auto', got {text!r}") from None
    return parse


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line: the reason, and where --help is."""

    def error(self, message: str) -> NoReturn:
        """Print ``message`` and the way to the options on one line; exit with status 2."""
        self.exit(EXIT_USAGE, f'{self.prog}: {message} (see {self.prog} --help)\n')


def check_output(path: str) -> None:
    """Refuse, before any work, an output file that exists or whose folder cannot take it."""
    import os
    if path is None:
        return
    if os.path.exists(path):
        raise UsageError(f'{path} exists; not overwriting it')
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise UsageError(f'{path}: the folder {folder} does not exist')
    check_writable(path, folder)


def check_writable(path: str, folder: FilePath) -> None:
    """Refuse a ``folder`` that a file cannot be written in (permissions, a read-only disk).

    A file is made there and removed again: what the permission bits say is not enough (root
    passes them, a read-only disk does not show in them).
    """
    import tempfile
    try:
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as error:
        raise UsageError(f'{path}: cannot write in {folder}: {error.strerror}') from None


def check_output_folder(path: str, must_exist: bool = False) -> None:
    """Refuse, before any work, an output folder that cannot be made or written.

    Its nearest existing part must be a writable folder (not a file); with ``must_exist`` the
    folder itself must exist.
    """
    import os
    import pathlib
    folder = pathlib.Path(os.path.abspath(path))
    existing = next(part for part in (folder, *folder.parents) if part.exists())
    if not existing.is_dir():
        raise UsageError(f'{path}: {existing} is not a folder')
    if must_exist and existing != folder:
        raise UsageError(f'{path}: no such folder')
    check_writable(path, existing)


def add_bag_selection(parser: argparse.ArgumentParser) -> None:
    """Add the options that say where in a bag the command and the measurement are."""
    parser.add_argument('--command-topic', metavar='TOPIC',
                        help='the valve command (std_msgs/Float64, V); default: valve_voltage '
                             'under any namespace')
    parser.add_argument('--measurement-topic', metavar='TOPIC',
                        help='the contraction (sensor_msgs/JointState, or std_msgs/Float64 in '
                             'm); default: muscle_state or muscle_length under any namespace')
    parser.add_argument('--joint', metavar='NAME',
                        help='the JointState joint to read (default pm_muscle, or the only '
                             'one)')
    parser.add_argument('--source', metavar='NAME',
                        help='the source to read when the measurement topic carries several: '
                             'its header frame_id, or one of its joints')
    parser.add_argument('--time', choices=('header', 'receive'), default='header',
                        help='time the measurements by their header stamps (default) or by '
                             'when the bag received them')

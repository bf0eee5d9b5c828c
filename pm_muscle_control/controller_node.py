"""The ``controller`` executable (node ``pm_muscle_controller``): not implemented yet.

It will run the H∞ or PID law on a timer (issue: robust-control toolkit and controller node).
"""

import sys


def main(args=None):
    """Say that the controller is not implemented yet and fail."""
    print('controller: not implemented yet', file=sys.stderr)
    return 1


if __name__ == '__main__':
    sys.exit(main())

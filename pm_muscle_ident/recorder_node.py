"""The ``ident_recorder`` executable (node ``pm_muscle_ident``): not implemented yet.

It will drive PRBS experiments and record them to rosbag2 bags (issue: identification).
"""

import sys


def main(args=None):
    """Say that the recorder is not implemented yet and fail."""
    print('ident_recorder: not implemented yet', file=sys.stderr)
    return 1


if __name__ == '__main__':
    sys.exit(main())

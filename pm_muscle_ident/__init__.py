"""PRBS identification experiments, recording and offline fitting."""

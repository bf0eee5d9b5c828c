"""The offline reproduction of the paper: its stages, the sweep, the twin's checks, the report."""

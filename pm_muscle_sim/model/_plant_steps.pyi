"""The compiled integration steps: ``plant._python_run_steps`` in C."""

from typing import Any, Sequence

def run_steps(constants: tuple[Any, ...], segments: Sequence[tuple[float, int]], h: float,
              y: float, velocity: float, p: float, supply_drop: float, valve_input: float,
              deflections: list[float], sliding: list[bool],
              ) -> tuple[float, float, float, float, float, float]: ...

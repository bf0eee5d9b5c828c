"""The compiled recursive filter of ``linear_filter``: rows of a C-contiguous array."""

from typing_extensions import Buffer

def filter_rows(b: Buffer, a: Buffer, x: Buffer, state: Buffer, y: Buffer, rows: int,
                samples: int) -> None: ...

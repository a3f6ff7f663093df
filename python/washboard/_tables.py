"""The CSV tables a study writes, as typed columns and as pandas DataFrames (NumPy record arrays
without pandas).

Every number in washboard's CSV files is written in its shortest round-trip form, so parsing a
cell with ``float`` gives back the bits the run computed.
"""

from __future__ import annotations

import csv
import re
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

_INTEGER = re.compile(r"^-?[0-9]+$")

#: Columns that count (vehicles, laps, steps, events, codes): int64 where every cell is a whole
#: number. Every other numeric column is float64 whatever its values (a speed of 20 stays 20.0).
INTEGER_COLUMNS = frozenset(
    [
        "vehicle",
        "laps",
        "steps",
        "events",
        "clamped_loads",
        "flights",
        "represented_passes",
        "transient",
        "regime",
        "stick_phases",
        "hb1_non_stop",
    ]
)

Columns = Tuple[List[str], Dict[str, np.ndarray]]


def _column(name: str, cells: List[str]) -> np.ndarray:
    """One column: int64 for one of :data:`INTEGER_COLUMNS` whose every cell is a whole number
    (no empty cell), float64 when every cell is a number or empty (empty cells NaN), else str."""
    if name in INTEGER_COLUMNS and cells and all(_INTEGER.match(c) for c in cells):
        try:
            return np.array([int(c) for c in cells], dtype=np.int64)
        except OverflowError:
            pass
    try:
        return np.array([float(c) if c != "" else np.nan for c in cells], dtype=np.float64)
    except ValueError:
        return np.array(cells, dtype=str)


def parse(text: str) -> Columns:
    """A CSV table's header names in order and its columns by name (see :func:`_column`)."""
    rows = list(csv.reader(text.splitlines()))
    if not rows:
        return [], {}
    names = rows[0]
    body = [r + [""] * (len(names) - len(r)) for r in rows[1:]]
    return names, {name: _column(name, [r[i] for r in body]) for i, name in enumerate(names)}


def numbers(columns: Columns) -> Dict[str, np.ndarray]:
    """The numeric columns of a table as float64 arrays (text columns left out)."""
    return {
        name: column.astype(np.float64)
        for name, column in columns[1].items()
        if column.dtype.kind in "if"
    }


def _pandas() -> Any:
    """The pandas module, or None when it is not installed."""
    try:
        import pandas
    except ImportError:
        return None
    return pandas


def frame(columns: Columns) -> Any:
    """A table as a pandas DataFrame (numeric columns int64/float64, text columns str), or as a
    NumPy record array with the same dtypes when pandas is not installed."""
    names, data = columns
    pandas = _pandas()
    if pandas is not None:
        return pandas.DataFrame({name: data[name] for name in names}, columns=names)
    if not names:
        return np.rec.fromarrays([np.zeros(0)], names="empty")[:0]
    return np.rec.fromarrays([data[name] for name in names], names=names)


def grid(column: np.ndarray, nx: int, ny: int) -> np.ndarray:
    """A per-point column of a grid study (rows y-major: x varies fastest) as (ny, nx)."""
    return np.asarray(column, dtype=np.float64).reshape(ny, nx)


def maybe(text: Optional[str]) -> Optional[Columns]:
    """:func:`parse` of a table that may be absent."""
    return None if text is None else parse(text)

"""Reading the stored reference data and comparing with it.

Every file of ``tests/data/`` is a CSV of the same shape: ``#`` comment lines (what the
columns mean, which script wrote the file, when), then a header row, then one row per
point. Inputs are written as the decimal strings of the doubles they denote, so
``float()`` gives back the exact inputs.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

__all__ = ["DATA", "read_columns", "read_rows", "relerr"]

#: The folder of the stored reference data (kept at ``tests/data/``: the validation
#: report's generator, ``docs/validate.py``, and the docs read it there too).
DATA = Path(__file__).resolve().parent.parent / "data"


def read_rows(path: str | Path) -> list[dict[str, str]]:
    """The rows of a reference CSV (a name in :data:`DATA`, or a path), by column name."""
    path = DATA / path if isinstance(path, str) else path
    with path.open(newline="") as handle:
        return list(csv.DictReader(line for line in handle if not line.startswith("#")))


def read_columns(path: str | Path, columns: tuple[str, ...]) -> NDArray[np.float64]:
    """The named numeric columns of a reference CSV as one array, a row per point."""
    rows = read_rows(path)
    return np.array([[float(row[c]) for c in columns] for row in rows], dtype=float).reshape(
        len(rows), len(columns)
    )


def relerr(a: complex, b: complex) -> float:
    """``|a - b| / |b|``: the relative error of ``a`` against the reference ``b``."""
    return abs(a - b) / abs(b)

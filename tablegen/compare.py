"""Comparing a rebuilt table file with the shipped one, value by value.

A rebuild on another machine cannot promise the shipped bytes: numpy's SIMD
transcendental functions round differently from one CPU to the next, so a
kernel value may land on the neighbouring float32. What a rebuild can
promise is every value to its stored precision:

* integer and string datasets, and the axis nodes (computed from the spec by
  correctly rounded operations, :mod:`tablegen.nodes`): equal;
* float32 datasets: within one float32 ulp of the shipped value, with a floor of
  1e-13 of the dataset's largest magnitude (values near zero, whose computation
  rounds at the scale of their neighbours);
* float64 datasets: within ``FLOAT64_ULPS`` ulp, or 1e-13 relative, with a floor
  of ``FLOOR64`` of the dataset's largest magnitude. The floor is the generator's
  precision, not the storage's: the 2-D table holds ``T2`` in float64, and its
  quadrature (accurate to about 1.3e-15 (|F2D| + kappa), ``tablegen.airfoil.kernel``)
  leaves up to a few 1e-12 in ``T2`` where the wake term is divided out at large
  ``q``; one ulp of M moves those values by 7e-13 (measured), and another machine's
  rounding does the same. 1e-11 of the scale is still 200 times below that table's
  stated accuracy (2e-9).

Attributes must be equal but for the checksums (which follow
the bytes), the writing package's version (reported, not a value of the
table) and the measured interpolation error, stored to three digits and
allowed to move by one unit of its last digit.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from houbolt_tables.lookup.container import ATTRS_DIGEST, read_attrs
from houbolt_tables.lookup.integrity import file_sha256

__all__ = ["Comparison", "compare_tables"]

FLOAT64_ULPS = 4
FLOAT64_RELATIVE = 1e-13
FLOOR32 = 1e-13
FLOOR64 = 1e-11
#: Axis nodes and their physical values: computed exactly, so equal.
EXACT = frozenset({"side", "n", "n_bridge", "u", "tau", "sigma", "tau_wake", "x_bridge", "s"})
#: Attributes that follow the bytes or the writer, not the table's values.
INFORMATIONAL = frozenset({"data_sha256", ATTRS_DIGEST, "package_version"})
MEASURED = "interpolation_error"


@dataclass(frozen=True)
class Comparison:
    """What a value-by-value comparison of two table files found.

    Attributes
    ----------
    shipped, rebuilt : Path
        The files compared.
    identical : bool
        Their bytes are equal.
    problems : tuple of str
        One sentence per value beyond its stored precision (dataset, where, by
        how much); empty when the rebuild agrees.
    float32_ulps : float
        Largest difference of a float32 value, in float32 ulp of the shipped value.
    float64_scaled : float
        Largest difference of a float64 value, relative to the largest magnitude of
        its dataset.
    differing : int
        Number of values that differ at all.
    notes : tuple of str
        Differences that are allowed (the writing package's version, ...).
    """

    shipped: Path
    rebuilt: Path
    identical: bool
    problems: tuple[str, ...]
    float32_ulps: float
    float64_scaled: float
    differing: int
    notes: tuple[str, ...]

    @property
    def agrees(self) -> bool:
        """Every value agrees with the shipped one to its stored precision."""
        return not self.problems

    @property
    def verdict(self) -> str:
        """One line: identical bytes, values agreeing within rounding, or what differs."""
        if self.identical:
            return "identical bytes"
        if self.agrees:
            parts = []
            if self.float32_ulps:
                parts.append(f"{self.float32_ulps:g} float32 ulp")
            if self.float64_scaled:
                parts.append(f"float64 within {self.float64_scaled:.2g} of their scale")
            text = (
                f"values agree to {' and '.join(parts) or 'the bit'} ({self.differing:,} "
                "values differ in their last bits); bytes differ by platform rounding"
            )
            return "; ".join([text, *self.notes])
        return "; ".join(self.problems)


def compare_tables(shipped: str | Path, rebuilt: str | Path) -> Comparison:
    """Compare a rebuilt table file with the shipped one, dataset by dataset.

    Parameters
    ----------
    shipped, rebuilt : str or Path
        Two table files of the same kind (any of the package's formats).

    Returns
    -------
    Comparison
    """
    shipped, rebuilt = Path(shipped), Path(rebuilt)
    if file_sha256(shipped) == file_sha256(rebuilt):
        return Comparison(shipped, rebuilt, True, (), 0.0, 0.0, 0, ())
    problems: list[str] = []
    notes: list[str] = []
    worst32, worst64, differing = 0.0, 0.0, 0
    with h5py.File(shipped, "r") as a, h5py.File(rebuilt, "r") as b:
        problems += _compare_attrs(read_attrs(a), read_attrs(b), notes)
        if set(a) != set(b):
            problems.append(f"datasets {sorted(a)} in the shipped file, {sorted(b)} rebuilt")
        for name in sorted(set(a) & set(b)):
            found = _compare_dataset(name, a[name], b[name])
            problems += found.problems
            worst32 = max(worst32, found.float32_ulps)
            worst64 = max(worst64, found.float64_scaled)
            differing += found.differing
    return Comparison(
        shipped, rebuilt, False, tuple(problems), worst32, worst64, differing, tuple(notes)
    )


@dataclass(frozen=True)
class _Found:
    problems: list[str]
    float32_ulps: float = 0.0
    float64_scaled: float = 0.0
    differing: int = 0


def _compare_dataset(name: str, a: h5py.Dataset, b: h5py.Dataset) -> _Found:
    if a.shape != b.shape or a.dtype != b.dtype:
        return _Found(
            [f"dataset '{name}' is {a.dtype}{a.shape} shipped, {b.dtype}{b.shape} rebuilt"]
        )
    x, y = a[()], b[()]
    differ = x != y
    count = int(np.count_nonzero(differ))
    if count == 0:
        return _Found([])
    if name in EXACT or x.dtype.kind not in "f":
        where = _where(a, np.unravel_index(np.argmax(differ), x.shape))
        return _Found(
            [
                f"dataset '{name}' must be reproduced exactly and differs at {count:,} values "
                f"(first at {where}: shipped {x[differ][0]!r}, rebuilt {y[differ][0]!r})"
            ],
            differing=count,
        )
    ulp = np.spacing(np.abs(x).astype(x.dtype)).astype(float)
    gap = np.abs(x.astype(float) - y.astype(float))
    scale = float(np.max(np.abs(x)))
    if x.dtype == np.float32:
        allowed = np.maximum(ulp, FLOOR32 * scale)
        rule = "1 float32 ulp"  # the floor matters only near zero
        # In ulp of the value, or of the floor near zero: at most 1 where it agrees.
        ulps, scaled = float(np.max(gap / allowed)), 0.0
    else:
        relative = np.maximum(FLOAT64_ULPS * ulp, FLOAT64_RELATIVE * np.abs(x))
        allowed = np.maximum(relative, FLOOR64 * scale)
        rule = (
            f"{FLOAT64_ULPS} float64 ulp, {FLOAT64_RELATIVE:g} relative or {FLOOR64:g} of "
            "the largest value"
        )
        ulps, scaled = 0.0, float(np.max(gap)) / scale
    beyond = gap > allowed
    if not np.any(beyond):
        return _Found([], ulps, scaled, count)
    i = np.unravel_index(np.argmax(np.where(beyond, gap / allowed, 0.0)), x.shape)
    return _Found(
        [
            f"dataset '{name}' differs beyond its stored precision ({rule}) at "
            f"{int(np.count_nonzero(beyond)):,} of {x.size:,} values, worst at {_where(a, i)}: "
            f"shipped {x[i]:.9g}, rebuilt {y[i]:.9g} (difference {gap[i]:.3g}, "
            f"{gap[i] / ulp[i]:.3g} ulp)"
        ],
        ulps,
        scaled,
        count,
    )


def _where(dset: h5py.Dataset, index: tuple) -> str:
    """A dataset index with the values of its dimension scales, e.g. ``n=2, tau=1.5``."""
    parts = []
    for axis, i in enumerate(index):
        scales = list(dset.dims[axis].values())
        if scales and scales[0].name.strip("/") != dset.name.strip("/"):
            parts.append(f"{scales[0].name.strip('/')}={scales[0][int(i)]:.6g}")
        else:
            parts.append(f"index {int(i)}")
    return ", ".join(parts)


def _compare_attrs(a: dict, b: dict, notes: list[str]) -> list[str]:
    """Problems of the attributes; allowed differences go to ``notes``."""
    problems = []
    for key in sorted(set(a) | set(b)):
        if a.get(key) == b.get(key) or key in INFORMATIONAL - {"package_version"}:
            continue
        if key == "package_version":
            notes.append(f"written by package {a.get(key)} (shipped) and {b.get(key)} (rebuilt)")
        elif key == MEASURED and key in a and key in b and _same_measure(a[key], b[key]):
            notes.append(f"measured interpolation error {b[key]} (shipped {a[key]})")
        else:
            problems.append(f"attribute {key!r} is {a.get(key)!r} shipped, {b.get(key)!r} rebuilt")
    return problems


def _same_measure(a: str, b: str) -> bool:
    """Two measured-error JSON records equal but for one unit in the third digit."""
    x, y = json.loads(a), json.loads(b)
    if set(x) != set(y):
        return False
    for key in x:
        p, q = x[key], y[key]
        if isinstance(p, float) and isinstance(q, float) and p != q:
            unit = 10.0 ** (math.floor(math.log10(max(abs(p), abs(q)))) - 2)
            if abs(p - q) > 1.01 * unit:
                return False
        elif p != q:
            return False
    return True

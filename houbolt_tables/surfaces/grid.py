"""Box grids: the boxes of Scheme I (eqs 25-27) on spanwise strips of equal width.

Every box carries a concentrated load at its 1/4 chord and a downwash point at its
3/4 chord, both on the strip centre line. Planforms make grids
(:mod:`houbolt_tables.surfaces.planform`).

Coordinates: root of the planform at y = 0, leading edge of the root at
x = 0, x downstream, y to starboard. Strip ``s`` (an integer, negative on the
port side) has its centre at ``y = (s + 1/2) lambda``, so the strip offset of
two boxes is the difference of their strip indices, and the mirror image of
strip ``s`` is strip ``-s - 1``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from houbolt_tables.surfaces.symmetry import Symmetry

__all__ = ["AirfoilGrid", "BoxGrid"]


@dataclass(frozen=True)
class BoxGrid:
    """Boxes of one or several coplanar surfaces, strip by strip, leading to trailing edge.

    Attributes
    ----------
    load_points : ndarray, shape (N, 2)
        (x, y) of each box's load point: 1/4 of its chord, strip centre.
    downwash_points : ndarray, shape (N, 2)
        (x, y) of each box's downwash point: 3/4 of its chord, strip centre.
    areas : ndarray, shape (N,)
        Box areas.
    chords : ndarray, shape (N,)
        Box chordwise lengths (eps).
    strip : ndarray of int, shape (N,)
        Strip index s, centre at ``y = (s + 1/2) strip_width`` (s, not k: k is the
        reduced frequency).
    strip_width : float
        lambda, the common width of all strips.
    symmetry : Symmetry
        As Nastran's AERO ``SYMXZ``: ``SYMMETRIC`` or ``ANTISYMMETRIC``, the
        starboard half of a wing with a symmetry plane at y = 0 (matrices add, or
        subtract, the mirror images of the loads); ``NONE``, the boxes as given and
        nothing else (a full span, or a half wing analysed without its image).
    two_dimensional : bool
        Class attribute: False here, True for :class:`AirfoilGrid`.
    """

    load_points: NDArray[np.float64]
    downwash_points: NDArray[np.float64]
    areas: NDArray[np.float64]
    chords: NDArray[np.float64]
    strip: NDArray[np.int64]
    strip_width: float
    symmetry: Symmetry = Symmetry.NONE

    two_dimensional: ClassVar[bool] = False

    def __post_init__(self) -> None:
        """Check the fields and keep read-only copies of the arrays.

        Every check here guards a silent wrong answer: the matrix quantizes offsets to
        integers (a NaN there changes every entry), looks strips up by index, and
        weights loads by chord and area; modes read the points' y. The arrays are
        copied and made read-only so that the checked grid cannot change afterwards.

        Raises
        ------
        ValueError
            Naming the field, the first bad box and what it must be.
        """
        object.__setattr__(self, "symmetry", Symmetry.of(self.symmetry, "BoxGrid symmetry"))
        if self.symmetric and self.two_dimensional:
            raise ValueError(
                f"an AirfoilGrid (infinite span) has no symmetry plane, got symmetry "
                f"{self.symmetry.name}: use Symmetry.NONE"
            )
        arrays = {
            name: _real_field(name, getattr(self, name))
            for name in ("load_points", "downwash_points", "areas", "chords", "strip")
        }
        n = len(arrays["areas"]) if arrays["areas"].ndim == 1 else -1
        for name, arr in arrays.items():
            shape = (n, 2) if name.endswith("points") else (n,)
            if n < 1 or arr.shape != shape:
                raise ValueError(
                    "BoxGrid fields must hold one row per box: (N, 2) load_points and "
                    "downwash_points, (N,) areas, chords and strip, N >= 1; got shapes "
                    + ", ".join(f"{k} {v.shape}" for k, v in arrays.items())
                )
        for name, arr in arrays.items():
            bad = ~np.isfinite(arr)
            if bad.any():
                i = _first(bad)
                raise ValueError(
                    f"BoxGrid {name}[{i}] = {_show(arr[i])} is not finite (box {i} of {n}): "
                    "every point, area, chord and strip index must be a finite number; "
                    "check the geometry that made the grid"
                )
        for name in ("areas", "chords"):
            bad = arrays[name] <= 0
            if bad.any():
                i = _first(bad)
                raise ValueError(
                    f"BoxGrid {name}[{i}] = {arrays[name][i]:g} (box {i} of {n}): box {name} "
                    "must be > 0; remove empty or inverted boxes"
                )
        strip = arrays["strip"]
        bad = strip != np.round(strip)
        if bad.any():
            i = _first(bad)
            raise ValueError(
                f"BoxGrid strip[{i}] = {strip[i]:g} (box {i} of {n}): strip indices must be "
                "whole numbers (strip s is centred at y = (s + 1/2) strip_width)"
            )
        if self.symmetric and strip.min() < 0:
            i = _first(strip < 0)
            raise ValueError(
                f"BoxGrid strip[{i}] = {strip[i]:g} on a grid with a symmetry plane "
                f"(symmetry {self.symmetry.name}), which holds the starboard half only: "
                "strips must be >= 0 (the image of strip s is strip -s - 1); use "
                "Symmetry.NONE for a full span"
            )
        width = self.strip_width
        if isinstance(width, bool) or np.ndim(width) != 0:
            raise ValueError(f"BoxGrid strip_width must be one number, got {width!r}")
        try:
            width = float(width)
        except (TypeError, ValueError):
            raise ValueError(f"BoxGrid strip_width must be a number, got {width!r}") from None
        if not np.isfinite(width) or width <= 0:
            raise ValueError(
                f"BoxGrid strip_width = {width:g}: it must be finite and > 0 "
                "(the common width of all strips)"
            )
        if not self.two_dimensional:
            # The matrix places strips by index, modes (roll) by y: the two must agree.
            centre = (strip + 0.5) * width
            for name in ("load_points", "downwash_points"):
                bad = np.abs(arrays[name][:, 1] - centre) > 1e-9 * width
                if bad.any():
                    i = _first(bad)
                    raise ValueError(
                        f"BoxGrid {name}[{i}] has y = {arrays[name][i, 1]:g}, but its strip "
                        f"{strip[i]:g} is centred at y = {centre[i]:g} (box {i} of {n}): "
                        "points lie on their strip's centre line, (strip + 1/2) strip_width"
                    )
        arrays["strip"] = strip.astype(np.int64)
        for name, arr in arrays.items():
            arr.flags.writeable = False
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "strip_width", width)

    def __eq__(self, other: object) -> bool:
        """The same boxes: equal arrays (exactly), strip width and flags."""
        if not isinstance(other, BoxGrid):
            return NotImplemented
        return self is other or (
            (type(self), self.strip_width, self.symmetry)
            == (type(other), other.strip_width, other.symmetry)
            and all(
                np.array_equal(getattr(self, name), getattr(other, name))
                for name in ("load_points", "downwash_points", "areas", "chords", "strip")
            )
        )

    def __repr__(self) -> str:
        if self.two_dimensional:
            layout = "two-dimensional airfoil, per unit span"
        else:
            half = (
                f"half span with symmetry plane y = 0 ({self.symmetry.name.lower()} motion)"
                if self.symmetric
                else "full span"
                if self.strip.min() < 0
                else "half span alone, no images"
            )
            layout = f"{len(np.unique(self.strip))} strips of width {self.strip_width:g}, {half}"
        return f"{type(self).__name__}({self.size} boxes, {layout})"

    @property
    def symmetric(self) -> bool:
        """Whether the grid has a symmetry plane: its matrices add (``SYMMETRIC``) or
        subtract (``ANTISYMMETRIC``) the mirror images of the loads."""
        return self.symmetry is not Symmetry.NONE

    def with_symmetry(self, symmetry: Symmetry | int) -> BoxGrid:
        """The same boxes with another symmetry (a half grid's other motion, or the
        half alone with ``NONE``).

        Raises
        ------
        ValueError
            If the boxes cannot have it (a symmetry plane needs strips >= 0).
        """
        return replace(self, symmetry=Symmetry.of(symmetry))

    @property
    def size(self) -> int:
        """Number of boxes N."""
        return len(self.areas)

    def panelaero_aerogrid(self) -> dict:
        """Deprecated alias of :func:`houbolt_tables.interop.panelaero.aerogrid` (one
        tool's dict layout belongs at the package's edge, not on the data model).

        .. deprecated:: 0.1.0
            Use ``houbolt_tables.interop.panelaero.aerogrid(grid)``.
        """
        # Imported on call: the interop module imports this one (a cycle otherwise), and
        # this alias is the file's only use of warnings (both go when the alias does).
        import warnings

        from houbolt_tables.interop.panelaero import aerogrid

        warnings.warn(
            "BoxGrid.panelaero_aerogrid() is deprecated: use "
            "houbolt_tables.interop.panelaero.aerogrid(grid)",
            DeprecationWarning,
            stacklevel=2,
        )
        return aerogrid(self)

    def translated(self, dx: float) -> BoxGrid:
        """The same grid moved downstream by ``dx`` (to place a tail behind a wing)."""
        shift = np.array([dx, 0.0])
        return replace(
            self, load_points=self.load_points + shift, downwash_points=self.downwash_points + shift
        )

    @classmethod
    def combine(cls, grids: Sequence[BoxGrid]) -> BoxGrid:
        """Several coplanar surfaces (a wing and a coplanar tail, say) in one grid.

        Raises
        ------
        ValueError
            If the grids differ in strip width, symmetry or dimension: the
            strip-averaged kernel needs one strip lattice for all surfaces
            (non-planar surfaces and unequal strips are not supported).
        """
        if not grids:
            raise ValueError("combine needs at least one grid")
        first = grids[0]
        for g in grids[1:]:
            if not np.isclose(g.strip_width, first.strip_width, rtol=1e-12, atol=0.0):
                raise ValueError(
                    f"surfaces must share one strip width to be combined: {first.strip_width:g} "
                    f"and {g.strip_width:g}; choose spanwise counts that make the strip "
                    "widths equal (unequal strips are not supported)"
                )
            if g.symmetry is not first.symmetry or type(g) is not type(first):
                raise ValueError(
                    "surfaces to combine must share one symmetry (all without images, all "
                    "symmetric or all antisymmetric) and one grid kind, got "
                    f"{type(first).__name__} {first.symmetry.name} and "
                    f"{type(g).__name__} {g.symmetry.name}"
                )
        return type(first)(
            load_points=np.concatenate([g.load_points for g in grids]),
            downwash_points=np.concatenate([g.downwash_points for g in grids]),
            areas=np.concatenate([g.areas for g in grids]),
            chords=np.concatenate([g.chords for g in grids]),
            strip=np.concatenate([g.strip for g in grids]),
            strip_width=first.strip_width,
            symmetry=first.symmetry,
        )


def _real_field(name: str, value: object) -> NDArray[np.float64]:
    """A BoxGrid field as a float array of its own (copied, so it can be made read-only)."""
    arr = np.array(value)
    if arr.dtype.kind not in "biuf":
        raise ValueError(f"BoxGrid {name} must hold real numbers, got dtype {arr.dtype}")
    return arr.astype(float, copy=False)


def _first(bad: NDArray[np.bool_]) -> int:
    """The first box (row) with a bad value."""
    return int(np.flatnonzero(bad.reshape(len(bad), -1).any(axis=1))[0])


def _show(row: NDArray) -> str:
    return f"({', '.join(f'{v:g}' for v in row)})" if np.ndim(row) else f"{row:g}"


@dataclass(frozen=True, eq=False, repr=False)
class AirfoilGrid(BoxGrid):
    """The boxes of a flat airfoil in two-dimensional flow (infinite span): one strip,
    per unit span (``strip_width`` 1, ``areas`` the box chords); matrices use the 2-D
    kernel (:class:`houbolt_tables.Airfoil` makes them)."""

    two_dimensional: ClassVar[bool] = True

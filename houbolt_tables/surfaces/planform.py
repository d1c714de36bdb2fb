"""Planforms and their cutting into boxes (report Section III, Scheme I; Figure 13(c)).

A trapezoidal planform half is cut into spanwise strips of equal width lambda and each
strip chordwise into boxes; tapered and swept wings give sheared boxes, whose edges
follow lines of constant fraction of the local chord. An airfoil is the
two-dimensional (infinite-span) problem: one strip, per unit span. Coordinates and
strip numbering are those of :mod:`houbolt_tables.surfaces.grid`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from houbolt_tables.surfaces.grid import AirfoilGrid, BoxGrid
from houbolt_tables.surfaces.symmetry import Symmetry

__all__ = ["Airfoil", "Planform"]

MAX_SWEEP_DEG = 80.0


def _divisions(chordwise: int, chord_divisions: Sequence[float] | None) -> NDArray[np.float64]:
    """Box edges as fractions of the local chord, 0 = leading edge, 1 = trailing edge."""
    if chord_divisions is None:
        if not isinstance(chordwise, int | np.integer) or chordwise < 1:
            raise ValueError(f"chordwise must be a whole number >= 1, got {chordwise!r}")
        return np.linspace(0.0, 1.0, chordwise + 1)
    edges = np.asarray(chord_divisions, dtype=float)
    if (
        edges.ndim != 1
        or len(edges) < 2
        or edges[0] != 0.0
        or edges[-1] != 1.0
        or np.any(np.diff(edges) <= 0)
    ):
        raise ValueError(
            "chord_divisions must be increasing fractions of the local chord from 0 "
            f"(leading edge) to 1 (trailing edge), got {list(edges)}"
        )
    if chordwise != len(edges) - 1:
        raise ValueError(
            f"chordwise = {chordwise} but chord_divisions define {len(edges) - 1} boxes"
        )
    return edges


@dataclass(frozen=True)
class Planform:
    """A trapezoidal wing half: root at y = 0, leading edge of the root at x = 0.

    Attributes
    ----------
    root_chord, tip_chord : float
        Chords at y = 0 and y = semispan (same length unit throughout).
    semispan : float
        Span of one half.
    sweep_le_deg : float
        Leading-edge sweep in degrees (positive aft), within +-80.
    """

    root_chord: float
    tip_chord: float
    semispan: float
    sweep_le_deg: float = 0.0

    def __post_init__(self) -> None:
        for name in ("root_chord", "tip_chord", "semispan", "sweep_le_deg"):
            value = getattr(self, name)
            if not np.isfinite(value):
                raise ValueError(f"{name} must be finite, got {value!r}")
        if self.root_chord <= 0 or self.tip_chord <= 0:
            raise ValueError(
                f"chords must be positive, got root {self.root_chord:g}, tip {self.tip_chord:g}"
            )
        if self.semispan <= 0:
            raise ValueError(f"semispan must be positive, got {self.semispan:g}")
        if abs(self.sweep_le_deg) > MAX_SWEEP_DEG:
            raise ValueError(
                f"leading-edge sweep {self.sweep_le_deg:g} deg is beyond +-{MAX_SWEEP_DEG:g} deg"
            )

    @classmethod
    def rectangle(cls, chord: float, semispan: float) -> Planform:
        """An unswept rectangular wing half."""
        return cls(chord, chord, semispan)

    @classmethod
    def trapezoid(
        cls, root_chord: float, tip_chord: float, semispan: float, sweep_le_deg: float = 0.0
    ) -> Planform:
        """A tapered, optionally swept, wing half."""
        return cls(root_chord, tip_chord, semispan, sweep_le_deg)

    @property
    def area(self) -> float:
        """Area of one half."""
        return 0.5 * (self.root_chord + self.tip_chord) * self.semispan

    def leading_edge(self, y: NDArray) -> NDArray:
        """x of the leading edge at span station |y|."""
        return np.tan(np.radians(self.sweep_le_deg)) * np.abs(y)

    def chord(self, y: NDArray) -> NDArray:
        """Local chord at span station |y|."""
        return self.root_chord + (self.tip_chord - self.root_chord) * np.abs(y) / self.semispan

    def grid(
        self,
        chordwise: int,
        spanwise: int,
        *,
        symmetric: bool = False,
        symmetry: Symmetry | int | None = None,
        chord_divisions: Sequence[float] | None = None,
    ) -> BoxGrid:
        """Cut the planform into boxes.

        Parameters
        ----------
        chordwise : int
            Boxes per strip (equal fractions of the local chord unless
            ``chord_divisions`` is given).
        spanwise : int
            Equal-width strips over the semispan (per half).
        symmetric : bool
            False: the full span (the half mirrored about y = 0, 2 spanwise
            strips in all). True: the starboard half with a symmetry plane,
            symmetric motion (``symmetry=Symmetry.SYMMETRIC``).
        symmetry : Symmetry, optional
            The starboard half alone, as Nastran's AERO ``SYMXZ`` says:
            ``SYMMETRIC`` or ``ANTISYMMETRIC`` motion about a symmetry plane at
            y = 0, or ``NONE``, the half wing without any image. Given, it
            replaces ``symmetric``.
        chord_divisions : sequence of float, optional
            Box edges as fractions of the local chord, from 0 to 1.

        Returns
        -------
        BoxGrid
        """
        edges = _divisions(chordwise, chord_divisions)
        if not isinstance(spanwise, int | np.integer) or spanwise < 1:
            raise ValueError(f"spanwise must be a whole number >= 1, got {spanwise!r}")
        if symmetry is None:
            half, symmetry = symmetric, Symmetry.SYMMETRIC if symmetric else Symmetry.NONE
        else:
            symmetry = Symmetry.of(symmetry)
            if symmetric and symmetry is Symmetry.NONE:
                raise ValueError(
                    "symmetric=True asks for a symmetry plane and symmetry=Symmetry.NONE "
                    "for none: give one of them"
                )
            half = True
        width = self.semispan / spanwise
        strips = np.arange(0 if half else -spanwise, spanwise)
        y = (strips + 0.5) * width
        le = self.leading_edge(y)[:, None]
        chord = self.chord(y)[:, None]
        start = le + chord * edges[:-1]
        eps = chord * np.diff(edges)
        shape = (len(strips), len(edges) - 1)
        yy = np.broadcast_to(y[:, None], shape).ravel()
        return BoxGrid(
            load_points=np.column_stack([(start + 0.25 * eps).ravel(), yy]),
            downwash_points=np.column_stack([(start + 0.75 * eps).ravel(), yy]),
            areas=(eps * width).ravel(),
            chords=np.broadcast_to(eps, shape).ravel().copy(),
            strip=np.broadcast_to(strips[:, None], shape).ravel().astype(np.int64),
            strip_width=float(width),
            symmetry=symmetry,
        )


@dataclass(frozen=True)
class Airfoil:
    """A flat airfoil in two-dimensional flow (infinite span), leading edge at x = 0.

    Attributes
    ----------
    chord : float
        Chord length.
    """

    chord: float

    def __post_init__(self) -> None:
        if not np.isfinite(self.chord) or self.chord <= 0:
            raise ValueError(f"chord must be positive and finite, got {self.chord!r}")

    def grid(
        self, chordwise: int, *, chord_divisions: Sequence[float] | None = None
    ) -> AirfoilGrid:
        """Cut the chord into boxes (Section VI: a load at each box's 1/4 chord, a
        downwash point at its 3/4 chord).

        Parameters
        ----------
        chordwise : int
            Number of boxes (equal unless ``chord_divisions`` is given).
        chord_divisions : sequence of float, optional
            Box edges as fractions of the chord, from 0 to 1.

        Returns
        -------
        AirfoilGrid
            One strip, per unit span (``strip_width = 1``, ``areas`` = box chords).
        """
        edges = self.chord * _divisions(chordwise, chord_divisions)
        eps = np.diff(edges)
        zero = np.zeros(len(eps))
        return AirfoilGrid(
            load_points=np.column_stack([edges[:-1] + 0.25 * eps, zero]),
            downwash_points=np.column_stack([edges[:-1] + 0.75 * eps, zero]),
            areas=eps.copy(),
            chords=eps,
            strip=np.zeros(len(eps), dtype=np.int64),
            strip_width=1.0,
        )

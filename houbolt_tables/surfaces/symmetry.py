"""Symmetry of motion about the plane y = 0, as Nastran's AERO card's ``SYMXZ``.

A grid holds its symmetry (``BoxGrid.symmetry``). With a symmetry plane
(``SYMMETRIC`` or ``ANTISYMMETRIC``) it holds the starboard half only, and the
port half moves either as the mirror image of the starboard half (symmetric:
heave, pitch, wing bending) or as its negative (antisymmetric: roll); matrices
and modes on such a grid each hold one of the two, and they must agree. With
``NONE`` the grid is the boxes as given and nothing else (a full span, an
airfoil, or a half wing analysed without its image, Nastran's SYMXZ = 0), and
its modes may move in any way.
"""

from __future__ import annotations

import enum
import numbers

__all__ = ["Symmetry"]


class Symmetry(enum.IntEnum):
    """Symmetry of motion about the plane y = 0 (Nastran ``SYMXZ``: 1, -1, 0)."""

    SYMMETRIC = 1
    """Port half the mirror image of the starboard half (images of loads added)."""
    ANTISYMMETRIC = -1
    """Port half the negative mirror image (images of loads subtracted)."""
    NONE = 0
    """No symmetry plane: the boxes as given, without images."""

    @classmethod
    def of(cls, value: Symmetry | int, name: str = "symmetry") -> Symmetry:
        """``value`` as a :class:`Symmetry`: a member, or its number 1, -1 or 0.

        Raises
        ------
        ValueError
            For anything else (booleans included: True would read as SYMMETRIC).
        """
        if isinstance(value, bool) or not isinstance(value, numbers.Integral):
            raise ValueError(
                f"{name} must be a houbolt_tables.Symmetry (SYMMETRIC, ANTISYMMETRIC or NONE), "
                f"got {value!r}"
            )
        try:
            return cls(int(value))
        except ValueError:
            raise ValueError(
                f"{name} must be Symmetry.SYMMETRIC (1), ANTISYMMETRIC (-1) or NONE (0), "
                f"got {value!r}"
            ) from None

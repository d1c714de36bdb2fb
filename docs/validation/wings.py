"""The full-span wings of the assembly-time measurement (those of ``bench/run.py``)."""

from __future__ import annotations

#: Box count -> (chordwise, spanwise boxes per half) of the full-span grids.
SIZES = {100: (10, 5), 400: (20, 10), 1600: (40, 20), 3600: (60, 30), 6400: (100, 32)}
#: Name -> (description, ``Planform.trapezoid`` arguments: root chord, tip chord,
#: semispan, leading-edge sweep in degrees).
WINGS = {
    "uniform": ("rectangle, chord 1, semispan 1", (1.0, 1.0, 1.0, 0.0)),
    "swept": ("taper 0.4, leading edge 30 deg, root chord 1, semispan 1", (1.0, 0.4, 1.0, 30.0)),
}

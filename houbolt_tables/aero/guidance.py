"""Grid guidance of Section VII: interval sizes that resolve the flow's wavelengths.

Three chordwise frequencies appear in the kernel (Section VII): omega/U, and
the acoustic omega M/(U(1 +- M)); the shortest wavelengths are
``2 pi U/omega`` and ``2 pi U (1 - M)/(omega M)``. With at least 12 intervals a
wavelength, and k = omega c/(2U),

    eps/c <= pi/(12 k)  and  eps/c <= pi (1 - M)/(12 k M),

the first governing for M <= 1/2. Spanwise the one frequency omega M/(U beta)
gives ``lambda/c <= pi sqrt(1 - M^2)/(12 k M)``. Independently of frequency
the report asks for at least 4 chordwise and 4 spanwise intervals.
"""

from __future__ import annotations

import math

__all__ = ["MIN_INTERVALS", "recommend_grid"]

#: Fewest chordwise and spanwise intervals that represent a motion (Section VII).
MIN_INTERVALS = 4


def recommend_grid(k: float, mach: float, chord: float) -> dict[str, float | int]:
    """Largest box length and strip width for reduced frequency k and Mach number M.

    Parameters
    ----------
    k : float
        Reduced frequency ``omega chord / (2 U)``, >= 0.
    mach : float
        Mach number, 0 <= M < 1.
    chord : float
        The chord that defines k; lengths come out in its unit.

    Returns
    -------
    dict
        ``max_box_length`` (the shorter of pi c/(12 k) and pi c (1-M)/(12 k M)),
        ``max_strip_width`` (pi c sqrt(1-M^2)/(12 k M)); infinite where the
        frequency sets no limit (k = 0, or M = 0 for the second terms);
        ``min_chordwise`` and ``min_spanwise``, the report's 4 intervals.
    """
    for name, value in (("k", k), ("mach", mach), ("chord", chord)):
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value!r}")
    if k < 0:
        raise ValueError(f"k must be >= 0, got {k}")
    if not 0 <= mach < 1:
        raise ValueError(f"mach must satisfy 0 <= mach < 1 (subsonic), got {mach}")
    if chord <= 0:
        raise ValueError(f"chord must be positive, got {chord}")
    base = math.pi * chord / (12 * k) if k > 0 else math.inf
    acoustic = base * (1 - mach) / mach if mach > 0 else math.inf
    strip = base * math.sqrt(1 - mach**2) / mach if mach > 0 else math.inf
    return {
        "max_box_length": min(base, acoustic),
        "max_strip_width": strip,
        "min_chordwise": MIN_INTERVALS,
        "min_spanwise": MIN_INTERVALS,
    }

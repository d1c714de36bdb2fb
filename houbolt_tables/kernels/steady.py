"""Closed forms of the steady strip-averaged kernel (eqs 43, 45, 68, any M).

They need no quadrature, so both the generator (to test against and to
normalize what it tabulates) and the runtime (to undo that normalization)
use these functions.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from houbolt_tables import _validate

_FOUR_PI = 4.0 * np.pi


def _antiderivative(x: NDArray, y: NDArray, beta2: NDArray) -> NDArray:
    """G(Y) with ``dG/dY = (1 + X/R) / (4 pi Y^2)``, in a cancellation-free form.

    ``G = (1/4pi) (-1/Y - R/(X Y))``; upstream (X < 0) the two terms nearly
    cancel and are combined into ``beta^2 Y / (|X| (R + |X|))``.
    """
    r = np.sqrt(x**2 + beta2 * y**2)
    ax = np.abs(x)
    upstream = beta2 * y / (ax * (r + ax))
    downstream = -(x + r) / (x * y)
    return np.where(x < 0, upstream, downstream) / _FOUR_PI


def steady_kbar(x: ArrayLike, n: ArrayLike, mach: ArrayLike) -> NDArray[np.float64]:
    """Steady strip-averaged kernel in closed form (eqs 45 and 68, any M).

    Parameters
    ----------
    x : array_like
        Chordwise offset X = (x_downwash - x_load) / lambda, nonzero for n = 0.
    n : array_like of int
        Strip offset (receiving minus loaded strip); F is even in n.
    mach : array_like
        Mach number, 0 <= M < 1.

    Returns
    -------
    ndarray of float
        ``F = rho U lambda^2 Kbar`` at kappa = 0, the broadcast shape of the
        inputs: ``G(n + 1/2) - G(n - 1/2)`` for n != 0 and ``2 G(1/2)`` for
        n = 0, with ``G(Y) = (1/4pi) (-1/Y - sqrt(X^2 + beta^2 Y^2) / (X Y))``.
    """
    n = np.abs(_validate.strips(n))
    x = _validate.offsets(x, n)
    mach = _validate.machs(mach)
    return strip_average(x, n, 1.0 - mach**2)


def strip_average(x: NDArray, n: NDArray, beta2: NDArray) -> NDArray[np.float64]:
    """:func:`steady_kbar` of unchecked arrays: x != 0, integer n >= 0, beta^2 = 1 - M^2.

    The steady kernel depends on M through beta^2 only, so tables may pad
    their Mach axis below M = 0 with it. For n != 0 the difference
    ``G(b) - G(a)`` (a, b = n -+ 1/2) is taken in the form
    ``(1/4pi)(1/a - 1/b)[1 + X (1/a + 1/b)/(S_a + S_b)]``, ``S_Y = R/Y``, whose
    bracket upstream is ``sum_Y beta^2/(S_Y + |X|/Y) / (S_a + S_b)``: nothing
    cancels, at any |X| or n, and X = 0 is allowed there.
    """
    x, n, beta2 = np.broadcast_arrays(x, n, beta2)
    # X = 0 is allowed off the load strip, where the centre form is not used.
    centre = 2.0 * _antiderivative(np.where(n == 0, x, 1.0), np.full(x.shape, 0.5), beta2)
    a = np.where(n == 0, 0.5, n - 0.5)
    b = n + 0.5
    sa, sb = np.sqrt(x**2 / a**2 + beta2), np.sqrt(x**2 / b**2 + beta2)
    ax = np.abs(x)
    upstream = (beta2 / (sa + ax / a) + beta2 / (sb + ax / b)) / (sa + sb)
    downstream = 1.0 + x * (1.0 / a + 1.0 / b) / (sa + sb)
    strips = (1.0 / a - 1.0 / b) * np.where(x < 0, upstream, downstream) / _FOUR_PI
    return np.where(n == 0, centre, strips)


def steady_wake(n: ArrayLike) -> NDArray[np.float64]:
    """Steady wake constant ``C_n(kappa = 0)``: the limit of F far downstream.

    ``(1/2pi) (1/(n - 1/2) - 1/(n + 1/2))`` for n != 0 and, for the finite
    part on the load strip, ``-2/pi`` (eq 61b, exact at kappa = 0).
    """
    n = np.abs(_validate.strips(n)).astype(float)
    safe = np.where(n == 0, 1.0, n)
    return np.where(n == 0, -2.0 / np.pi, (1.0 / (safe - 0.5) - 1.0 / (safe + 0.5)) / (2 * np.pi))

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
        Chordwise offset X = (x_downwash - x_load) / lambda, nonzero.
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
    x = _validate.offsets(x)
    n = np.abs(_validate.strips(n))
    mach = _validate.machs(mach)
    x, n, mach = np.broadcast_arrays(x, n, mach)
    beta2 = 1.0 - mach**2
    upper = _antiderivative(x, n + 0.5, beta2)
    lower = _antiderivative(x, np.where(n == 0, 0.5, n - 0.5), beta2)
    return np.where(n == 0, 2.0 * upper, upper - lower)


def steady_wake(n: ArrayLike) -> NDArray[np.float64]:
    """Steady wake constant ``C_n(kappa = 0)``: the limit of F far downstream.

    ``(1/2pi) (1/(n - 1/2) - 1/(n + 1/2))`` for n != 0 and, for the finite
    part on the load strip, ``-2/pi`` (eq 61b, exact at kappa = 0).
    """
    n = np.abs(_validate.strips(n)).astype(float)
    safe = np.where(n == 0, 1.0, n)
    return np.where(n == 0, -2.0 / np.pi, (1.0 / (safe - 0.5) - 1.0 / (safe + 0.5)) / (2 * np.pi))

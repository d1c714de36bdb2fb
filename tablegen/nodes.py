"""Axis nodes that are the same on every machine.

numpy's transcendental functions (``log``, ``exp``, ``tanh``, ...) may differ in
the last bit from one CPU or library build to the next (SIMD implementations
round differently), so a table whose nodes came from them would have other
nodes elsewhere, and other kernel values at them. Here every transcendental
function of a node is evaluated in multiple precision (mpmath) and rounded
once to float64: the correctly rounded value, identical everywhere. Uniform
axes are built from their float64 ends with IEEE arithmetic (``+`` and ``*``
are correctly rounded on every platform), in one fixed order.
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import mpmath
import numpy as np
from numpy.typing import ArrayLike, NDArray

#: Decimal digits of the multiple-precision evaluation: far beyond float64, so
#: that rounding the result once gives the correctly rounded value.
DIGITS = 40


def _rounded(function: Callable, values: ArrayLike, *args: float) -> NDArray[np.float64]:
    """``function(v, *args)`` (an mpmath function of an mpf) at each value, correctly
    rounded; read-only, and computed once per process for the same values (a table
    build asks for the same nodes in every chunk)."""
    values = np.asarray(values, dtype=float)
    return _evaluated(function, args, values.tobytes(), values.shape)


@functools.lru_cache(maxsize=256)
def _evaluated(function: Callable, args: tuple, data: bytes, shape: tuple) -> NDArray:
    with mpmath.workdps(DIGITS):
        out = [float(function(mpmath.mpf(float(v)), *args)) for v in np.frombuffer(data)]
    result = np.array(out, dtype=float).reshape(shape)
    result.flags.writeable = False
    return result


def log(x: ArrayLike) -> NDArray[np.float64]:
    """Natural logarithm, correctly rounded."""
    return _rounded(mpmath.log, x)


def exp(x: ArrayLike) -> NDArray[np.float64]:
    """Exponential, correctly rounded."""
    return _rounded(mpmath.exp, x)


def asinh(x: ArrayLike) -> NDArray[np.float64]:
    """Inverse hyperbolic sine, correctly rounded."""
    return _rounded(mpmath.asinh, x)


def atanh(x: ArrayLike) -> NDArray[np.float64]:
    """Inverse hyperbolic tangent, correctly rounded."""
    return _rounded(mpmath.atanh, x)


def tanh(x: ArrayLike) -> NDArray[np.float64]:
    """Hyperbolic tangent, correctly rounded."""
    return _rounded(mpmath.tanh, x)


def uniform(lo: float, hi: float, count: int, pad: int) -> NDArray[np.float64]:
    """``count`` uniform nodes from ``lo`` to ``hi`` plus ``pad`` beyond each end:
    ``lo + step i`` for ``i = -pad .. count + pad - 1``, ``step = (hi - lo)/(count - 1)``
    (IEEE arithmetic only)."""
    step = (hi - lo) / (count - 1)
    return lo + step * np.arange(-pad, count + pad)


def kappa_coordinate(kappa: float, kappa0: float, kappa1: float) -> float:
    """``tau = asinh(kappa/kappa0) + kappa/kappa1`` of one value, each term correctly
    rounded and then added (the order :func:`houbolt_tables.lookup.strip.layout.kappa_coordinate`
    uses)."""
    return float(asinh(kappa / kappa0)) + kappa / kappa1


def kappa_from_coordinate(tau: ArrayLike, kappa0: float, kappa1: float) -> NDArray[np.float64]:
    """kappa with ``asinh(kappa/kappa0) + kappa/kappa1 = tau`` exactly, correctly rounded
    (the function is odd and increasing, so the root is unique)."""
    return _rounded(_kappa_root, tau, kappa0, kappa1)


def _kappa_root(tau: mpmath.mpf, kappa0: float, kappa1: float) -> mpmath.mpf:
    if tau == 0:
        return mpmath.mpf(0)
    k0, k1 = mpmath.mpf(kappa0), mpmath.mpf(kappa1)
    guess = min(k0 * mpmath.sinh(abs(tau)), k1 * abs(tau))
    kappa = mpmath.findroot(lambda k: mpmath.asinh(k / k0) + k / k1 - abs(tau), guess)
    return mpmath.sign(tau) * kappa

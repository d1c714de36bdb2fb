"""The tabulated quantity: the kernel with its fast variations divided out.

Upstream of the load (X < 0) the kernel is, for every strip, an acoustic phase
times a smooth amplitude; downstream (X > 0) it is the wake term
``exp(-i kappa X) C_n`` (eqs 59, 62b) minus a part of the same kind. Dividing
the phase and the steady closed form out leaves ``T``, of order one and
smooth in log|X|, kappa and M, which is what a table holds:

    X < 0:  T = F exp(-i phi) / Fs
    X > 0:  T = (exp(-i kappa X) C_n - F) exp(-i phi) / (Cs_n - Fs)

with ``phi = kappa M (M X - sqrt(X^2 + beta^2 n^2)) / beta^2`` (the retarded
phase of eq 42 at the strip centre), ``Fs`` the steady kernel and ``Cs_n``
the steady wake constant (:mod:`houbolt_tables.steady`), both positive
nonzero divisors on their side.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from houbolt_tables.steady import steady_kbar, steady_wake


def acoustic_phase(x: NDArray, n: NDArray, kappa: NDArray, mach: NDArray) -> NDArray:
    """``phi = kappa M (M X - R) / beta^2``, ``R = sqrt(X^2 + beta^2 n^2)``."""
    beta2 = 1.0 - mach**2
    return kappa * mach * (mach * x - np.sqrt(x**2 + beta2 * n**2)) / beta2


def _parts(x, n, kappa, mach):
    rotate = np.exp(-1j * acoustic_phase(x, n, kappa, mach))
    steady = steady_kbar(x, n, mach)
    scale = np.where(x < 0, steady, steady_wake(n) - steady)
    return rotate, scale, np.exp(-1j * kappa * x)


def encode(f, x, n, kappa, mach, wake) -> NDArray[np.complex128]:
    """``T`` from the kernel ``f`` and the wake constant ``wake`` = C_n(kappa)."""
    rotate, scale, wake_phase = _parts(x, n, kappa, mach)
    return np.where(x < 0, f, wake_phase * wake - f) * rotate / scale


def decode(t, x, n, kappa, mach, wake) -> NDArray[np.complex128]:
    """The kernel F from ``T`` (inverse of :func:`encode`)."""
    rotate, scale, wake_phase = _parts(x, n, kappa, mach)
    rest = t * scale / rotate
    return np.where(x < 0, rest, wake_phase * wake - rest)

"""The tabulated quantity: the kernel with its fast variations divided out.

Upstream of the load (X < 0) the kernel is, for every strip, an acoustic phase
times a smooth amplitude. Downstream (X > 0) it is that too near the load
(for n != 0 the kernel is smooth through X = 0), while far behind it the wake
term ``exp(-i kappa X) C_n`` (eqs 59, 62b) dominates and what is left after
subtracting it is again phase times amplitude. Dividing the phase and a
steady closed form out leaves ``T``, of order one and smooth in log|X|,
kappa and M, which is what a table holds:

    T = (F - w exp(-i kappa X) C_n) exp(-i phi) / S

* ``phi = kappa M (M X - sqrt(X^2 + beta^2 n^2)) / beta^2``, the retarded
  phase of eq 42 at the strip centre;
* ``w`` = 0 upstream; downstream ``w = X^4 / (X^4 + (h n)^4)`` for n != 0,
  which hands over from the near form to the wake form, and w = 1 on the
  load strip n = 0. The hand-over point h is 0.45 (transform v2): where
  the near form's interpolation error meets that of the wake form's tail
  ``(1 - w) C_n exp(-i kappa X)``, which oscillates too fast for the log|X|
  nodes at large kappa and falls only like ``(h n / X)^4`` (v1, h = 0.7, left
  2.8e-5 at n = 2, kappa = 2, X ~ 10; measured on the default nodes);
* ``S = Fs`` upstream and ``(1 - w) Fs + w (Cs_n - Fs)`` downstream, with
  ``Fs`` the steady kernel and ``Cs_n`` the steady wake constant
  (:mod:`houbolt_tables.kernels.steady`): positive on both sides, the size of what
  it divides.

For n != 0 the kernel is smooth through X = 0, and tables hold it there
(the "bridge", on uniform nodes of X) with only the phase and the steady
kernel divided out, the same on both sides of the load:

    T_bridge = F exp(-i phi) / Fs        (n != 0, |X| small)

The functions take checked arrays (integer n >= 0) and accept -1 < M < 1, so
that tables can pad their axes beyond M = 0; for kappa < 0 (the mirror image
that pads the kappa axis), ``T(-kappa) = conj(T(kappa))``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from houbolt_tables.kernels.steady import steady_wake, strip_average

#: Downstream hand-over point from the near form to the wake form, in strips per n,
#: of each version of the tabulated quantity (the name a table file records).
HANDOVERS = {"phase-steady-wake-handover-v1": 0.7, "phase-steady-wake-handover-v2": 0.45}
#: The version the generator writes.
CURRENT = "phase-steady-wake-handover-v2"
HANDOVER = HANDOVERS[CURRENT]
HANDOVER_POWER = 4


def acoustic_phase(x: NDArray, n: NDArray, kappa: NDArray, mach: NDArray) -> NDArray:
    """``phi = kappa M (M X - R) / beta^2``, ``R = sqrt(X^2 + beta^2 n^2)``."""
    beta2 = 1.0 - mach**2
    return kappa * mach * (mach * x - np.sqrt(x**2 + beta2 * n**2)) / beta2


def wake_weight(x: NDArray, n: NDArray, handover: float = HANDOVER) -> NDArray:
    """``w``: how much of the wake term is subtracted before tabulating."""
    # Capped so that the power cannot overflow (w is 0 to round-off there).
    ratio = np.minimum(handover * np.maximum(n, 1) / np.where(x > 0, x, 1.0), 1e30)
    ratio = ratio**HANDOVER_POWER
    return np.where(x <= 0, 0.0, np.where(n == 0, 1.0, 1.0 / (1.0 + ratio)))


def _parts(x, n, kappa, mach, handover):
    steady = strip_average(x, n, 1.0 - mach**2)
    w = wake_weight(x, n, handover)
    scale = np.where(x < 0, steady, (1.0 - w) * steady + w * (steady_wake(n) - steady))
    rotate = np.exp(-1j * acoustic_phase(x, n, kappa, mach))
    return w * np.exp(-1j * kappa * x), rotate, scale


def encode(f, x, n, kappa, mach, wake, handover: float = HANDOVER) -> NDArray[np.complex128]:
    """``T`` from the kernel ``f`` and the wake constant ``wake`` = C_n(kappa)."""
    wake_part, rotate, scale = _parts(x, n, kappa, mach, handover)
    return (f - wake_part * wake) * rotate / scale


def decode(t, x, n, kappa, mach, wake, handover: float = HANDOVER) -> NDArray[np.complex128]:
    """The kernel F from ``T`` (inverse of :func:`encode`; ``|rotate| = 1``)."""
    wake_part, rotate, scale = _parts(x, n, kappa, mach, handover)
    return t * scale * np.conj(rotate) + wake_part * wake


def encode_bridge(f, x, n, kappa, mach) -> NDArray[np.complex128]:
    """``T_bridge`` from the kernel ``f`` (n != 0; X = 0 allowed)."""
    rotate = np.exp(-1j * acoustic_phase(x, n, kappa, mach))
    return f * rotate / strip_average(x, n, 1.0 - mach**2)


def decode_bridge(t, x, n, kappa, mach) -> NDArray[np.complex128]:
    """The kernel F from ``T_bridge`` (inverse of :func:`encode_bridge`)."""
    unrotate = np.exp(1j * acoustic_phase(x, n, kappa, mach))
    return t * strip_average(x, n, 1.0 - mach**2) * unrotate

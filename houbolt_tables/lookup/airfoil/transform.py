"""The tabulated quantity of the two-dimensional (Possio) kernel table.

The 2-D kernel scales exactly: ``X F2D(X; kappa, M) = P(q, M)`` with
``q = kappa X`` (:mod:`houbolt_tables.kernels.airfoil`), so one table over (q, M)
serves every frequency and length unit. Far downstream ``P`` is dominated by
the wake term ``-(q/2) e^{-iq}`` (the same for every M); beyond it, on either
side, ``P`` is an acoustic phase ``e^{i phi}`` times an amplitude falling like
``|q|^{-1/2}``, and near the load it tends to ``-beta/(2 pi)`` (the steady
kernel, lift slope 2 pi / beta). Dividing these out leaves

    T2 = (P + [q > 0] (q/2) e^{-iq}) e^{-i phi} / S,
    phi = q M (M - sign q) / beta^2,     S = -(beta / 2pi) (1 + |q|)^{-1/2},

of order one (1 at q -> 0) and smooth in log|q| on each side of the load.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def _parts(q: NDArray, mach: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    beta2 = 1.0 - mach**2
    wake = np.where(q > 0, 0.5 * q * np.exp(-1j * q), 0.0)
    rotate = np.exp(-1j * q * mach * (mach - np.sign(q)) / beta2)
    scale = -np.sqrt(beta2) / (2 * np.pi) / np.sqrt(1.0 + np.abs(q))
    return wake, rotate, scale


def encode(p: NDArray, q: NDArray, mach: NDArray) -> NDArray[np.complex128]:
    """``T2`` from ``P = X F2D`` at ``q = kappa X`` (q != 0)."""
    wake, rotate, scale = _parts(q, mach)
    return (p + wake) * rotate / scale


def decode(t: NDArray, q: NDArray, mach: NDArray) -> NDArray[np.complex128]:
    """``P = X F2D`` from ``T2`` (inverse of :func:`encode`)."""
    wake, rotate, scale = _parts(q, mach)
    return t * scale / rotate - wake

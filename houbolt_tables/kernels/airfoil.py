"""The two-dimensional (infinite-span) kernel: its closed-form part (eq 67; Possio).

Summed over all strips, the strip-averaged kernel becomes the kernel of an
airfoil in two-dimensional flow, per unit span (lengths in any unit, ``nu`` =
omega / U per that unit, the argument ``omega_over_u``, where 3-D tables take the
dimensionless ``kappa = omega lambda / U``; ``beta^2 = 1 - M^2``, ``a = nu / beta^2``):

    F2D(X) = (beta^2/4pi) e^{-i nu X} FP Int_{-inf}^{X} g(xi) e^{i a xi} dxi,
    g(xi) = -(i pi mu / beta) H1^(2)(mu |xi|) / |xi|,   mu = nu M / beta^2.

``g = (2/beta)/xi^2 + (a log-singular, integrable rest)``. The ``1/xi^2`` part
integrates in closed form (:func:`singular_part`); at M = 0 the rest vanishes
and ``singular_part`` is the whole kernel, eq 67 in its E1 form
(:func:`incompressible`). For M > 0 the rest is an ordinary integral, which
the generator tabulates.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from houbolt_tables import _validate

__all__ = ["incompressible", "singular_part"]


def singular_part(x: ArrayLike, omega_over_u: ArrayLike, mach: ArrayLike) -> NDArray[np.complex128]:
    """Closed-form part of the 2-D kernel: the ``(2/beta) / xi^2`` term of ``g``.

    With ``nu = omega / U`` and ``a = nu / beta^2``:
    ``(beta/2pi) [ -e^{i(a - nu)X}/X + i a e^{-i nu X} (i pi [X > 0] - E1(-i a X)) ]``,
    the finite part at xi = 0 of ``(beta/2pi) e^{-i nu X} Int_{-inf}^X e^{i a xi}/xi^2 dxi``.

    Parameters
    ----------
    x : array_like
        Offset of the downwash point behind the load (nonzero), any length unit.
    omega_over_u : array_like
        ``omega / U`` in the inverse of that unit, >= 0.
    mach : array_like
        Mach number, 0 <= M < 1.

    Returns
    -------
    ndarray of complex
        Per unit span, in the inverse of the length unit; steady
        (omega_over_u = 0) it is ``-beta / (2 pi X)``.
    """
    from scipy.special import exp1  # complex E1; loaded on first use

    x = _validate.offsets(x)
    nu = _validate.frequencies(omega_over_u, name="omega_over_u")
    x, nu, mach = np.broadcast_arrays(x, nu, _validate.machs(mach))
    beta2 = 1.0 - mach**2
    beta = np.sqrt(beta2)
    a = nu / beta2
    steady = -np.exp(1j * (a - nu) * x) / x
    moving = nu > 0
    # E1(-i a X) diverges like -log(a X) as nu -> 0, but a E1 -> 0: no term at nu = 0.
    e1 = exp1(np.where(moving, -1j * a * x, 1.0))
    wake = np.where(x > 0, 1j * np.pi, 0.0)
    oscillating = np.where(moving, 1j * a * np.exp(-1j * nu * x) * (wake - e1), 0.0)
    return beta / (2 * np.pi) * (steady + oscillating)


def incompressible(x: ArrayLike, omega_over_u: ArrayLike) -> NDArray[np.complex128]:
    """The 2-D kernel at M = 0 (eq 67, E1 form; exact).

    With ``nu = omega / U``: ``-1/(2 pi X) - (i nu/2pi) e^{-i nu X} E1(-i nu X)
    - (nu/2) e^{-i nu X} [X > 0]``.
    """
    return singular_part(x, omega_over_u, 0.0)

"""The compressible two-dimensional (Possio) kernel by direct quadrature.

Per unit span, with lengths in any unit, ``kappa = omega / U`` in the inverse unit,
``beta^2 = 1 - M^2``, ``a = kappa / beta^2``, ``mu = kappa M / beta^2`` and time factor
``exp(+i omega t)`` (conventions of ``docs/theory.md`` §9), the two-dimensional kernel is

    F2D(X) = (beta^2/4pi) e^{-i kappa X} FP Int_{-inf}^{X} g(xi) e^{i a xi} dxi,
    g(xi) = -(i pi mu / beta) H1^(2)(mu |xi|) / |xi|.

Its ``(2/beta)/xi^2`` part is integrated in closed form by
:func:`houbolt_tables.kernels.airfoil.singular_part` (at M = 0 that is the whole kernel,
eq 67). This module computes the rest, the ordinary integral

    R(X) = (beta^2/4pi) e^{-i kappa X} Int_{-inf}^{X} [g(xi) - (2/beta)/xi^2] e^{i a xi} dxi,

and :func:`kbar2d` = ``singular_part + R``.

Method
------
With ``t = kappa xi``, ``q = kappa X``, ``m = M / beta^2`` and ``b = 1 / beta^2``,

    R = kappa * (-i beta m^2 / 4) e^{-i q} Int_{-inf}^{q} phi(m |t|) e^{i b t} dt,
    phi(z) = [H1^(2)(z) - 2i / (pi z)] / z,

so ``X R`` depends on ``q`` and M only. ``phi`` is summed from its power series
(Abramowitz and Stegun 9.1.10-11; logarithmic at z = 0) for ``|z| <= 2`` and taken from
``scipy.special.hankel2`` beyond, where the subtraction loses nothing. One pass gives a
whole row of X values: Gauss-Legendre panels on the real axis between consecutive
breakpoints (the requested q values, plus edges that double in size away from the log
singularity at t = 0 down to 1e-22, and are at most one wavelength of the fastest
oscillation long), summed cumulatively from the far upstream end; the part upstream of
``t0 = min(q) - 4`` (or -4) is one integral along the vertical ray ``t = t0 + i s``,
``s >= 0``, on which both ``e^{i b t}`` and ``H1^(2)(m (-t)) ~ e^{i m t}`` decay
exponentially (the real-axis tail oscillates like ``e^{i t/(1-M)} |t|^{-3/2}``, for
which an oscillatory-weight quadrature is not reliable at tight tolerance).

Accuracy
--------
Against an independent 30-digit mpmath evaluation of the definition at 35 points
(``tests/data/possio_kernel_mpmath.csv``; 1e-5 <= |kappa X| <= 64, 0.05 <= kappa <= 20,
0.1 <= M <= 0.95): ``|kbar2d - F2D| <= 1.3e-15 (|F2D| + kappa)`` and ``<= 2e-12 |F2D|``
(the latter upstream, where ``|F2D|`` is ~1e-5 kappa); the target is 1e-10. Doubling
every quadrature order changes a row by <= 1e-15 (|F2D| + kappa) up to M = 0.95
(4e-15 at M = 0.99). At M = 0 or kappa = 0 the remainder is exactly zero. A row of 400
X values with |kappa X| <= 64 costs 2-5 ms; the cost grows with the span of kappa X
over the upstream wavelength ``2 pi (1 - M)``.

Far field (checked numerically, see ``tests/test_kernel2d.py``):
``e^{i kappa X} F2D -> -kappa/2`` as X -> +inf for every M (exactly: the finite-part
Fourier transform of ``H1^(2)(mu |xi|)/|xi|`` at ``a`` is ``-2i sqrt(a^2 - mu^2)/mu``,
and ``sqrt(a^2 - mu^2) = kappa/beta``). Beyond the wake term, for M > 0,

    X -> +inf:  F2D + (kappa/2) e^{-i kappa X} ~ c (1 + M) X^{-3/2} e^{-i kappa M X/(1+M)},
    X -> -inf:  F2D ~ c (1 - M) |X|^{-3/2} e^{+i kappa M X/(1-M)},
    c = -(1/4) sqrt(2M/(pi kappa)) e^{3 pi i/4},

both with relative corrections O(1/(kappa X)); at M = 0 both are ``-i/(2 pi kappa X^2)``
(non-uniform in M: the |X|^{-3/2} law sets in where ``mu |X| >> 1``).
"""

from __future__ import annotations

from functools import cache

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.special import digamma, gammaln, hankel2

from houbolt_tables import _validate
from houbolt_tables.kernels.airfoil import singular_part

__all__ = ["kbar2d", "remainder", "remainder_row"]

_SERIES_TERMS = 16  # of phi's series at |z| <= 2: 1/(k! (k+1)!) < 1e-26 beyond
_SERIES_RADIUS = 2.0
# Gauss-Legendre order by panel length over its local scale (distance to the log
# singularity at t = 0, or one wavelength): at ratio 1 the nearest singularity lies
# 3 half-lengths from the panel centre, and 16 points leave < 1e-16.
_PANEL_ORDERS = ((0.1, 6), (0.25, 8), (0.5, 10), (1.0 + 1e-9, 16))
_INNER = 1e-22  # Int_0^inner |phi| dt ~ 1e-20: the graded edges stop there
_RAY_START = 4.0  # the ray starts at least this far upstream of t = 0 (in q)
_RAY_ORDER = 64
_CHUNK = 8192  # nodes evaluated at once


@cache
def _gauss01(order: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Gauss-Legendre nodes and weights on [0, 1]."""
    nodes, weights = np.polynomial.legendre.leggauss(order)
    return 0.5 * (nodes + 1.0), 0.5 * weights


@cache
def _series_coefficients() -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``c_k = 1/(k! (k+1)!)`` and ``c_k (psi(k+1) + psi(k+2))`` of the J1, Y1 series."""
    k = np.arange(_SERIES_TERMS, dtype=float)
    c = np.exp(-(gammaln(k + 1.0) + gammaln(k + 2.0)))
    return c, c * (digamma(k + 1.0) + digamma(k + 2.0))


def _phi(z: NDArray) -> NDArray[np.complex128]:
    """``phi(z) = [H1^(2)(z) - 2i/(pi z)] / z`` for Re z > 0 (principal branch).

    For ``|z| <= 2`` from ``H1^(2) = J1 - i Y1`` and A&S 9.1.10-11::

        phi = (1/2) S0 [1 - (2i/pi) log(z/2)] + (i/(2pi)) S1,
        S0 = sum c_k w^k, S1 = sum c_k (psi(k+1) + psi(k+2)) w^k, w = -z^2/4,

    where the direct difference would cancel (all digits as z -> 0).
    """
    z = np.asarray(z, dtype=complex)
    out = np.empty(z.shape, dtype=complex)
    near = np.abs(z) <= _SERIES_RADIUS
    zn = z[near]
    c, cd = _series_coefficients()
    w = -0.25 * zn * zn
    s0 = np.full(zn.shape, c[-1], dtype=complex)
    s1 = np.full(zn.shape, cd[-1], dtype=complex)
    for ck, cdk in zip(c[-2::-1], cd[-2::-1], strict=True):  # Horner
        s0 = s0 * w + ck
        s1 = s1 * w + cdk
    out[near] = 0.5 * s0 * (1.0 - (2j / np.pi) * np.log(0.5 * zn)) + (0.5j / np.pi) * s1
    zf = z[~near]
    out[~near] = (hankel2(1, zf) - 2j / (np.pi * zf)) / zf
    return out


def _outward_edges(stop: float, wavelength: float) -> NDArray[np.float64]:
    """Distances from t = 0 out to ``stop``: 0, then edges that double from ``_INNER``
    until a step reaches one wavelength, then steps of one wavelength."""
    edges = [0.0, _INNER]
    d = _INNER
    while d < stop:
        d = min(stop, d + min(d, wavelength))
        edges.append(d)
    return np.asarray(edges)


def _panel_orders(edges: NDArray, wavelength: NDArray) -> NDArray[np.int64]:
    """Gauss-Legendre order of each panel between consecutive (sorted) edges."""
    lengths = np.diff(edges)
    distance = np.minimum(np.abs(edges[:-1]), np.abs(edges[1:]))
    distance = np.where(edges[:-1] * edges[1:] < 0, 0.0, distance)
    with np.errstate(divide="ignore"):
        ratio = lengths / np.minimum(distance, wavelength)  # inf on a panel that touches 0
    orders = np.full(len(lengths), _PANEL_ORDERS[-1][1])
    for limit, order in reversed(_PANEL_ORDERS):
        orders[ratio <= limit] = order
    return orders


def _ray_integral(t0: float, m: float, b: float) -> complex:
    """``Int_{-inf}^{t0} phi(m |t|) e^{i b t} dt`` for t0 < 0, along ``t = t0 + i s``.

    Closing the contour in the upper left quarter plane (no singularity: the branch
    point t = 0 lies to the right) turns it into ``-i Int_0^inf f(t0 + i s) ds``. There
    ``e^{i b t}`` decays like ``e^{-b s}`` and the Hankel part like ``e^{-(b + m) s}``;
    the map ``s = w / (b (1 - w))`` puts the nodes on the slower scale ``1/b <= 1``,
    while the integrand's singularity at ``s = -i |t0|`` is at least 4 away.
    """
    nodes, weights = _gauss01(_RAY_ORDER)
    s = nodes / (b * (1.0 - nodes))
    ds = weights / (b * (1.0 - nodes) ** 2)
    t = t0 + 1j * s
    f = _phi(-m * t) * np.exp(1j * b * t)  # |t| continued as -t: Re(-t) > 0
    return -1j * np.sum(ds * f)


def _cumulative(q: NDArray[np.float64], mach: float) -> NDArray[np.complex128]:
    """``J(q) = Int_{-inf}^{q} phi(m |t|) e^{i b t} dt`` at sorted, distinct, nonzero q."""
    beta2 = 1.0 - mach * mach
    m, b = mach / beta2, 1.0 / beta2
    # Fastest oscillations: e^{i(b + m)t} upstream, and downstream e^{i b t} of the
    # subtracted 1/t^2 term (the Hankel part there turns only at b - m).
    wave_up, wave_down = 2 * np.pi / (b + m), 2 * np.pi / b
    t0 = min(q[0], 0.0) - _RAY_START
    up = -_outward_edges(-t0, wave_up)[::-1]
    down = _outward_edges(q[-1], wave_down)[1:] if q[-1] > 0 else np.empty(0)
    edges = np.concatenate([up, down])
    edges = np.union1d(edges[edges <= q[-1]], q)
    orders = _panel_orders(edges, np.where(edges[1:] > 0, wave_down, wave_up))
    lengths = np.diff(edges)
    sums = np.empty(len(lengths), dtype=complex)
    for order in np.unique(orders):
        sel = np.flatnonzero(orders == order)
        nodes, weights = _gauss01(int(order))
        for block in np.array_split(sel, max(1, len(sel) * int(order) // _CHUNK)):
            t = edges[block, None] + lengths[block, None] * nodes
            f = _phi(m * np.abs(t)) * np.exp(1j * b * t)
            sums[block] = np.sum(f * (lengths[block, None] * weights), axis=-1)
    # From the far upstream end, so that the small tail terms are added first.
    cumulative = _ray_integral(edges[0], m, b) + np.concatenate([[0.0], np.cumsum(sums)])
    return cumulative[np.searchsorted(edges, q)]


def remainder_row(x: ArrayLike, omega_over_u: float, mach: float) -> NDArray[np.complex128]:
    """The remainder ``R(X)`` of the 2-D kernel along one row of fixed (omega_over_u, M).

    Parameters
    ----------
    x : array_like
        Offsets X of the downwash point behind the load, nonzero, any order and sign.
    omega_over_u : float
        ``omega / U`` in the inverse of the length unit of x, >= 0.
    mach : float
        Mach number, 0 <= M < 1.

    Returns
    -------
    ndarray of complex
        ``R = F2D - singular_part``, the shape of x; exactly zero if omega_over_u = 0 or M = 0.
        All values share one quadrature pass (see the module docstring).

    Raises
    ------
    ValueError
        If an argument is NaN or infinite, x = 0, omega_over_u < 0, M is outside [0, 1), or
        omega_over_u or M is not a scalar.
    """
    x = _validate.offsets(x)
    if np.ndim(omega_over_u) != 0 or np.ndim(mach) != 0:
        raise ValueError("remainder_row takes scalar omega_over_u and mach (see remainder)")
    omega_over_u = float(_validate.frequencies(omega_over_u, name="omega_over_u"))
    mach = float(_validate.machs(mach))
    out = np.zeros(x.shape, dtype=complex)
    if omega_over_u == 0.0 or mach == 0.0 or x.size == 0:
        return out  # mu = 0: g is exactly (2/beta)/xi^2
    beta2 = 1.0 - mach * mach
    m = mach / beta2
    q, inverse = np.unique(omega_over_u * x.ravel(), return_inverse=True)
    j = _cumulative(q, mach)
    r = (-0.25j * np.sqrt(beta2) * m * m) * np.exp(-1j * q) * j
    return omega_over_u * r[inverse.ravel()].reshape(x.shape)


def remainder(x: ArrayLike, omega_over_u: ArrayLike, mach: ArrayLike) -> NDArray[np.complex128]:
    """The remainder ``R(X)``, broadcasting like a numpy ufunc.

    Parameters
    ----------
    x, omega_over_u, mach : array_like
        As in :func:`remainder_row`, broadcast together.

    Returns
    -------
    ndarray of complex
        ``R``, the broadcast shape; one :func:`remainder_row` pass per distinct (omega_over_u, M).
    """
    x = _validate.offsets(x)
    omega_over_u, mach = (
        _validate.frequencies(omega_over_u, name="omega_over_u"),
        _validate.machs(mach),
    )
    x, omega_over_u, mach = np.broadcast_arrays(x, omega_over_u, mach)
    out = np.empty(x.shape, dtype=complex)
    flat = out.reshape(-1)
    keys = np.stack([omega_over_u.ravel(), mach.ravel()], axis=-1)
    rows, inverse = np.unique(keys, axis=0, return_inverse=True)
    inverse = inverse.ravel()
    xs = x.ravel()
    for i, (kap, m) in enumerate(rows):
        idx = np.flatnonzero(inverse == i)
        flat[idx] = remainder_row(xs[idx], kap, m)
    return out


def kbar2d(x: ArrayLike, omega_over_u: ArrayLike, mach: ArrayLike) -> NDArray[np.complex128]:
    """The compressible two-dimensional kernel F2D (Possio), per unit span.

    Parameters
    ----------
    x : array_like
        Offset of the downwash point behind the load (downstream positive), nonzero.
    omega_over_u : array_like
        ``omega / U`` in the inverse of the length unit of x, >= 0.
    mach : array_like
        Mach number, 0 <= M < 1.

    Returns
    -------
    ndarray of complex
        ``F2D = singular_part + remainder``, the broadcast shape of the inputs, in the
        inverse length unit (``rho U`` times the downwash of a unit load per unit span,
        Houbolt's sign). Steady it is ``-beta / (2 pi X)``; at M = 0 it is eq 67.
        Accuracy about 1e-13 relative to ``|F2D| + omega_over_u``.

    Raises
    ------
    ValueError
        If an argument is NaN or infinite, x = 0, omega_over_u < 0 or M is outside [0, 1).
    """
    x = _validate.offsets(x)
    omega_over_u, mach = (
        _validate.frequencies(omega_over_u, name="omega_over_u"),
        _validate.machs(mach),
    )
    return singular_part(x, omega_over_u, mach) + remainder(x, omega_over_u, mach)

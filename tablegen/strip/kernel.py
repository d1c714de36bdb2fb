"""The exact modified kernel: point kernel, strip average and wake constant.

Everything is in the nondimensional form of the package: lengths in strip
widths lambda (``X = (x_downwash - x_load) / lambda``, downstream positive),
``kappa = omega lambda / U``, ``beta^2 = 1 - M^2``, time factor
``exp(+i omega t)``, and the value returned is ``F = rho U lambda^2 Kbar``.

The strip average is computed in the even/odd form of the report
(eqs 55-62, with the phase of eq 62a corrected): with
``a = kappa / beta^2`` and ``mu = kappa M / beta^2``, the band-averaged
integrand

    hbar_n(t) = Int_band (beta^2/4pi) R^-3 (1 + i mu R) exp(-i mu R) dY,
    R = sqrt(t^2 + beta^2 Y^2),

is even in t, so that one pair of tail integrals

    P(x1) = Int_{x1}^inf hbar_n(t) exp(-i a t) dt,
    Q(x1) = Int_{x1}^inf hbar_n(t) exp(+i a t) dt

gives a whole row of X values of one strip offset:

    X = -x1 < 0:  Fbar_n = exp(+i kappa x1) P(x1)             (eq 62a)
    X = +x1 > 0:  Fbar_n = exp(-i kappa x1) (C_n - Q(x1))     (eq 62b)

with the wake constant ``C_n`` of eq 59 kept exact (not the small-argument
value -2/pi of eqs 60-61b). The tails are summed over Gauss-Legendre panels
on the real axis up to a point beyond every branch point of hbar_n, then
along a ray into the complex plane on which the oscillation becomes an
exponential decay.
"""

from __future__ import annotations

from functools import cache

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.special import digamma, k1

from houbolt_tables import _validate

# The closed form lives in the runtime, which needs it without quadrature.
from houbolt_tables.kernels.steady import steady_kbar as kbar_steady

__all__ = ["kbar", "kbar_row", "kbar_steady", "kernel", "wake_constant"]

_FOUR_PI = 4.0 * np.pi
# Gauss-Legendre orders. Panels no longer than the local scale of the
# integrand (its distance to the nearest singularity, or one wavelength of
# the oscillation) need at most 16 points for ~1e-15 per panel; shorter
# panels (the ones a requested x value cuts off) need fewer.
_PANEL_ORDERS = ((0.1, 6), (0.25, 8), (0.5, 10), (1.0 + 1e-9, 16))
_BAND_ORDER = 24  # across a strip, variable Y (n != 0, or complex t)
_CORE_ORDER = 32  # across the n = 0 strip, variable v = asinh(beta Y / t)
_RAY_ORDER = 64  # along the complex ray, variable w = s / (s + L)
_SERIES_TERMS = 24  # of the x K_1(x) series, for x <= 2
_T_MIN = 2.0  # the ray never starts closer than this to the origin
_CHUNK = 4096  # t nodes evaluated at once (bounds the temporary arrays)


@cache
def _gauss01(order: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Gauss-Legendre nodes and weights on [0, 1]."""
    nodes, weights = np.polynomial.legendre.leggauss(order)
    return 0.5 * (nodes + 1.0), 0.5 * weights


@cache
def _xk1_series_coefficients() -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Coefficients of x K_1(x) - 1 = (x^2/4) sum_k c_k (x^2/4)^k (2 ln(x/2) - d_k).

    ``c_k = 1 / (k! (k+1)!)``, ``d_k = psi(k+1) + psi(k+2)`` (Abramowitz and
    Stegun 9.6.11 for K_1 multiplied by x).
    """
    k = np.arange(_SERIES_TERMS)
    log_fact = np.cumsum(np.log(np.maximum(k, 1)))
    c = np.exp(-(log_fact + log_fact + np.log(k + 1.0)))
    d = digamma(k + 1.0) + digamma(k + 2.0)
    return c, d


def _xk1_minus_one_over_x2(x: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(x K_1(x) - 1) / x^2`` for 0 < x <= 2, by its series (no cancellation)."""
    c, d = _xk1_series_coefficients()
    q = 0.25 * x[..., None] ** 2
    powers = q ** np.arange(_SERIES_TERMS)
    return 0.25 * np.sum(c * powers * (2.0 * np.log(0.5 * x[..., None]) - d), axis=-1)


def _xk1(x: NDArray[np.float64]) -> NDArray[np.float64]:
    """``x K_1(x)`` for x >= 0, with its limit 1 at x = 0."""
    x = np.asarray(x, dtype=float)
    small = x <= 2.0
    out = np.empty_like(x)
    xs = x[small]
    # x^2 * (finite series) vanishes at x = 0; the floor only keeps log() finite.
    out[small] = 1.0 + xs**2 * _xk1_minus_one_over_x2(np.maximum(xs, 1e-300))
    out[~small] = x[~small] * k1(x[~small])
    return out


# --------------------------------------------------------------------------
# Closed forms
# --------------------------------------------------------------------------


def wake_constant(n: ArrayLike, kappa: ArrayLike) -> NDArray[np.float64]:
    """Exact wake constant ``C_n`` of eqs 58-59 (independent of Mach number).

    ``C_n = (1/2pi) Int_band kappa K_1(kappa |Y|) / |Y| dY`` for n != 0, and
    for the strip that holds the load line its Hadamard finite part

        C_0 = -2/pi + (1/pi) Int_0^{1/2} (kappa Y K_1(kappa Y) - 1) / Y^2 dY,

    which the report (eqs 60-61b) replaces by its small-kappa value -2/pi.

    Parameters
    ----------
    n : array_like of int
        Strip offset.
    kappa : array_like
        Strip reduced frequency, >= 0.

    Returns
    -------
    ndarray of float
        ``C_n``: far downstream, ``F -> C_n exp(-i kappa X)``.
    """
    n = np.abs(_validate.strips(n))
    kappa = _validate.frequencies(kappa)
    n, kappa = np.broadcast_arrays(n, kappa)
    out = np.empty(n.shape)
    centre = n == 0
    out[centre] = _wake_constant_centre(kappa[centre])
    nodes, weights = _gauss01(_BAND_ORDER)
    y = n[~centre, None] - 0.5 + nodes
    out[~centre] = np.sum(weights * _xk1(kappa[~centre, None] * y) / y**2, axis=-1) / (2 * np.pi)
    return out


def _wake_constant_centre(kappa: NDArray[np.float64]) -> NDArray[np.float64]:
    """``C_0`` for kappa >= 0: the x K_1 series integrated term by term up to
    x = min(kappa/2, 1), Gauss-Legendre beyond (where nothing cancels)."""
    c, d = _xk1_series_coefficients()
    k = np.arange(_SERIES_TERMS)
    z = np.minimum(0.5 * kappa, 1.0)[:, None]
    safe_z = np.where(z > 0, z, 1.0)
    # Int_0^z (x K_1(x) - 1)/x^2 dx, term by term (A&S 9.6.11).
    terms = (
        c
        * 0.25**k
        * safe_z ** (2 * k + 1)
        / (2 * k + 1)
        * (2.0 * np.log(0.5 * safe_z) - 2.0 / (2 * k + 1) - d)
    )
    integral = np.where(z[:, 0] > 0, 0.25 * np.sum(terms, axis=-1), 0.0)
    far = 0.5 * kappa > 1.0
    if np.any(far):
        zf = 0.5 * kappa[far]
        panels = np.maximum(1, np.ceil(zf - 1.0)).astype(int)
        nodes, weights = _gauss01(_BAND_ORDER)
        for i, (zi, m) in enumerate(zip(zf, panels, strict=True)):
            edges = np.linspace(1.0, zi, m + 1)
            xs = edges[:-1, None] + np.diff(edges)[:, None] * nodes
            f = (xs * k1(xs) - 1.0) / xs**2
            integral[np.flatnonzero(far)[i]] += np.sum(np.diff(edges)[:, None] * weights * f)
    return -2.0 / np.pi + kappa * integral / np.pi


# --------------------------------------------------------------------------
# The band integrand and the oscillatory tails
# --------------------------------------------------------------------------


def _h_factor(r: NDArray, mu: float, t: NDArray | None = None) -> NDArray:
    """``(1 + i mu R) exp(-i mu R)``, the oscillatory factor of eq 42, or with
    ``t`` given ``(1 + i mu R) exp(-i mu (R - t))``: on the complex ray the
    factor ``exp(-i mu t)`` overflows on its own and is combined with the
    phase it cancels against (``R - t = beta^2 Y^2 / (R + t)`` stays small)."""
    if t is None:
        return (1.0 + 1j * mu * r) * np.exp(-1j * mu * r)
    return (1.0 + 1j * mu * r) * np.exp(-1j * mu * (r - t))


def _band_integrand(
    t: NDArray, n: int, beta2: float, mu: float, on_ray: bool = False
) -> NDArray[np.complex128]:
    """``hbar_n(t)``: eq 57 integrand averaged over strip n, for real t > 0,
    or, ``on_ray``, ``hbar_n(t) exp(+i mu t)`` for complex t beyond the branch
    points ``t = +-i beta Y`` of the band."""
    beta = np.sqrt(beta2)
    if n == 0 and not on_ray:
        # The band holds the load line: the integrand peaks at Y = 0 with
        # width t/beta. Y = (t/beta) sinh(v) makes it smooth: R = t cosh v,
        # R^-3 dY = dv / (beta t^2 cosh^2 v).
        nodes, weights = _gauss01(_CORE_ORDER)
        v_end = np.arcsinh(0.5 * beta / t)[:, None]
        v = v_end * nodes
        r = t[:, None] * np.cosh(v)
        f = _h_factor(r, mu) / np.cosh(v) ** 2
        return 2.0 * beta / (_FOUR_PI * t**2) * np.sum(v_end * weights * f, axis=-1)
    nodes, weights = _gauss01(_BAND_ORDER)
    if n == 0:
        y, w = 0.5 * nodes, weights  # symmetric band: twice the half [0, 1/2]
    else:
        y, w = n - 0.5 + nodes, weights
    r = np.sqrt(t[:, None] ** 2 + beta2 * y**2)
    factor = _h_factor(r, mu, t[:, None] if on_ray else None)
    return beta2 / _FOUR_PI * np.sum(w * factor / r**3, axis=-1)


def _point_integrand(
    t: NDArray, y: float, beta2: float, mu: float, on_ray: bool = False
) -> NDArray[np.complex128]:
    """``h(t, Y) = (beta^2/4pi) R^-3 (1 + i mu R) exp(-i mu R)`` (eq 42), or,
    ``on_ray``, ``h(t, Y) exp(+i mu t)``."""
    r = np.sqrt(t**2 + beta2 * y**2)
    return beta2 / _FOUR_PI * _h_factor(r, mu, t if on_ray else None) / r**3


def _panel_edges(start: float, stop: float, scale0: float, wavelength: float) -> NDArray:
    """Panel edges on [start, stop], each panel at most the local scale long:
    the distance to the nearest singularity, ``max(t, scale0)``, or one
    wavelength of the oscillation."""
    edges = [start]
    t = start
    while t < stop:
        t = min(stop, t + min(max(t, scale0), wavelength))
        edges.append(t)
    return np.asarray(edges)


def _oscillatory_tails(x1, integrand, scale0, singular_radius, kappa, mach):
    """Tail integrals P(x1) and Q(x1) (see the module docstring) at sorted x1 >= 0.

    ``integrand(t)`` evaluates the even function h(t) at real or complex t;
    ``scale0`` is its length scale at t -> 0 (zero when it is singular at
    t = 0) and ``singular_radius`` the largest |t| of its complex singularities.
    """
    beta2 = 1.0 - mach**2
    a = kappa / beta2
    fast = kappa / (1.0 - abs(mach))  # the faster of the two phases a -+ mu
    wavelength = 2 * np.pi / fast if kappa > 0 else np.inf
    t_end = max(x1[-1], 2.0 * singular_radius + 1.0, _T_MIN)
    edges = np.union1d(_panel_edges(x1[0], t_end, scale0, wavelength), x1)
    lengths = np.diff(edges)
    local = np.minimum(np.maximum(edges[:-1], scale0), wavelength)
    ratio = lengths / local
    orders = np.empty(len(lengths), dtype=int)
    for limit, order in reversed(_PANEL_ORDERS):
        orders[ratio <= limit] = order

    sums_p = np.empty(len(lengths), dtype=complex)
    sums_q = np.empty(len(lengths), dtype=complex)
    for order in np.unique(orders):
        sel = np.flatnonzero(orders == order)
        nodes, weights = _gauss01(int(order))
        for block in np.array_split(sel, max(1, len(sel) * order // _CHUNK)):
            t = edges[block, None] + lengths[block, None] * nodes
            h = integrand(t.ravel()).reshape(t.shape) * (lengths[block, None] * weights)
            phase = np.exp(1j * a * t)
            sums_q[block] = np.sum(h * phase, axis=-1)
            sums_p[block] = np.sum(h / phase, axis=-1)

    ray_p, ray_q = _ray_tails(t_end, integrand, kappa, mach)
    # Integrals from each edge to infinity: panels summed from the far end,
    # the small contributions first.
    tail_p = np.concatenate([np.cumsum(sums_p[::-1])[::-1], [0.0]]) + ray_p
    tail_q = np.concatenate([np.cumsum(sums_q[::-1])[::-1], [0.0]]) + ray_q
    at = np.searchsorted(edges, x1)
    return tail_p[at], tail_q[at]


def _ray_nodes(t_end: float, decay: float) -> tuple[NDArray, NDArray]:
    """Nodes s and weights ds on [0, inf) for an integrand that decays
    algebraically on the scale t_end and like ``exp(-decay s)``.

    Where the exponential takes over first (``decay t_end >= 1``), or alone
    is missing (``decay = 0``), one map ``s = L w / (1 - w)`` does. Otherwise
    ``v = log(1 + s/t_end)`` covers the algebraic decay on [0, 1/decay] over
    all its scales and ``s = (1 + w/(1 - w)) / decay`` the exponential tail.
    """
    nodes, weights = _gauss01(_RAY_ORDER)
    rational, jacobian = nodes / (1.0 - nodes), weights / (1.0 - nodes) ** 2
    if decay == 0.0 or decay * t_end >= 1.0:
        length = t_end if decay == 0.0 else 1.0 / decay
        return length * rational, length * jacobian
    top = np.log1p(1.0 / (decay * t_end))
    v = top * nodes
    near = (t_end * np.expm1(v), top * weights * t_end * np.exp(v))
    far = ((1.0 + rational) / decay, jacobian / decay)
    return np.concatenate([near[0], far[0]]), np.concatenate([near[1], far[1]])


def _ray_tails(t_end, integrand, kappa, mach):
    """``Int_{t_end}^inf h(t) exp(-+i a t) dt`` along the rays ``t = t_end -+ i s``.

    Along them the phases ``exp(-i(a + mu)t)`` and ``exp(+i(a - mu)t)`` decay
    like ``exp(-kappa s/(1 -+ M))`` (:func:`_ray_nodes` places the nodes).
    """
    beta2 = 1.0 - mach**2
    a, mu = kappa / beta2, kappa * mach / beta2
    out = []
    for sign, decay in ((-1.0, kappa / (1.0 - mach)), (1.0, kappa / (1.0 + mach))):
        s, ds = _ray_nodes(t_end, decay)
        t = t_end + sign * 1j * s
        # h exp(-+i a t) = [h exp(i mu t)] exp(-i (mu -+ a) t), the latter decaying.
        f = integrand(t, True) * np.exp(-1j * (mu - sign * a) * t)
        out.append(sign * 1j * np.sum(ds * f))
    return out[0], out[1]


# --------------------------------------------------------------------------
# Public kernels
# --------------------------------------------------------------------------


def _strip_row(x: NDArray, n: int, kappa: float, mach: float) -> NDArray[np.complex128]:
    """Fbar_n at every X of one row of fixed (n >= 0, kappa, M)."""
    beta2 = 1.0 - mach**2
    mu = kappa * mach / beta2
    x1, inverse = np.unique(np.abs(x), return_inverse=True)
    p, q = _oscillatory_tails(
        x1,
        lambda t, on_ray=False: _band_integrand(t, n, beta2, mu, on_ray),
        scale0=0.0 if n == 0 else np.sqrt(beta2) * (n - 0.5),
        singular_radius=np.sqrt(beta2) * (n + 0.5),
        kappa=kappa,
        mach=mach,
    )
    wake = wake_constant(n, kappa)
    p, q, x1 = p[inverse], q[inverse], x1[inverse]
    # X = 0 (allowed for n != 0 only: there hbar_n is smooth at t = 0 and the first
    # panel is scale0 > 0 long; for n = 0, scale0 = 0) takes the downstream form
    # C_n - Q(0). It equals the upstream form P(0): P(0) + Q(0), the Fourier integral
    # of the even hbar_n over the whole line, is C_n.
    return np.where(x < 0, np.exp(1j * kappa * x1) * p, np.exp(-1j * kappa * x1) * (wake - q))


def _point_row(x: NDArray, y: float, kappa: float, mach: float) -> NDArray[np.complex128]:
    """F(X, Y) at every X of one row of fixed (Y > 0, kappa, M)."""
    beta2 = 1.0 - mach**2
    mu = kappa * mach / beta2
    beta_y = np.sqrt(beta2) * y
    x1, inverse = np.unique(np.abs(x), return_inverse=True)
    p, q = _oscillatory_tails(
        x1,
        lambda t, on_ray=False: _point_integrand(t, y, beta2, mu, on_ray),
        scale0=beta_y,
        singular_radius=beta_y,
        kappa=kappa,
        mach=mach,
    )
    wake = _xk1(np.asarray(kappa * y)) / (2 * np.pi * y**2)
    p, q, x1 = p[inverse], q[inverse], x1[inverse]
    return np.where(x <= 0, np.exp(1j * kappa * x1) * p, np.exp(-1j * kappa * x1) * (wake - q))


def kbar_row(x: ArrayLike, n: int, kappa: float, mach: float) -> NDArray[np.complex128]:
    """:func:`kbar` along one row of fixed (n, kappa, M), sharing one quadrature.

    Unlike :func:`kbar` it accepts -1 < M < 0: the kernel continues smoothly
    there, and tables use such nodes to centre their interpolation stencils
    up to M = 0.
    """
    x = _validate.offsets(x, int(n))
    if not (-1.0 < mach < 1.0 and kappa >= 0):
        raise ValueError(f"kbar_row needs |mach| < 1 and kappa >= 0, got {mach}, {kappa}")
    return _strip_row(x, abs(int(n)), float(kappa), float(mach))


def _by_rows(row, x, offset, kappa, mach):
    """Evaluate ``row`` once per distinct (offset, kappa, M), vectorized over x."""
    x, offset, kappa, mach = np.broadcast_arrays(x, offset, kappa, mach)
    out = np.empty(x.shape, dtype=complex)
    keys = np.stack([offset.ravel(), kappa.ravel(), mach.ravel()], axis=-1)
    rows, inverse = np.unique(keys, axis=0, return_inverse=True)
    inverse = inverse.ravel()
    order = np.argsort(inverse, kind="stable")
    starts = np.searchsorted(inverse[order], np.arange(len(rows) + 1))
    flat = out.reshape(-1)
    xs = x.ravel()
    for i, (off, kap, m) in enumerate(rows):
        idx = order[starts[i] : starts[i + 1]]
        flat[idx] = row(xs[idx], off, kap, m)
    return out


def kbar(x: ArrayLike, n: ArrayLike, kappa: ArrayLike, mach: ArrayLike) -> NDArray[np.complex128]:
    """Strip-averaged modified kernel by quadrature (eqs 25, 44, 57-62).

    Parameters
    ----------
    x : array_like
        Chordwise offset X = (x_downwash - x_load) / lambda; nonzero where n = 0
        (the load line). Off the load strip F is smooth through X = 0.
    n : array_like of int
        Strip offset (receiving strip minus loaded strip); F is even in n.
    kappa : array_like
        Strip reduced frequency omega lambda / U, >= 0.
    mach : array_like
        Mach number, 0 <= M < 1.

    Returns
    -------
    ndarray of complex
        ``F = rho U lambda^2 Kbar``, the broadcast shape of the inputs. For
        n = 0 this is the Hadamard finite part over the band with the exact
        wake constant (eq 59). Accuracy about 1e-12 relative over
        0 <= M <= 0.95, 0 <= kappa <= 4, 0.01 <= |X| <= 128, |n| <= 128.

    Raises
    ------
    ValueError
        If an argument is NaN or infinite, x = 0 where n = 0, n is not
        integer-valued, kappa < 0, or M is outside [0, 1).
    """
    n = np.abs(_validate.strips(n))
    x = _validate.offsets(x, n)
    kappa, mach = _validate.frequencies(kappa), _validate.machs(mach)
    return _by_rows(lambda xs, off, kap, m: _strip_row(xs, int(off), kap, m), x, n, kappa, mach)


def kernel(x: ArrayLike, y: ArrayLike, kappa: ArrayLike, mach: ArrayLike) -> NDArray[np.complex128]:
    """Planar point kernel F(X, Y) of eq 42 (downwash at (X, Y) of a unit load).

    Parameters
    ----------
    x, y : array_like
        Offsets of the downwash point from the load, in strip widths; y != 0.
    kappa : array_like
        Reduced frequency omega lambda / U, >= 0.
    mach : array_like
        Mach number, 0 <= M < 1.

    Returns
    -------
    ndarray of complex
        ``F(X, Y) = (beta^2/4pi) e^{-i kappa X} Int_{-inf}^X R^-3 (1 + i kappa M R/beta^2)
        exp[i kappa (xi - M R)/beta^2] dxi``, the broadcast shape of the inputs.
    """
    x = _validate.real_array("x", x)
    y = np.abs(_validate.real_array("y", y))
    if np.any(y == 0):
        raise ValueError("y must be nonzero: the point kernel is singular on the load line")
    kappa, mach = _validate.frequencies(kappa), _validate.machs(mach)
    return _by_rows(_point_row, x, y, kappa, mach)

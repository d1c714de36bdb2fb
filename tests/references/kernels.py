"""Independent reference evaluations of the kernel, for the tests only.

This module shares no code with ``tablegen.kernel``. It evaluates the planar
kernel of eq 42 of AFFDL-TR-69-2 in Landahl's form (not the report's
even/odd form of eqs 55-62 that ``tablegen.kernel`` uses), and the strip
average of eqs 25 and 44 as an integral over Y of that point kernel (Y
outermost, where the production code integrates over xi last). All
integrals are done by scipy's adaptive tanh-sinh quadrature
(``scipy.integrate.tanhsinh``, vectorized over points, with its own error
control), not by fixed Gauss-Legendre panels.

Conventions are those of ``docs/theory.md`` (section 1): lengths in strip widths,
``X`` downstream positive, ``kappa = omega lambda / U``, ``beta^2 = 1 - M^2``,
time factor ``exp(+i omega t)``, value ``F = rho U lambda^2 Kbar``.

Landahl form of the point kernel (equivalent to eq 42)::

    F(X, Y) = -exp(-i kappa X) K1 / (4 pi Y^2),
    K1 = -I1 - M r exp(-i k1 u1) / (R sqrt(1 + u1^2)),
    I1 = Int_{u1}^inf exp(-i k1 u) (1 + u^2)^(-3/2) du,
    r = |Y|, k1 = kappa r, u1 = (M R - X) / (beta^2 r), R = sqrt(X^2 + beta^2 r^2).

Two identities are used (both elementary algebra):
``sqrt(1 + u1^2) = (R - M X) / (beta^2 r)``, and at kappa = 0
``K1 = -(1 + X / R)``, the steady kernel, whose Y-antiderivative is the
``G(Y)`` of eq 45.

How I1 is evaluated
-------------------
The integrand is analytic except at the branch points ``u = +-i``. The ray
``u = a + t exp(-i pi/4)``, ``t >= 0``, started at any ``a >= 0``, stays at
least ``1/sqrt(2)`` away from ``-i``, never meets a branch cut, and along it
``exp(-i k1 u)`` decays like ``exp(-k1 t / sqrt(2))``; so
``Int_a^inf exp(-i k1 u) (1+u^2)^(-3/2) du`` is one smooth, non-oscillatory
integral along that ray whatever k1 is. For ``u1 < 0`` the identity
``Int_{-inf}^{inf} exp(-i k1 u) (1+u^2)^(-3/2) du = 2 k1 K_1(k1)`` reduces
it to an integral from ``|u1|`` (the complex conjugate of the same ray
integral).

For the strip that holds the load line (n = 0) the singular part
``exp(-i kappa X) (1 + X/R) / (4 pi Y^2)`` is subtracted analytically (its
Hadamard finite part over the band is ``2 G(1/2)`` times the phase, eq 68 for
M = 0), and the remainder, which involves ``D = K1 - K1_steady``, is formed
without cancellation: ``k1 K_1(k1) - 1`` from its power series, ``exp(z) - 1``
from ``expm1``, and ``I1 - I1_steady`` either as one ray integral of
``(exp(-i k1 u) - 1) (1+u^2)^(-3/2)`` or with the closed form
``I1_steady(a) = 1 - a / sqrt(1 + a^2)``. The remainder has only a
logarithmic singularity at Y = 0, removed by the substitution ``Y = s^4/2``.

Accuracy: about 1e-14 relative typically and 1e-12 at worst over
0.01 <= |X| <= 128, |n| <= 128, kappa <= 4, M <= 0.95 (strip tolerance 3e-13;
at the far corners the phase ``kappa (M R - X) / beta^2``, up to ~1e3 rad, is
itself only good to ~1e-13 in double precision). Checked against the nine
reference values of the design notes (``NOTES_TABLE`` of ``tests/test_kernel.py``:
two independent double-precision evaluations, reproduced there; <= 9e-15), against
the point kernel of eq 42 integrated in xi by mpmath at 20-25 digits (<= 2e-13, and
strip averages of it at 1e-14), against an adaptive Gauss-Kronrod (QUADPACK)
version of the same formulas, and through the M = 0 spanwise sum rule
against the two-dimensional kernel of eq 67 (<= 1e-14).

Cost: vectorized over points; a few hundred strip values take about 10 s.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import integrate, special

__all__ = [
    "kernel_2d_incompressible",
    "point_kernel",
    "steady_antiderivative",
    "steady_strip",
    "strip_kernel",
    "xk1_minus_one",
]

_OMEGA = np.exp(-0.25j * np.pi)  # direction of the integration ray for I1
_EULER_GAMMA = 0.57721566490153286061
_RTOL_RAY = 1e-14  # tanh-sinh tolerance of the I1 ray integrals
_RTOL_STRIP = 3e-13  # and of the integral across a strip
_STRIP_MAXLEVEL = 9  # of the outer (strip) quadrature
_ACCEPT = 1e-12  # error estimate accepted when a quadrature stalls at its maximum level
_CHUNK = 2048  # outer nodes per inner (vectorized) quadrature call


# --------------------------------------------------------------------------
# Cancellation-free building blocks
# --------------------------------------------------------------------------


def _expm1_complex(z: NDArray) -> NDArray[np.complex128]:
    """``exp(z) - 1`` for complex z, accurate also for small |z|."""
    x, y = np.real(z), np.imag(z)
    sin_half = np.sin(0.5 * y)
    real = np.expm1(x) * np.cos(y) - 2.0 * sin_half * sin_half
    return real + 1j * np.exp(x) * np.sin(y)


def xk1_minus_one(x: ArrayLike) -> NDArray[np.float64]:
    """``x K_1(x) - 1`` for real x >= 0, without cancellation at small x.

    Parameters
    ----------
    x : array_like
        Argument, >= 0.

    Returns
    -------
    ndarray of float
        ``x K_1(x) - 1`` (0 at x = 0). For ``x <= 1`` it is summed from
        Abramowitz and Stegun 9.6.11 multiplied by x,
        ``x ln(x/2) I_1(x) - (x^2/4) sum_k [psi(k+1) + psi(k+2)] (x^2/4)^k / (k! (k+1)!)``,
        with ``psi(k+1) = -gamma + H_k`` (H_k the harmonic number); beyond,
        directly from ``scipy.special.k1``.
    """
    x = np.asarray(x, dtype=float)
    small = x <= 1.0
    xs = np.where(small & (x > 0), x, 1.0)
    q = 0.25 * xs * xs
    total = np.zeros_like(xs)
    term = np.ones_like(xs)  # q^k / (k! (k+1)!)
    harmonic = 0.0  # H_k
    for k in range(20):
        if k > 0:
            harmonic += 1.0 / k
            term = term * q / (k * (k + 1))
        total = total + term * (-2.0 * _EULER_GAMMA + 2.0 * harmonic + 1.0 / (k + 1))
    series = xs * np.log(0.5 * xs) * special.i1(xs) - q * total
    direct = np.where(small, 1.0, x) * special.k1(np.where(small, 1.0, x)) - 1.0
    return np.where(x == 0, 0.0, np.where(small, series, direct))


def _steady_tail(a: NDArray) -> NDArray[np.float64]:
    """``Int_a^inf (1 + u^2)^(-3/2) du = 1 - a/sqrt(1 + a^2)`` for a >= 0, cancellation-free."""
    root = np.sqrt(1.0 + a * a)
    return 1.0 / (root * (root + a))


def _inv_pow_three_halves(u: NDArray) -> NDArray[np.complex128]:
    """``(1 + u^2)^(-3/2)`` on the branch continuous from u >= 0 along the ray (Re u > 0),
    written as ``u^-3 (1 + u^-2)^(-3/2)`` for |u| > 1 so that huge u neither overflows
    nor leaves the branch."""
    big = np.abs(u) > 1.0
    w = 1.0 / np.where(big, u, 1.0)
    far = w**3 * (1.0 + w * w) ** -1.5
    near = (1.0 + np.where(big, 0.0, u) ** 2) ** -1.5
    return np.where(big, far, near)


def _tanhsinh(
    func, lower, upper, args, rtol: float, what: str, maxlevel: int = 11
) -> NDArray[np.complex128]:
    """Vectorized tanh-sinh quadrature to relative tolerance ``rtol``.

    An element that stops at the maximum level (rounding noise in the integrand
    can stall the error estimate just above ``rtol``) is accepted if its error
    estimate is below ``_ACCEPT`` relative; anything else raises ``RuntimeError``.
    """
    with np.errstate(all="ignore"):
        res = integrate.tanhsinh(
            func, lower, upper, args=args, rtol=rtol, atol=0.0, maxlevel=maxlevel
        )
    integral = np.asarray(res.integral, dtype=complex)
    error = np.abs(np.asarray(res.error))
    good = np.asarray(res.success) | (
        (np.asarray(res.status) == -2) & (error <= _ACCEPT * np.abs(integral))
    )
    if not np.all(good):
        bad = np.flatnonzero(~good.ravel())
        raise RuntimeError(
            f"{what}: tanh-sinh failed at {bad.size} element(s), status "
            f"{np.asarray(res.status).ravel()[bad[:5]]}, relative error estimate "
            f"{(error / np.abs(integral)).ravel()[bad[:5]]}, "
            f"args {[np.ravel(a)[bad[:3]] for a in args]}"
        )
    return integral


def _ray_difference_integrand(tau, a, k1, scale):
    """``(exp(-i k1 u) - 1) (1+u^2)^(-3/2) du/dtau`` on ``u = a + scale tau e^{-i pi/4}``."""
    tau = np.real(tau)
    finite = np.isfinite(tau) & (tau < 1e150)
    tau = np.where(finite, tau, 0.0)
    step = scale * _OMEGA
    u = a + tau * step
    value = _expm1_complex(-1j * k1 * u) * _inv_pow_three_halves(u) * step
    return np.where(finite, value, 0.0)


def _ray_integrand(tau, a, k1, scale):
    """``exp(-i k1 (u - a)) (1+u^2)^(-3/2) du/dtau`` on ``u = a + scale tau e^{-i pi/4}``."""
    tau = np.real(tau)
    finite = np.isfinite(tau) & (tau < 1e150)
    tau = np.where(finite, tau, 0.0)
    step = scale * _OMEGA
    u = a + tau * step
    exponent = -1j * k1 * tau * step  # real part -k1 scale tau / sqrt(2) <= 0
    value = np.exp(np.maximum(exponent.real, -700.0) + 1j * exponent.imag)
    value = value * _inv_pow_three_halves(u) * step
    return np.where(finite & (exponent.real > -700.0), value, 0.0)


def _ray_tail(a: NDArray, k1: NDArray, minus_steady: bool) -> NDArray[np.complex128]:
    """``Int_a^inf exp(-i k1 u) (1+u^2)^(-3/2) du`` (a >= 0, k1 >= 0) along the ray
    ``u = a + t e^{-i pi/4}``; with ``minus_steady`` less its k1 = 0 value ``1 - a/sqrt(1+a^2)``.

    Two length scales: ``1 + a`` (the branch points ``+-i``) and ``1/k1`` (the decay
    along the ray). When ``k1 (1 + a) <= 1`` the difference
    ``(exp(-i k1 u) - 1) (1+u^2)^(-3/2)`` is integrated as one function (it is small,
    and forming it from two integrals would cancel); otherwise the exponential part is
    integrated on the scale ``min(1 + a, 1/k1)`` and the closed form subtracted.
    """
    a, k1 = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(k1, dtype=float))
    steady = _steady_tail(a)
    out = np.zeros(a.shape, dtype=complex) if minus_steady else steady.astype(complex)
    scale_alg = 1.0 + a
    moving = k1 > 0
    diff = moving & (k1 * scale_alg <= 1.0) if minus_steady else np.zeros(a.shape, dtype=bool)
    expo = moving & ~diff
    if np.any(diff):
        out[diff] = _tanhsinh(
            _ray_difference_integrand,
            0.0,
            np.inf,
            (a[diff], k1[diff], scale_alg[diff]),
            _RTOL_RAY,
            "I1 - I1_steady ray integral",
        )
    if np.any(expo):
        ae, ke = a[expo], k1[expo]
        value = _tanhsinh(
            _ray_integrand,
            0.0,
            np.inf,
            (ae, ke, np.minimum(1.0 + ae, 1.0 / ke)),
            _RTOL_RAY,
            "I1 ray integral",
        )
        value = value * np.exp(-1j * ke * ae)
        out[expo] = value - steady[expo] if minus_steady else value
    return out


def _geometry(x, r, mach):
    """``u1`` and ``M r / (R sqrt(1 + u1^2)) = M beta^2 r^2 / (R (R - M X))`` of Landahl's form."""
    beta2 = 1.0 - mach * mach
    big_r = np.sqrt(x * x + beta2 * r * r)
    u1 = (mach * big_r - x) / (beta2 * r)
    coeff = mach * beta2 * r * r / (big_r * (big_r - mach * x))
    return u1, coeff


def _k1_landahl(x, r, kappa, mach) -> NDArray[np.complex128]:
    """Landahl's ``K1(X, r)`` directly (nothing subtracted); arrays of one shape."""
    u1, coeff = _geometry(x, r, mach)
    k1 = kappa * r
    tail = _ray_tail(np.abs(u1), k1, minus_steady=False)
    i1 = np.where(u1 >= 0, tail, 2.0 * (1.0 + xk1_minus_one(k1)) - np.conj(tail))
    return -i1 - coeff * np.exp(-1j * k1 * u1)


def _k1_minus_steady(x, r, kappa, mach) -> NDArray[np.complex128]:
    """``D = K1 - K1_steady`` (``K1_steady = -(1 + X/R)``), O(r^2 log r) as r -> 0."""
    u1, coeff = _geometry(x, r, mach)
    k1 = kappa * r
    tail = _ray_tail(np.abs(u1), k1, minus_steady=True)
    i1_diff = np.where(u1 >= 0, tail, 2.0 * xk1_minus_one(k1) - np.conj(tail))
    return -i1_diff - coeff * _expm1_complex(-1j * k1 * u1)


def _chunked(func, *arrays):
    """Apply ``func`` to flattened, broadcast arrays in chunks; return the broadcast shape."""
    arrays = np.broadcast_arrays(*[np.asarray(a, dtype=float) for a in arrays])
    shape = arrays[0].shape
    flat = [a.ravel() for a in arrays]
    out = np.empty(flat[0].size, dtype=complex)
    for start in range(0, out.size, _CHUNK):
        sl = slice(start, start + _CHUNK)
        out[sl] = func(*[a[sl] for a in flat])
    return out.reshape(shape)


def _validate(kappa, mach) -> None:
    if np.any((np.asarray(mach) < 0) | (np.asarray(mach) >= 1)):
        raise ValueError("mach must satisfy 0 <= mach < 1")
    if np.any(np.asarray(kappa) < 0):
        raise ValueError("kappa must be >= 0")


def _scalar_or_array(value: NDArray):
    return value[()] if value.ndim == 0 else value


# --------------------------------------------------------------------------
# Public reference kernels
# --------------------------------------------------------------------------


def point_kernel(
    x: ArrayLike, y: ArrayLike, kappa: ArrayLike, mach: ArrayLike, *, split: bool = False
):
    """Planar point kernel F(X, Y) of eq 42, evaluated in Landahl's form.

    Parameters
    ----------
    x, y : array_like
        Offsets of the downwash point from the load in strip widths; ``y != 0``.
    kappa : array_like
        Strip reduced frequency ``omega lambda / U``, >= 0.
    mach : array_like
        Mach number, 0 <= M < 1.
    split : bool, optional
        Evaluate as ``exp(-i kappa X) [(1 + X/R) - D] / (4 pi Y^2)`` with
        ``D = K1 - K1_steady`` (the route used inside the n = 0 strip) instead of
        ``-exp(-i kappa X) K1 / (4 pi Y^2)``. The two must agree.

    Returns
    -------
    complex or ndarray of complex
        ``F = rho U lambda^2 Kbar``, broadcast shape of the inputs.
    """
    _validate(kappa, mach)
    if np.any(np.asarray(y) == 0):
        raise ValueError("y must be nonzero")

    def evaluate(xs, ys, ks, ms):
        r = np.abs(ys)
        phase = np.exp(-1j * ks * xs)
        if not split:
            return -phase * _k1_landahl(xs, r, ks, ms) / (4.0 * np.pi * r * r)
        beta2 = 1.0 - ms * ms
        big_r = np.sqrt(xs * xs + beta2 * r * r)
        upstream = beta2 * r * r / (big_r * (big_r - np.minimum(xs, 0.0)))
        steady = np.where(xs < 0, upstream, 1.0 + xs / big_r)  # 1 + X/R
        return phase * (steady - _k1_minus_steady(xs, r, ks, ms)) / (4.0 * np.pi * r * r)

    return _scalar_or_array(_chunked(evaluate, x, y, kappa, mach))


def steady_antiderivative(x: ArrayLike, y: ArrayLike, mach: ArrayLike) -> NDArray[np.float64]:
    """``G(Y) = (1/4pi)(-1/Y - sqrt(X^2 + beta^2 Y^2)/(X Y))`` for Y > 0 (eq 45, any M).

    ``dG/dY = (1 + X/R)/(4 pi Y^2)``. Upstream (X < 0) the two terms nearly cancel
    and are combined into ``beta^2 Y / (4 pi |X| (R + |X|))``.
    """
    x, y, mach = (np.asarray(v, dtype=float) for v in (x, y, mach))
    beta2 = 1.0 - mach * mach
    big_r = np.sqrt(x * x + beta2 * y * y)
    ax = np.abs(x)
    upstream = beta2 * y / (4.0 * np.pi * ax * (big_r + ax))
    downstream = -(1.0 + big_r / x) / (4.0 * np.pi * y)
    return np.where(x < 0, upstream, downstream)


def steady_strip(x: ArrayLike, n: ArrayLike, mach: ArrayLike) -> NDArray[np.float64]:
    """Steady strip average: ``G(n+1/2) - G(n-1/2)`` (n != 0), ``2 G(1/2)`` (n = 0)."""
    n = np.abs(np.asarray(n))
    upper = steady_antiderivative(x, n + 0.5, mach)
    lower = steady_antiderivative(x, np.where(n == 0, 0.5, n - 0.5), mach)
    return np.where(n == 0, 2.0 * upper, upper - lower)


def _centre_remainder(s, x, kappa, mach):
    """``8 D(X, s^4/2) / s^5``: ``D / Y^2 dY/ds`` with ``Y = s^4/2`` (eq 25 finite part rest)."""
    s = np.real(s)
    # Below Y = 1e-40 the integrand (~ s^3 log s) contributes below 1e-38: dropped, which
    # keeps u1 ~ X/Y finite in double precision at the nodes tanh-sinh puts near s = 0.
    ok = s > 1.2e-10
    s_safe = np.where(ok, s, 1.0)
    y = 0.5 * s_safe**4
    value = _chunked(_k1_minus_steady, x, y, kappa, mach)
    return np.where(ok, 8.0 * value / s_safe**5, 0.0)


def _off_centre_integrand(y, x, kappa, mach):
    """Point kernel at real Y (the strip integrand for n != 0)."""
    y = np.real(y)

    def evaluate(xs, ys, ks, ms):
        return -np.exp(-1j * ks * xs) * _k1_landahl(xs, ys, ks, ms) / (4.0 * np.pi * ys * ys)

    return _chunked(evaluate, x, y, kappa, mach)


def strip_kernel(x: ArrayLike, n: ArrayLike, kappa: ArrayLike, mach: ArrayLike):
    """Strip-averaged kernel ``Fbar_n(X) = Int_{n-1/2}^{n+1/2} F(X, Y) dY`` (eqs 25, 44).

    Parameters
    ----------
    x : array_like
        Chordwise offset in strip widths, nonzero.
    n : array_like of int
        Strip offset; the result is even in n.
    kappa : array_like
        Strip reduced frequency, >= 0.
    mach : array_like
        Mach number, 0 <= M < 1.

    Returns
    -------
    complex or ndarray of complex
        ``F = rho U lambda^2 Kbar``, broadcast shape of the inputs. For n = 0 the
        Hadamard finite part over the band, evaluated as
        ``exp(-i kappa X) [2 G(1/2) - (1/2pi) Int_0^{1/2} D / Y^2 dY]`` with
        ``D = K1 - K1_steady`` and the substitution ``Y = s^4/2``; for n != 0 the
        point kernel integrated across the strip. Both integrals by tanh-sinh
        quadrature, all points at once.
    """
    _validate(kappa, mach)
    x, n, kappa, mach = np.broadcast_arrays(
        np.asarray(x, dtype=float), np.abs(np.asarray(n)), np.asarray(kappa, float), mach
    )
    mach = np.asarray(mach, dtype=float)
    if np.any(x == 0):
        raise ValueError("x must be nonzero")
    if np.any(n != np.round(n)):
        raise ValueError("n must be integer-valued")
    out = np.empty(x.shape, dtype=complex)
    centre = n == 0
    steady_centre = centre & (kappa == 0)
    out[steady_centre] = steady_strip(x[steady_centre], 0, mach[steady_centre])
    moving_centre = centre & (kappa > 0)
    if np.any(moving_centre):
        xc, kc, mc = x[moving_centre], kappa[moving_centre], mach[moving_centre]
        rest = _tanhsinh(_centre_remainder, 0.0, 1.0, (xc, kc, mc), _RTOL_STRIP, "n = 0 remainder")
        singular = 2.0 * steady_antiderivative(xc, 0.5, mc)
        out[moving_centre] = np.exp(-1j * kc * xc) * (singular - rest / (2.0 * np.pi))
    off = ~centre
    if np.any(off):
        no = n[off].astype(float)
        out[off] = _tanhsinh(
            _off_centre_integrand,
            no - 0.5,
            no + 0.5,
            (x[off], kappa[off], mach[off]),
            _RTOL_STRIP,
            "strip integral",
            maxlevel=_STRIP_MAXLEVEL,
        )
    return _scalar_or_array(out)


def kernel_2d_incompressible(x: ArrayLike, kappa: ArrayLike):
    """Two-dimensional (infinite span) incompressible kernel, eq 67 in E1 form.

    ``K2D(X) = -1/(2 pi X) - (i kappa/2pi) e^{-i kappa X} E1(-i kappa X)
    - (kappa/2) e^{-i kappa X} [X > 0]``, per unit span, both signs of X, M = 0.
    ``E1`` is on its principal branch (cut along the negative real axis), which a
    purely imaginary argument never meets; this replaces eq 67's ``Ci`` of a
    negative argument.

    Parameters
    ----------
    x : array_like
        Chordwise offset, nonzero.
    kappa : array_like
        Reduced frequency, >= 0.

    Returns
    -------
    complex or ndarray of complex
        ``rho U`` times the downwash of a unit load per unit span (Houbolt's sign).
    """
    x, kappa = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(kappa, dtype=float))
    if np.any(x == 0):
        raise ValueError("x must be nonzero")
    phase = np.exp(-1j * kappa * x)
    moving = kappa > 0
    e1 = special.exp1(np.where(moving, -1j * kappa * x, 1.0 + 0j))
    value = -1.0 / (2.0 * np.pi * x) + np.where(
        moving, -0.5j * kappa / np.pi * phase * e1 - np.where(x > 0, 0.5 * kappa * phase, 0.0), 0.0
    )
    return _scalar_or_array(np.asarray(value, dtype=complex))

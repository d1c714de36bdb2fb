"""High-precision reference values of Houbolt's strip-averaged kernel.

Computes ``F = rho U lambda^2 Kbar`` (the project's canonical nondimensional
strip-averaged kernel, conventions of ``docs/theory.md``, section 1) at a
fixed list of points with mpmath and writes them to ``tests/data/kbar_mpmath.csv``.  It is
an independent check of the double-precision kernel in ``tablegen/strip/kernel.py``: it shares no
code with it, does not import it, and uses a different formulation (the Landahl form of the
point kernel with the spanwise average outermost, instead of the even/odd xi-first form).

Formulation
-----------
Point kernel (report eq. 42) in Landahl's variables, ``r = |Y|``, ``beta^2 = 1 - M^2``,
``R = sqrt(X^2 + beta^2 r^2)``, ``k1 = kappa r``, ``u1 = (M R - X) / (beta^2 r)``::

    F(X, Y) = e^{-i kappa X} Q / (4 pi r^2),   Q = I1 + M r e^{-i k1 u1} / (R sqrt(1 + u1^2)),
    I1 = J(k1, u1)                                   (u1 >= 0)
    I1 = 2 k1 K_1(k1) - conj(J(k1, -u1))             (u1 < 0)
    J(k, a) = Int_a^inf e^{-i k u} (1 + u^2)^(-3/2) du.

``J`` is integrated along a straight ray into the lower half plane where ``e^{-i k u}``
decays: straight down (``u = a - i s``) for ``a >= 1``, at -45 degrees for ``0 <= a < 1``
(the ray then keeps at least 1/sqrt(2) from the branch point ``u = -i``; a vertical ray
from a small ``a`` would graze it).  The ray variable is scaled by
``min(1/k, max(a, 1))`` and the integral done with a fixed-step double-exponential rule
for the half line, ``t = exp(tau - exp(-tau))``, step chosen from the working precision.
At ``kappa = 0``, ``J`` has the closed form ``1 - a / sqrt(1 + a^2)``.

Strip average.  ``Qs = 1 + X/R`` is the steady (``kappa = 0``) value of ``Q`` for any
``M``, with the closed-form strip integral ``S_n`` (``G(n+1/2) - G(n-1/2)`` for
``n != 0``, ``2 G(1/2)`` for ``n = 0``; ``G`` as in ``docs/theory.md``, section 6; evaluated in a
rearranged form that does not cancel, see :func:`steady_strip`).  Then::

    Fbar_n = e^{-i kappa X} [ S_n + Int_band D(Y) / (4 pi Y^2) dY ],   D = Q - Qs.

For ``n = 0`` this is the Hadamard finite part: the ``1/Y^2`` singularity of the point
kernel is ``e^{-i kappa X} / (2 pi Y^2)`` (X > 0), carried entirely by
``e^{-i kappa X} Qs``, and ``D / Y^2`` has only a ``log |Y|`` singularity.  ``D`` is
assembled without cancellation as ``r -> 0``: for ``u1 < 0`` (only ``X > 0``) as
``2 (k1 K_1(k1) - 1) + beta^2 r^2 / (R (R + X)) - conj(J) + (M term)``, with
``x K_1(x) - 1`` evaluated at raised precision; for ``X < 0``,
``Qs = beta^2 r^2 / (R (R - X))``.  The band integral uses tanh-sinh panels on
``[0, 1/2]`` for ``n = 0`` (log endpoint singularity, panel breaks at ``|X|/beta`` times
powers of 4) and two Gauss-Legendre panels for ``n != 0``; ``Fbar`` is even in ``n``.

Accuracy
--------
Every point is computed twice, with ``mp.dps = 40`` (the stored value) and with
``mp.dps = 30``; all step sizes and node counts follow the working precision, so the two
runs differ in rounding and in every discretisation.  ``relerr_est`` is
``|F_30 - F_40| / |F_40|``, an estimate of the error of the 30-digit value and so a
conservative bound for the stored one.  The script also asserts:

* the nine reference values of the design notes (``NOTES_TABLE``) to 1e-13 relative;
* ``kappa = 0`` points against the steady closed form (the literal ``G`` difference,
  at 30 extra digits) to 1e-25: the full quadrature path runs, so this checks the Landahl
  algebra, whose ``D`` must vanish; and the rearranged ``S_n`` against the literal form
  to 1e-35 at every point;
* ``n = -3`` equals ``n = 3`` to 1e-25;
* a second formulation: eq. 42 integrated directly in ``xi`` (substitution
  ``xi = beta r sinh t`` for the real part, a vertical contour ``Re xi = min(X, 0) - 1``
  for the oscillatory upstream tail, steady part subtracted under the integral, mpmath's
  adaptive ``quad`` inside and outside) agrees with the Landahl route to 1e-20: pointwise
  in ``D`` at 18 points from ``Y = 1e-6`` to ``Y = 128.3`` and at the strip level at
  five points;
* ``relerr_est < 1e-20`` at every point.

Known hard points and their handling
------------------------------------
``relerr_est`` values quoted are those of the 30-digit run (the stored 40-digit values are
some ten digits better).

* ``n = 0``, ``|X| = 0.01``, ``kappa = 4``, ``M = 0.95``: the remainder varies on the scale
  ``|X|/beta = 0.03`` next to the log singularity; panel breaks at ``|X|/beta * 4^j``
  (relerr_est 2e-30).
* ``n = 0``, ``X > 0``, ``r -> 0``: ``u1 -> -inf``; the ``u1 < 0`` branch above avoids the
  cancellation in ``K1 + 2``.  Tanh-sinh nodes reach ``Y ~ 1e-40`` (dps 30) and ``1e-48``
  (dps 40); ``D`` keeps its relative accuracy there because ``J`` at ``a ~ 1/Y`` is
  computed directly, never as a difference.
* ``X = -128``, ``M = 0.9``, ``kappa = 2``: the phase ``k1 u1`` reaches ~2600 rad; it is
  carried by ``e^{-i k a}`` outside the ray integral, whose integrand does not oscillate.
  The value is conditioned like ``phase * eps`` (relerr_est 2e-28).
* ``n = 128``, ``|X| = 0.01``, ``kappa = 4``, ``M = 0.95``: ``k1 ~ 514`` (the ray is scaled
  by ``1/k``), the phase ``k1 u1 ~ 1560`` rad turns ~12 rad across the band, and ``|F|`` is
  ~30 times smaller than the steady part ``S_n`` it is built from (relerr_est 5e-28).
  ``S_n`` itself must be taken in the rearranged form: the plain ``G`` difference loses
  ~6 digits here (it gave relerr_est 6e-25).
* Small ``kappa |X|`` (``kappa = 0.05``, ``|X| = 0.01``): the exponential cut-off of the ray
  integral moves out to ``t ~ 1/(kappa |X|)``; the rule just takes more nodes.
* Small ``kappa`` (``1e-4`` to ``1e-2``): the ray's exponential decay ``e^{-k t}`` is slow,
  but the integrand also falls off as ``t^-3`` (``(1 + u^2)^(-3/2)``), which sets where the
  rule stops; no special handling (relerr_est 5e-31 or less; the strip values at
  ``(0.01, 32, 1e-4, 0.95)`` and ``(1.0, 8, 1e-3, 0.95)`` agree with an independent
  eq. 42 evaluation to the 16 digits it gives).
* Cross-check: the vertical upstream contour of the eq. 42 route passes ``xi = +-i beta r``
  at distance 1, so its quadrature is split at ``s = beta r`` (without that split it was
  wrong by 6e-3 at ``Y = 128``).

Runtime: about 6 minutes (350 s measured, 47 points) on the 2-core development machine,
2 worker processes, both precisions and all cross-checks; the eq. 42 strip checks take about
half.

Run ``python tests/_precompute/kbar_mpmath.py`` from the repository root; it overwrites
``tests/data/kbar_mpmath.csv`` and prints a summary.  Needs only mpmath.
"""

from __future__ import annotations

import datetime
import itertools
import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from mpmath import mp

OUTFILE = Path(__file__).resolve().parents[1] / "data" / "kbar_mpmath.csv"
DPS = 40
DPS_CHECK = 30
DIGITS = 25
MAX_RELERR = 1e-20
TS_STEP = 0.5  # tanh-sinh step, in units of pi^2 / ((dps + 6) ln 10)

# (X, n, kappa, M); every input is the double written here.
POINTS = [
    # the nine points of NOTES_TABLE
    (1.5, 0, 0.0, 0.0),
    (1.5, 0, 0.5, 0.0),
    (-1.5, 0, 0.5, 0.5),
    (0.5, 1, 0.5, 0.5),
    (2.5, 0, 1.0, 0.8),
    (-2.5, 2, 1.0, 0.8),
    (3.5, 3, 2.0, 0.9),
    (0.25, 0, 2.0, 0.3),
    (-0.25, 1, 3.0, 0.6),
    # n = 0 next to the load, high frequency and Mach number
    (0.01, 0, 4.0, 0.95),
    (-0.01, 0, 4.0, 0.95),
    (0.05, 0, 4.0, 0.9),
    (0.01, 0, 0.05, 0.0),
    (-0.01, 0, 0.05, 0.6),
    (-0.01, 0, 0.5, 0.0),
    (0.05, 0, 0.05, 0.3),
    # far strips at tiny |X|
    (0.01, 128, 4.0, 0.95),
    (-0.01, 128, 0.5, 0.3),
    (0.01, 1, 4.0, 0.9),
    (-0.05, 1, 2.0, 0.9),
    # large |X|: fast acoustic oscillation upstream, long wake downstream
    (-128.0, 0, 2.0, 0.9),
    (-128.0, 5, 2.0, 0.9),
    (-128.0, 128, 4.0, 0.6),
    (128.0, 0, 2.0, 0.9),
    (128.0, 30, 1.0, 0.6),
    (128.0, 128, 0.05, 0.0),
    (-40.0, 30, 0.5, 0.3),
    (40.0, 2, 0.05, 0.95),
    (7.0, 5, 1.0, 0.6),
    (-7.0, 0, 4.0, 0.0),
    (7.0, 0, 0.5, 0.95),
    (1.5, 30, 2.0, 0.0),
    (-1.5, 5, 0.05, 0.95),
    (-0.3, 2, 4.0, 0.95),
    # small kappa: the complex ray's slow exponential decay
    (0.01, 32, 1e-4, 0.95),
    (1.0, 8, 1e-3, 0.95),
    (-1.469, 0, 1e-3, 0.0),
    (1.469, 0, 1e-3, 0.0),
    (0.3, 3, 1e-2, 0.5),
    (-20.0, 1, 3e-3, 0.8),
    # symmetry in n
    (0.3, 3, 1.0, 0.6),
    (0.3, -3, 1.0, 0.6),
    # steady points, checked against the closed form
    (0.3, 0, 0.0, 0.6),
    (-0.01, 0, 0.0, 0.3),
    (0.01, 128, 0.0, 0.95),
    (40.0, 1, 0.0, 0.0),
    (-7.0, 5, 0.0, 0.9),
]

# The nine reference values of the design notes, reproduced here (two independent
# double-precision evaluations): (X, n, kappa, M) -> F
NOTES_TABLE = {
    (1.5, 0, 0.0, 0.0): complex(-0.653837966880371, 0.0),
    (1.5, 0, 0.5, 0.0): complex(-0.522264078704313, 0.468780077420892),
    (-1.5, 0, 0.5, 0.5): complex(0.00671630500978125, -0.00876987673392511),
    (0.5, 1, 0.5, 0.5): complex(0.142796336939492, -0.0659383013836314),
    (2.5, 0, 1.0, 0.8): complex(0.654436771680461, 0.482287442392803),
    (-2.5, 2, 1.0, 0.8): complex(-0.000615738565791448, 0.00159855731202395),
    (3.5, 3, 2.0, 0.9): complex(0.00511089842841842, 0.00266694672627353),
    (0.25, 0, 2.0, 0.3): complex(-1.30753420732297, 0.410016974690768),
    (-0.25, 1, 3.0, 0.6): complex(-0.0352126157848381, -0.0214662467254896),
}

# second-formulation (eq. 42) checks: strip averages, and the remainder D at (X, Y, kappa, M)
CROSS_STRIPS = [
    (0.01, 128, 4.0, 0.95),
    (-1.5, 0, 0.5, 0.5),
    (0.25, 0, 2.0, 0.3),
    (-2.5, 2, 1.0, 0.8),
    (3.5, 3, 2.0, 0.9),
]
CROSS_POINTS = [
    (0.01, 1e-6, 4.0, 0.95),
    (0.01, 0.004, 4.0, 0.95),
    (0.01, 0.3, 4.0, 0.95),
    (-0.01, 0.02, 4.0, 0.95),
    (1.5, 0.001, 0.5, 0.0),
    (1.5, 0.4, 0.5, 0.0),
    (-128.0, 0.3, 2.0, 0.9),
    (-128.0, 5.2, 2.0, 0.9),
    (128.0, 0.2, 2.0, 0.9),
    (0.01, 128.3, 4.0, 0.95),
    (0.05, 0.05, 0.05, 0.3),
    (-0.01, 0.01, 0.05, 0.6),
    (0.3, 2.7, 1.0, 0.6),
    (-0.01, 127.6, 0.5, 0.3),
    (1.5, 30.2, 2.0, 0.0),
    (128.0, 30.4, 1.0, 0.6),
    (-40.0, 29.8, 0.5, 0.3),
    (7.0, 5.3, 1.0, 0.6),
]


# ---------------------------------------------------------------------------
# quadrature rules (nodes cached per working precision)

_HALFLINE = {}
_GAUSS = {}


def _halfline_step():
    """Step of the half-line rule for the current precision (error ~ exp(-2 pi 0.55 / h))."""
    return 2 * mp.pi * mp.mpf("0.55") / ((mp.dps + 6) * mp.log(10))


def _halfline_nodes(j):
    """Node ``(t, w)`` number ``j`` of the rule ``t = exp(tau - exp(-tau))``, ``tau = j h``.

    Parameters
    ----------
    j : int
        Node index; negative indices cluster towards ``t = 0``.

    Returns
    -------
    tuple of mpf
        Abscissa ``t`` and weight ``h dt/dtau``.
    """
    key = (mp.prec, j)
    if key not in _HALFLINE:
        h = _halfline_step()
        e = mp.exp(-j * h)
        t = mp.exp(j * h - e)
        _HALFLINE[key] = (t, h * t * (1 + e))
    return _HALFLINE[key]


def _halfline_quad(f):
    """Integrate ``f`` over ``[0, inf)``; ``|f|`` must be O(1) near 0 and decay beyond t ~ 4.

    Parameters
    ----------
    f : callable
        Integrand, analytic in a sector around the positive axis.

    Returns
    -------
    mpc
        The integral.
    """
    tiny = mp.eps * mp.mpf(10) ** -6
    tol = mp.eps / 100
    total = mp.zero
    j = -1
    while True:
        t, w = _halfline_nodes(j)
        if w < tiny:
            break
        total += w * f(t)
        j -= 1
    j, quiet = 0, 0
    while quiet < 3:
        t, w = _halfline_nodes(j)
        term = w * f(t)
        total += term
        quiet = quiet + 1 if t > 4 and abs(term) < tol * abs(total) else 0
        j += 1
    return total


def _tanh_sinh(lo, hi):
    """Tanh-sinh nodes and weights on ``[lo, hi]`` for the current precision.

    Parameters
    ----------
    lo, hi : mpf
        Interval end points; nodes next to each end are formed from the distance to it.

    Returns
    -------
    list of tuple of mpf
        ``(y, w)`` pairs.
    """
    h = TS_STEP * mp.pi**2 / ((mp.dps + 6) * mp.log(10))
    width = hi - lo
    tiny = mp.eps * mp.mpf(10) ** -8
    nodes = [((lo + hi) / 2, width * mp.pi / 4 * h)]
    j = 1
    while True:
        tau = j * h
        e = 1 / (mp.exp(mp.pi * mp.sinh(tau)) + 1)
        w = width * mp.pi * mp.cosh(tau) * e * (1 - e) * h
        if w < tiny * width:
            return nodes
        nodes += [(lo + width * e, w), (hi - width * e, w)]
        j += 1


def _gauss_legendre(lo, hi, npts):
    """Gauss-Legendre nodes and weights on ``[lo, hi]``.

    Parameters
    ----------
    lo, hi : mpf
        Interval end points.
    npts : int
        Number of nodes.

    Returns
    -------
    list of tuple of mpf
        ``(y, w)`` pairs.
    """
    key = (mp.prec, npts)
    if key not in _GAUSS:
        with mp.extradps(15):
            x, w = mp.gauss_quadrature(npts, "legendre")
        _GAUSS[key] = [(+xi, +wi) for xi, wi in zip(x, w, strict=True)]
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    return [(mid + half * xi, half * wi) for xi, wi in _GAUSS[key]]


# ---------------------------------------------------------------------------
# Landahl form of the point kernel


def _ray_integral(k, a):
    """``J(k, a) = Int_a^inf e^{-i k u} (1 + u^2)^(-3/2) du`` for real ``k >= 0``, ``a >= 0``.

    Parameters
    ----------
    k, a : mpf
        Frequency and lower limit.

    Returns
    -------
    mpc or mpf
        The integral, taken along a ray into ``Im u < 0``.
    """
    if k == 0:
        s = mp.sqrt(1 + a * a)
        return 1 / (s * (s + a))
    if a >= 1:
        step = mp.mpc(0, -1) * min(1 / k, a)
    else:
        step = mp.expjpi(mp.mpf(-0.25)) * min(1 / k, mp.one)
    c = 1 + a * a
    decay = mp.mpc(0, 1) * k * step

    def integrand(t):
        z = (1 + (a + step * t) ** 2) / c
        return mp.exp(-decay * t) / (z * mp.sqrt(z))

    return mp.expj(-k * a) * step * _halfline_quad(integrand) / (c * mp.sqrt(c))


def _xk1_minus_one(x):
    """``x K_1(x) - 1`` without cancellation for small ``x >= 0``.

    Parameters
    ----------
    x : mpf
        Argument.

    Returns
    -------
    mpf
        The value (0 at x = 0).
    """
    if x == 0:
        return mp.zero
    with mp.extraprec(10 + 2 * max(0, int(-mp.log(x, 2)))):
        v = x * mp.besselk(1, x) - 1
    return +v


def landahl_remainder(x, r, kappa, mach):
    """``D = Q - Qs`` of the point kernel at ``r = |Y| > 0`` (Landahl form).

    Parameters
    ----------
    x, r, kappa, mach : mpf
        ``X``, ``|Y|``, strip reduced frequency, Mach number.

    Returns
    -------
    mpc
        ``D``; the point kernel is ``e^{-i kappa X} (Qs + D) / (4 pi r^2)``.
    """
    b2 = 1 - mach * mach
    big_r = mp.sqrt(x * x + b2 * r * r)
    u1 = (mach * big_r - x) / (b2 * r)
    k1 = kappa * r
    m_term = mach * r * mp.expj(-kappa * (mach * big_r - x) / b2)
    m_term /= big_r * mp.sqrt(1 + u1 * u1)
    if u1 < 0:
        return (
            2 * _xk1_minus_one(k1)
            + b2 * r * r / (big_r * (big_r + x))
            - mp.conj(_ray_integral(k1, -u1))
            + m_term
        )
    q_steady = b2 * r * r / (big_r * (big_r - x)) if x < 0 else 1 + x / big_r
    return _ray_integral(k1, u1) + m_term - q_steady


def steady_strip(x, n, mach):
    """Closed-form steady strip average ``S_n`` (any M), free of cancellation.

    ``S_0 = 2 G(1/2) = -(R + X) / (pi X)`` with ``R = R(1/2)``, and for ``n >= 1``, with
    ``a = n - 1/2``, ``b = n + 1/2``, ``R_y = sqrt(X^2 + beta^2 y^2)``,
    ``S_n = G(b) - G(a) = [b (R_a + X) + a (R_b + X)] / (4 pi a b (b R_a + a R_b))``;
    ``R + X`` is formed as ``beta^2 y^2 / (R - X)`` for ``X < 0``.  (The plain difference
    ``G(b) - G(a)`` loses ~6 digits at ``X = 0.01``, ``n = 128``.)

    Parameters
    ----------
    x : mpf
        ``X`` (nonzero).
    n : int
        Strip index, ``n >= 0``.
    mach : mpf
        Mach number.

    Returns
    -------
    mpf
        ``S_n``.
    """
    b2 = 1 - mach * mach

    def r_and_sum(y):
        big_r = mp.sqrt(x * x + b2 * y * y)
        return big_r, (b2 * y * y / (big_r - x) if x < 0 else big_r + x)

    half = mp.mpf(0.5)
    if n == 0:
        return -r_and_sum(half)[1] / (mp.pi * x)
    a, b = n - half, n + half
    (r_a, s_a), (r_b, s_b) = r_and_sum(a), r_and_sum(b)
    return (b * s_a + a * s_b) / (4 * mp.pi * a * b * (b * r_a + a * r_b))


def steady_strip_g(x, n, mach):
    """``S_n`` as the literal ``G`` difference (docs/theory.md, section 6), 30 extra digits.

    An independent expression for checking :func:`steady_strip` and the ``kappa = 0`` points.

    Parameters
    ----------
    x : mpf
        ``X`` (nonzero).
    n : int
        Strip index, ``n >= 0``.
    mach : mpf
        Mach number.

    Returns
    -------
    mpf
        ``G(n+1/2) - G(n-1/2)`` for ``n >= 1``, ``2 G(1/2)`` for ``n = 0``.
    """
    with mp.extradps(30):
        b2 = 1 - mach * mach

        def g(y):
            return (-1 / y - mp.sqrt(x * x + b2 * y * y) / (x * y)) / (4 * mp.pi)

        half = mp.mpf(0.5)
        value = 2 * g(half) if n == 0 else g(n + half) - g(n - half)
    return +value


def _band(x, n, mach):
    """Panel edges of the band (half band for n = 0) and the weight of its integral.

    For n = 0 the panels break at ``|X|/beta * 4^j``, where the remainder changes from its
    logarithmic behaviour at Y = 0 to its far form; for n != 0 the band is halved.
    """
    half = mp.mpf(0.5)
    if n != 0:
        return [n - half, mp.mpf(n), n + half], 1
    scale = abs(x) / mp.sqrt(1 - mach * mach)
    breaks = [scale * 4**j for j in range(8) if scale * 4**j < 3 * half / 4]
    return [mp.zero, *breaks, half], 2


def strip_average(x, n, kappa, mach):
    """Strip-averaged kernel ``Fbar_n(X)`` by the Landahl route.

    Parameters
    ----------
    x, kappa, mach : float
        ``X`` (nonzero), strip reduced frequency, Mach number (< 1); converted exactly.
    n : int
        Strip index (any sign).

    Returns
    -------
    mpc
        ``F = rho U lambda^2 Kbar`` at the current ``mp.dps``.
    """
    x, kappa, mach, n = mp.mpf(x), mp.mpf(kappa), mp.mpf(mach), abs(n)
    steady = steady_strip(x, n, mach)
    edges, weight = _band(x, n, mach)
    total = mp.zero
    for lo, hi in itertools.pairwise(edges):
        rule = _tanh_sinh(lo, hi) if n == 0 else _gauss_legendre(lo, hi, mp.dps)
        total += mp.fsum(w * landahl_remainder(x, y, kappa, mach) / y**2 for y, w in rule)
    return mp.expj(-kappa * x) * (steady + weight * total / (4 * mp.pi))


# ---------------------------------------------------------------------------
# second formulation: eq. 42 integrated directly in xi


def eq42_remainder(x, r, kappa, mach):
    """``D = Q - Qs`` from a direct quadrature of eq. 42 (no Landahl variables).

    ``D = beta^2 r^2 Int_{-inf}^{X} R^-3 [(1 + i a M R) e^{i a (xi - M R)} - 1] dxi``,
    ``a = kappa / beta^2``, ``R = sqrt(xi^2 + beta^2 r^2)``.

    Parameters
    ----------
    x, r, kappa, mach : mpf
        ``X``, ``|Y|``, strip reduced frequency, Mach number.

    Returns
    -------
    mpc
        ``D``.
    """
    with mp.extradps(8 + max(0, int(-mp.log10(r)))):
        b2 = 1 - mach * mach
        br = mp.sqrt(b2) * r
        a = kappa / b2
        xi0 = min(x, mp.zero) - 1

        def bracket(xi, big_r):
            phase = a * (xi - mach * big_r)
            return mp.expm1(1j * phase) + 1j * a * mach * big_r * mp.expj(phase)

        def real_part(t):
            return bracket(br * mp.sinh(t), br * mp.cosh(t)) / mp.cosh(t) ** 2

        def upstream(s):
            xi = xi0 + 1j * s
            big_r = mp.sqrt(xi * xi + br * br)
            return bracket(xi, big_r) / big_r**3

        t0, t1 = mp.asinh(xi0 / br), mp.asinh(x / br)
        d_real = mp.quad(real_part, [t0, 0, t1] if x > 0 else [t0, t1])
        # e^{i phi} decays on the scale 1 / (a (1 + M)); R is smallest near s = beta r
        s_decay = min(mp.one, 1 / (a * (1 + mach))) if kappa > 0 else mp.one
        d_up = mp.quad(upstream, [0, *sorted({s_decay, br, 2 * br}), mp.inf])
        value = d_real - 1j * b2 * r * r * d_up
    return +value


def strip_average_eq42(x, n, kappa, mach):
    """Strip average from :func:`eq42_remainder`, with mpmath's adaptive ``quad`` outside.

    Parameters
    ----------
    x, kappa, mach : float
        As in :func:`strip_average`.
    n : int
        Strip index.

    Returns
    -------
    mpc
        ``F`` at the current ``mp.dps``.
    """
    x, kappa, mach, n = mp.mpf(x), mp.mpf(kappa), mp.mpf(mach), abs(n)
    steady = steady_strip(x, n, mach)
    edges, weight = _band(x, n, mach)
    total = mp.quad(lambda y: eq42_remainder(x, y, kappa, mach) / y**2, edges)
    return mp.expj(-kappa * x) * (steady + weight * total / (4 * mp.pi))


# ---------------------------------------------------------------------------
# driver


def _relerr(u, v):
    return abs(u - v) / abs(v)


def _task(job):
    """Worker: one point (both precisions) or one cross-check.

    Returns ``(kind, args, value, relerr, seconds)``; for a point ``relerr`` is the
    dps-30 vs dps-40 difference, for a cross-check the eq. 42 vs Landahl difference.
    """
    kind, args = job
    start = time.perf_counter()
    if kind == "point":
        mp.dps = DPS_CHECK
        other = strip_average(*args)
        mp.dps = DPS
        value = strip_average(*args)
    elif kind == "strip42":
        mp.dps = DPS_CHECK
        other = strip_average_eq42(*args)
        value = strip_average(*args)
    else:
        mp.dps = DPS_CHECK
        x, y, kappa, mach = (mp.mpf(v) for v in args)
        other = eq42_remainder(x, y, kappa, mach)
        value = landahl_remainder(x, y, kappa, mach)
    return kind, args, value, _relerr(other, value), time.perf_counter() - start


def _cost(job):
    """Rough cost ranking for scheduling (largest first)."""
    kind, args = job
    if kind == "strip42":
        return 3.0
    if kind == "d42":
        return 0.1
    return (1.0 if args[1] == 0 else 0.3) * (args[2] > 0)


def _check_points(results):
    """Assert the reference table, the steady closed form, n-symmetry and accuracy."""
    mp.dps = DPS
    for key, expected in NOTES_TABLE.items():
        err = abs(complex(results[key][0]) - expected) / abs(expected)
        assert err < 1e-13, (key, err)
    for (x, n, kappa, mach), (value, _) in results.items():
        exact = steady_strip_g(mp.mpf(x), abs(n), mp.mpf(mach))
        assert _relerr(steady_strip(mp.mpf(x), abs(n), mp.mpf(mach)), exact) < 1e-35
        if kappa == 0:
            assert _relerr(value, exact) < 1e-25, (x, n, mach)
    for (x, n, kappa, mach), (value, _) in results.items():
        if n < 0:
            assert _relerr(value, results[(x, -n, kappa, mach)][0]) < 1e-25
    bad = {key: err for key, (_, err) in results.items() if err >= MAX_RELERR}
    assert not bad, bad


def _write_csv(results, seconds):
    today = datetime.date.today().isoformat()
    lines = [
        "# Houbolt strip-averaged kernel F = rho U lambda^2 Kbar (AFFDL-TR-69-2 eq. 44;",
        "# Hadamard finite part for n = 0), conventions of docs/theory.md: x = X,",
        "# n = strip offset, kappa = omega lambda / U, mach = M; inputs are the doubles",
        "# these decimal strings denote.",
        "# written by tests/_precompute/kbar_mpmath.py (Landahl form, mpmath quadrature)",
        f"# values at mpmath dps {DPS}; relerr_est = |F(dps {DPS_CHECK}) - F(dps {DPS})| / |F|",
        f"# date {today}; runtime {seconds:.0f} s",
        "x,n,kappa,mach,re,im,relerr_est",
    ]
    for x, n, kappa, mach in POINTS:
        value, err = results[(x, n, kappa, mach)]
        re, im = (
            mp.nstr(part, DIGITS, strip_zeros=False, min_fixed=-1, max_fixed=1)
            for part in (value.real, value.imag)
        )
        lines.append(f"{x!r},{n},{kappa!r},{mach!r},{re},{im},{mp.nstr(err, 2)}")
    OUTFILE.parent.mkdir(parents=True, exist_ok=True)
    OUTFILE.write_text("\n".join(lines) + "\n")


def main():
    """Compute all points and cross-checks, verify them, write the CSV, print a summary."""
    start = time.perf_counter()
    mp.dps = DPS
    jobs = [("point", p) for p in POINTS]
    jobs += [("strip42", p) for p in CROSS_STRIPS] + [("d42", p) for p in CROSS_POINTS]
    jobs.sort(key=_cost, reverse=True)
    results, cross = {}, []
    with ProcessPoolExecutor(max_workers=min(2, os.cpu_count() or 1)) as pool:
        for kind, args, value, err, seconds in pool.map(_task, jobs):
            if kind == "point":
                results[args] = (value, err)
            else:
                cross.append((kind, args, err))
            label = "relerr_est" if kind == "point" else "eq42 vs Landahl"
            print(
                f"{kind:7} {args!s:30} {mp.nstr(value, 18):46} {label} {mp.nstr(err, 2):8}"
                f" {seconds:6.1f} s",
                flush=True,
            )
    assert all(err < MAX_RELERR for _, _, err in cross), cross
    _check_points(results)
    seconds = time.perf_counter() - start
    _write_csv(results, seconds)
    worst = max(err for _, err in results.values())
    print(
        f"{len(results)} points, worst relerr_est {mp.nstr(worst, 2)}; worst eq42 check "
        f"{mp.nstr(max(e for _, _, e in cross), 2)}; wrote {OUTFILE} in {seconds:.0f} s"
    )


if __name__ == "__main__":
    main()

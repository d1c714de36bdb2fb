"""High-precision reference for non-planar normalwash (influence) coefficients.

Computes the normalwash coefficient ``A`` that a uniformly loaded box induces at a point
of another surface at any orientation, with mpmath, and writes a list of cases (T-tail,
tail below a wing, dihedral halves, biplanes, near-coplanar surfaces, planar checks) to
``tests/data/nonplanar_reference.json``. It is the independent reference for the
runtime's non-planar influence coefficient: it does not import ``houbolt_tables`` or
``tablegen``, and it is built from the pressure field of an oscillating point force, not
from Landahl's I1/I2 kernel.

The quantity
------------
Linearized subsonic potential flow, free stream ``U`` along +x, Mach ``M < 1``, time
factor ``exp(+i omega t)`` (the report's). Box ``j`` carries the lift
``P = dCp q eps lam`` (``q = rho U^2 / 2``) along the unit normal ``n_s = x_hat x e_s``,
spread uniformly along the segment ``q_j + t e_s``, ``|t| <= lam / 2`` (``e_s`` a unit
vector perpendicular to x). At a point ``r`` with unit normal ``n_r`` (perpendicular to
x) the coefficient is ``A = (v(r) . n_r) / U`` per unit ``dCp``. In the plane
(``e_s = y_hat``, ``n_s = n_r = z_hat``, ``r = q + (X lam, n lam, 0)``) it is
``A = (eps / 2 lam) F(X, n, kappa, M)`` with Houbolt's strip-averaged kernel ``F``
(AFFDL-TR-69-2 eqs 42, 44; ``docs/theory.md`` sections 3, 4, 7), ``kappa = omega lam / U``.

Formulation (lengths in strip widths ``lam`` from here on)
----------------------------------------------------------
1. Pressure of a point force. With ``p = a^2 rho'`` the linearized continuity and
   momentum equations with a force density ``f delta(x)`` give the convected wave
   equation ``(1/a^2) D^2 p / Dt^2 - lap p = -div(f delta)``, ``D/Dt = i omega + U d/dx``.
   Its outgoing Green's function (the Prandtl-Glauert-Lorentz transformation; at
   ``omega = 0`` it is the Prandtl-Glauert source ``1 / (4 pi R)``) is, with
   ``beta^2 = 1 - M^2``, ``R = sqrt(x^2 + beta^2 (y^2 + z^2))``, ``mu = kappa M / beta^2``:

       G = exp(-i mu (R - M x)) / (4 pi R),   (M^2 (i kappa + d/dx)^2 - lap) G = delta,

   so ``p = -f . grad G``. The lift ``P n_s`` on the wing is the force ``-P n_s`` on the
   fluid: ``p = P n_s . grad G = -(P beta^2 / 4 pi) (d . n_s) g``,
   ``g = exp(-i mu (R - M xi)) (1 + i mu R) / R^3``, ``d`` the offset from the load point.
2. Velocity by the momentum equation. ``rho (i omega + U d/dx) v = -grad p`` integrated
   along the streamline from upstream infinity; its transverse component along ``n_r``
   (``n_r`` and ``n_s`` are perpendicular to x, so only ``R`` depends on them), with
   ``a = kappa / beta^2`` (``a xi - mu R`` is the combined phase, ``mu = a M``):

       v . n_r = (P / rho U) K,   K = e^{-i kappa X} Int_{-inf}^{X} k(xi) dxi,
       k(xi) = (beta^2 / 4 pi) e^{i (a xi - mu R)} [ (n_r . n_s) (1 + i mu R) / R^3
               - beta^2 (d . n_s)(d . n_r) (3 + 3 i mu R - mu^2 R^2) / R^5 ],

   ``R = sqrt(xi^2 + beta^2 rho^2)``, ``rho = |d_perp|`` (:func:`kernel_integrand`). With
   ``n_r = n_s = z_hat`` in the plane this is eq 42 exactly.
3. The line load. ``d = d0 - t e_s``: ``d . n_s = h`` is constant, ``d . n_r`` is linear in
   ``t`` and ``rho^2 = (t - t*)^2 + h^2`` (``t* = d0 . e_s``), and

       A = (eps / 2 lam) Int_{-1/2}^{1/2} K dt

   (a unit dCp gives ``P / rho U^2 = eps lam / 2``; the line average of ``K`` over the
   segment's length brings ``1 / lam^2`` when ``K`` and ``t`` are in strip widths).

   The receiver must be off the load's wake sheet (``h = 0``, ``|t*| <= 1/2``,
   ``X >= 0``), where the line integral exists only as a Hadamard finite part (planar
   same-strip entries: use the planar kernel there).

Quadrature
----------
The order of integration is swapped (Fubini; the double integral converges absolutely
off the wake sheet): ``A = (eps / 2 lam) e^{-i kappa X} Int_{-inf}^{X} L(xi) dxi`` with
``L(xi) = Int k dt`` over the segment. Everything is Gauss-Legendre on panels chosen by
bisection until every panel is at least ``ratio`` half-lengths away from the integrand's
nearest singularity and the phase ``a xi - mu R`` turns by at most ``phase`` across it:

* ``t``: singularities at ``t* +- i sqrt(h^2 + xi^2 / beta^2)`` (where ``R = 0``); the
  panels grade geometrically towards ``t*`` when the receiver nearly touches the sheet.
* ``xi``, real part ``[xi0, X]``, ``xi0 = min(X, 0) - offset``: ``L`` is singular on
  ``xi = +-i beta [rho_min, rho_max]`` (the segment's range of ``rho``); panels grade
  towards ``xi = 0`` when ``rho_min`` is small.
* ``xi``, upstream tail ``(-inf, xi0]``: the oscillatory tail is not integrated on the
  real axis; the path is deformed to the vertical ray ``xi0 + i s``, ``s >= 0``
  (``Int_{-inf}^{xi0} = -i Int_0^inf L(xi0 + i s) ds``: the integrand is analytic in the
  quarter plane ``Re xi < xi0 < 0``, ``Im xi > 0`` where ``Re R > 0``, ``Im R < 0``, and
  decays there like ``exp(-a (1 + M) Im xi) / |xi|^2``). Along the ray it decays at least
  like ``e^{-a s}``, so the ray stops at ``a s = dps ln 10``, with panels doubling in
  length as far as the two criteria allow. At ``kappa = 0`` the decay is algebraic
  (``s^-3``) and the ray ends in ``[S, inf)`` mapped by ``s = S / w``, ``w`` in ``(0, 1]``
  (analytic in ``w`` for ``S >= 4 (|xi0| + beta rho_max)``).

Accuracy
--------
Every case is computed twice: with :data:`STORED` (``mp.dps = 30``, 20-node panels,
ratio 3, phase 10, ``offset = 1``) and with :data:`CHECK` (``mp.dps = 20``, 14-node
panels, ratio 4, phase 5, ``offset = 0.6``): a different precision, node count, set of
panels and point where the path leaves the real axis. ``relerr_est = |A_check - A| / |A|``
estimates the error of the check run and bounds that of the stored one. The script
asserts ``relerr_est < 1e-12`` (the target is 1e-9), steady cases against
:func:`horseshoe` (Biot-Savart with Prandtl-Glauert, an independent closed form) to
``1e-12``, and mirror pairs equal to ``1e-12``. Measured: ``relerr_est`` 4e-21 (median)
to 1e-18 (worst, near-coplanar, where the segment integral cancels ~6 digits); the 26
steady cases meet Biot-Savart to 3e-29; the in-plane cases meet ``tablegen.kernel.kbar``
to 1e-14 (``tests/test_nonplanar_reference.py`` holds these and the near-coplanar limit).

Run ``python tests/_precompute/nonplanar_mpmath.py`` from the repository root (needs only
mpmath); it overwrites ``tests/data/nonplanar_reference.json`` (written atomically) and
prints one line a case; ``--every N`` keeps every N-th case (a quick partial file).
Runtime: 518 s for the 142 cases (2 processes, on a shared 2-core machine): 2 to 17 s a
case, 30 to 95 s for the near-coplanar ones on the load's strip.
"""

from __future__ import annotations

import datetime
import json
import math
import os
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path

from mpmath import mp

OUTFILE = Path(__file__).resolve().parents[1] / "data" / "nonplanar_reference.json"
MAX_RELERR = 1e-12
#: Closest approach to the load's wake sheet (strip widths) below which the line integral
#: is refused: there it tends to a Hadamard finite part that cancels ~2 log10(1/h) digits.
SHEET_GAP = 1e-6
_PANEL_LIMIT = 20000


@dataclass(frozen=True)
class Rule:
    """Quadrature settings of one evaluation.

    Attributes
    ----------
    dps : int
        mpmath working precision (decimal digits).
    order : int
        Gauss-Legendre nodes per panel.
    ratio : float
        Least distance from a panel's centre to the nearest singularity, in half-lengths.
    phase : float
        Largest change of the phase ``a xi - mu R`` (or of the exponent's real part along
        the ray) across one panel, in radians.
    offset : float
        ``xi0 = min(X, 0) - offset``: where the path leaves the real axis (strip widths).
    """

    dps: int
    order: int
    ratio: float
    phase: float
    offset: float


STORED = Rule(dps=30, order=20, ratio=3.0, phase=10.0, offset=1.0)
CHECK = Rule(dps=20, order=14, ratio=4.0, phase=5.0, offset=0.6)

_GAUSS: dict[tuple[int, int], list] = {}


def _gauss(order: int) -> list:
    """Gauss-Legendre ``(node, weight)`` pairs on [-1, 1] at the current precision."""
    key = (mp.prec, order)
    if key not in _GAUSS:
        with mp.extradps(15):
            x, w = mp.gauss_quadrature(order, "legendre")
        _GAUSS[key] = [(+xi, +wi) for xi, wi in zip(x, w, strict=True)]
    return _GAUSS[key]


def _bisect(lo, hi, fits: Callable) -> list:
    """Panels ``(centre, half_length)`` covering ``[lo, hi]``, halved until ``fits``."""
    done, todo = [], [(lo, hi)]
    while todo:
        a, b = todo.pop()
        centre, half = (a + b) / 2, (b - a) / 2
        if fits(centre, half):
            done.append((centre, half))
        else:
            todo += [(centre, b), (a, centre)]
        if len(done) + len(todo) > _PANEL_LIMIT:
            raise ValueError(f"more than {_PANEL_LIMIT} panels on [{lo}, {hi}]")
    return done


def _distance_to_cuts(z, lo, hi):
    """Distance from ``z`` to the segments ``+-i [lo, hi]`` of the imaginary axis."""
    x, y = abs(mp.re(z)), abs(mp.im(z))
    if y < lo:
        return mp.hypot(x, lo - y)
    if y > hi:
        return mp.hypot(x, y - hi)
    return x


@dataclass(frozen=True)
class _Setup:
    """One case in strip-width units, at the working precision (all mpf).

    ``x`` = X; ``tstar`` = t*; ``h2`` = h^2; ``c1`` = n_r . n_s; ``d . n_r = g0 - g1 t``;
    ``hw = beta^2 h``; ``half`` the segment's half length (0 for a point load);
    ``rho_lo``, ``rho_hi`` the range of ``rho`` over the segment.
    """

    x: object
    tstar: object
    h2: object
    c1: object
    g0: object
    g1: object
    hw: object
    half: object
    rho_lo: object
    rho_hi: object
    mach: object
    b2: object
    beta: object
    a: object
    mu: object
    kappa: object


def _make_setup(x, d0, e_s, n_r, kappa, mach, half) -> _Setup:
    """``_Setup`` from X, the offset ``d0 = (r - q)_perp`` and unit ``e_s``, ``n_r`` (y, z)."""
    b2 = 1 - mach * mach
    n_s = (-e_s[1], e_s[0])  # x_hat cross e_s, in (y, z)
    tstar = d0[0] * e_s[0] + d0[1] * e_s[1]
    h = d0[0] * n_s[0] + d0[1] * n_s[1]
    ends = [mp.hypot(t - tstar, h) for t in (-half, half)]
    return _Setup(
        x=x,
        tstar=tstar,
        h2=h * h,
        c1=n_r[0] * n_s[0] + n_r[1] * n_s[1],
        g0=d0[0] * n_r[0] + d0[1] * n_r[1],
        g1=e_s[0] * n_r[0] + e_s[1] * n_r[1],
        hw=b2 * h,
        half=half,
        rho_lo=abs(h) if abs(tstar) <= half else min(ends),
        rho_hi=max(ends),
        mach=mach,
        b2=b2,
        beta=mp.sqrt(b2),
        a=kappa / b2,
        mu=kappa * mach / b2,
        kappa=kappa,
    )


def _terms_real(s: _Setup, xi, axi, t):
    """``(4 pi / beta^2) k`` at real ``xi`` and ``t`` as ``(re, im)``, in real arithmetic."""
    dt = t - s.tstar
    r2 = xi * xi + s.b2 * (dt * dt + s.h2)
    big_r = mp.sqrt(r2)
    cs, sn = mp.cos_sin(axi - s.mu * big_r)
    mr = s.mu * big_r
    w2 = s.hw * (s.g0 - s.g1 * t) / r2
    pr = s.c1 - w2 * (3 - mr * mr)
    pi_ = mr * (s.c1 - 3 * w2)
    inv = 1 / (r2 * big_r)
    return inv * (cs * pr - sn * pi_), inv * (sn * pr + cs * pi_)


def _terms_complex(s: _Setup, xi, iaxi, t):
    """``(4 pi / beta^2) k`` at complex ``xi`` (``iaxi = i a xi``) and real ``t``."""
    dt = t - s.tstar
    r2 = xi * xi + s.b2 * (dt * dt + s.h2)
    big_r = mp.sqrt(r2)
    imr = mp.mpc(0, s.mu) * big_r
    w2 = s.hw * (s.g0 - s.g1 * t) / r2
    bracket = s.c1 * (1 + imr) - w2 * (3 + 3 * imr + imr * imr)
    return mp.exp(iaxi - imr) * bracket / (r2 * big_r)


def _t_rate(s: _Setup):
    """Bound on ``|d(mu R)/dt|``, the phase rate along the segment."""
    return s.mu * s.beta


def _line_real(s: _Setup, xi, rule: Rule):
    """``L(xi)`` (times ``4 pi / beta^2``) at real ``xi``, as ``(re, im)``."""
    axi = s.a * xi
    if s.half == 0:
        return _terms_real(s, xi, axi, mp.zero)
    sigma = mp.sqrt(s.h2 + xi * xi / s.b2)
    cap = rule.phase / (2 * _t_rate(s)) if s.mu > 0 else mp.inf

    def fits(centre, half):
        return mp.hypot(centre - s.tstar, sigma) >= rule.ratio * half and half <= cap

    re = im = mp.zero
    nodes = _gauss(rule.order)
    for centre, half in _bisect(-s.half, s.half, fits):
        for u, w in nodes:
            fr, fi = _terms_real(s, xi, axi, centre + half * u)
            re += w * half * fr
            im += w * half * fi
    return re, im


def _line_complex(s: _Setup, xi, rule: Rule):
    """``L(xi)`` (times ``4 pi / beta^2``) at complex ``xi``."""
    iaxi = mp.mpc(0, s.a) * xi
    if s.half == 0:
        return _terms_complex(s, xi, iaxi, mp.zero)
    sigma = mp.sqrt(s.h2 + xi * xi / s.b2)
    poles = (s.tstar + mp.mpc(0, 1) * sigma, s.tstar - mp.mpc(0, 1) * sigma)
    cap = rule.phase / (2 * _t_rate(s)) if s.mu > 0 else mp.inf

    def fits(centre, half):
        near = min(abs(centre - p) for p in poles)
        return near >= rule.ratio * half and half <= cap

    total = mp.zero
    nodes = _gauss(rule.order)
    for centre, half in _bisect(-s.half, s.half, fits):
        for u, w in nodes:
            total += (w * half) * _terms_complex(s, xi, iaxi, centre + half * u)
    return total


def _xi_rate(s: _Setup, xi):
    """``|d(a xi - mu R)/dxi| = a |1 - M xi / R|`` at the extreme ``rho`` of the segment."""
    if s.a == 0:
        return mp.zero
    return s.a * max(
        abs(1 - s.mach * xi / mp.sqrt(xi * xi + s.b2 * rho * rho)) for rho in (s.rho_lo, s.rho_hi)
    )


def _xi_integral(s: _Setup, rule: Rule):
    """``Int_{-inf}^{X} L(xi) dxi`` (times ``4 pi / beta^2``): real part, then the ray."""
    lo, hi = s.beta * s.rho_lo, s.beta * s.rho_hi
    xi0 = min(s.x, mp.zero) - rule.offset
    nodes = _gauss(rule.order)

    def fits(centre, half):
        return (
            _distance_to_cuts(centre, lo, hi) >= rule.ratio * half
            and 2 * half * _xi_rate(s, centre) <= rule.phase
        )

    re = im = mp.zero
    for centre, half in _bisect(xi0, s.x, fits):
        for u, w in nodes:
            fr, fi = _line_real(s, centre + half * u, rule)
            re += w * half * fr
            im += w * half * fi

    # The ray xi0 + i s: panels double while they fit, until e^{-a s} is below 10^-dps.
    ray = mp.zero
    if s.a > 0:
        s_end = mp.dps * mp.log(10) / s.a
    else:
        s_end = 4 * (abs(xi0) + hi)
    start, length = mp.zero, mp.mpf(rule.offset)
    while start < s_end:
        while True:
            half = length / 2
            z = mp.mpc(xi0, start + half)
            if (
                _distance_to_cuts(z, lo, hi) >= rule.ratio * half
                and 2 * half * _xi_rate(s, z) <= rule.phase
            ):
                break
            length = half
        for u, w in nodes:
            ray += (w * half) * _line_complex(s, mp.mpc(xi0, start + half * (1 + u)), rule)
        start += length
        length *= 2
    if s.a == 0:
        # [S, inf) with s = S / w: the integrand ~ s^-3 becomes ~ w / S^2, analytic.
        for u, w in nodes:
            v = (1 + u) / 2
            ray += (w / 2) * (start / (v * v)) * _line_complex(s, mp.mpc(xi0, start / v), rule)
    return mp.mpc(re, im) - mp.mpc(0, 1) * ray


# ---------------------------------------------------------------------------
# public functions


def _vector(name: str, value: Sequence[float], unit: bool = False) -> list:
    """Three finite components as mpf; unit vectors must be perpendicular to x."""
    try:
        comps = [float(c) for c in value]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a sequence of 3 numbers, got {value!r}") from None
    if len(comps) != 3 or not all(math.isfinite(c) for c in comps):
        raise ValueError(f"{name} must be 3 finite numbers, got {value!r}")
    vec = [mp.mpf(c) for c in comps]
    if unit:
        norm = mp.norm(vec)
        if abs(norm - 1) > 1e-9:
            raise ValueError(f"{name} must be a unit vector, got |{name}| = {float(norm)!r}")
        if abs(comps[0]) > 1e-9:
            raise ValueError(
                f"{name} must be perpendicular to the free stream (x), got {name}[0] = "
                f"{comps[0]!r}: surfaces are flat in x here"
            )
        # the x component (at most 1e-9) is dropped, the rest made exactly unit
        across = mp.hypot(vec[1], vec[2])
        vec = [mp.zero, vec[1] / across, vec[2] / across]
    return vec


def _positive(name: str, value: float, allow_zero: bool = False):
    """A finite positive (or non-negative) number as mpf."""
    v = float(value)
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        need = "finite and >= 0" if allow_zero else "finite and > 0"
        raise ValueError(f"{name} must be {need}, got {value!r}")
    return mp.mpf(v)


def _mach(value: float):
    v = float(value)
    if not (0 <= v < 1):
        raise ValueError(f"mach must be in [0, 1) (subsonic), got {value!r}")
    return mp.mpf(v)


def normalwash(
    r: Sequence[float],
    n_r: Sequence[float],
    q: Sequence[float],
    e_s: Sequence[float],
    lam: float,
    eps: float,
    omega_over_u: float,
    mach: float,
    rule: Rule = STORED,
):
    """Normalwash coefficient ``A = (v(r) . n_r) / U`` per unit ``dCp`` of one box.

    The box's lift ``dCp q eps lam`` acts along ``n_s = x_hat x e_s``, spread uniformly
    along ``q + t e_s``, ``|t| <= lam / 2`` (eqs 42, 44 generalized to any orientation;
    module docstring, "Formulation").

    Parameters
    ----------
    r, n_r : sequence of 3 float
        Receiving point and its unit normal (perpendicular to x; upwash along it > 0).
    q, e_s : sequence of 3 float
        Centre of the loaded segment and its unit direction (perpendicular to x).
    lam, eps : float
        Segment length (strip width) and box chord, > 0.
    omega_over_u : float
        ``omega / U`` (an inverse length), >= 0.
    mach : float
        Mach number, in [0, 1).
    rule : Rule
        Quadrature settings (:data:`STORED` or :data:`CHECK`), including the working
        precision (restored on return).

    Returns
    -------
    mpc
        ``A``; in the plane it equals ``(eps / 2 lam) F(X, n, kappa, M)``.

    Raises
    ------
    ValueError
        For a bad argument, or a receiver within :data:`SHEET_GAP` strip widths of the
        load's wake sheet (including the load line), where only a finite part exists.
    """
    with mp.workdps(rule.dps):
        r, q = _vector("r", r), _vector("q", q)
        n_r, e_s = _vector("n_r", n_r, unit=True), _vector("e_s", e_s, unit=True)
        lam, eps = _positive("lam", lam), _positive("eps", eps)
        kappa = _positive("omega_over_u", omega_over_u, allow_zero=True) * lam
        mach = _mach(mach)
        x = (r[0] - q[0]) / lam
        d0 = ((r[1] - q[1]) / lam, (r[2] - q[2]) / lam)
        s = _make_setup(x, d0, e_s[1:], n_r[1:], kappa, mach, mp.mpf(0.5))
        if s.h2 < SHEET_GAP**2 and abs(s.tstar) <= s.half + SHEET_GAP and x > -SHEET_GAP:
            raise ValueError(
                f"r = {[float(c) for c in r]} lies within {SHEET_GAP} lam of the load's wake "
                f"sheet (X = {float(x):.6g}, t* = {float(s.tstar):.6g}, "
                f"h = {float(mp.sqrt(s.h2)):.3g}): the line integral is a Hadamard finite "
                "part there; use the planar kernel for same-strip entries of one surface"
            )
        total = _xi_integral(s, rule)
        return eps / (2 * lam) * s.b2 / (4 * mp.pi) * mp.expj(-kappa * x) * total


def _unit2(v):
    """A (y, z) pair as an exactly unit mpf pair."""
    y, z = mp.mpf(v[0]), mp.mpf(v[1])
    norm = mp.hypot(y, z)
    return y / norm, z / norm


def point_normalwash(x, d, n_s, n_r, kappa, mach, rule: Rule = CHECK):
    """``K``: normalwash of a unit point load, ``v . n_r = (P / rho U) K`` (lengths in lam).

    Parameters
    ----------
    x : float
        Streamwise offset X of the receiver from the load.
    d, n_s, n_r : sequence of 2 float
        Transverse (y, z) offset of the receiver, load direction and receiver normal
        (normalized here).
    kappa, mach : float
        ``omega lam / U`` and the Mach number.
    rule : Rule
        Quadrature settings; the working precision (restored on return).

    Returns
    -------
    mpc
        ``e^{-i kappa X} Int_{-inf}^{X} k(xi) dxi`` (module docstring, step 2); with
        ``n_s = n_r = z_hat``, ``d = (Y, 0)`` it is the planar point kernel of eq 42.
    """
    with mp.workdps(rule.dps):
        f = mp.mpf
        n_s, n_r = _unit2(n_s), _unit2(n_r)
        e_s = (n_s[1], -n_s[0])  # n_s = x_hat cross e_s
        s = _make_setup(f(x), (f(d[0]), f(d[1])), e_s, n_r, f(kappa), f(mach), 0)
        return s.b2 / (4 * mp.pi) * mp.expj(-s.kappa * s.x) * _xi_integral(s, rule)


def kernel_integrand(xi, d, n_s, n_r, kappa, mach):
    """The integrand ``k(xi)`` of :func:`point_normalwash` (module docstring, step 2).

    Parameters
    ----------
    xi : mpf or mpc
        Streamwise offset of the integration point from the load.
    d, n_s, n_r : sequence of 2
        As in :func:`point_normalwash`.
    kappa, mach : float
        As in :func:`point_normalwash`.

    Returns
    -------
    mpc
        ``k(xi)``, evaluated by the same code as the quadrature's ray.
    """
    f = mp.mpf
    n_s, n_r = _unit2(n_s), _unit2(n_r)
    s = _make_setup(mp.zero, (f(d[0]), f(d[1])), (n_s[1], -n_s[0]), n_r, f(kappa), f(mach), 0)
    xi = mp.mpc(xi)
    return s.b2 / (4 * mp.pi) * _terms_complex(s, xi, mp.mpc(0, s.a) * xi, mp.zero)


def green(x, y, z, kappa, mach):
    """Green's function ``G = exp(-i mu (R - M x)) / (4 pi R)`` (module docstring, step 1).

    It solves ``(M^2 (i kappa + d/dx)^2 - lap) G = delta`` (lengths in lam, U = 1); the
    pressure of a lift ``P n_s`` at the origin is ``P n_s . grad G``.

    Parameters
    ----------
    x, y, z : number
        Offset from the source (``x`` may be complex, for the deformed path).
    kappa, mach : float
        ``omega lam / U`` and the Mach number.

    Returns
    -------
    mpc
    """
    x, y, z, kappa, mach = (mp.mpmathify(v) for v in (x, y, z, kappa, mach))
    b2 = 1 - mach * mach
    big_r = mp.sqrt(x * x + b2 * (y * y + z * z))
    mu = kappa * mach / b2
    return mp.expj(-mu * (big_r - mach * x)) / (4 * mp.pi * big_r)


def horseshoe(r, n_r, q, e_s, lam, eps, mach, dps: int = 30):
    """Steady ``A`` of one box by Biot-Savart: a horseshoe vortex with Prandtl-Glauert.

    A steady uniform line load ``P`` is a horseshoe vortex of circulation
    ``Gamma = P / (rho U lam)`` (Kutta-Joukowski, ``rho U x Gamma`` along ``n_s`` needs the
    bound leg along ``+e_s``): bound leg on the segment, trailing legs from its ends to
    ``x = +inf``. In the Prandtl-Glauert coordinates ``(x / beta, y, z)`` the flow is
    incompressible with the same circulation and the same transverse velocity, so
    ``A = (eps / 2) V . n_r`` with ``V`` the Biot-Savart velocity of a unit-strength
    horseshoe there (lengths in lam). Independent of the pressure formulation.

    Parameters
    ----------
    r, n_r, q, e_s, lam, eps, mach
        As in :func:`normalwash`.
    dps : int
        Working precision.

    Returns
    -------
    mpf
        ``A`` at ``omega = 0``.
    """
    with mp.workdps(dps):
        r, q = _vector("r", r), _vector("q", q)
        n_r, e_s = _vector("n_r", n_r, unit=True), _vector("e_s", e_s, unit=True)
        lam, eps, mach = _positive("lam", lam), _positive("eps", eps), _mach(mach)
        beta = mp.sqrt(1 - mach * mach)

        def cross(u, v):
            return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]

        def dot(u, v):
            return sum(ui * vi for ui, vi in zip(u, v, strict=True))

        def minus(u, v):
            return [ui - vi for ui, vi in zip(u, v, strict=True)]

        def pg(p):
            return [p[0] / (beta * lam), p[1] / lam, p[2] / lam]

        point, centre = pg(r), pg(q)
        start = [c - e / 2 for c, e in zip(centre, e_s, strict=True)]
        end = [c + e / 2 for c, e in zip(centre, e_s, strict=True)]

        def bound():
            r1, r2 = minus(point, start), minus(point, end)
            normal = cross(r1, r2)
            along = dot(
                e_s, [a / mp.norm(r1) - b / mp.norm(r2) for a, b in zip(r1, r2, strict=True)]
            )
            return [c * along / (4 * mp.pi * dot(normal, normal)) for c in normal]

        def trailing(foot):
            # semi-infinite filament from foot along +x
            rr = minus(point, foot)
            normal = cross([1, 0, 0], rr)
            return [
                c * (1 + rr[0] / mp.norm(rr)) / (4 * mp.pi * dot(normal, normal)) for c in normal
            ]

        v = [b + t1 - t0 for b, t1, t0 in zip(bound(), trailing(end), trailing(start), strict=True)]
        return eps / (2 * lam) * dot(v, n_r)


def mirror(case: dict) -> dict:
    """The mirror image ``y -> -y`` of a case, with the same lift direction mirrored.

    A reflection reverses cross products, so mirroring ``e_s`` would turn
    ``n_s = x_hat x e_s`` into minus the mirrored ``n_s``; the image of the load is
    therefore ``e_s -> -S e_s`` (the same segment, run the other way). ``A`` is unchanged.
    """

    def flip(v):
        return [v[0], -v[1], v[2]]

    out = dict(case)
    out.update(
        r=flip(case["r"]),
        n_r=flip(case["n_r"]),
        q=flip(case["q"]),
        e_s=[-c for c in flip(case["e_s"])],
        label=case["label"] + "-mirror",
    )
    return out


# ---------------------------------------------------------------------------
# the cases

KAPPAS = (0.0, 0.05, 0.3, 1.0, 2.0)
MACHS = (0.0, 0.5, 0.85)
EPS_OVER_LAM = (0.5, 1.0, 2.0)
LAMS = (1.0, 1.0, 2.5, 1.0, 1.0, 0.1)
_COMBOS = [(k, m) for k in KAPPAS for m in MACHS]

Y_HAT, Z_HAT, MINUS_Y = (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (0.0, -1.0, 0.0)


def _case(group, label, r, n_r, q, e_s, lam, eps, kappa, mach) -> dict:
    """A case in the JSON's form; ``r``, ``q``, ``eps`` in strip widths, scaled by ``lam``."""
    return {
        "group": group,
        "label": label,
        "r": [lam * c for c in r],
        "n_r": list(n_r),
        "q": [lam * c for c in q],
        "e_s": list(e_s),
        "lam": lam,
        "eps": lam * eps,
        "omega_over_u": kappa / lam,
        "mach": mach,
    }


def _planar() -> list[dict]:
    """Receivers in the plane of the load, off its strip: the checks against eq 44."""
    pairs = [(0.3, 0.0), (1.5, 0.0), (0.3, 0.5), (1.5, 0.5), (0.3, 0.8), (1.5, 0.8)]
    out = []
    q = (0.3, -0.7, 0.2)
    i = 0
    for n in (1, 2, 5):
        for x in (-3.0, -0.5, 0.7, 4.0):
            for j in (0, 3):
                kappa, mach = pairs[(i + j) % 6]
                lam = (1.0, 2.5, 1.0, 0.1)[i % 4] if j == 0 else 1.0
                r = (q[0] + x, q[1] + n, q[2])
                label = f"planar-X{x}-n{n}-k{kappa}-M{mach}"
                out.append(
                    _case(
                        "planar", label, r, Z_HAT, q, Y_HAT, lam, EPS_OVER_LAM[i % 3], kappa, mach
                    )
                )
            i += 1
    for x, kappa, mach in ((-0.5, 1.5, 0.5), (-3.0, 0.3, 0.8)):
        r = (q[0] + x, q[1], q[2])
        label = f"planar-X{x}-n0-k{kappa}-M{mach}"
        out.append(_case("planar", label, r, Z_HAT, q, Y_HAT, 1.0, 1.0, kappa, mach))
    return out


def _t_tail() -> list[dict]:
    """Fin in y = 0 (span z, normal -y) under a horizontal tail at z = 2 (span y, normal z)."""
    height = 2.0

    def fin(j):
        return (0.0, height - 0.5 - j), Z_HAT, MINUS_Y

    def tail(i):
        y = 0.5 + i if i >= 0 else -0.5 + i + 1
        return (y, height), Y_HAT, Z_HAT

    strips = {"fin0": fin(0), "fin1": fin(1), "tailR0": tail(0), "tailR1": tail(1)}
    strips |= {"tailR2": tail(2), "tailL0": tail(-1), "tailL2": tail(-3)}
    junction = [("fin0", "tailR0"), ("fin0", "tailL0"), ("tailR0", "fin0"), ("tailL0", "fin0")]
    others = [("fin1", "tailR1"), ("fin0", "tailR2"), ("tailR1", "fin1")]
    others += [("tailL2", "fin0"), ("fin1", "tailL0"), ("tailR0", "fin1")]
    plan = [(pair, x) for pair in junction for x in (None, -1.5, 2.5)]
    plan += [(pair, x) for pair in others for x in (None, 3.0)]
    out = []
    for i, ((load, recv), x) in enumerate(plan):
        kappa, mach = _COMBOS[(7 * i + 1) % 15]
        eps, lam = EPS_OVER_LAM[i % 3], LAMS[i % 6]
        x = eps / 2 if x is None else x
        (qy, qz), e_s, _ = strips[load]
        (ry, rz), _, n_r = strips[recv]
        label = f"ttail-{load}-to-{recv}-X{x}-k{kappa}-M{mach}"
        out.append(
            _case("t_tail", label, (x, ry, rz), n_r, (0.0, qy, qz), e_s, lam, eps, kappa, mach)
        )
    return out


def _tail_below() -> list[dict]:
    """A wing in z = 0 and a tail in z = -1 (half a chord of 2 strip widths below)."""
    pairs = [(0, 0), (1, 0), (0, 1), (3, 1)]
    plan = [("wing", pair, x) for pair in pairs for x in (2.5, 4.5)]
    plan += [("tail", pair, x) for pair in pairs for x in (-2.5, -4.5)]
    plan += [("wing", (0, 0), -0.5), ("wing", (1, 0), -0.5)]
    plan += [("tail", (0, 0), 0.5), ("tail", (0, 1), 0.5)]
    out = []
    for i, (loaded, (iw, it), x) in enumerate(plan):
        kappa, mach = _COMBOS[(7 * i + 3) % 15]
        eps, lam = EPS_OVER_LAM[(i + 1) % 3], LAMS[(i + 2) % 6]
        wing, tail = (0.5 + iw, 0.0), (0.5 + it, -1.0)
        (qy, qz), (ry, rz) = (wing, tail) if loaded == "wing" else (tail, wing)
        label = f"below-{loaded}-loaded-w{iw}-t{it}-X{x}-k{kappa}-M{mach}"
        case = _case(
            "tail_below", label, (x, ry, rz), Z_HAT, (0.0, qy, qz), Y_HAT, lam, eps, kappa, mach
        )
        out.append(case)
    return out


def _dihedral() -> list[dict]:
    """Starboard and port halves at 10 and 30 deg dihedral meeting at y = z = 0.

    Starboard strip j: centre (j + 1/2)(0, cos G, sin G), ``e_s = (0, cos G, sin G)``;
    port strip j: centre (j + 1/2)(0, -cos G, sin G), ``e_s = (0, cos G, -sin G)`` (so that
    ``n_s = x_hat x e_s`` points up on both halves).
    """
    out = []
    i = 0
    for degrees in (10.0, 30.0):
        c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))

        def strip(side, j, c=c, s=s):
            if side == "S":
                return (0.0, (j + 0.5) * c, (j + 0.5) * s), (0.0, c, s), (0.0, -s, c)
            return (0.0, -(j + 0.5) * c, (j + 0.5) * s), (0.0, c, -s), (0.0, s, c)

        plan = [(("S", 0), ("P", 0)), (("S", 0), ("P", 1)), (("S", 1), ("P", 0))]
        for load, recv in plan:
            for x in (None, 2.5):
                kappa, mach = _COMBOS[(7 * i + 5) % 15]
                eps, lam = EPS_OVER_LAM[i % 3], LAMS[(i + 4) % 6]
                x = eps / 2 if x is None else x
                q, e_s, _ = strip(*load)
                r, _, n_r = strip(*recv)
                label = f"dihedral{degrees:g}-{load[0]}{load[1]}-to-{recv[0]}{recv[1]}"
                label += f"-X{x}-k{kappa}-M{mach}"
                case = _case("dihedral", label, (x, *r[1:]), n_r, q, e_s, lam, eps, kappa, mach)
                out += [case, mirror(case)]
                i += 1
        for n, x, kappa, mach in ((1, 0.7, 0.3, 0.5), (2, -0.5, 1.5, 0.8)):
            q, e_s, _ = strip("S", 0)
            r, _, n_r = strip("S", n)
            label = f"dihedral{degrees:g}-inplane-n{n}-X{x}-k{kappa}-M{mach}"
            out.append(_case("dihedral", label, (x, *r[1:]), n_r, q, e_s, 1.0, 1.0, kappa, mach))
    return out


def _biplane() -> list[dict]:
    """Two parallel planes, z = 0 and z = g, g = 0.05, 0.2, 1, 5 chords of 2 strip widths."""
    plan = [("up", 0, 0.5), ("up", 0, 3.0), ("up", 1, 0.5), ("down", 0, -1.5), ("down", 2, 0.5)]
    plan += [("down", 0, 0.5)]
    out = []
    i = 0
    for gap in (0.1, 0.4, 2.0, 10.0):
        for direction, dy, x in plan:
            kappa, mach = _COMBOS[(7 * i + 2) % 15]
            eps, lam = EPS_OVER_LAM[(i + 2) % 3], LAMS[(i + 1) % 6]
            qz, rz = (0.0, gap) if direction == "up" else (gap, 0.0)
            label = f"biplane-g{gap}-{direction}-dy{dy}-X{x}-k{kappa}-M{mach}"
            case = _case(
                "biplane",
                label,
                (x, 0.5 + dy, rz),
                Z_HAT,
                (0.0, 0.5, qz),
                Y_HAT,
                lam,
                eps,
                kappa,
                mach,
            )
            out.append(case)
            i += 1
    return out


def _near_coplanar() -> list[dict]:
    """A tail 1e-3 and 1e-2 strip widths above the wing plane; same strip and others."""
    plan = [("up", 0, 0.5, 0.3, 0.5), ("up", 0, 2.0, 2.0, 0.85), ("up", 1, 0.5, 0.0, 0.0)]
    plan += [("up", -2, -1.0, 1.0, 0.5), ("down", 0, 0.5, 0.05, 0.85), ("down", 0, 0.5, 0.0, 0.5)]
    out = []
    for height in (1e-3, 1e-2):
        for direction, dy, x, kappa, mach in plan:
            qz, rz = (0.0, height) if direction == "up" else (height, 0.0)
            label = f"near-h{height}-{direction}-dy{dy}-X{x}-k{kappa}-M{mach}"
            case = _case(
                "near_coplanar",
                label,
                (x, 0.5 + dy, rz),
                Z_HAT,
                (0.0, 0.5, qz),
                Y_HAT,
                1.0,
                1.0,
                kappa,
                mach,
            )
            out.append(case)
    return out


def _far() -> list[dict]:
    """Large separations: kappa times the distance up to about 40."""
    c, s = math.cos(math.radians(30.0)), math.sin(math.radians(30.0))
    plan = [
        ("far-downstream", (20.0, 1.0, 0.5), Z_HAT, (0.0, 0.0, 0.0), Y_HAT, 2.0, 0.85),
        ("far-upstream", (-20.0, 1.0, 0.5), Z_HAT, (0.0, 0.0, 0.0), Y_HAT, 2.0, 0.85),
        ("far-biplane", (10.0, 0.5, 10.0), Z_HAT, (0.0, 0.5, 0.0), Y_HAT, 2.0, 0.5),
        ("far-lateral", (15.0, 5.0, 3.0), Z_HAT, (0.0, 0.0, 0.0), Y_HAT, 2.0, 0.0),
        ("far-fin", (-12.0, 0.0, 1.5), MINUS_Y, (0.0, 6.5, 2.0), Y_HAT, 2.0, 0.5),
        (
            "far-dihedral",
            (20.0, -0.5 * c, 0.5 * s),
            (0.0, s, c),
            (0.0, 0.5 * c, 0.5 * s),
            (0.0, c, s),
            1.0,
            0.85,
        ),
        ("far-below", (30.0, 2.5, -1.0), Z_HAT, (0.0, 0.5, 0.0), Y_HAT, 1.0, 0.5),
        ("far-tail-fin", (8.0, 0.0, 0.5), MINUS_Y, (0.0, 8.5, 2.0), Y_HAT, 2.0, 0.85),
    ]
    out = []
    for i, (name, r, n_r, q, e_s, kappa, mach) in enumerate(plan):
        lam = (1.0, 2.5, 1.0, 0.1)[i % 4]
        label = f"{name}-k{kappa}-M{mach}"
        out.append(_case("far", label, r, n_r, q, e_s, lam, EPS_OVER_LAM[i % 3], kappa, mach))
    return out


def build_cases() -> list[dict]:
    """All cases of the data file, in order (inputs only)."""
    return (
        _planar() + _t_tail() + _tail_below() + _dihedral() + _biplane() + _near_coplanar() + _far()
    )


# ---------------------------------------------------------------------------
# driver

_INPUTS = ("r", "n_r", "q", "e_s", "lam", "eps", "omega_over_u", "mach")


def evaluate(case: dict, rule: Rule = STORED):
    """:func:`normalwash` of a case (a dict with the JSON's input keys)."""
    return normalwash(*(case[k] for k in _INPUTS), rule=rule)


def _job(case: dict) -> dict:
    """Both rules (and Biot-Savart when steady) for one case."""
    start = time.perf_counter()
    check = evaluate(case, CHECK)
    value = evaluate(case, STORED)
    out = dict(case)
    out["A"] = [float(value.real), float(value.imag)]
    with mp.workdps(STORED.dps):
        out["relerr_est"] = float(abs(check - value) / abs(value))
        if case["omega_over_u"] == 0:
            steady = horseshoe(*(case[k] for k in _INPUTS if k != "omega_over_u"))
            out["biot_savart_relerr"] = float(abs(value - steady) / abs(steady))
    out["seconds"] = round(time.perf_counter() - start, 1)
    return out


def _cost(case: dict) -> float:
    """Rough cost for scheduling: near the wake sheet is slowest."""
    return 10.0 if case["group"] == "near_coplanar" else 1.0 + case["omega_over_u"] * case["lam"]


def _check(results: list[dict]) -> None:
    """Assert the accuracy estimates, the Biot-Savart checks and the mirror pairs."""
    bad = [(c["label"], c["relerr_est"]) for c in results if not c["relerr_est"] < MAX_RELERR]
    assert not bad, bad
    bad = [c["label"] for c in results if c.get("biot_savart_relerr", 0.0) >= MAX_RELERR]
    assert not bad, bad
    by_label = {c["label"]: c for c in results}
    for label, case in by_label.items():
        if label.endswith("-mirror"):
            a, b = (complex(*x["A"]) for x in (case, by_label[label.removesuffix("-mirror")]))
            assert abs(a - b) <= MAX_RELERR * abs(b), (label, a, b)


def _write(results: list[dict], seconds: float) -> None:
    """Write the JSON next to its final name, then rename it (atomic)."""
    payload = {
        "description": (
            "Normalwash coefficients A = (v . n_r) / U per unit dCp of a box whose lift "
            "dCp q eps lam acts along n_s = x_hat x e_s, spread uniformly along q + t e_s, "
            "|t| <= lam / 2; linearized subsonic flow along +x, time factor exp(+i omega t). "
            "In the plane A = (eps / 2 lam) F(X, n, kappa, M) (docs/theory.md section 7)."
        ),
        "generator": "tests/_precompute/nonplanar_mpmath.py (mpmath; pressure of an "
        "oscillating point force integrated along the streamline, then along the segment)",
        "date": datetime.date.today().isoformat(),
        "runtime_seconds": round(seconds),
        "processes": 2,
        "stored_rule": asdict(STORED),
        "check_rule": asdict(CHECK),
        "relerr_est": "|A(check rule) - A(stored rule)| / |A(stored rule)|",
        "cases": results,
    }
    OUTFILE.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=OUTFILE.parent, prefix=".nonplanar-", suffix=".json")
    try:
        os.chmod(tmp, 0o644)  # mkstemp's 0600 would survive the rename
        with os.fdopen(fd, "w") as handle:
            json.dump(payload, handle, indent=1)
            handle.write("\n")
        os.replace(tmp, OUTFILE)
    except BaseException:
        os.unlink(tmp)
        raise


def main(argv: Sequence[str] = ()) -> None:
    """Compute every case with both rules, check them, write the JSON, print a summary.

    ``--every N`` keeps every N-th case only (a quick partial file).
    """
    cases = build_cases()
    if argv[:1] == ["--every"]:
        cases = cases[:: int(argv[1])]
    start = time.perf_counter()
    order = sorted(range(len(cases)), key=lambda i: -_cost(cases[i]))
    results: list[dict | None] = [None] * len(cases)
    with ProcessPoolExecutor(max_workers=min(2, os.cpu_count() or 1)) as pool:
        done = pool.map(_job, [cases[i] for i in order])
        for i, out in zip(order, done, strict=True):
            results[i] = out
            a = complex(*out["A"])
            print(
                f"{out['label']:58} {a.real:+.15e} {a.imag:+.15e}j relerr_est "
                f"{out['relerr_est']:.1e} {out['seconds']:6.1f} s",
                flush=True,
            )
    _check(results)
    seconds = time.perf_counter() - start
    _write(results, seconds)
    worst = max(c["relerr_est"] for c in results)
    print(f"{len(results)} cases, worst relerr_est {worst:.1e}; wrote {OUTFILE} in {seconds:.0f} s")


if __name__ == "__main__":
    main(sys.argv[1:])

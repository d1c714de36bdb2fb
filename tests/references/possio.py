"""Independent reference for the oscillating airfoil in 2-D subsonic flow (Possio's problem).

Lift and mid-chord moment of a rigid airfoil heaving or pitching in compressible subsonic
flow, for the tests of the box method only.  Nothing here imports ``houbolt_tables`` or
``tablegen``, and neither the kernel nor the discretization resembles theirs: the integral
equation is solved by a Galerkin method in Fourier space, where Possio's kernel is an
algebraic function, with Chebyshev (Glauert) pressure modes whose transforms are Bessel
functions.

Conventions
-----------
Chord ``c = 1`` (half-chord ``b = 1/2``), leading edge at ``x = 0``, flow in ``+x``, time
factor ``exp(+i omega t)``, reduced frequency ``k = omega b / U``, ``beta = sqrt(1 - M^2)``.
Deflection ``Z(x)`` positive up; downwash ``w / U = dZ/dx + i (2 k / c) Z``.  Lifting
pressure coefficient ``dCp`` positive up, ``CL = Int_0^1 dCp dx``, mid-chord moment nose up
``CM = Int_0^1 dCp (1/2 - x) dx``.  Heave: ``Z = b`` (``h / b = 1``); pitch about
mid-chord: ``Z = -(x - 1/2)`` (``alpha = 1`` nose up).

Formulation
-----------
Internally lengths are in half-chords, ``u = 2 x - 1`` in ``[-1, 1]``, so that the
frequency is ``k`` itself.  ``w / U (u) = (1/2) Int G(u - v) dCp(v) dv``, and the
transform ``Ghat(alpha) = Int G(U) exp(-i alpha U) dU`` follows from a single Fourier mode
``exp(i (omega t + alpha x) - gamma |z|)`` of the convected wave equation (``p = -rho (d/dt
+ U d/dx) phi``, ``w = d phi / dz``, ``phi`` odd in ``z``)::

    Ghat(alpha) = i gamma / (2 (alpha + k)),   gamma^2 = alpha^2 - M^2 (alpha + k)^2
                = beta^2 (alpha - alpha_1)(alpha - alpha_2),
    alpha_{1,2} = c0 +- h,  c0 = M^2 k / beta^2,  h = M k / beta^2.

Causality (``omega`` given a small negative imaginary part) puts ``alpha_1`` just below the
real axis, ``alpha_2`` and the wake pole ``-k`` just above it, so ``gamma > 0`` on the real
axis outside ``[alpha_2, alpha_1]`` and ``gamma = +i |gamma|`` inside.  As ``|alpha| ->
inf``, ``Ghat -> Ghat_s = (i/2) beta sgn(alpha)``, the transform of the Prandtl-Glauert
steady kernel ``-beta / (2 pi U)``; the next term, ``-(i/2) k / (beta |alpha|)``, is the
logarithmic singularity.  At ``M = 0`` the residue of the pole is the wake term
``-(kappa/2) exp(-i kappa X) [X > 0]`` of the brief's closed form, which fixes the signs.

Pressure modes (``v = -cos(theta)``, ``theta = 0`` at the leading edge), all zero at the
trailing edge (Kutta condition), and their transforms ``Phat = Int dCp exp(-i alpha v) dv``::

    P_0 = cot(theta/2),   Phat_0 = pi (J_0(alpha) + i J_1(alpha)),
    P_n = sin(n theta),   Phat_n = pi n i^(n-1) J_n(alpha) / alpha      (n = 1..N).

The boundary condition is imposed in the Galerkin sense with the test weights
``sin(theta) sin(m theta)`` (``m = 1..N+1``), i.e. ``Int_0^pi (w/U) sin(theta) sin(m theta)
d theta``, of transform ``That_m = pi m (-i)^(m-1) J_m(alpha) / alpha``.  These test
functions vanish at both edges; that matters: with the weights ``cos(m theta) d theta``
(unbounded at the edges) Parseval's relation fails for the leading-edge mode, whose
downwash is singular just outside the chord, and gives a steady lift off by a factor 2.
With them every Galerkin integral converges absolutely::

    A_mn = (1 / 4 pi) Int_{-inf}^{inf} Ghat(alpha) Phat_n(alpha) That_m(alpha) d alpha.

How the integrals are done
--------------------------
* Steady part ``Ghat_s``: exactly, from the x-space Glauert integrals (downwash
  ``-beta/4`` for ``P_0`` and ``(beta/4) cos(n theta)`` for ``P_n``), which gives
  ``A_s[m=1, 0] = -beta pi / 8`` and ``A_s[m, n] = (beta pi / 16)(delta_{n,m-1} -
  delta_{n,m+1})``.  :func:`steady_matrix_fourier` recomputes it by quadrature as a check
  of the Parseval argument above.
* Near field ``|alpha| < alpha_c`` (``alpha_c = max(alpha_1, k) + 3``): the full
  ``Ghat``, on a contour that passes below the pole and ``alpha_2`` and above
  ``alpha_1``.  For ``M > 0`` the substitution ``alpha = c0 + h cosh(tau)`` makes
  ``gamma = beta h sinh(tau)`` entire; the real axis becomes the path ``i pi - T_L -> i pi
  -> 0 -> T_R`` in the ``tau`` plane, replaced by the straight segment from ``i pi - T_L``
  to ``T_R``, which passes below the pole ``tau = i pi - arccosh(1/M)`` (as causality
  requires) at a distance of order 1.  Composite Gauss-Legendre, exponentially
  convergent.  For ``M = 0`` (``gamma = |alpha|``, not analytic at 0) the half lines are
  done separately, the left one on a polygon below the pole, graded towards 0.
  ``Ghat_s`` is subtracted on the real axis of ``[-alpha_c, alpha_c]``.
* Far field ``alpha_c <= |alpha| <= alpha_max``: ``Ghat - Ghat_s`` in a form free of
  cancellation, ``(i/2)(-k (2 alpha + k)) / ((alpha + k)(gamma + beta |alpha + k|))``,
  composite Gauss-Legendre on the real axis (Bessel functions by forward recurrence where
  ``alpha`` exceeds the order).  Beyond ``alpha_max`` the integrand is ``O(alpha^-4)``
  after the leading non-oscillatory ``alpha^-3`` terms of ``+alpha`` and ``-alpha``
  cancel; the truncation error is ``O(N^3 / alpha_max^3)``: a few 1e-9 relative for
  ``N = 32``, ``alpha_max = 8000``, and 1e-10 for the defaults ``N = 24``,
  ``alpha_max = 16000`` (checked by doubling ``alpha_max``).

Accuracy and cost
-----------------
At ``M = 0`` the method reproduces Theodorsen's closed form to 1e-10 relative or better
(k = 0.003 to 2) with 2 modes or more: the exact pressure has only three.  For
``M <= 0.8``, ``k <= 1`` the loads converge geometrically in the number of modes (the
hardest case, M = 0.8, k = 1, changes by 1e-4 from N = 8 to 12 and by 1e-7 from 12 to 16)
to a floor of about 1e-10 set by the ``alpha_max`` truncation.  The Galerkin pressure
satisfies the integral equation pointwise, with the brief's x-space kernel, to 1e-9 (see
``tests/_precompute/possio_lift.py``).  One Galerkin matrix with the defaults takes about
1 s.

The module also evaluates the kernel itself in the brief's normalization (chord units,
``kappa = omega / U``): by inverting ``Ghat`` (:func:`kernel_fourier`, tails rotated into
the complex plane), and directly from the brief's Hankel-function form
(:func:`kernel_hankel`) and M = 0 closed form (:func:`kernel_incompressible`), for the
tests to compare.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import integrate, special

__all__ = [
    "MOTIONS",
    "Loads",
    "galerkin_matrix",
    "kernel_fourier",
    "kernel_hankel",
    "kernel_incompressible",
    "kernel_transform",
    "possio_loads",
    "possio_loads_by_modes",
    "pressure_distribution",
    "steady_loads",
    "steady_matrix",
    "steady_matrix_fourier",
    "theodorsen_function",
    "theodorsen_loads",
]

MOTIONS = ("heave", "pitch")

N_MODES = 24  # default number of pressure modes beyond the leading-edge one
ALPHA_MAX = 16000.0  # default truncation of the Fourier integrals
NQ = 16  # Gauss-Legendre nodes per panel
NEAR_PANEL = 0.5  # panel length of the near-field contours (tau or alpha units)
FAR_PANEL = np.pi  # panel length on the real far-field axis (integrand period is pi)
ALPHA_MARGIN = 3.0  # alpha_c = max(alpha_1, k) + ALPHA_MARGIN


@dataclass(frozen=True)
class Loads:
    """Complex lift and mid-chord moment coefficients of one motion.

    Attributes
    ----------
    cl, cm : complex
        ``CL`` (lift / (q c)) and ``CM`` (nose-up moment about mid-chord / (q c^2)).
    coeffs : ndarray of complex
        Pressure mode amplitudes ``a_0`` (``cot(theta/2)``) and ``a_n`` (``sin(n theta)``).
    """

    cl: complex
    cm: complex
    coeffs: NDArray[np.complex128]


# ---------------------------------------------------------------------------
# closed forms


def theodorsen_function(k: ArrayLike) -> NDArray[np.complex128]:
    """Theodorsen's function ``C(k) = H1(k) / (H1(k) + i H0(k))``, Hankel functions of the
    second kind (time factor ``exp(+i omega t)``, so ``Im C < 0``).

    Parameters
    ----------
    k : array_like
        Reduced frequency ``omega b / U > 0``.

    Returns
    -------
    ndarray of complex
        ``C(k)``.
    """
    k = np.asarray(k, dtype=float)
    h1 = special.hankel2(1, k)
    return h1 / (h1 + 1j * special.hankel2(0, k))


def theodorsen_loads(k: float) -> dict[str, tuple[complex, complex]]:
    """Incompressible ``(CL, CM)`` of the two motions from Theodorsen's closed form.

    With ``Z`` up, heave ``h = b`` and pitch ``alpha = 1`` about mid-chord (``a = 0``),
    Theodorsen's lift and moment (his ``h`` is positive down) give, ``C = C(k)``::

        heave: CL = pi k^2 - 2 pi i k C,             CM = -(i pi / 2) k C
        pitch: CL = i pi k + 2 pi C (1 + i k / 2),   CM = -i pi k / 4 + pi k^2 / 16
                                                          + (pi / 2) C (1 + i k / 2)

    The circulatory lift acts at the quarter chord, the apparent-mass lift of heave at
    mid-chord.

    Parameters
    ----------
    k : float
        Reduced frequency.

    Returns
    -------
    dict
        ``{"heave": (CL, CM), "pitch": (CL, CM)}``.
    """
    c = complex(theodorsen_function(k))
    pi = np.pi
    return {
        "heave": (pi * k**2 - 2j * pi * k * c, -0.5j * pi * k * c),
        "pitch": (
            1j * pi * k + 2 * pi * c * (1 + 0.5j * k),
            -0.25j * pi * k + pi * k**2 / 16 + 0.5 * pi * c * (1 + 0.5j * k),
        ),
    }


def steady_loads(mach: float) -> dict[str, tuple[float, float]]:
    """The ``k -> 0`` limits (Prandtl-Glauert): pitch ``CL = 2 pi / beta``,
    ``CM = pi / (2 beta)`` (lift at the quarter chord); heave gives no steady load.

    Parameters
    ----------
    mach : float
        Mach number, ``0 <= M < 1``.

    Returns
    -------
    dict
        ``{"heave": (0, 0), "pitch": (CL, CM)}``.
    """
    beta = np.sqrt(1.0 - mach * mach)
    return {"heave": (0.0, 0.0), "pitch": (2 * np.pi / beta, np.pi / (2 * beta))}


def kernel_incompressible(x: ArrayLike, kappa: float) -> NDArray[np.complex128]:
    """The brief's M = 0 kernel ``F2D(X)`` (chord units, ``kappa = omega / U``)::

        -1/(2 pi X) - (i kappa / 2 pi) e^{-i kappa X} E1(-i kappa X)
                    - (kappa / 2) e^{-i kappa X} [X > 0].

    Parameters
    ----------
    x : array_like
        ``X = x - xi`` (nonzero).
    kappa : float
        ``omega / U`` in the length unit of ``X`` (``> 0``).

    Returns
    -------
    ndarray of complex
        ``F2D(X)``.
    """
    x = np.asarray(x, dtype=float)
    ph = np.exp(-1j * kappa * x)
    return (
        -1 / (2 * np.pi * x)
        - 1j * kappa / (2 * np.pi) * ph * special.exp1(-1j * kappa * x)
        - kappa / 2 * ph * (x > 0)
    )


# ---------------------------------------------------------------------------
# the kernel transform


def _branch_points(k: float, mach: float) -> tuple[float, float, float]:
    """``(beta, c0, h)``: ``alpha_{1,2} = c0 +- h`` are the branch points of ``gamma``."""
    beta = np.sqrt(1.0 - mach * mach)
    return beta, mach * mach * k / beta**2, mach * k / beta**2


def _gamma(alpha: NDArray, k: float, mach: float) -> NDArray[np.complex128]:
    """``gamma(alpha)`` for complex ``alpha``, cut from ``alpha_1`` straight down and from
    ``alpha_2`` straight up (so that contours rotated from the real axis into either half
    plane outside ``[alpha_2, alpha_1]`` meet no cut)."""
    beta, c0, h = _branch_points(k, mach)
    z1 = np.asarray(alpha, dtype=complex) - (c0 + h)
    z2 = np.asarray(alpha, dtype=complex) - (c0 - h)
    s1 = np.sqrt(-1j * z1) * np.exp(0.25j * np.pi)  # arg z1 in (-pi/2, 3pi/2)
    s2 = np.sqrt(1j * z2) * np.exp(-0.25j * np.pi)  # arg z2 in (-3pi/2, pi/2)
    return beta * s1 * s2


def kernel_transform(alpha: ArrayLike, k: float, mach: float) -> NDArray[np.complex128]:
    """``Ghat(alpha) = i gamma / (2 (alpha + k))`` (half-chord units, frequency ``k``).

    Parameters
    ----------
    alpha : array_like
        Wavenumber, real or complex; on the real axis the causal values (the pole and
        branch points lie off the axis by an infinitesimal amount).
    k : float
        Reduced frequency.
    mach : float
        Mach number.

    Returns
    -------
    ndarray of complex
        ``Ghat``.
    """
    alpha = np.asarray(alpha, dtype=complex)
    return 0.5j * _gamma(alpha, k, mach) / (alpha + k)


def _transform_remainder(alpha: NDArray, k: float, mach: float) -> NDArray[np.complex128]:
    """``Ghat - Ghat_s`` for ``|Re alpha| >= alpha_c`` without cancellation.

    ``gamma^2 - beta^2 (alpha + k)^2 = -k (2 alpha + k)``, and ``Ghat_s = +-(i/2) beta``
    on the right and left, continued analytically off the real axis.
    """
    alpha = np.asarray(alpha, dtype=complex)
    beta = np.sqrt(1.0 - mach * mach)
    side = np.where(alpha.real > 0, 1.0, -1.0)
    den = (alpha + k) * (_gamma(alpha, k, mach) + side * beta * (alpha + k))
    return 0.5j * (-k * (2 * alpha + k)) / den


def _alpha_c(k: float, mach: float) -> float:
    """Edge of the near field, clear of the pole and both branch points."""
    _, c0, h = _branch_points(k, mach)
    return max(c0 + h, k) + ALPHA_MARGIN


# ---------------------------------------------------------------------------
# quadrature


def _gauss(nq: int) -> tuple[NDArray, NDArray]:
    return np.polynomial.legendre.leggauss(nq)


def _segment(a: complex, b: complex, npan: int, nq: int) -> tuple[NDArray, NDArray]:
    """Composite Gauss-Legendre nodes and (complex) weights on the segment ``a -> b``."""
    x, w = _gauss(nq)
    edges = np.linspace(0.0, 1.0, npan + 1)
    mid = 0.5 * (edges[1:] + edges[:-1])[:, None]
    half = 0.5 * (edges[1:] - edges[:-1])[:, None]
    s = (mid + half * x).ravel()
    ws = (half * w).ravel()
    return a + (b - a) * s, (b - a) * ws


def _graded_segment(
    a: complex, b: complex, scale: float, panel: float, nq: int
) -> tuple[NDArray, NDArray]:
    """Gauss-Legendre on ``a -> b`` for an integrand that varies on the length ``scale``
    near ``a``: panels doubling from ``scale / 8`` at ``a`` up to ``panel``, then
    uniform."""
    length = abs(b - a)
    edges = [0.0]
    step = scale / 8
    while edges[-1] + step < length and step < panel:
        edges.append(edges[-1] + step)
        step *= 2
    rest = length - edges[-1]
    edges.extend(
        edges[-1] + rest * np.arange(1, int(np.ceil(rest / panel)) + 1) / np.ceil(rest / panel)
    )
    edges = np.array(edges) / length
    x, w = _gauss(nq)
    mid = 0.5 * (edges[1:] + edges[:-1])[:, None]
    half = 0.5 * (edges[1:] - edges[:-1])[:, None]
    s = (mid + half * x).ravel()
    return a + (b - a) * s, (b - a) * (half * w).ravel()


def _near_contour(k: float, mach: float, nq: int, panel: float) -> tuple[NDArray, NDArray, NDArray]:
    """Nodes ``alpha``, weights ``d alpha`` and ``Ghat(alpha)`` on the near-field contour
    from ``-alpha_c`` to ``alpha_c`` (below the pole and ``alpha_2``, above ``alpha_1``)."""
    beta, c0, h = _branch_points(k, mach)
    ac = _alpha_c(k, mach)
    if mach > 0:
        t_left = np.arccosh((ac + c0) / h)
        t_right = np.arccosh((ac - c0) / h)
        ta, tb = 1j * np.pi - t_left, complex(t_right)
        tau, wt = _segment(ta, tb, int(np.ceil(abs(tb - ta) / panel)), nq)
        alpha = c0 + h * np.cosh(tau)
        weight = wt * h * np.sinh(tau)
        gamma = beta * h * np.sinh(tau)  # entire in tau: no branch to choose
        return alpha, weight, 0.5j * gamma / (alpha + k)
    # M = 0: gamma = alpha on the right, -alpha (continued below the pole) on the left,
    # where the polygon -alpha_c -> corner -> 0 is built backwards (hence the signs)
    ar, wr = _graded_segment(0.0, ac, k, panel, nq)  # the pole is k from 0
    corner = -0.5 * ac * (1 + 1j)
    a1, w1 = _graded_segment(0.0, corner, k, panel, nq)
    a2, w2 = _segment(corner, -ac, int(np.ceil(abs(corner + ac) / panel)), nq)
    alpha = np.concatenate([ar + 0j, a1, a2])
    weight = np.concatenate([wr + 0j, -w1, -w2])
    gamma = np.concatenate([ar + 0j, -a1, -a2])
    return alpha, weight, 0.5j * gamma / (alpha + k)


def _bessel_table(alpha: NDArray, order_max: int) -> NDArray:
    """``J_0 .. J_order_max`` at ``alpha``; forward recurrence where it is stable
    (real ``alpha`` beyond the order), scipy's ``jv`` elsewhere."""
    alpha = np.asarray(alpha)
    orders = np.arange(order_max + 1)
    out = np.empty((order_max + 1, alpha.size), dtype=alpha.dtype)
    fast = (alpha.imag == 0) & (np.abs(alpha.real) > order_max + 10)
    if np.any(~fast):
        out[:, ~fast] = special.jv(orders[:, None], alpha[None, ~fast])
    if np.any(fast):
        x = alpha[fast].real
        rows = np.empty((order_max + 1, x.size))
        rows[0] = special.j0(x)
        rows[1] = special.j1(x)
        for n in range(1, order_max):
            rows[n + 1] = (2 * n / x) * rows[n] - rows[n - 1]
        out[:, fast] = rows
    return out


def _mode_transforms(alpha: NDArray, n_modes: int) -> tuple[NDArray, NDArray]:
    """``Phat_n`` (``n = 0..N``) and ``That_m`` (``m = 1..N+1``) at ``alpha``, rows by
    mode."""
    jt = _bessel_table(np.asarray(alpha, dtype=complex), n_modes + 1)
    n = np.arange(1, n_modes + 1)[:, None]
    m = np.arange(1, n_modes + 2)[:, None]
    phat = np.empty((n_modes + 1, jt.shape[1]), dtype=complex)
    phat[0] = np.pi * (jt[0] + 1j * jt[1])
    phat[1:] = np.pi * n * (1j) ** (n - 1) * jt[1 : n_modes + 1] / alpha
    that = np.pi * m * (-1j) ** (m - 1) * jt[1 : n_modes + 2] / alpha
    return phat, that


def _assemble(alpha: NDArray, weight: NDArray, n_modes: int) -> NDArray[np.complex128]:
    """``Sum_j weight_j Phat_n(alpha_j) That_m(alpha_j)`` as an ``(N+1) x (N+1)`` matrix
    (row ``m - 1``, column ``n``); ``weight`` includes the kernel."""
    phat, that = _mode_transforms(alpha, n_modes)
    return (that * weight) @ phat.T


# ---------------------------------------------------------------------------
# Galerkin system


def steady_matrix(n_modes: int, mach: float = 0.0) -> NDArray[np.float64]:
    """The steady (Prandtl-Glauert) part of the Galerkin matrix, exactly.

    Parameters
    ----------
    n_modes : int
        ``N``; unknowns ``a_0..a_N``, test weights ``m = 1..N+1``.
    mach : float
        Mach number (the steady kernel is ``beta`` times the incompressible one).

    Returns
    -------
    ndarray
        ``(N+1, N+1)``, row ``m - 1``, column ``n``.
    """
    beta = np.sqrt(1.0 - mach * mach)
    a = np.zeros((n_modes + 1, n_modes + 1))
    a[0, 0] = -beta * np.pi / 8
    for n in range(1, n_modes + 1):
        if n + 1 <= n_modes + 1:  # test m = n + 1
            a[n, n] += beta * np.pi / 16
        if n >= 2:  # test m = n - 1
            a[n - 2, n] -= beta * np.pi / 16
    return a


def steady_matrix_fourier(
    n_modes: int, mach: float = 0.0, alpha_max: float = 4000.0
) -> NDArray[np.complex128]:
    """The steady Galerkin matrix by Fourier quadrature, ``(1/4 pi) Int Ghat_s Phat That``
    over ``|alpha| <= alpha_max`` (converges like ``1 / alpha_max``), to check
    :func:`steady_matrix` and the choice of test functions.

    Parameters
    ----------
    n_modes : int
        ``N``.
    mach : float
        Mach number.
    alpha_max : float
        Truncation.

    Returns
    -------
    ndarray of complex
        ``(N+1, N+1)``.
    """
    beta = np.sqrt(1.0 - mach * mach)
    npan = int(np.ceil(alpha_max / FAR_PANEL))
    a, w = _segment(0.0, alpha_max, npan, NQ)
    alpha = np.concatenate([-a, a])
    weight = 0.5j * beta * np.concatenate([-w, w])
    return _assemble(alpha.astype(complex), weight.astype(complex), n_modes) / (4 * np.pi)


def galerkin_matrix(
    k: float,
    mach: float,
    n_modes: int = N_MODES,
    *,
    alpha_max: float = ALPHA_MAX,
    nq: int = NQ,
    near_panel: float = NEAR_PANEL,
    far_panel: float = FAR_PANEL,
) -> NDArray[np.complex128]:
    """The Galerkin matrix ``A_mn`` of Possio's equation.

    Parameters
    ----------
    k : float
        Reduced frequency ``omega b / U > 0``.
    mach : float
        Mach number, ``0 <= M < 1``.
    n_modes : int
        ``N``: unknowns ``a_0..a_N``, test weights ``m = 1..N+1``.  The matrix for fewer
        modes is the leading block of this one.
    alpha_max : float
        Truncation of the Fourier integrals.
    nq : int
        Gauss-Legendre nodes per panel.
    near_panel, far_panel : float
        Panel lengths on the near-field contour and on the real far-field axis.

    Returns
    -------
    ndarray of complex
        ``(N+1, N+1)``, row ``m - 1``, column ``n``.
    """
    if not (k > 0 and 0 <= mach < 1):
        raise ValueError(f"need k > 0 and 0 <= M < 1, got k={k}, M={mach}")
    beta = np.sqrt(1.0 - mach * mach)
    ac = _alpha_c(k, mach)
    alpha, weight, ghat = _near_contour(k, mach, nq, near_panel)
    near = _assemble(alpha, weight * ghat, n_modes)
    # Ghat_s on [-alpha_c, alpha_c], counted in steady_matrix, taken out again
    npan = int(np.ceil(ac / near_panel))
    a, w = _segment(0.0, ac, npan, nq)
    sub = _assemble(
        np.concatenate([-a, a]) + 0j, 0.5j * beta * np.concatenate([-w, w]) + 0j, n_modes
    )
    a, w = _segment(ac, alpha_max, int(np.ceil((alpha_max - ac) / far_panel)), nq)
    alpha = np.concatenate([-a, a]) + 0j
    far = _assemble(alpha, np.concatenate([w, w]) * _transform_remainder(alpha, k, mach), n_modes)
    return steady_matrix(n_modes, mach) + (near - sub + far) / (4 * np.pi)


def _rhs(k: float, n_modes: int) -> dict[str, NDArray[np.complex128]]:
    """``b_m = Int_0^pi (w/U) sin(theta) sin(m theta) d theta`` of the two motions.

    Heave ``Z = 1/2``: ``w/U = i k``.  Pitch ``Z = -u/2``: ``w/U = -1 + i k cos(theta)``.
    """
    heave = np.zeros(n_modes + 1, dtype=complex)
    pitch = np.zeros(n_modes + 1, dtype=complex)
    heave[0] = 0.5j * np.pi * k
    pitch[0] = -0.5 * np.pi
    if n_modes >= 1:
        pitch[1] = 0.25j * np.pi * k
    return {"heave": heave, "pitch": pitch}


def _loads_from_coeffs(a: NDArray) -> tuple[complex, complex]:
    """``CL = (pi a_0 + pi a_1 / 2) / 2`` and ``CM = (pi a_0 / 2 + pi a_2 / 4) / 4``."""
    a = np.concatenate([a, np.zeros(2, dtype=complex)])
    return (
        complex(0.5 * (np.pi * a[0] + 0.5 * np.pi * a[1])),
        complex(0.25 * (0.5 * np.pi * a[0] + 0.25 * np.pi * a[2])),
    )


def possio_loads_by_modes(
    k: float, mach: float, n_list: list[int] | tuple[int, ...], **quad: float
) -> dict[int, dict[str, Loads]]:
    """Loads for several mode counts from one matrix (the smaller systems are its leading
    blocks).

    Parameters
    ----------
    k : float
        Reduced frequency.
    mach : float
        Mach number.
    n_list : sequence of int
        Mode counts ``N``.
    **quad
        Passed to :func:`galerkin_matrix` (``alpha_max``, ``nq``, ...).

    Returns
    -------
    dict
        ``{N: {"heave": Loads, "pitch": Loads}}``.
    """
    big = galerkin_matrix(k, mach, max(n_list), **quad)
    out = {}
    for n in n_list:
        rhs = _rhs(k, n)
        coeffs = {m: np.linalg.solve(big[: n + 1, : n + 1], rhs[m]) for m in MOTIONS}
        out[n] = {m: Loads(*_loads_from_coeffs(c), c) for m, c in coeffs.items()}
    return out


def possio_loads(k: float, mach: float, n_modes: int = N_MODES, **quad: float) -> dict[str, Loads]:
    """Lift and mid-chord moment of the heaving and the pitching airfoil.

    Parameters
    ----------
    k : float
        Reduced frequency ``omega b / U``.
    mach : float
        Mach number.
    n_modes : int
        Number of ``sin(n theta)`` modes besides ``cot(theta/2)``.
    **quad
        Passed to :func:`galerkin_matrix`.

    Returns
    -------
    dict
        ``{"heave": Loads, "pitch": Loads}``.
    """
    return possio_loads_by_modes(k, mach, [n_modes], **quad)[n_modes]


def pressure_distribution(coeffs: ArrayLike, x: ArrayLike) -> NDArray[np.complex128]:
    """``dCp(x) = a_0 cot(theta/2) + Sum a_n sin(n theta)``, ``x = (1 - cos theta) / 2``.

    Parameters
    ----------
    coeffs : array_like
        Mode amplitudes (``Loads.coeffs``).
    x : array_like
        Chordwise positions in ``(0, 1]``.

    Returns
    -------
    ndarray of complex
        ``dCp``.
    """
    coeffs = np.asarray(coeffs)
    theta = np.arccos(1 - 2 * np.asarray(x, dtype=float))
    n = np.arange(1, coeffs.size)
    out = coeffs[0] / np.tan(theta / 2)
    return out + np.sin(np.multiply.outer(theta, n)) @ coeffs[1:]


# ---------------------------------------------------------------------------
# the kernel in x space, two ways


def kernel_fourier(x: float, kappa: float, mach: float) -> complex:
    """``F2D(X)`` (chord units, ``kappa = omega / U``) by inverting ``Ghat``.

    ``G(U) = -beta / (2 pi U) + (1 / 2 pi) Int (Ghat - Ghat_s) e^{i alpha U} d alpha`` in
    half-chords, with ``|alpha| < alpha_c`` on the near-field contour and the two tails
    turned to ``Re alpha = +-alpha_c`` towards the half plane where ``e^{i alpha U}``
    decays; ``F2D(X) = 2 G(2 X)`` at ``k = kappa / 2``.

    Parameters
    ----------
    x : float
        ``X = x - xi``, nonzero (a few chords at most: the near contour leaves the real
        axis by up to ~3, and ``e^{i alpha U}`` grows there).
    kappa : float
        ``omega / U`` per chord.
    mach : float
        Mach number.

    Returns
    -------
    complex
        ``F2D(X)``.
    """
    k, u = 0.5 * kappa, 2.0 * x
    beta = np.sqrt(1.0 - mach * mach)
    ac = _alpha_c(k, mach)
    alpha, weight, ghat = _near_contour(k, mach, 2 * NQ, NEAR_PANEL / 2)
    near = np.sum(weight * ghat * np.exp(1j * alpha * u))
    # Int_{-ac}^{ac} Ghat_s e^{i alpha u}, in closed form
    sub = 0.5j * beta * ((np.exp(1j * ac * u) - 1) - (1 - np.exp(-1j * ac * u))) / (1j * u)
    sgn = 1.0 if u > 0 else -1.0  # tails turn up for u > 0, down for u < 0

    def tail(edge: float) -> complex:
        def f(t: float) -> complex:
            a = edge + 1j * sgn * t
            return complex(_transform_remainder(np.array([a]), k, mach)[0] * np.exp(1j * a * u))

        val, _ = integrate.quad(f, 0.0, np.inf, complex_func=True, epsabs=1e-14, epsrel=1e-12)
        return 1j * sgn * val

    total = near - sub + tail(ac) - tail(-ac)
    return complex(2 * (-beta / (2 * np.pi * u) + total / (2 * np.pi)))


# Y_1(z) + 2/(pi z) = (2/pi) ln(z/2) J_1(z) - (z / 2 pi) Sum_j c_j (-z^2/4)^j,
# c_j = (psi(j+1) + psi(j+2)) / (j! (j+1)!)   (Abramowitz & Stegun 9.1.11, n = 1)
_Y1_SERIES = np.array(
    [
        (special.digamma(j + 1) + special.digamma(j + 2))
        / (special.factorial(j) * special.factorial(j + 1))
        for j in range(24)
    ]
)


def _y1_regular(z: float) -> float:
    """``Y_1(z) + 2 / (pi z)`` for real ``z > 0``, by its series where it would cancel."""
    if z >= 2.0:
        return float(special.y1(z) + 2 / (np.pi * z))
    series = np.polyval(_Y1_SERIES[::-1], -0.25 * z * z)
    return float(2 / np.pi * np.log(0.5 * z) * special.j1(z) - z / (2 * np.pi) * series)


def kernel_hankel(x: float, kappa: float, mach: float) -> complex:
    """``F2D(X)`` straight from the brief's form (chord units)::

        F2D(X) = (beta^2 / 4 pi) e^{-i kappa X} FP Int_{-inf}^{X} g(s) e^{i a s} ds,
        g(s) = -(i pi mu / beta) H1^(2)(mu |s|) / |s|,  a = kappa / beta^2,
        mu = kappa M / beta^2.

    The upstream part runs along ``s = s0 + t e^{3 i pi / 4}`` (``H^(2)`` and ``e^{i a s}``
    both decay there).  For ``X > 0`` the finite part over ``[-X, X]`` is
    ``Int_0^X (f(s) + f(-s) - 4 / (beta s^2)) ds - 4 / (beta X)``, ``f = g e^{ias}``, with
    ``f(s) + f(-s) = 2 g(s) cos(a s)`` split so that nothing cancels.

    Parameters
    ----------
    x : float
        ``X``, nonzero.
    kappa : float
        ``omega / U`` (``> 0``).
    mach : float
        Mach number, ``0 < M < 1``.

    Returns
    -------
    complex
        ``F2D(X)``.
    """
    beta2 = 1.0 - mach * mach
    beta = np.sqrt(beta2)
    a, mu = kappa / beta2, kappa * mach / beta2
    rot = np.exp(0.75j * np.pi)
    opts = {"complex_func": True, "epsabs": 1e-13, "epsrel": 1e-12, "limit": 200}

    def upstream(s0: float) -> complex:
        # Int_{-inf}^{s0}, s0 < 0; |s| continues as -s
        def f(t: float) -> complex:
            s = s0 + rot * t
            return complex(-1j * np.pi * mu / beta * special.hankel2(1, -mu * s) / (-s))

        def fe(t: float) -> complex:
            return f(t) * np.exp(1j * a * (s0 + rot * t))

        # the integrand ~ 1/s^2 varies on the scale |s0| near t = 0, and on 1/(a + mu)
        # beyond: break points in geometric progression between the two
        edges = [0.0, abs(s0)]
        while edges[-1] < 1.0 / (a + mu):
            edges.append(8 * edges[-1])
        val = sum(integrate.quad(fe, lo, hi, **opts)[0] for lo, hi in itertools.pairwise(edges))
        val += integrate.quad(fe, edges[-1], np.inf, **opts)[0]
        return -rot * val

    if x < 0:
        total = upstream(x)
    else:

        def sym(s: float) -> float | complex:
            # 2 g cos(as) - 4/(beta s^2) = 2 (g - 2/(beta s^2)) cos(as)
            #                              - (8 / (beta s^2)) sin^2(as/2)
            z = mu * s
            g_reg = (-1j * np.pi * mu / beta) * special.j1(z) / s - (
                np.pi * mu / (beta * s)
            ) * _y1_regular(z)
            return complex(
                2 * g_reg * np.cos(a * s) - 8 / (beta * s * s) * np.sin(0.5 * a * s) ** 2
            )

        inner, _ = integrate.quad(sym, 0.0, x, **opts)
        total = upstream(-x) + inner - 4 / (beta * x)
    return complex(beta2 / (4 * np.pi) * np.exp(-1j * kappa * x) * total)

"""High-precision reference values of the compressible two-dimensional (Possio) kernel.

Computes ``F2D(X)`` (per unit span; conventions of ``docs/theory.md``, section 9) at a
fixed list of points with mpmath and writes them to ``tests/data/possio_kernel_mpmath.csv``. It
is an independent check of ``tablegen/airfoil/kernel.py``: it does not import it or
``houbolt_tables``, and uses mpmath's own Hankel functions, exponential integral and
quadrature throughout.

Definition
----------
With ``beta^2 = 1 - M^2``, ``a = kappa / beta^2``, ``mu = kappa M / beta^2``::

    F2D(X) = (beta^2/4pi) e^{-i kappa X} FP Int_{-inf}^{X} g(xi) e^{i a xi} dxi,
    g(xi) = -(i pi mu / beta) H1^(2)(mu |xi|) / |xi|.

Off the real axis, upstream (Re xi < 0), ``|xi|`` is continued as ``-xi``; the argument
``z = -mu xi`` then stays in the quarter plane Re z > 0, Im z <= 0, away from the Hankel
function's cut. ``H1^(2)(z)`` is mpmath's ``hankel2`` for ``|z| < Z_FAST = 64`` and
``-(2/pi) besselk(1, i z)`` (DLMF 10.27.8) beyond, where mpmath sums K_1 from its
asymptotic series; ``hankel2`` of a complex argument cancels J against Y and costs 0.1
to 3 s a call there.

Two formulations, both evaluated at every point
-----------------------------------------------
Both take the far upstream part along a ray into the upper half plane, on which
``e^{i a xi}`` and ``H1^(2)(-mu xi) ~ e^{i mu xi}`` decay exponentially (the contour
closed through the upper left quarter plane encloses no singularity), started at
``|xi| >= Z_FAST / mu`` so that the ray stays in the fast region, and the rest on the
real axis.

A (the stored value). The finite part is taken symmetrically about ``xi = 0``:
``I = Int_{-inf}^{xA} g e^{i a xi} dxi + Int_{xA}^{-|X|} g e^{i a xi} dxi`` plus, for
X > 0, ``FP Int_{-X}^{X} = Int_0^X [2 g cos(a xi) - 4/(beta xi^2)] dxi - 4/(beta X)``;
the upstream ray is ``xi = xA + s e^{3 pi i/4}`` (135 degrees), so that
``Int_{-inf}^{xA} = -e^{3 pi i/4} Int_0^inf f ds``, ``xA = min(-|X|, -Z_FAST/mu)``.

B (the check). The ``(2/beta)/xi^2`` part of ``g`` is integrated in closed form,
``(2/beta) [ -e^{i a X}/X + i a (i pi [X > 0] - E1(-i a X)) ]`` (mpmath's ``e1``), and
the rest, ``Int_{-inf}^{X} [g - (2/beta)/xi^2] e^{i a xi} dxi``, along the vertical ray
``xi = xB + i s`` (``-i Int_0^inf f ds``) from ``xB = 1.3 xA - 1`` and the real segment
``[xB, X]`` (through the log singularity at 0 when X > 0).

A and B share no contour, no subtraction and no panel; ``relerr`` in the CSV is
``|F_A - F_B| / |F_A|``. Real panels grow away from ``xi = 0`` (each at most as long as
its distance to 0) up to 1/2 (A) or 2/5 (B) of the fastest wavelength
``2 pi / (a + mu)``, with 24-node Gauss-Legendre rules; the panel that ends at 0
(log singularity) is done by tanh-sinh. Near 0 the subtractions cancel many digits; the
working precision is raised there by twice the number of digits lost. The rays use
tanh-sinh, cut at powers of 2 of their decay length.

The script also asserts ``relerr < 1e-24`` at every point (measured: 1e-31 to 6e-29,
the larger ones upstream where ``|F2D|`` is small beside the pieces it is made of) and
the three reference values of the design notes (``NOTES``) to 2e-10 per component: they are printed
to 10 decimals, but their last digit is off by up to 1.4e-10.

Runtime: 10 to 18 minutes on the 2-core development machine (1077 s measured while
other jobs ran; 2 worker processes, 35 points at mp.dps = 30, both formulations; 1 to
160 s a point, the longest at small M, where the rays start far upstream,
``|xi| >= Z_FAST / mu``).

Run ``python tests/_precompute/possio_kernel_mpmath.py`` from the repository root; it
overwrites ``tests/data/possio_kernel_mpmath.csv`` and prints a summary. Needs only
mpmath.
"""

from __future__ import annotations

import datetime
import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from mpmath import mp
from mpmath.calculus.quadrature import GaussLegendre

OUTFILE = Path(__file__).resolve().parents[1] / "data" / "possio_kernel_mpmath.csv"
DPS = 30
DIGITS = 25
MAX_RELERR = 1e-24
Z_FAST = 64  # |z| from which mpmath's K_1 asymptotic series is fast at dps 30
GL_DEGREE = 4  # mpmath's Gauss-Legendre degree 4: 24 nodes
_GAUSS = GaussLegendre(mp)

# (X, kappa, M); every input is the double written here. q = kappa X spans -30..30,
# plus the corners |q| = 1e-5 and 64.
POINTS = [
    # the three points of NOTES
    (1.7, 0.5, 0.7),
    (-0.625, 0.3, 0.8),
    (0.125, 1.0, 0.3),
    # small |q| next to the load
    (1e-3, 1.0, 0.5),
    (-1e-3, 1.0, 0.5),
    (2e-4, 5.0, 0.95),
    (-2e-4, 5.0, 0.95),
    (0.02, 0.05, 0.1),
    (-0.0125, 0.08, 0.9),
    # moderate q, various kappa and M
    (0.7, 2.0, 0.1),
    (-0.7, 2.0, 0.1),
    (3.0, 1.0, 0.95),
    (-3.0, 1.0, 0.95),
    (0.25, 20.0, 0.6),
    (-0.25, 20.0, 0.6),
    (12.0, 0.25, 0.4),
    (-12.0, 0.25, 0.4),
    (4.0, 2.5, 0.8),
    (-1.6, 2.5, 0.8),
    (100.0, 0.05, 0.3),
    (-150.0, 0.05, 0.7),
    # large |q|: the wake downstream, fast acoustic oscillation upstream
    (30.0, 1.0, 0.5),
    (-30.0, 1.0, 0.5),
    (1.5, 20.0, 0.95),
    (-1.5, 20.0, 0.95),
    (15.0, 2.0, 0.1),
    (-15.0, 2.0, 0.9),
    (3.75, 8.0, 0.7),
    (-3.75, 8.0, 0.3),
    (24.0, 1.25, 0.95),
    (-24.0, 1.25, 0.8),
    # corners of the accuracy contract, 1e-5 <= |q| <= 64
    (64.0, 1.0, 0.95),
    (-64.0, 1.0, 0.95),
    (1e-5, 1.0, 0.95),
    (-1e-5, 20.0, 0.3),
]

# Three values of the design notes, reproduced here: (X, kappa, M) -> F2D, printed to 10
# decimals
NOTES = {
    (1.7, 0.5, 0.7): mp.mpc("-0.2103111453", "0.1271059830"),
    (-0.625, 0.3, 0.8): mp.mpc("0.0402636869", "-0.0949008605"),
    (0.125, 1.0, 0.3): mp.mpc("-1.5240553566", "-0.2334055079"),
}


class Kernel:
    """Integrands and pieces of ``F2D`` at one (kappa, M), in mpmath numbers."""

    def __init__(self, kappa, mach):
        self.kappa, self.mach = mp.mpf(kappa), mp.mpf(mach)
        self.beta2 = 1 - self.mach**2
        self.beta = mp.sqrt(self.beta2)
        self.a = self.kappa / self.beta2
        self.mu = self.kappa * self.mach / self.beta2
        self.wavelength = 2 * mp.pi / (self.a + self.mu)  # of the fastest phase
        self.far = Z_FAST / self.mu  # |xi| beyond which the rays start

    # -- integrands ----------------------------------------------------------

    def hankel(self, z):
        """``H1^(2)(z)`` for Re z > 0, Im z <= 0: ``mp.hankel2`` up to |z| = Z_FAST,
        beyond as ``-(2/pi) K_1(i z)`` (DLMF 10.27.8), which mpmath sums from its
        asymptotic series there (``hankel2`` of a complex argument cancels J against Y
        and is some 100 times slower)."""
        if abs(z) >= Z_FAST:
            return -2 / mp.pi * mp.besselk(1, 1j * z)
        return mp.hankel2(1, z)

    def _extra(self, xi):
        """Digits lost to the 1/xi^2 subtraction at xi, plus a margin."""
        z = abs(self.mu * xi)
        return 10 + (2 * int(-mp.log10(z)) if z < 1 else 0)

    def g(self, xi):
        """``g(xi)`` for real xi != 0, or complex xi with Re xi < 0 (``|xi|`` as ``-xi``)."""
        xi_abs = -xi if (mp.im(xi) != 0 or xi < 0) else xi
        return -1j * mp.pi * self.mu / self.beta * self.hankel(self.mu * xi_abs) / xi_abs

    def g_minus_singular(self, xi):
        """``g(xi) - (2/beta)/xi^2``, where ``g`` is defined."""
        with mp.extradps(self._extra(xi)):
            value = self.g(xi) - 2 / (self.beta * xi**2)
        return +value

    def symmetric_integrand(self, xi):
        """``2 g(xi) cos(a xi) - 4/(beta xi^2)`` for real xi > 0."""
        with mp.extradps(self._extra(xi)):
            cos = mp.cos(self.a * xi)
            value = 2 * self.g_minus_singular(xi) * cos + 4 / self.beta * (cos - 1) / xi**2
        return +value

    # -- quadrature ----------------------------------------------------------

    def _real(self, f, lo, hi, step):
        """``Int_lo^hi f(xi) dxi`` for real lo < hi on one side of 0 (0 may be an end).

        Gauss-Legendre (24 nodes) on panels growing away from 0 (each at most as long
        as its distance to 0, and at most ``step`` wavelengths); tanh-sinh on the
        first panel when 0 is an end (log singularity).
        """
        sign = 1 if lo >= 0 else -1
        near, far = sorted([abs(lo), abs(hi)])
        total = mp.zero
        longest = step * self.wavelength
        if near == 0:
            near = min(far, longest / 4)
            total += mp.quad(lambda r: f(sign * r), [0, near / 64, near])
        d = near
        while d < far:
            d_next = min(far, d + min(d, longest))
            nodes = _GAUSS.get_nodes(d, d_next, GL_DEGREE, mp.prec)
            total += mp.fsum(w * f(sign * r) for r, w in nodes)
            d = d_next
        return total  # with xi = sign r, the sign of dxi and of the limits cancel

    def _ray(self, f, start, direction, decay):
        """``Int_0^inf f(start + s direction) ds`` by tanh-sinh, cut at powers of 2 of
        the decay length."""
        cuts = [mp.zero] + [2**j / decay for j in range(-2, 8)] + [mp.inf]
        return mp.quad(lambda s: f(start + s * direction), cuts)

    # -- formulation A -------------------------------------------------------

    def formulation_a(self, x):
        """Symmetric finite part; upstream tail along the 135-degree ray."""
        start = min(-abs(x), -self.far)
        direction = mp.expjpi(mp.mpf(3) / 4)

        def f(xi):
            return self.g(xi) * mp.expj(self.a * xi)

        # Int_{-inf}^{start}: the closed contour through the ray encloses no singularity
        total = -direction * self._ray(f, start, direction, self.a / mp.sqrt(2))
        total += self._real(f, start, min(x, -x), step=mp.mpf(1) / 2)
        if x > 0:
            total += self._real(self.symmetric_integrand, mp.zero, x, step=mp.mpf(1) / 2)
            total -= 4 / (self.beta * x)
        return self.beta2 / (4 * mp.pi) * mp.expj(-self.kappa * x) * total

    # -- formulation B -------------------------------------------------------

    def singular_closed_form(self, x):
        """``FP Int_{-inf}^{X} (2/beta) e^{i a xi} / xi^2 dxi``."""
        wake = 1j * mp.pi if x > 0 else mp.zero
        e1 = mp.e1(-1j * self.a * x)
        return 2 / self.beta * (-mp.expj(self.a * x) / x + 1j * self.a * (wake - e1))

    def formulation_b(self, x):
        """Closed-form 1/xi^2 part; the rest along the vertical ray and the real axis."""
        start = min(-abs(x), -self.far) * mp.mpf(1.3) - 1

        def f(xi):
            return self.g_minus_singular(xi) * mp.expj(self.a * xi)

        rest = -1j * self._ray(f, start, 1j, self.a)
        step = mp.mpf(2) / 5
        if x < 0:
            rest += self._real(f, start, x, step)
        else:
            rest += self._real(f, start, mp.zero, step) + self._real(f, mp.zero, x, step)
        total = self.singular_closed_form(x) + rest
        return self.beta2 / (4 * mp.pi) * mp.expj(-self.kappa * x) * total


def _relerr(u, v):
    return abs(u - v) / abs(v)


def _task(point):
    """Worker: one point by both formulations; returns (point, value, relerr, seconds)."""
    start = time.perf_counter()
    mp.dps = DPS
    x, kappa, mach = point
    kernel = Kernel(kappa, mach)
    value = kernel.formulation_a(mp.mpf(x))
    other = kernel.formulation_b(mp.mpf(x))
    return point, value, _relerr(other, value), time.perf_counter() - start


def _check(results):
    """The design notes' values (NOTES), and the A/B agreement everywhere.

    The design notes' values are printed to 10 decimals but are off by up to 1.4e-10
    in the last one (about 1.3 units: both formulations here, and the double-precision
    code, agree with each other to 1e-17 and differ from them by that much), so they
    are checked to 2e-10 per component, not to half a unit.
    """
    for key, expected in NOTES.items():
        value = results[key][0]
        assert abs(value.real - expected.real) <= 2e-10, (key, value)
        assert abs(value.imag - expected.imag) <= 2e-10, (key, value)
    bad = {key: err for key, (_, err) in results.items() if err >= MAX_RELERR}
    assert not bad, bad


def _write_csv(results, seconds):
    today = datetime.date.today().isoformat()
    lines = [
        "# Compressible (Possio) two-dimensional kernel F2D per unit span, conventions of",
        "# docs/theory.md: x = X (downstream positive, any length unit), kappa = omega / U",
        "# in the inverse unit, mach = M; inputs are the doubles these decimal strings denote.",
        "# written by tests/_precompute/possio_kernel_mpmath.py (mpmath Hankel functions and",
        f"# quadrature from the definition); values at mpmath dps {DPS}; relerr = |F_A - F_B|",
        "# / |F_A| between two formulations (different contours and subtractions)",
        f"# date {today}; runtime {seconds:.0f} s",
        "x,kappa,mach,re,im,relerr",
    ]
    for point in POINTS:
        value, err = results[point]
        re, im = (
            mp.nstr(part, DIGITS, strip_zeros=False, min_fixed=-1, max_fixed=1)
            for part in (value.real, value.imag)
        )
        x, kappa, mach = point
        lines.append(f"{x!r},{kappa!r},{mach!r},{re},{im},{mp.nstr(err, 2)}")
    OUTFILE.parent.mkdir(parents=True, exist_ok=True)
    OUTFILE.write_text("\n".join(lines) + "\n")


def main():
    """Compute all points, verify them, write the CSV, print a summary."""
    start = time.perf_counter()
    results = {}
    with ProcessPoolExecutor(max_workers=min(2, os.cpu_count() or 1)) as pool:
        for point, value, err, seconds in pool.map(_task, POINTS):
            results[point] = (value, err)
            print(
                f"{point!s:24} {mp.nstr(value, 20):50} relerr {mp.nstr(err, 2):8} {seconds:6.1f} s",
                flush=True,
            )
    _check(results)
    seconds = time.perf_counter() - start
    _write_csv(results, seconds)
    worst = max(err for _, err in results.values())
    print(
        f"{len(results)} points, worst relerr {mp.nstr(worst, 2)}; wrote {OUTFILE} "
        f"in {seconds:.0f} s"
    )


if __name__ == "__main__":
    main()

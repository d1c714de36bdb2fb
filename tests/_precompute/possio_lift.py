"""Reference lift and moment of the oscillating airfoil in 2-D subsonic flow (Possio).

Computes the complex lift coefficient ``CL`` and mid-chord moment coefficient ``CM`` of a
rigid airfoil in heave (``Z = b``, ``h / b = 1``) and in pitch about mid-chord
(``Z = -(x - c/2)``, nose-up ``alpha = 1``) for ``M`` in (0, 0.3, 0.5, 0.7, 0.8) and
``k = omega b / U`` in (0.1, 0.25, 0.5, 1.0), and writes them to
``tests/data/possio_lift.csv``.  Conventions (those of ``tests/references/possio.py``):
``c = 1``, leading edge at ``x = 0``, time factor ``exp(+i omega t)``,
``w / U = dZ/dx + i (2k/c) Z``, ``dCp`` positive up, ``CL = (1/c) Int dCp dx``,
``CM = (1/c^2) Int dCp (c/2 - x) dx`` (nose up).

It is the independent reference for the box-method loads: it does not import
``houbolt_tables`` or ``tablegen`` and shares neither kernel nor discretization with them.

Method
------
Possio's integral equation solved by Galerkin's method in Fourier space
(``tests/references/possio.py`` gives the derivation): the kernel transform is algebraic,
``i gamma / (2 (alpha + k))`` with ``gamma^2 = alpha^2 - M^2 (alpha + k)^2`` and the causal
branch; pressure modes ``cot(theta/2)`` (Kutta condition) and ``sin(n theta)``, n = 1..N,
with Bessel-function transforms; test weights ``sin(theta) sin(m theta)``, m = 1..N+1.  The
steady (Prandtl-Glauert) part of the matrix is exact; the rest is integrated over the
wavenumber on a complex contour near the branch points and the wake pole and on the real
axis up to ``alpha_max``.  Stored values: N = 24, ``alpha_max`` = 16000.

Accuracy
--------
``relerr_est`` is the largest over ``CL`` and ``CM`` of two relative differences:

* modes: N = 24 against N = 16 (the loads converge geometrically in N: at the hardest case,
  M = 0.8, k = 1, the change from N = 8 to 12 is 1e-4 and from 12 to 16 below 1e-7; the
  script prints the whole sequence N = 4..24 for every case);
* quadrature: the stored run against one with ``alpha_max`` = 32000, 24 instead of 16
  Gauss points per panel and all panels halved.

Measured: ``relerr_est`` 1.8e-10 at worst (M = 0.8, k = 1, heave), between 1.6e-11 and
1.8e-10 over the table; the N-sequence flattens at 1e-10, the truncation floor.

The script also asserts, beside ``relerr_est < 1e-8`` everywhere:

* M = 0: both motions agree with Theodorsen's closed form to 1e-9 relative;
* the kernel: its Fourier inversion agrees with the brief's Hankel-function form
  (M = 0.5, 0.8) and with the M = 0 exponential-integral form to 1e-11 relative at
  ``X`` from -1 to 1;
* x space: the Galerkin pressure of M = 0.7, k = 0.5 and M = 0.8, k = 1 put back into the
  integral equation with the brief's Hankel-function kernel (Glauert integrals for the
  Cauchy part, geometrically graded Gauss panels for the logarithmic remainder, no Fourier
  transform anywhere) reproduces the boundary condition at three chordwise points to 1e-8
  for both motions (measured: 5e-10 at worst);
* M = 0.5, k = 1e-8: pitch CL and CM within 1e-6 of the Prandtl-Glauert values
  ``2 pi / beta`` and ``pi / (2 beta)``.

Runtime: about 2.5 minutes (148 s measured) on the 2-core development machine, 2 worker
processes; the x-space check takes about half of it.

Run ``PYTHONPATH=tests python tests/_precompute/possio_lift.py`` from the repository root
(``tests/`` on the path, as pytest has it, for the ``references`` package); it overwrites
``tests/data/possio_lift.csv`` and prints a summary.  Needs numpy and scipy.
"""

from __future__ import annotations

import datetime
import itertools
import os
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

try:
    from references import compare
    from references import possio as rp
    from references.compare import relerr as _relerr
except ModuleNotFoundError as exc:  # started without tests/ on the path
    raise SystemExit(
        "the references package is not importable: run "
        "`PYTHONPATH=tests python tests/_precompute/possio_lift.py` from the repository root"
    ) from exc

OUTFILE = compare.DATA / "possio_lift.csv"

MACHS = (0.0, 0.3, 0.5, 0.7, 0.8)
KS = (0.1, 0.25, 0.5, 1.0)
N_MODES = 24
N_COMPARE = 16
N_LIST = (4, 6, 8, 10, 12, 14, 16, 20, 24)
QUAD = {"alpha_max": 16000.0}
QUAD_CHECK = {"alpha_max": 32000.0, "nq": 24, "near_panel": 0.25, "far_panel": np.pi / 2}
MAX_RELERR = 1e-8
DIGITS = 13

XSPACE_CASES = ((0.7, 0.5), (0.8, 1.0))
XSPACE_THETAS = (0.7, 1.9, 2.8)
KERNEL_POINTS = (-1.0, -0.3, -1e-3, 1e-3, 0.2, 1.0)


def _case(args: tuple[float, float]) -> dict:
    """All mode counts, the quadrature check and the error estimate of one (M, k)."""
    mach, k = args
    start = time.perf_counter()
    by_n = rp.possio_loads_by_modes(k, mach, N_LIST, **QUAD)
    check = rp.possio_loads(k, mach, N_MODES, **QUAD_CHECK)
    best = by_n[N_MODES]
    err = {}
    for m in rp.MOTIONS:
        e = []
        for q in ("cl", "cm"):
            ref = getattr(best[m], q)
            e.append(_relerr(getattr(by_n[N_COMPARE][m], q), ref))
            e.append(_relerr(getattr(check[m], q), ref))
        err[m] = max(e)
    history = {
        n: max(
            _relerr(getattr(by_n[n][m], q), getattr(best[m], q))
            for m in rp.MOTIONS
            for q in ("cl", "cm")
        )
        for n in N_LIST[:-1]
    }
    return {
        "mach": mach,
        "k": k,
        "loads": {m: (best[m].cl, best[m].cm) for m in rp.MOTIONS},
        "coeffs": {m: best[m].coeffs for m in rp.MOTIONS},
        "err": err,
        "history": history,
        "seconds": time.perf_counter() - start,
    }


def _graded(a: float, b: float, ratio: float = 0.2, levels: int = 14, nq: int = 20):
    """Gauss-Legendre panels on ``[a, b]`` shrinking geometrically towards ``a`` (for the
    logarithmic singularity there); weights positive whatever the orientation."""
    x, w = np.polynomial.legendre.leggauss(nq)
    edges = a + (b - a) * np.concatenate([[0.0], ratio ** np.arange(levels, -1, -1)])
    mid = 0.5 * (edges[1:] + edges[:-1])[:, None]
    half = 0.5 * (edges[1:] - edges[:-1])[:, None]
    return (mid + half * x).ravel(), np.abs(half * w).ravel()


def _xspace_residual(args: tuple[float, float, float, dict]) -> dict:
    """``|w/U - BC|`` at ``x = (1 - cos theta) / 2`` for the stored pressure, in x space.

    ``w/U = (1/2) Int F2D(x - xi) dCp(xi) dxi`` with the brief's Hankel-form kernel: the
    Prandtl-Glauert part ``-beta / (2 pi X)`` by the Glauert integrals (``-beta a_0 / 4 +
    Sum (beta / 4) a_n cos(n theta)``), the remainder, logarithmic at ``xi = x``, with
    ``xi = (1 - cos phi) / 2`` and panels graded towards ``phi = theta`` from both sides.
    """
    mach, k, theta, coeffs = args
    start = time.perf_counter()
    beta = np.sqrt(1 - mach * mach)
    x = 0.5 * (1 - np.cos(theta))
    p1, w1 = _graded(theta, 0.0)
    p2, w2 = _graded(theta, np.pi)
    phi, wphi = np.concatenate([p1, p2]), np.concatenate([w1, w2])
    xi = 0.5 * (1 - np.cos(phi))
    remainder = np.array(
        [rp.kernel_hankel(x - q, 2 * k, mach) + beta / (2 * np.pi * (x - q)) for q in xi]
    )
    out = {}
    for motion, a in coeffs.items():
        n = np.arange(1, a.size)
        steady = -beta * a[0] / 4 + np.sum(beta / 4 * a[1:] * np.cos(n * theta))
        # dCp dxi = (a_0 (1 + cos phi) + Sum a_n sin(n phi) sin(phi)) d phi / 2
        dens = a[0] * (1 + np.cos(phi)) + (np.sin(np.outer(phi, n)) @ a[1:]) * np.sin(phi)
        w = steady + 0.5 * np.sum(wphi * remainder * dens * 0.5)
        bc = 1j * k if motion == "heave" else -1 + 1j * k * np.cos(theta)
        out[motion] = abs(w - bc)
    return {
        "mach": mach,
        "k": k,
        "theta": theta,
        "res": out,
        "seconds": time.perf_counter() - start,
    }


def _kernel_checks() -> float:
    """Largest relative difference of the Fourier-inverted kernel from the brief's forms."""
    worst = 0.0
    for x, kappa in itertools.product(KERNEL_POINTS, (0.5, 2.0)):
        f = rp.kernel_fourier(x, kappa, 0.0)
        worst = max(worst, _relerr(f, complex(rp.kernel_incompressible(x, kappa))))
        for mach in (0.5, 0.8):
            f = rp.kernel_fourier(x, kappa, mach)
            worst = max(worst, _relerr(f, rp.kernel_hankel(x, kappa, mach)))
    return worst


def _check(results: list[dict], residuals: list[dict], kernel_err: float) -> None:
    """The assertions listed in the module docstring."""
    assert kernel_err < 1e-11, kernel_err
    for r in results:
        assert max(r["err"].values()) < MAX_RELERR, (r["mach"], r["k"], r["err"])
        if r["mach"] == 0.0:
            th = rp.theodorsen_loads(r["k"])
            for m in rp.MOTIONS:
                for got, ref in zip(r["loads"][m], th[m], strict=True):
                    assert _relerr(got, ref) < 1e-9, (r["k"], m, got, ref)
    for r in residuals:
        assert max(r["res"].values()) < 1e-8, r
    mach, k = 0.5, 1e-8
    pitch = rp.possio_loads(k, mach, 8)["pitch"]
    cl0, cm0 = rp.steady_loads(mach)["pitch"]
    # the approach to the steady values is O(k log k)
    assert _relerr(pitch.cl, cl0) < 1e-6 and _relerr(pitch.cm, cm0) < 1e-6, pitch


def _fmt(v: float) -> str:
    return f"{v:.{DIGITS - 1}e}"


def _write_csv(results: list[dict], seconds: float) -> None:
    today = datetime.date.today().isoformat()
    lines = [
        "# Oscillating airfoil in 2-D subsonic flow (Possio): complex lift and mid-chord",
        "# moment coefficients. c = 1, leading edge x = 0, time factor exp(+i omega t),",
        "# k = omega b / U; heave Z = b (h/b = 1), pitch Z = -(x - c/2) (alpha = 1 nose up);",
        "# w/U = dZ/dx + i (2k/c) Z; cl = Int dCp dx / c, cm = Int dCp (c/2 - x) dx / c^2.",
        "# written by tests/_precompute/possio_lift.py (Galerkin in Fourier space, Glauert",
        f"# pressure modes N = {N_MODES}, alpha_max = {QUAD['alpha_max']:g}); relerr_est = max of",
        f"# the relative changes of cl, cm from N = {N_COMPARE} and from refined quadrature",
        f"# date {today}; runtime {seconds:.0f} s",
        "mach,k,motion,cl_re,cl_im,cm_re,cm_im,relerr_est",
    ]
    for r in results:
        for m in rp.MOTIONS:
            cl, cm = r["loads"][m]
            vals = ",".join(_fmt(v) for v in (cl.real, cl.imag, cm.real, cm.imag))
            lines.append(f"{r['mach']!r},{r['k']!r},{m},{vals},{r['err'][m]:.1e}")
    OUTFILE.parent.mkdir(parents=True, exist_ok=True)
    OUTFILE.write_text("\n".join(lines) + "\n")


def main() -> None:
    """Compute every case and check, verify them, write the CSV, print a summary."""
    start = time.perf_counter()
    cases = list(itertools.product(MACHS, KS))
    with ProcessPoolExecutor(max_workers=min(2, os.cpu_count() or 1)) as pool:
        results = list(pool.map(_case, cases))
        for r in results:
            hist = " ".join(f"{n}:{e:.0e}" for n, e in r["history"].items())
            print(f"M={r['mach']:<4} k={r['k']:<5} N-history (relerr vs N={N_MODES}) {hist}")
            for m in rp.MOTIONS:
                cl, cm = r["loads"][m]
                print(
                    f"    {m:5} CL {cl.real:+.10f} {cl.imag:+.10f}i  "
                    f"CM {cm.real:+.10f} {cm.imag:+.10f}i  relerr_est {r['err'][m]:.1e}"
                )
            print(f"    {r['seconds']:.1f} s", flush=True)
        coeffs = {(r["mach"], r["k"]): r["coeffs"] for r in results}
        jobs = [
            (mach, k, theta, coeffs[(mach, k)])
            for (mach, k), theta in itertools.product(XSPACE_CASES, XSPACE_THETAS)
        ]
        residuals = list(pool.map(_xspace_residual, jobs))
    for r in residuals:
        res = ", ".join(f"{m} {v:.1e}" for m, v in r["res"].items())
        print(f"x-space residual M={r['mach']} k={r['k']} theta={r['theta']}: {res}")
    kernel_err = _kernel_checks()
    print(f"kernel: Fourier inversion vs brief's forms, worst relative difference {kernel_err:.1e}")
    _check(results, residuals, kernel_err)
    seconds = time.perf_counter() - start
    _write_csv(results, seconds)
    worst = max(max(r["err"].values()) for r in results)
    print(
        f"{2 * len(results)} rows, worst relerr_est {worst:.1e}; wrote {OUTFILE} in {seconds:.0f} s"
    )


if __name__ == "__main__":
    main()

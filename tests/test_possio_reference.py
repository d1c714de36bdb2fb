"""Tests of the 2-D oscillating-airfoil reference itself (``tests/references/possio.py``).

That module is what the box-method loads are compared with, so these tests check it
against things that do not come from it: Theodorsen's closed form and the classical
tabulated values of ``C(k)``, the Prandtl-Glauert steady limit, the brief's two x-space
forms of the kernel, and the x-space Glauert integrals behind its exact steady matrix.  They
also check that ``tests/data/possio_lift.csv`` is what the module computes, and that the
loads converge in the number of pressure modes.
"""

from __future__ import annotations

import numpy as np
import pytest
from references import compare
from references import possio as rp
from references.compare import relerr as _relerr

DATA_CSV = compare.DATA / "possio_lift.csv"
needs_csv = pytest.mark.skipif(not DATA_CSV.exists(), reason=f"{DATA_CSV} not written yet")
# cheaper than the stored run (N = 24, alpha_max = 16000), still converged to ~1e-9
FAST = {"alpha_max": 8000.0}


def _read_csv() -> list[dict[str, str]]:
    return compare.read_rows(DATA_CSV)


@pytest.mark.parametrize(
    ("k", "expected"),
    # the classical 4-place values of Theodorsen's F + iG
    [(0.1, 0.8319 - 0.1723j), (0.5, 0.5979 - 0.1507j), (1.0, 0.5394 - 0.1003j)],
)
def test_theodorsen_function_table(k: float, expected: complex) -> None:
    c = complex(rp.theodorsen_function(k))
    assert abs(c.real - expected.real) < 6e-5 and abs(c.imag - expected.imag) < 6e-5


def test_theodorsen_function_limits() -> None:
    assert abs(rp.theodorsen_function(1e-9) - 1) < 1e-7
    assert abs(rp.theodorsen_function(1e5) - 0.5) < 1e-5


@pytest.mark.parametrize("k", [0.1, 0.5, 1.0])
def test_incompressible_matches_theodorsen(k: float) -> None:
    # the key check of the conventions: signs, the factor 2k/c, the moment axis
    loads = rp.possio_loads(k, 0.0, 6, **FAST)
    th = rp.theodorsen_loads(k)
    for motion in rp.MOTIONS:
        assert _relerr(loads[motion].cl, th[motion][0]) < 1e-9, motion
        assert _relerr(loads[motion].cm, th[motion][1]) < 1e-9, motion


def test_incompressible_pressure_has_three_modes() -> None:
    # At M = 0 a downwash linear in x gives a pressure in cot(theta/2), sin(theta) and
    # sin(2 theta) only (Soehngen's inversion); heave has no sin(2 theta) part, so its
    # moment -(i pi / 2) k C = (pi / 8) a_0 fixes a_0 = -4 i k C.
    k = 0.5
    loads = rp.possio_loads(k, 0.0, 10, **FAST)
    for motion in rp.MOTIONS:
        assert np.max(np.abs(loads[motion].coeffs[3:])) < 1e-8, motion
    heave = loads["heave"].coeffs
    assert abs(heave[2]) < 1e-8
    assert _relerr(heave[0], -4j * k * complex(rp.theodorsen_function(k))) < 1e-9


@pytest.mark.parametrize("mach", [0.5, 0.8])
def test_steady_prandtl_glauert_limit(mach: float) -> None:
    k = 1e-8
    beta = np.sqrt(1 - mach * mach)
    loads = rp.possio_loads(k, mach, 8, **FAST)
    cl0, cm0 = rp.steady_loads(mach)["pitch"]
    assert cl0 == pytest.approx(2 * np.pi / beta) and cm0 == pytest.approx(np.pi / (2 * beta))
    # the approach is O(k log k), 2e-7 (M = 0.5) and 5e-7 (M = 0.8) here
    assert _relerr(loads["pitch"].cl, cl0) < 1e-6
    assert _relerr(loads["pitch"].cm, cm0) < 1e-6
    # heave: quasi-steady lift of the plunge velocity, -2 pi i k / beta, at the 1/4 chord
    assert _relerr(loads["heave"].cl, -2j * np.pi * k / beta) < 1e-6
    assert _relerr(loads["heave"].cm, -0.5j * np.pi * k / beta) < 1e-6


def test_steady_matrix_by_fourier_quadrature() -> None:
    # The exact steady matrix comes from x-space Glauert integrals; its Fourier-space
    # counterpart converges only like 1/alpha_max, so compare two truncations
    # extrapolated. Catches a broken Parseval relation (a factor 2 in the
    # leading-edge column with edge-singular test weights).
    exact = rp.steady_matrix(5, 0.5)
    a1 = rp.steady_matrix_fourier(5, 0.5, alpha_max=1000.0)
    a2 = rp.steady_matrix_fourier(5, 0.5, alpha_max=2000.0)
    extrapolated = 2 * a2 - a1
    assert np.max(np.abs(a2 - exact)) < 2e-3
    assert np.max(np.abs(extrapolated - exact)) < 1e-5 * np.max(np.abs(exact))


@pytest.mark.parametrize("x", [-0.8, -0.05, 0.01, 0.4])
@pytest.mark.parametrize("kappa", [0.5, 2.0])
def test_kernel_fourier_matches_closed_form(x: float, kappa: float) -> None:
    ref = complex(rp.kernel_incompressible(x, kappa))
    assert _relerr(rp.kernel_fourier(x, kappa, 0.0), ref) < 1e-11


@pytest.mark.parametrize(("x", "kappa", "mach"), [(-0.6, 2.0, 0.5), (0.3, 2.0, 0.8)])
def test_kernel_fourier_matches_hankel_form(x: float, kappa: float, mach: float) -> None:
    ref = rp.kernel_hankel(x, kappa, mach)
    assert _relerr(rp.kernel_fourier(x, kappa, mach), ref) < 1e-11


def test_kernel_steady_limit() -> None:
    # kappa -> 0: -beta / (2 pi X), the normalization of the brief
    mach, x = 0.6, 0.37
    ref = -np.sqrt(1 - mach * mach) / (2 * np.pi * x)
    assert _relerr(rp.kernel_fourier(x, 1e-7, mach), ref) < 1e-5


def test_incompressible_integral_equation_in_x_space() -> None:
    # put the M = 0 Galerkin pressure back into w/U = (1/2) Int F2D dCp dxi with the
    # closed-form kernel: steady part by Glauert, log-singular rest by graded panels
    k = 0.5
    loads = rp.possio_loads(k, 0.0, 6, **FAST)
    xg, wg = np.polynomial.legendre.leggauss(16)

    def graded(a: float, b: float) -> tuple[np.ndarray, np.ndarray]:
        edges = a + (b - a) * np.concatenate([[0.0], 0.2 ** np.arange(14, -1, -1)])
        mid, half = 0.5 * (edges[1:] + edges[:-1]), 0.5 * (edges[1:] - edges[:-1])
        return (mid[:, None] + half[:, None] * xg).ravel(), np.abs(half[:, None] * wg).ravel()

    for theta in (0.6, 2.5):
        x = 0.5 * (1 - np.cos(theta))
        (p1, w1), (p2, w2) = graded(theta, 0.0), graded(theta, np.pi)
        phi, wphi = np.concatenate([p1, p2]), np.concatenate([w1, w2])
        xi = 0.5 * (1 - np.cos(phi))
        rest = rp.kernel_incompressible(x - xi, 2 * k) + 1 / (2 * np.pi * (x - xi))
        for motion in rp.MOTIONS:
            a = loads[motion].coeffs
            n = np.arange(1, a.size)
            steady = -a[0] / 4 + np.sum(a[1:] * np.cos(n * theta)) / 4
            dens = a[0] * (1 + np.cos(phi)) + (np.sin(np.outer(phi, n)) @ a[1:]) * np.sin(phi)
            w = steady + 0.25 * np.sum(wphi * rest * dens)
            bc = 1j * k if motion == "heave" else -1 + 1j * k * np.cos(theta)
            assert abs(w - bc) < 1e-8, (theta, motion)


def test_mode_convergence() -> None:
    # M = 0.8, k = 1 is the hardest case: the loads change by O(1e-4) from N = 8 to 12
    # and converge geometrically (each 4 more modes gain 2-3 digits) to below 1e-9
    ns = (4, 8, 12, 16, 20)
    res = rp.possio_loads_by_modes(1.0, 0.8, ns, **FAST)
    errs = [
        max(
            _relerr(getattr(res[n][m], q), getattr(res[20][m], q))
            for m in rp.MOTIONS
            for q in ("cl", "cm")
        )
        for n in ns[:-1]
    ]
    assert errs[0] > 1e-2  # four modes are not enough: the test has teeth
    assert errs[1] > 1e-5
    assert errs[2] < 1e-6 and errs[3] < 1e-9
    assert errs[1] < errs[0] / 30 and errs[2] < errs[1] / 30


@needs_csv
def test_csv_layout() -> None:
    rows = _read_csv()
    assert len(rows) == 40
    assert set(rows[0]) == {"mach", "k", "motion", "cl_re", "cl_im", "cm_re", "cm_im", "relerr_est"}
    keys = {(float(r["mach"]), float(r["k"]), r["motion"]) for r in rows}
    assert len(keys) == 40
    assert {m for m, _, _ in keys} == {0.0, 0.3, 0.5, 0.7, 0.8}
    assert {k for _, k, _ in keys} == {0.1, 0.25, 0.5, 1.0}
    assert max(float(r["relerr_est"]) for r in rows) < 1e-8


@needs_csv
def test_csv_incompressible_rows_are_theodorsen() -> None:
    for r in _read_csv():
        if float(r["mach"]) == 0.0:
            cl, cm = rp.theodorsen_loads(float(r["k"]))[r["motion"]]
            assert _relerr(float(r["cl_re"]) + 1j * float(r["cl_im"]), cl) < 1e-9
            assert _relerr(float(r["cm_re"]) + 1j * float(r["cm_im"]), cm) < 1e-9


@needs_csv
@pytest.mark.parametrize(("mach", "k"), [(0.7, 0.25), (0.8, 1.0)])
def test_csv_rows_reproduced(mach: float, k: float) -> None:
    rows = {r["motion"]: r for r in _read_csv() if float(r["mach"]) == mach and float(r["k"]) == k}
    assert set(rows) == set(rp.MOTIONS)
    loads = rp.possio_loads(k, mach, 20, **FAST)
    for motion, row in rows.items():
        cl = float(row["cl_re"]) + 1j * float(row["cl_im"])
        cm = float(row["cm_re"]) + 1j * float(row["cm_im"])
        assert _relerr(loads[motion].cl, cl) < 1e-8, motion
        assert _relerr(loads[motion].cm, cm) < 1e-8, motion

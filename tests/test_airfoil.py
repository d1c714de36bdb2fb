"""The two-dimensional airfoil (Sections V and VI): layout, the report's worked
examples, and convergence to Theodorsen's exact oscillatory solution."""

from __future__ import annotations

import numpy as np
import pytest
from references import compare
from references.possio import theodorsen_loads

from houbolt_tables import (
    Airfoil,
    lift_coefficient,
    load_table,
    moment_coefficient,
    normalwash_matrix,
    richardson,
    solve,
)
from houbolt_tables.kernels.airfoil import incompressible, singular_part


@pytest.fixture(scope="module")
def table():
    return load_table()


def theodorsen(k: float) -> tuple[complex, complex, complex, complex]:
    """(pitch CL, pitch CM, heave CL, heave CM) of Theodorsen's closed form."""
    loads = theodorsen_loads(k)
    return (*loads["pitch"], *loads["heave"])


def possio_reference() -> list[dict]:
    """Rows of tests/data/possio_lift.csv (Galerkin solution of Possio's equation,
    tests/_precompute/possio_lift.py, about 1e-10 accurate)."""
    return compare.read_rows("possio_lift.csv")


def airfoil_loads(table, chordwise, k, mach=0.0):
    """Box-method (CL, CM) for pitch about mid-chord and for heave Z = b, chord 1."""
    grid = Airfoil(1.0).grid(chordwise)
    x = grid.downwash_points[:, 0]
    w = np.column_stack([-1 - 2j * k * (x - 0.5), 2j * k * 0.5 * np.ones_like(x)])
    dcp = solve(grid, table, w, mach=mach, k=k, ref_chord=1.0)
    return lift_coefficient(grid, dcp, 1.0), moment_coefficient(grid, dcp, 1.0, 1.0, 0.5)


def test_layout():
    grid = Airfoil(2.0).grid(4)
    assert grid.two_dimensional and grid.strip_width == 1.0
    np.testing.assert_allclose(grid.load_points[:, 0], [0.125, 0.625, 1.125, 1.625])
    np.testing.assert_allclose(grid.downwash_points[:, 0], [0.375, 0.875, 1.375, 1.875])
    np.testing.assert_allclose(grid.areas, 0.5)
    mixed = Airfoil(1.0).grid(2, chord_divisions=[0.0, 0.8, 1.0])
    np.testing.assert_allclose(mixed.chords, [0.8, 0.2])
    with pytest.raises(ValueError, match="chord"):
        Airfoil(0.0)


def test_example_3_matrix(table):
    """Section VI, Example 3: w = (3/(pi rho U c)) M L with the printed M, i.e.
    A = M / (2 pi) in the normalwash form (L_j = q (c/3) dCp_j)."""
    printed = np.array([[-1, 1, 1 / 3], [-1 / 3, -1, 1], [-1 / 5, -1 / 3, -1]])
    a = normalwash_matrix(Airfoil(1.0).grid(3), table, mach=0.0, k=0.0, ref_chord=1.0)
    np.testing.assert_allclose(a, printed / (2 * np.pi), rtol=1e-15)


@pytest.mark.parametrize("boxes", [1, 2, 3, 7])
@pytest.mark.parametrize("mach", [0.0, 0.6])
def test_examples_1_to_3_are_exact_in_steady_flow(table, boxes, mach):
    """One, two, three (and more) equal boxes give thin-airfoil theory exactly:
    CL = 2 pi / beta, CM about mid-chord pi / (2 beta) (lift at the quarter chord)."""
    grid = Airfoil(1.0).grid(boxes)
    dcp = solve(grid, table, -np.ones(boxes), mach=mach, k=0.0, ref_chord=1.0)
    beta = np.sqrt(1 - mach**2)
    assert lift_coefficient(grid, dcp, 1.0) == pytest.approx(2 * np.pi / beta, rel=1e-13)
    cm = moment_coefficient(grid, dcp, 1.0, 1.0, 0.5)
    assert cm == pytest.approx(np.pi / (2 * beta), rel=1e-13)
    if boxes == 3:  # the report's L1 : L2 : L3 = 5/8 : 2/8 : 1/8
        np.testing.assert_allclose(dcp * grid.chords / (2 * np.pi / beta), [5 / 8, 2 / 8, 1 / 8])


def test_mixed_intervals_example(table):
    """Section VII: boxes of 4/5 and 1/5 of the chord still give the exact lift, at the
    quarter chord, split 12/13 : 1/13 (the report's .923 and .077)."""
    grid = Airfoil(1.0).grid(2, chord_divisions=[0.0, 0.8, 1.0])
    dcp = solve(grid, table, -np.ones(2), mach=0.0, k=0.0, ref_chord=1.0)
    loads = dcp * grid.chords / (2 * np.pi)
    np.testing.assert_allclose(loads, [12 / 13, 1 / 13], rtol=1e-13)
    assert moment_coefficient(grid, dcp, 1.0, 1.0, 0.25) == pytest.approx(0.0, abs=1e-13)


def test_incompressible_kernel_is_eq_67():
    """The closed form against eq 67 in its sine and cosine integrals (real argument),
    downstream: E1(-i t) = -Ci(t) - i (Si(t) - pi/2) for t > 0."""
    from scipy.special import sici

    x, kappa = np.array([0.3, 1.7, 4.0]), 0.8
    si, ci = sici(kappa * x)
    e1 = -ci - 1j * (si - np.pi / 2)
    expected = (
        -1 / (2 * np.pi * x)
        - 1j * kappa / (2 * np.pi) * np.exp(-1j * kappa * x) * e1
        - kappa / 2 * np.exp(-1j * kappa * x)
    )
    np.testing.assert_allclose(incompressible(x, kappa), expected, rtol=1e-13)
    np.testing.assert_allclose(singular_part(-x, 0.0, 0.6), np.sqrt(0.64) / (2 * np.pi * x))


@pytest.mark.parametrize(
    ("k", "errors"),
    [(0.5, {4: 0.042, 16: 0.0096, 64: 0.0024}), (1.0, {4: 0.13, 16: 0.031, 64: 0.0078})],
)
def test_convergence_to_theodorsen_is_first_order(table, k, errors):
    """Pitch about mid-chord: the relative CL error falls like 1/N (the design notes'
    figures, reproduced here: 4.2 %, 0.96 %, 0.24 % at k = 0.5, as docs/theory.md,
    section 9, states; 13 %, 3.1 %, 0.78 % at k = 1)."""
    exact = theodorsen(k)[0]
    for boxes, expected in errors.items():
        cl, _ = airfoil_loads(table, boxes, k)
        error = abs(cl[0] / exact - 1)
        assert error == pytest.approx(expected, rel=0.08), boxes


@pytest.mark.parametrize("k", [0.25, 0.5, 1.0])
def test_richardson_reaches_theodorsen(table, k):
    """``2 f(2N) - f(N)`` at N = 32 -> 64: within 1e-3 of Theodorsen for lift and
    moment of both motions (the design notes measured 1e-4 for pitch CL at k = 1)."""
    coarse, fine = airfoil_loads(table, 32, k), airfoil_loads(table, 64, k)
    exact = theodorsen(k)
    ours = (
        richardson(coarse[0][0], fine[0][0]),
        richardson(coarse[1][0], fine[1][0]),
        richardson(coarse[0][1], fine[0][1]),
        richardson(coarse[1][1], fine[1][1]),
    )
    names = ("CL pitch", "CM pitch", "CL heave", "CM heave")
    for name, got, want in zip(names, ours, exact, strict=True):
        assert abs(got - want) < 1e-3 * abs(want), (name, got, want)
    # The extrapolation matters: the N = 64 value alone is further off.
    assert abs(fine[0][0] - exact[0]) > 2 * abs(ours[0] - exact[0])


@pytest.mark.parametrize("mach", [0.3, 0.5, 0.7, 0.8])
def test_compressible_loads_against_possio(table, mach):
    """M > 0 (the 2-D table): Richardson over 32 -> 64 boxes against an independent
    Galerkin solution of Possio's equation, lift and moment of heave and pitch at
    k = 0.1 .. 1. The issue asks for 1 %; measured 0.03-0.15 % (N = 64 alone: 1.2-2.6 %),
    so 0.5 % is asserted."""
    rows = [r for r in possio_reference() if float(r["mach"]) == mach]
    assert len(rows) == 8
    for k in sorted({float(r["k"]) for r in rows}):
        coarse, fine = airfoil_loads(table, 32, k, mach), airfoil_loads(table, 64, k, mach)
        for r in (r for r in rows if float(r["k"]) == k):
            column = 0 if r["motion"] == "pitch" else 1
            for name, (ours_c, ours_f) in (
                ("cl", (coarse[0], fine[0])),
                ("cm", (coarse[1], fine[1])),
            ):
                want = complex(float(r[f"{name}_re"]), float(r[f"{name}_im"]))
                got = richardson(ours_c[column], ours_f[column])
                assert abs(got - want) < 0.005 * abs(want), (mach, k, r["motion"], name, got, want)

"""Tests of ``tablegen.airfoil.kernel``, the compressible two-dimensional (Possio) kernel.

Expected values come from evaluations that share no code with it:

- ``tests/data/possio_kernel_mpmath.csv``: mpmath at 30 digits straight from the
  definition, by two formulations that agree to 1e-24 or better
  (``tests/_precompute/possio_kernel_mpmath.py``);
- three values of the design notes, reproduced here (``NOTES``: printed to 10 decimals,
  good to about 1.4e-10 only, see below);
- eq 67 (M = 0), written here with ``scipy.special.exp1``, and the steady closed form;
- the three-dimensional point kernel of ``tests/references/kernels.py`` (Landahl's form)
  integrated over the whole span;
- the exact wake limit ``-kappa/2`` (the Fourier transform of ``H1^(2)(mu|xi|)/|xi|``
  in closed form) and the leading far-field terms, stationary-phase-free endpoint
  asymptotics of the definition.

Conventions (``docs/theory.md``, section 9): per unit span, X downstream positive,
``kappa = omega / U``, time factor ``exp(+i omega t)``.
"""

from __future__ import annotations

import time

import numpy as np
import pytest
from references import compare
from references import kernels as ref
from scipy.special import exp1

from tablegen.airfoil.kernel import kbar2d, remainder, remainder_row

DATA_CSV = compare.DATA / "possio_kernel_mpmath.csv"

# Three values of the design notes, reproduced here: (X, kappa, M) -> F2D, printed to 10
# decimals (the first three rows of tests/data/possio_kernel_mpmath.csv are these points).
NOTES = [
    (1.7, 0.5, 0.7, -0.2103111453 + 0.1271059830j),
    (-0.625, 0.3, 0.8, 0.0402636869 - 0.0949008605j),
    (0.125, 1.0, 0.3, -1.5240553566 - 0.2334055079j),
]


def _read_csv():
    columns = ("x", "kappa", "mach", "re", "im", "relerr")
    x, kappa, mach, re, im, relerr = compare.read_columns(DATA_CSV, columns).T
    return x, kappa, mach, re + 1j * im, relerr


def _eq67(x, kappa):
    """Eq 67 in its E1 form: the M = 0 kernel, per unit span."""
    x, kappa = np.broadcast_arrays(np.asarray(x, float), np.asarray(kappa, float))
    phase = np.exp(-1j * kappa * x)
    return (
        -1.0 / (2 * np.pi * x)
        - 0.5j * kappa / np.pi * phase * exp1(-1j * kappa * x)
        - np.where(x > 0, 0.5 * kappa * phase, 0.0)
    )


def _row(q_max=64.0, n=200):
    """A row of offsets in q = kappa X: both signs, 1e-5 <= |q| <= q_max, sorted."""
    side = np.geomspace(1e-5, q_max, n)
    return np.concatenate([-side[::-1], side])


# --------------------------------------------------------------------------
# Independent reference values
# --------------------------------------------------------------------------


def test_mpmath_reference_values():
    """30-digit mpmath values: relative error <= 1e-10 (measured: 2e-12 at worst,
    upstream where |F2D| ~ 1e-5 kappa; 1.3e-15 in units of |F2D| + kappa)."""
    x, kappa, mach, expected, relerr = _read_csv()
    assert len(x) >= 30 and np.all(relerr < 1e-24)
    assert np.any(x < 0) and np.any(x > 0) and mach.max() >= 0.95
    assert np.abs(kappa * x).min() <= 1e-3 and np.abs(kappa * x).max() >= 30
    got = kbar2d(x, kappa, mach)  # one call: rows grouped by (kappa, M)
    assert got.shape == x.shape
    err = np.abs(got - expected)
    assert np.all(err <= 1e-10 * np.abs(expected)), np.max(err / np.abs(expected))
    assert np.all(err <= 1e-13 * (np.abs(expected) + kappa)), np.max(
        err / (np.abs(expected) + kappa)
    )


def test_kernel_notes_values():
    """The three values of the design notes (NOTES). They are printed to 10 decimals but
    their last digit is off by up to 1.4e-10 (about 1.3 units): the mpmath CSV, this
    module and the spanwise integral of the 3-D kernel all agree with one another to
    1e-13 and differ from them by that much. So: 2e-10 per component (not half a unit)."""
    for x, kappa, mach, expected in NOTES:
        got = complex(kbar2d(x, kappa, mach))
        assert abs(got.real - expected.real) <= 2e-10, (x, kappa, mach, got)
        assert abs(got.imag - expected.imag) <= 2e-10, (x, kappa, mach, got)


@pytest.mark.parametrize(("x", "kappa", "mach"), [(1.7, 0.5, 0.7), (-0.625, 0.3, 0.8)])
def test_spanwise_integral_of_point_kernel(x, kappa, mach):
    """F2D = FP Int F(X, Y) dY over the whole span, with the 3-D point kernel of
    ``tests/references/kernels.py`` (Landahl's form; nothing shared with this module).

    ``FP Int = Fbar_0 + 2 Int_{1/2}^inf F dY``: Fbar_0 is the reference strip average
    (its own finite part), and beyond Y = 1/2 the kernel oscillates like
    ``e^{-i kappa M Y / beta} / Y^2``; a C-infinity cut-off ``w(Y)`` (1 below Y = 40,
    0 beyond Y = 800) makes the truncated integral converge faster than any power of
    the window length (measured 2e-13; 1e-9 asserted).
    """
    centre = complex(ref.strip_kernel(x, 0, kappa, mach))
    y_a, y_b, panel = 40.0, 800.0, 4.0
    nodes, weights = np.polynomial.legendre.leggauss(24)
    starts = np.arange(0.5, y_b, panel)
    y = (starts[:, None] + 0.5 * panel * (nodes + 1.0)).ravel()
    w = np.tile(0.5 * panel * weights, len(starts))
    t = np.clip((y_b - y) / (y_b - y_a), 0.0, 1.0)
    with np.errstate(divide="ignore"):
        rise = np.where(t > 0, np.exp(-1.0 / np.where(t > 0, t, 1.0)), 0.0)
        fall = np.where(t < 1, np.exp(-1.0 / np.where(t < 1, 1.0 - t, 1.0)), 0.0)
    window = rise / (rise + fall)
    outer = ref.point_kernel(np.full(y.shape, x), y, kappa, mach)
    spanwise = centre + 2.0 * np.sum(w * window * outer)
    got = complex(kbar2d(x, kappa, mach))
    assert abs(got - spanwise) <= 1e-9 * abs(spanwise), abs(got - spanwise) / abs(spanwise)


# --------------------------------------------------------------------------
# Exact limits and properties
# --------------------------------------------------------------------------


@pytest.mark.parametrize("kappa", [0.01, 0.5, 3.0, 20.0])
def test_incompressible_is_eq67(kappa):
    """M = 0: the remainder is exactly zero and kbar2d is eq 67 (to 1e-13)."""
    x = _row() / kappa
    assert np.all(remainder(x, kappa, 0.0) == 0)
    assert np.all(remainder_row(x, kappa, 0.0) == 0)
    expected = _eq67(x, kappa)
    err = np.abs(kbar2d(x, kappa, 0.0) - expected)
    assert np.all(err <= 1e-13 * np.abs(expected)), np.max(err / np.abs(expected))


@pytest.mark.parametrize("mach", [0.0, 0.3, 0.7, 0.95])
def test_steady(mach):
    """kappa = 0: remainder exactly zero, F2D = -beta / (2 pi X); and continuously so:
    at kappa = 1e-9 the kernel is within ~kappa of it."""
    x = _row(q_max=100.0)
    beta = np.sqrt(1.0 - mach**2)
    expected = -beta / (2 * np.pi * x)
    assert np.all(remainder(x, 0.0, mach) == 0)
    np.testing.assert_allclose(kbar2d(x, 0.0, mach), expected, rtol=1e-14, atol=0)
    near = kbar2d(x, 1e-9, mach)
    assert np.all(np.abs(near - expected) <= 1e-6 * np.abs(expected) + 1e-8)


@pytest.mark.parametrize("mach", [0.1, 0.5, 0.8, 0.95])
def test_kappa_scaling(mach):
    """F2D(X; kappa, M) = kappa f(kappa X, M): X F2D depends on q = kappa X and M only."""
    q = _row()
    scaled = [q / kappa * kbar2d(q / kappa, kappa, mach) for kappa in (0.05, 1.0, 20.0)]
    for other in scaled[1:]:
        err = np.abs(other - scaled[0])
        assert np.all(err <= 1e-12 * (np.abs(scaled[0]) + np.abs(q))), np.max(err)


def test_small_offsets():
    """Next to the load the steady singularity dominates: X F2D -> -beta/(2 pi)."""
    for mach in (0.2, 0.9):
        beta = np.sqrt(1.0 - mach**2)
        x = np.array([-1e-12, 1e-12])  # the next terms are O(q log q)
        np.testing.assert_allclose(x * kbar2d(x, 2.0, mach), -beta / (2 * np.pi), rtol=1e-9)


def test_continuous_in_mach_at_zero():
    """The remainder vanishes smoothly as M -> 0 (it is O(M^2 log M) at fixed X)."""
    x = _row(q_max=30.0) / 1.5
    assert np.max(np.abs(remainder(x, 1.5, 1e-4))) < 1e-6
    eq67 = _eq67(x, 1.5)
    assert np.all(np.abs(kbar2d(x, 1.5, 1e-4) - eq67) < 1e-7 * (np.abs(eq67) + 1.5))


# --------------------------------------------------------------------------
# Far field
# --------------------------------------------------------------------------


def _far_terms(x, kappa, mach):
    """Leading far-field terms beyond the wake (endpoint asymptotics of the definition,
    H1^(2)(z) ~ sqrt(2/(pi z)) e^{-i(z - 3 pi/4)}): amplitude ``c |X|^{-3/2}`` with
    ``c = -((1 -+ M)/4) sqrt(2M/(pi kappa)) e^{3 pi i/4}`` and phase
    ``e^{i kappa M X/(1 - M)}`` upstream, ``e^{-i kappa M X/(1 + M)}`` downstream."""
    amplitude = -0.25 * np.sqrt(2 * mach / (np.pi * kappa)) * np.exp(0.75j * np.pi)
    up = (1 - mach) * np.exp(1j * kappa * mach * x / (1 - mach))
    down = (1 + mach) * np.exp(-1j * kappa * mach * x / (1 + mach))
    return amplitude * np.abs(x) ** -1.5 * np.where(x < 0, up, down)


@pytest.mark.parametrize(("kappa", "mach"), [(0.7, 0.0), (0.7, 0.3), (2.0, 0.7), (0.2, 0.9)])
def test_wake_limit_and_far_field(kappa, mach):
    """``e^{i kappa X} F2D -> -kappa/2`` as X -> +inf for every M (the exact value,
    ``(beta^2/4pi) FP Int g e^{i a xi} = (beta^2/4pi)(-2 pi kappa/beta^2)``); beyond the
    wake term F2D decays like |X|^{-3/2} with the phases of ``_far_terms`` (M > 0), like
    ``-i/(2 pi kappa X^2)`` at M = 0. The relative corrections are O(1/q)."""
    q = np.array([-1e4, -3e3, 3e3, 1e4])
    x = q / kappa
    f = kbar2d(x, kappa, mach)
    wake = np.where(x > 0, -0.5 * kappa * np.exp(-1j * kappa * x), 0.0)
    down = x > 0
    assert np.all(np.abs(f[down] * np.exp(1j * kappa * x[down]) + 0.5 * kappa) < 1e-5 * kappa)
    beyond = f - wake
    lead = _far_terms(x, kappa, mach) if mach > 0 else -0.5j / (np.pi * kappa * x**2)
    rel = np.abs(beyond / lead - 1.0)
    # so that, downstream, e^{i kappa X} (F2D - lead) + kappa/2 = O(|lead| / q) ~ 1e-11 kappa
    assert np.all(rel < 10.0 / np.abs(q)), rel


# --------------------------------------------------------------------------
# Rows, broadcasting, arguments, speed
# --------------------------------------------------------------------------


def test_row_any_order_matches_single_points():
    """The cumulative pass gives every point its own integral: shuffled, repeated
    offsets equal one-point evaluations."""
    rng = np.random.default_rng(7)
    x = rng.permutation(np.concatenate([_row(q_max=40.0, n=30), [2.5, 2.5, -0.3]])) / 1.3
    row = remainder_row(x, 1.3, 0.85)
    single = np.array([remainder_row([xi], 1.3, 0.85)[0] for xi in x])
    np.testing.assert_allclose(row, single, rtol=1e-12, atol=1e-14)


def test_broadcasting():
    """ufunc-like broadcasting, grouped by (kappa, M) rows."""
    x = np.array([-2.0, -0.1, 0.4, 3.0])[:, None, None]
    kappa = np.array([0.0, 0.5, 4.0])[None, :, None]
    mach = np.array([0.0, 0.6])[None, None, :]
    got = kbar2d(x, kappa, mach)
    assert got.shape == (4, 3, 2)
    for j, k in enumerate(kappa.ravel()):
        for m_index, m in enumerate(mach.ravel()):
            np.testing.assert_allclose(got[:, j, m_index], kbar2d(x.ravel(), k, m), rtol=1e-14)
    assert remainder(1.0, 0.5, 0.5).shape == ()
    assert remainder_row(np.ones((2, 3)), 0.5, 0.5).shape == (2, 3)


@pytest.mark.parametrize(
    ("x", "kappa", "mach"),
    [
        (0.0, 0.5, 0.5),
        ([1.0, 0.0], 0.5, 0.5),
        (np.nan, 0.5, 0.5),
        (np.inf, 0.5, 0.5),
        (1.0j, 0.5, 0.5),
        (1.0, -0.1, 0.5),
        (1.0, np.nan, 0.5),
        (1.0, 0.5, 1.0),
        (1.0, 0.5, 1.2),
        (1.0, 0.5, -0.1),
        (1.0, 0.5, np.nan),
    ],
)
def test_bad_arguments(x, kappa, mach):
    for func in (kbar2d, remainder, remainder_row):
        with pytest.raises(ValueError):
            func(x, kappa, mach)


def test_row_needs_scalars():
    with pytest.raises(ValueError):
        remainder_row([1.0, 2.0], [0.5, 0.6], 0.5)


def test_row_speed():
    """400 offsets, both signs, at the hardest Mach number: well under 0.5 s
    (about 5 ms measured)."""
    x = _row(n=200)
    remainder_row(x, 1.0, 0.95)  # warm the node caches
    start = time.perf_counter()
    remainder_row(x, 1.0, 0.95)
    assert time.perf_counter() - start < 0.5

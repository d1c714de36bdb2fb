"""Oscillatory loads of an AR = 2 rectangular wing at M = 0.5, k = 0.5 against panelaero's
doublet lattice on the identical box layout, and their convergence under refinement.

Heave (Z = 1, up) and pitch (one radian nose up about the mid-chord) on full-span grids of
8 x 8, 16 x 16 and 32 x 32 boxes per half span; CL per unit heave amplitude h/c and per
radian of pitch, CM about the mid-chord. panelaero's matrix is VLM + DLM(quartic)
(:func:`houbolt_tables.interop.panelaero.normalwash_matrix`), as in tests/test_matrix.py.
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest

from houbolt_tables import (
    BoxGrid,
    Planform,
    lift_coefficient,
    load_table,
    moment_coefficient,
    normalwash_matrix,
    rigid_modes,
    solve,
)
from houbolt_tables.interop import panelaero

MACH, K, CHORD = 0.5, 0.5, 1.0
AXIS = 0.5 * CHORD  # pitch and moment axis: the mid-chord
WING = Planform.rectangle(CHORD, 1.0)  # semispan 1: aspect ratio 2
AREA = 2 * WING.area
BOXES = (8, 16, 32)  # chordwise = spanwise boxes per half span


@pytest.fixture(scope="module")
def table():
    return load_table()


def difference_cover(count: int) -> np.ndarray:
    """Strips 0..count-1 whose pairwise differences take every value 0..count-1.

    ``0..b-1`` and then every b-th strip from ``2b-1``, with b about sqrt(count): some
    2 sqrt(count) strips instead of count.
    """
    b = math.isqrt(count - 1) + 1
    marks = set(range(b)) | set(range(2 * b - 1, count, b)) | {count - 1}
    return np.array(sorted(marks))


def panelaero_matrix(grid: BoxGrid, mach: float, k: float) -> np.ndarray:
    """panelaero's VLM + DLM(quartic) normalwash matrix of a rectangular grid (``k`` on
    ``CHORD``).

    Computed on a difference cover of the strips and spread over all strip pairs: on a
    planar grid whose strips all have the same boxes, every entry depends only on the
    strip offset and the two chordwise positions, and panelaero evaluates each entry from
    that pair's relative geometry alone. Of 64 strips the cover holds 15 (1.4 s instead
    of 34 s for the 2048-box grid); ``test_panelaero_matrix_from_a_difference_cover`` checks
    it against the direct call.
    """
    strips = grid.strip - grid.strip.min()
    count = int(strips.max()) + 1
    per_strip = grid.size // count
    marks = difference_cover(count)
    keep = np.isin(strips, marks)
    fields = ("load_points", "downwash_points", "areas", "chords", "strip")
    cover = dataclasses.replace(grid, **{name: getattr(grid, name)[keep] for name in fields})
    a = panelaero.normalwash_matrix(cover, mach=mach, k=k, ref_chord=CHORD)
    blocks = a.reshape(len(marks), per_strip, len(marks), per_strip)
    # For each strip offset, one pair of covered strips (receiving, loaded) that has it.
    receiving = np.full(2 * count - 1, -1)
    loaded = np.full(2 * count - 1, -1)
    offset = marks[:, None] - marks[None, :] + count - 1
    receiving[offset], loaded[offset] = np.indices(offset.shape)
    assert np.all(receiving >= 0), "the strips chosen miss an offset"
    pair = np.arange(count)[:, None] - np.arange(count)[None, :] + count - 1
    c = np.arange(per_strip)
    spread = blocks[
        receiving[pair][:, None, :, None],
        c[None, :, None, None],
        loaded[pair][:, None, :, None],
        c[None, None, None, :],
    ]
    return spread.reshape(grid.size, grid.size)


def coefficients(grid: BoxGrid, dcp: np.ndarray) -> np.ndarray:
    """[[CL heave, CL pitch], [CM heave, CM pitch]] from the pressures of the two modes."""
    return np.array(
        [
            lift_coefficient(grid, dcp, AREA),
            moment_coefficient(grid, dcp, AREA, CHORD, x_axis=AXIS),
        ]
    )


@pytest.fixture(scope="module")
def results(table):
    """Per half-span box count: (ours, panelaero's) coefficients at M = 0.5, k = 0.5."""
    out = {}
    for n in BOXES:
        grid = WING.grid(n, n)
        w = rigid_modes(grid, x_axis=AXIS).downwash(K, CHORD)
        ours = solve(grid, table, w, mach=MACH, k=K, ref_chord=CHORD)
        theirs = np.linalg.solve(panelaero_matrix(grid, MACH, K), w)
        out[n] = coefficients(grid, ours), coefficients(grid, theirs)
    return out


def test_panelaero_matrix_from_a_difference_cover():
    grid = WING.grid(8, 8)  # 16 strips, 7 of them in the cover
    direct = panelaero.normalwash_matrix(grid, mach=MACH, k=K, ref_chord=CHORD)
    # Measured bitwise equal (the strip centres are multiples of the strip width, so the
    # relative coordinates round alike); the tolerance allows for round-off all the same.
    np.testing.assert_allclose(panelaero_matrix(grid, MACH, K), direct, rtol=1e-13)


@pytest.mark.parametrize("n", BOXES)
def test_agrees_with_the_doublet_lattice(results, n):
    ours, theirs = results[n]
    # Measured relative differences (CL heave, CL pitch, CM heave, CM pitch):
    # 8 x 8: 4.2e-3, 4.0e-3, 3.4e-3, 3.3e-3; 16 x 16: 2.0e-3, 1.9e-3, 1.6e-3, 1.6e-3;
    # 32 x 32: 1.1e-3, 1.1e-3, 1.0e-3, 1.0e-3. The issue asks for 1 %; 0.5 % holds at
    # every grid with a fifth to spare at the coarsest.
    rel = np.abs(ours - theirs) / np.abs(theirs)
    assert rel.max() < 5e-3


def test_the_two_codes_meet_as_the_strips_narrow(results):
    """The codes differ on the load strip, where the doublet lattice fits the kernel across
    the strip by a polynomial (docs/theory.md §7); the fit's error falls with the strip
    reduced frequency 2 k lambda / c, so the difference falls with the strip width."""
    first, last = (np.abs(results[n][0] - results[n][1]) / np.abs(results[n][1]) for n in (8, 32))
    # Measured: 3.4 to 3.6 times smaller on 32 x 32 than on 8 x 8 (first order: 4).
    assert np.all(first / last > 2.5)


def test_converges_at_first_order(results):
    """Halving the boxes roughly halves the change: first order in the box size, as
    Scheme I is (docs/theory.md §7), and small by the finest grid."""
    change = [results[b][0] - results[a][0] for a, b in itertools.pairwise(BOXES)]
    ratio = np.abs(change[0]) / np.abs(change[1])
    # Measured (CL heave, CL pitch, CM heave, CM pitch): 1.78, 1.63, 1.99, 2.52; second
    # order would give 4, no convergence 1.
    assert np.all((ratio > 1.5) & (ratio < 3.0))
    # At first order the last change estimates the remaining error of 32 x 32 (the
    # Richardson correction): measured 0.56 % to 0.72 %.
    assert np.all(np.abs(change[1]) / np.abs(results[32][0]) < 1e-2)


def test_zero_frequency_limit(table):
    """The k-sequence path: its k = 0 slice is panelaero's vortex lattice, and the first
    k > 0 (the table, not the closed form) continues it, to first order in k."""
    grid = WING.grid(8, 8)
    ks = [0.0, 1e-3]
    stack = normalwash_matrix(grid, table, mach=MACH, k=ks, ref_chord=CHORD)[0]
    modes = rigid_modes(grid, x_axis=AXIS)
    (steady, small) = (
        coefficients(grid, np.linalg.solve(a, modes.downwash(k, CHORD)))
        for a, k in zip(stack, ks, strict=True)
    )
    vlm = coefficients(
        grid, np.linalg.solve(panelaero_matrix(grid, MACH, 0.0), modes.downwash(0.0, CHORD))
    )
    # Pitch: the same matrix as the vortex lattice (measured 7e-16 relative).
    np.testing.assert_allclose(steady[:, 1], vlm[:, 1], rtol=1e-10)
    # Quasi-steady heave: w/U = 2ik is an angle of attack -2ik, so CL -> -2ik CL_alpha.
    # Measured 5.3e-4 at k = 1e-3 (5.3e-5 at 1e-4: first order in k).
    assert small[0, 0] / (-2j * ks[1]) == pytest.approx(vlm[0, 1], rel=1e-3)
    # And the table path meets panelaero's doublet lattice there (measured 1.6e-6).
    dlm = np.linalg.solve(panelaero_matrix(grid, MACH, ks[1]), modes.downwash(ks[1], CHORD))
    np.testing.assert_allclose(small, coefficients(grid, dlm), rtol=1e-5)

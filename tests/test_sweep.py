"""Frequency sweeps past the LU (houbolt_tables.aero.sweep): block GMRES preconditioned by
one single-precision factorization per segment of the k list, against double-precision
LU solves of the same systems."""

import numpy as np
import pytest
from scipy.linalg import lu_factor, lu_solve, solve

import houbolt_tables as ht
from houbolt_tables.aero import sweep


@pytest.fixture(scope="module")
def table():
    return ht.load_table()


def _system(n=300, m=6, seed=3):
    rng = np.random.default_rng(seed)
    a = np.eye(n) * n**0.5 + rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
    b = rng.standard_normal((n, m)) + 1j * rng.standard_normal((n, m))
    return a, b, rng


def test_block_gmres_solves_a_system_its_preconditioner_only_approximates():
    a, b, rng = _system()
    near = a + 0.05 * (rng.standard_normal(a.shape) + 1j * rng.standard_normal(a.shape))
    lu = lu_factor(near.astype(np.complex64))

    def precondition(v):
        return lu_solve(lu, v.astype(np.complex64))

    x, blocks, ok = sweep.block_gmres(lambda v: a @ v, precondition, b, tol=1e-11)
    exact = solve(a, b)
    assert ok and 2 <= blocks <= sweep.MAX_BLOCKS
    assert np.abs(x - exact).max() <= 1e-9 * np.abs(exact).max()
    # Its residual test is each column's own: the residuals are within the tolerance.
    residual = np.linalg.norm(b - a @ x, axis=0) / np.linalg.norm(b, axis=0)
    assert residual.max() <= 2e-11


def test_block_gmres_takes_repeated_and_nil_right_hand_sides():
    a, b, _ = _system(m=3)
    b = np.column_stack([b, b[:, 0], np.zeros(len(b))])
    lu = lu_factor(a.astype(np.complex64))
    x, _, ok = sweep.block_gmres(lambda v: a @ v, lambda v: lu_solve(lu, v.astype(np.complex64)), b)
    assert ok
    exact = solve(a, b)
    assert np.abs(x - exact).max() <= 1e-8 * np.abs(exact).max()
    assert np.all(x[:, 4] == 0.0)


def test_a_guess_worse_than_none_is_dropped_and_an_exact_one_kept():
    a, b, _ = _system()
    lu = lu_factor(a.astype(np.complex64))

    def precondition(v):
        return lu_solve(lu, v.astype(np.complex64))

    x, _, ok = sweep.block_gmres(lambda v: a @ v, precondition, b, guess=1e6 * b)
    assert ok and np.abs(x - solve(a, b)).max() <= 1e-8 * np.abs(x).max()
    exact = solve(a, b)
    again, blocks, ok = sweep.block_gmres(lambda v: a @ v, precondition, b, guess=exact)
    assert ok and blocks == 0 and np.array_equal(again, exact)


def test_segments_span_at_most_their_phase_and_are_greedy():
    ks = np.sort(np.random.default_rng(0).uniform(0.01, 3.0, 40))
    length, chord, mach = 2.5, 1.0, 0.6
    per_k = 2 * length / (chord * (1 - mach))
    plan = sweep.segments(ks, length=length, ref_chord=chord, mach=mach)
    seen = []
    for i, segment in enumerate(plan):
        members = sorted(segment.order)
        assert members == list(range(members[0], members[-1] + 1))
        assert (ks[members[-1]] - ks[members[0]]) * per_k <= sweep.SEGMENT_PHASE
        if i + 1 < len(plan):  # the next k would not have fitted
            assert (ks[members[-1] + 1] - ks[members[0]]) * per_k > sweep.SEGMENT_PHASE
        # The reference first (the member nearest the middle), then up, then down.
        ref = segment.order[0]
        middle = 0.5 * (ks[members[0]] + ks[members[-1]])
        assert abs(ks[ref] - middle) == np.abs(ks[members] - middle).min()
        up = [j for j in segment.order[1:] if j > ref]
        down = [j for j in segment.order[1:] if j < ref]
        assert segment.order == (ref, *sorted(up), *sorted(down, reverse=True))
        seen += members
    assert seen == list(range(len(ks)))
    # A run of whole segments is cut into the same segments.
    first = sorted(plan[1].order)[0]
    last = sorted(plan[3].order)[-1]
    again = sweep.segments(ks[first : last + 1], length=length, ref_chord=chord, mach=mach)
    assert [tuple(j + first for j in s.order) for s in again] == [s.order for s in plan[1:4]]


def _wing(chordwise=12, spanwise=14):
    grid = ht.Planform.trapezoid(1.0, 0.5, 2.0, sweep_le_deg=25.0).grid(
        chordwise, spanwise, symmetry=ht.Symmetry.SYMMETRIC
    )

    def shapes(x, y):
        eta = y / 2.0
        return np.column_stack(
            [eta**2, eta**3, -(x - 0.4) * eta, -(x - 0.4) * eta**2, np.ones_like(x)]
        )

    return grid, ht.Modes.from_function(grid, shapes)


# Unsorted, with k = 0 and a repeated k, and beyond one segment's phase.
KS = [0.6, 0.0, 0.2, 0.003, 0.2, 1.1, 0.35, 2.5, 0.05]


def test_krylov_q_is_the_direct_q(table):
    grid, modes = _wing()
    kwargs = dict(mach=[0.3, 0.85], k=KS, ref_chord=1.0)
    direct = ht.generalized_aero_forces(modes, table, solver="direct", **kwargs)
    krylov = ht.generalized_aero_forces(modes, table, solver="krylov", **kwargs)
    assert np.abs(krylov - direct).max() <= 1e-8 * np.abs(direct).max()
    assert np.array_equal(krylov[:, 2], krylov[:, 4])  # one solve for a repeated k
    assert not np.imag(krylov[:, 1]).any()  # k = 0: a real system, solved as one
    # Below KRYLOV_FROM unknowns "auto" is the direct path, to the bit.
    assert grid.size < sweep.KRYLOV_FROM
    assert np.array_equal(ht.generalized_aero_forces(modes, table, **kwargs), direct)


@pytest.mark.parametrize("blocks", [1, 2])
def test_a_k_that_does_not_converge_is_refactorized_or_solved_directly(table, monkeypatch, blocks):
    _, modes = _wing()
    kwargs = dict(mach=0.5, k=KS, ref_chord=1.0)
    direct = ht.generalized_aero_forces(modes, table, solver="direct", **kwargs)
    monkeypatch.setattr(sweep, "MAX_BLOCKS", blocks)
    krylov = ht.generalized_aero_forces(modes, table, solver="krylov", **kwargs)
    assert np.abs(krylov - direct).max() <= 1e-8 * np.abs(direct).max()


def test_flutter_from_krylov_q_is_flutter_from_direct_q(table):
    # A wing on heave and pitch springs, its c.g. 0.1 aft of the axis: flutter near 109 at
    # k 0.095, in the k list.
    grid, _ = _wing()
    modes = ht.rigid_modes(grid, 0.5)
    m, xa, ra2, wa = 50.0, 0.1, 0.06, 30.0
    mass = np.array([[m, -m * xa], [-m * xa, m * ra2]])  # pitch Z = -(x - x_axis)
    model = ht.StructuralModel(mass, np.diag([m * (wa / 2.5) ** 2, m * ra2 * wa**2]), modes)
    from houbolt_tables.aeroelastic.flutter import flutter_from_forces

    ks = np.linspace(0.0, 1.5, 16)
    points = []
    for solver in ("direct", "krylov"):
        q = ht.generalized_aero_forces(modes, table, mach=0.5, k=ks, ref_chord=1.0, solver=solver)
        result = flutter_from_forces(model, ks, q, density=1.225, mach=0.5, ref_chord=1.0,
                                     velocities=np.linspace(10.0, 300.0, 60))  # fmt: skip
        points.append((result.flutter_speed, result.flutter_frequency))
    (v_direct, w_direct), (v_krylov, w_krylov) = points
    assert 100.0 < v_direct < 120.0
    assert abs(v_krylov - v_direct) <= 1e-5 * v_direct
    assert abs(w_krylov - w_direct) <= 1e-5 * w_direct


def test_an_unknown_solver_is_refused(table):
    _, modes = _wing(4, 4)
    with pytest.raises(ValueError, match=r"solver must be one of \('auto', 'direct', 'krylov'\)"):
        ht.generalized_aero_forces(modes, table, mach=0.5, k=0.2, ref_chord=1.0, solver="gmres")


def test_the_next_matrix_filled_meanwhile_is_the_same_and_a_fill_error_reaches_the_caller():
    def fill(out, k):
        if k > 2.5:
            raise ValueError(f"k = {k}: no such matrix")
        out[...] = k * np.arange(9.0).reshape(3, 3) + 1j

    ks = [0.5, 1.0, 2.0, 0.0]
    alone = [m.copy() for m in sweep._matrices(fill, 3, ks, ahead=False)]
    ahead = [m.copy() for m in sweep._matrices(fill, 3, ks, ahead=True)]
    assert all(np.array_equal(a, b) for a, b in zip(alone, ahead, strict=True))
    with pytest.raises(ValueError, match=r"^k = 3\.0: no such matrix$"):
        list(sweep._matrices(fill, 3, [1.0, 3.0], ahead=True))

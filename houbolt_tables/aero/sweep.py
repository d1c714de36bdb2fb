"""The normalwash equations over a list of reduced frequencies: one factorization for many k.

A frequency sweep (the generalized forces at 20 k of a p-k analysis) solves
``A(M, k) X = W(k)`` at every k of a list. A dense LU per k costs ``N^3/3`` complex
operations: above :data:`KRYLOV_FROM` unknowns most of the sweep (1,600 boxes: 0.11 s
against the fill's 0.02 s), and out of reach at 10,000. Yet the matrices of neighbouring
k differ little: the kernel's k-dependence is a phase ``omega r / U`` over the distances r
between boxes, and its singular near field, which sets the matrix's character, does not
depend on k at all. So one factorization serves many k as a preconditioner:

1. The sorted k list is cut into segments (:func:`segments`), each spanning a phase
   ``2 dk L / (c (1 - M))`` of at most :data:`SEGMENT_PHASE` over the grid's extent L
   (the longest distance between its points and their images; ``1/(1 - M)`` is the
   upstream phase speed's factor of the subsonic kernel).
2. In each segment the matrix of its middle k is factorized once, in single precision
   (complex64: half the time and memory of the double LU).
3. Every k of the segment is solved in double precision by block GMRES with all its
   right-hand sides at once (:func:`block_gmres`), right-preconditioned by that
   factorization and started from the solutions already found, extrapolated in k; for the
   middle k itself this is iterative refinement of the single-precision solve.

Each k stops where every column's residual is below :data:`TOLERANCE` of its right-hand
side, in double precision: the solutions then agree with a double LU's to about
``cond(A) TOLERANCE`` (Q within 1e-10 of its largest entry on the bench's wing, where the
requirement is 1e-8). A k whose iteration does not converge within :data:`MAX_BLOCKS`
blocks gets a factorization of its own, which then serves the rest of its segment; one
that fails even so is solved by a double LU. The plan depends only on the k list, the
Mach number and the grid, so a batch of whole segments (a Dask worker's share) gives the
numbers of the whole list in one process, bit for bit. k = 0, whose matrix and
right-hand sides are real, is solved by a real single-precision LU refined in double
precision (a real double LU on the direct path: a quarter of the complex one).

Below :data:`KRYLOV_FROM` unknowns the LU is cheap next to the iterations' passes over
the matrix and their Python overhead, and each k is factorized in double precision as
before (docs/theory.md §15 gives the measurements).
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import NDArray

from houbolt_tables._threads import blas_threads, one_blas_thread

if TYPE_CHECKING:
    from houbolt_tables.aero.normalwash import MatrixAssembly
    from houbolt_tables.surfaces.grid import BoxGrid

__all__ = [
    "KRYLOV_FROM",
    "MAX_BLOCKS",
    "PASS_THREADS_FROM",
    "SEGMENT_PHASE",
    "SOLVERS",
    "TOLERANCE",
    "Segment",
    "batches",
    "block_gmres",
    "check_solver",
    "extent",
    "matrices_held",
    "segments",
    "solve_sweep",
    "threads",
    "uses_krylov",
]

#: Unknowns from which a sweep uses the preconditioned Krylov solves (``solver="auto"``).
KRYLOV_FROM = 600
#: Largest phase ``2 dk L / (c (1 - M))`` across one segment, radians.
SEGMENT_PHASE = 2.0 * np.pi
#: Relative residual of each column at which an iteration stops.
TOLERANCE = 1e-9
#: Most blocks of Krylov vectors (each one pass over the matrix) before a k is refactorized.
MAX_BLOCKS = 24
#: The ways of solving a sweep: by the size (``auto``), a double LU per k, or Krylov.
SOLVERS = ("auto", "direct", "krylov")
#: Unknowns from which the Krylov iterations' passes over the matrix run on the BLAS's
#: own threads (:func:`threads`).
PASS_THREADS_FROM = 3000

Solver = Literal["auto", "direct", "krylov"]
RightHandSides = Callable[[float], NDArray[np.complex128]]


@dataclass(frozen=True)
class Segment:
    """k values solved with one factorization: ``order[0]`` is the reference (the middle
    k), then those above it ascending, then those below descending (indices into the
    sorted distinct k)."""

    order: tuple[int, ...]


def extent(grid: BoxGrid) -> float:
    """The longest distance between the grid's load and downwash points, their mirror
    images included on a grid with a symmetry plane: the bounding box's diagonal."""
    points = np.vstack([grid.load_points_3d, grid.downwash_points_3d])
    if grid.symmetric:
        points = np.vstack([points, points * np.array([1.0, -1.0, 1.0])])
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


def segments(
    ks: Sequence[float] | NDArray, *, length: float, ref_chord: float, mach: float
) -> tuple[Segment, ...]:
    """Cut the sorted, distinct, positive ``ks`` into segments of one factorization each.

    Greedy from the lowest k: a segment takes each next k while the phase
    ``2 (k - k_first) length / (ref_chord (1 - mach))`` stays within
    :data:`SEGMENT_PHASE`. Whole segments of a list are segments of any run of them,
    which is what lets a batch of them reproduce the whole list's numbers.

    Examples
    --------
    >>> [s.order for s in segments([0.1, 0.2, 0.3, 2.0], length=1.0, ref_chord=1.0, mach=0.5)]
    [(1, 2, 0), (3,)]
    """
    ks = np.asarray(ks, dtype=float)
    if np.any(np.diff(ks) <= 0) or np.any(ks <= 0):
        raise ValueError("segments: ks must be positive and strictly increasing")
    per_k = 2.0 * length / (ref_chord * (1.0 - mach))
    out, start = [], 0
    while start < len(ks):
        stop = start + 1
        while stop < len(ks) and (ks[stop] - ks[start]) * per_k <= SEGMENT_PHASE:
            stop += 1
        middle = 0.5 * (ks[start] + ks[stop - 1])
        ref = start + int(np.argmin(np.abs(ks[start:stop] - middle)))
        out.append(Segment((ref, *range(ref + 1, stop), *range(ref - 1, start - 1, -1))))
        start = stop
    return tuple(out)


def check_solver(solver: object) -> Solver:
    """``solver``, if it is one of :data:`SOLVERS`; a ValueError naming them otherwise."""
    if solver not in SOLVERS:
        raise ValueError(f"solver must be one of {SOLVERS}, got {solver!r}")
    return solver  # type: ignore[return-value]


def uses_krylov(size: int, solver: Solver) -> bool:
    """Whether a sweep of ``size`` unknowns is solved by Krylov iterations."""
    check_solver(solver)
    return solver == "krylov" or (solver == "auto" and size >= KRYLOV_FROM)


def threads(size: int, solver: Solver) -> contextlib.AbstractContextManager:
    """The BLAS threads to run a sweep of ``size`` unknowns under, its callers' work on
    each solution included: on the direct path
    :func:`houbolt_tables._threads.blas_threads`; on the Krylov path one thread, but for
    the factorizations and, from :data:`PASS_THREADS_FROM` unknowns, the passes over the
    matrix. A BLAS thread left spinning after a call on two slows the next matrix fill
    (the package's own threads) for its spin's length: on the bench's 1,600 boxes the
    fills took 70-116 ms inside the sweep against 34 ms alone, 38-65 ms with the BLAS
    on one thread throughout; a pass over 1,600 unknowns gains 3 ms on two threads, one
    over 6,400 gains 50 ms (93 against 126-132 ms, 10 columns), more than its fill loses."""
    return one_blas_thread() if uses_krylov(size, solver) else blas_threads(size)


def matrices_held(size: int, columns: int, solver: Solver) -> float:
    """Complex128 matrices' worth of memory a sweep of ``columns`` right-hand sides holds:
    its one matrix, and with Krylov a second (the next k's, filled meanwhile), two
    single-precision factorizations (the reference's and, after a refactorization, its
    side's) and the blocks of Krylov vectors (two sets of up to MAX_BLOCKS + 1 blocks of
    ``columns``)."""
    if not uses_krylov(size, solver):
        return 1.0
    return 3.0 + 2.0 * (MAX_BLOCKS + 1) * columns / size


def _plan(
    grid: BoxGrid, ks: NDArray, *, ref_chord: float, mach: float, krylov: bool
) -> tuple[NDArray[np.float64], NDArray[np.int64], list[list[int]]]:
    """The sorted distinct k, each k's place among them, and the order they are solved
    in, as units of one factorization each: every k = 0 alone first (a real system), then
    the :func:`segments` (Krylov) or each k alone (a double LU each)."""
    values, where = np.unique(np.asarray(ks, dtype=float), return_inverse=True)
    zeros = int(np.sum(values <= 0.0))  # sorted: the k = 0 come first
    if krylov:
        plan = segments(values[zeros:], length=extent(grid), ref_chord=ref_chord, mach=mach)
        rest = [[zeros + i for i in segment.order] for segment in plan]
    else:
        rest = [[i] for i in range(zeros, len(values))]
    return values, where, [[i] for i in range(zeros)] + rest


def batches(
    grid: BoxGrid,
    ks: NDArray[np.float64],
    parts: int,
    *,
    ref_chord: float,
    mach: float,
    solver: Solver = "auto",
) -> list[NDArray[np.int64]]:
    """Positions in ``ks`` for ``parts`` batches of nearly equal work, each of whole
    segments (and so solved as in the whole list): for a sweep on ``grid`` split over
    workers."""
    krylov = uses_krylov(grid.size, solver)
    _, where, units = _plan(grid, ks, ref_chord=ref_chord, mach=mach, krylov=krylov)
    out = []
    for group in np.array_split(np.arange(len(units)), min(parts, len(units))):
        members = [i for unit in group for i in units[unit]]
        out.append(np.flatnonzero(np.isin(where, members)))
    return out


def block_gmres(
    matvec: Callable[[NDArray], NDArray],
    precondition: Callable[[NDArray], NDArray],
    rhs: NDArray[np.complex128],
    guess: NDArray[np.complex128] | None = None,
    *,
    tol: float = TOLERANCE,
    max_blocks: int = MAX_BLOCKS,
) -> tuple[NDArray[np.complex128], int, bool]:
    """Solve ``A X = rhs`` (N, m) by right-preconditioned block GMRES (Saad, *Iterative
    Methods for Sparse Linear Systems*, 2nd ed., §6.12, with §9.3's right preconditioning).

    Parameters
    ----------
    matvec : callable
        ``V -> A @ V`` for blocks V (N, r), in double precision.
    precondition : callable
        ``V -> M^-1 V`` with M close to A.
    rhs : ndarray (N, m)
        The right-hand sides, all solved at once (each block step is one pass over A);
        complex, or real (float64) where A and the preconditioner are real too.
    guess : ndarray (N, m), optional
        A starting solution; dropped if its residual is larger than ``rhs`` itself.
    tol : float
        Stop when every column's residual is below ``tol`` times that column's norm.
    max_blocks : int
        Most blocks of Krylov vectors (matrix passes).

    Returns
    -------
    X : ndarray (N, m)
    blocks : int
        The passes taken (0 if the guess already satisfied ``tol``).
    converged : bool
        Whether every column met ``tol``; if not, X is the best found in the space.

    Examples
    --------
    >>> a = np.diag([1.0, 2.0, 3.0]) + 0.1j
    >>> x, blocks, ok = block_gmres(lambda v: a @ v, lambda v: v, np.eye(3, 2) + 0j)
    >>> ok, blocks <= 3, bool(np.allclose(a @ x, np.eye(3, 2)))
    (True, True, True)
    """
    from scipy.linalg import lstsq, qr, svd

    scale = np.linalg.norm(rhs, axis=0)
    scale[scale == 0.0] = 1.0
    x = np.zeros_like(rhs)
    residual = rhs
    if guess is not None:
        tried = rhs - matvec(guess)
        if np.linalg.norm(tried) < np.linalg.norm(rhs):
            x, residual = guess.copy(), tried
    if np.max(np.linalg.norm(residual, axis=0) / scale) <= tol:
        return x, 0, True
    # The residual block's orthonormal basis: its rank r may be below m (modes whose
    # downwash repeats, or is nil), and the blocks then have r columns.
    u, s, vh = svd(residual, full_matrices=False)
    r = max(1, int(np.sum(s > 1e-14 * s[0])))
    n, m = rhs.shape
    kind = rhs.dtype  # complex, or real for a real system (k = 0)
    basis = np.empty((n, (max_blocks + 1) * r), dtype=kind)
    directions = np.empty((n, max_blocks * r), dtype=kind)
    hessenberg = np.zeros(((max_blocks + 1) * r, max_blocks * r), dtype=kind)
    basis[:, :r] = u[:, :r]
    start = np.zeros(((max_blocks + 1) * r, m), dtype=kind)
    start[:r] = s[:r, None] * vh[:r]
    converged, blocks = False, 0
    for j in range(max_blocks):
        blocks = j + 1
        done, new = slice(0, (j + 1) * r), slice(j * r, (j + 1) * r)
        directions[:, new] = precondition(basis[:, new])
        w = matvec(directions[:, new])
        # Classical Gram-Schmidt twice: orthogonal to rounding, in two BLAS-3 passes.
        h = basis[:, done].conj().T @ w
        w -= basis[:, done] @ h
        again = basis[:, done].conj().T @ w
        w -= basis[:, done] @ again
        q, top = qr(w, mode="economic", check_finite=False)
        hessenberg[done, new] = h + again
        hessenberg[(j + 1) * r : (j + 2) * r, new] = top
        rows, cols = (j + 2) * r, (j + 1) * r
        y = lstsq(hessenberg[:rows, :cols], start[:rows], check_finite=False)[0]
        misfit = start[:rows] - hessenberg[:rows, :cols] @ y
        if np.max(np.linalg.norm(misfit, axis=0) / scale) <= tol:
            converged = True
            break
        # A block that is (nearly) nil: the space holds all it can give.
        if np.min(np.abs(np.diag(top))) <= 1e-14 * np.abs(hessenberg[:rows, :cols]).max():
            break
        basis[:, (j + 1) * r : (j + 2) * r] = q
    x = x + directions[:, : blocks * r] @ y
    return x, blocks, converged


def solve_sweep(
    assembly: MatrixAssembly,
    mach: float,
    ks: NDArray[np.float64],
    rhs: RightHandSides,
    *,
    solver: Solver = "auto",
) -> Iterator[tuple[NDArray[np.int64], NDArray[np.complex128]]]:
    """Solve ``A(M, k) X = rhs(k)`` at every k of ``ks`` (module docstring).

    Parameters
    ----------
    assembly : MatrixAssembly
        The grid's matrices (:class:`houbolt_tables.aero.normalwash.MatrixAssembly`), whose
        lists hold ``mach`` and every k of ``ks``.
    mach : float
        The Mach number.
    ks : ndarray
        Reduced frequencies, >= 0, in any order, repeats allowed.
    rhs : callable
        ``k -> (N, m)`` right-hand sides.
    solver : {"auto", "direct", "krylov"}
        ``auto``: Krylov from :data:`KRYLOV_FROM` unknowns, a double LU per k below.

    Yields
    ------
    indices : ndarray of int
        The positions in ``ks`` of one distinct k (each solved once).
    X : ndarray (N, m)
        Its solution (a fresh array).
    """
    size = assembly.grid.size
    krylov = uses_krylov(size, solver)

    def fill(out: NDArray[np.complex128], k: float) -> None:
        assembly.fill(out, mach, k)

    values, where, units = _plan(
        assembly.grid, ks, ref_chord=assembly.ref_chord, mach=mach, krylov=krylov
    )
    order = [float(values[i]) for unit in units for i in unit]
    matrices = _matrices(fill, size, order, ahead=krylov)
    for unit in units:
        if values[unit[0]] == 0.0:  # its own real system
            steady = _steady_iterate if krylov else _steady_solve
            yield np.flatnonzero(where == unit[0]), steady(next(matrices), rhs(0.0))
            continue
        run = _Run(rhs) if krylov else None
        for i in unit:
            kk, matrix = float(values[i]), next(matrices)
            x = run.solve(kk, matrix) if run is not None else _solve_in_place(matrix, rhs(kk))
            yield np.flatnonzero(where == i), x


def _matrices(
    fill: Callable[[NDArray, float], None], size: int, ks: list[float], *, ahead: bool
) -> Iterator[NDArray[np.complex128]]:
    """The matrix of each k of ``ks`` in turn, filled; ``ahead``, the next one's is filled
    (into a second buffer, on a thread of its own) while the caller solves the current one.

    A Krylov iteration runs on one BLAS thread and the fill on the package's threads, so
    the two share the cores instead of taking turns (each k's fill had come between its
    iterations). The caller must be done with a matrix when it asks for the next."""
    if not ahead or len(ks) < 2:
        matrix = np.empty((size, size), dtype=complex)
        for k in ks:
            fill(matrix, k)
            yield matrix
        return
    from concurrent.futures import ThreadPoolExecutor

    buffers = [np.empty((size, size), dtype=complex) for _ in range(2)]
    with ThreadPoolExecutor(max_workers=1, thread_name_prefix="houbolt-tables-fill") as pool:
        job = pool.submit(fill, buffers[0], ks[0])
        for n in range(len(ks)):
            job.result()
            if n + 1 < len(ks):
                job = pool.submit(fill, buffers[(n + 1) % 2], ks[n + 1])
            yield buffers[n % 2]


class _Run:
    """One segment's solves (module docstring): the reference's factorization and
    solution, and along the side being solved, the factorization serving it and the
    solutions found so far (for the next k's starting guess)."""

    def __init__(self, rhs: RightHandSides) -> None:
        self._rhs = rhs
        self._origin: tuple[float, tuple | None, NDArray] | None = None
        self._side = 0
        self._lu: tuple | None = None
        self._known: list[tuple[float, NDArray]] = []

    def solve(self, k: float, matrix: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """The solution at k, whose matrix ``matrix`` is (lost if a double LU solves it)."""
        rhs = self._rhs(k)
        if self._origin is None:
            lu = _single_lu(matrix)
            x, ok = _iterate(matrix, lu, rhs, None)
            if not ok:  # too ill-conditioned for single precision: a double LU per k
                lu, x = None, _solve_in_place(matrix, rhs)
            self._origin = (k, lu, x)
            return x
        k0, lu0, x0 = self._origin
        if lu0 is None:
            return _solve_in_place(matrix, rhs)
        side = 1 if k > k0 else -1
        if side != self._side:
            self._side, self._lu, self._known = side, lu0, [(k0, x0)]
        x, ok = _iterate(matrix, self._lu, rhs, _extrapolate(self._known[-3:], k))
        if not ok:
            # Too far from the reference: this k's own factorization, which then serves
            # the rest of this side; a double LU if even that does not converge.
            self._lu = _single_lu(matrix)
            x, ok = _iterate(matrix, self._lu, rhs, x)
            if not ok:
                x = _solve_in_place(matrix, rhs)
        self._known.append((k, x))
        return x


def _single_lu(matrix: NDArray[np.complex128], *, real: bool = False) -> tuple:
    """The single-precision LU of ``matrix`` (its real part, ``real``) as LAPACK wants it:
    of A^T, in Fortran order, which a C-ordered copy's transpose is."""
    from scipy.linalg import lu_factor

    single = matrix.real.astype(np.float32) if real else matrix.astype(np.complex64)
    with blas_threads(len(single)):
        return lu_factor(single.T, overwrite_a=True, check_finite=False)


def _iterate(
    matrix: NDArray[np.complex128], lu: tuple, rhs: NDArray, guess: NDArray | None
) -> tuple[NDArray, bool]:
    """Block GMRES on ``matrix X = rhs`` right-preconditioned by the single-precision
    ``lu`` (:func:`_single_lu`); a real ``rhs`` iterates in real arithmetic, ``matrix``
    then being real too (its passes' real parts)."""
    from scipy.linalg import lu_solve

    single = np.float32 if np.isrealobj(rhs) else np.complex64
    product = _pass(matrix)

    def precondition(v: NDArray) -> NDArray:
        return lu_solve(lu, v.astype(single), trans=1, check_finite=False)

    def matvec(v: NDArray) -> NDArray:
        return product(v).real if single is np.float32 else product(v)

    # On one BLAS thread but for the passes over a large matrix (:func:`threads`): the
    # iteration's other calls are small, and each would wait for a second thread's core
    # (measured on 2 busy cores, 1,600 boxes, 20 k: the iterations 1.9 s on one thread
    # against 9.9 s on two; the triangular solves 4.0-5.2 ms on one, 7.2-12 ms on two,
    # idle).
    with one_blas_thread():
        x, _, ok = block_gmres(matvec, precondition, rhs, guess, max_blocks=MAX_BLOCKS)
    return x, ok


def _solve_in_place(matrix: NDArray[np.complex128], rhs: NDArray) -> NDArray[np.complex128]:
    """``matrix X = rhs`` by a double LU of ``matrix``, factorized in place (its entries
    are lost). LAPACK works on Fortran order, which the C-ordered matrix is as its
    transpose: factorize A^T and solve with its transpose."""
    from scipy.linalg import lu_factor, lu_solve

    lu = lu_factor(matrix.T, overwrite_a=True, check_finite=False)
    return lu_solve(lu, rhs, trans=1, check_finite=False)


def _extrapolate(known: list[tuple[float, NDArray]], k: float) -> NDArray[np.complex128]:
    """The polynomial in k through the ``known`` (k_i, X_i), at k (Lagrange's form)."""
    out = np.zeros_like(known[0][1])
    for i, (ki, xi) in enumerate(known):
        weight = 1.0
        for j, (kj, _) in enumerate(known):
            if j != i:
                weight *= (k - kj) / (ki - kj)
        out += weight * xi
    return out


def _pass(matrix: NDArray) -> Callable[[NDArray], NDArray]:
    """``V -> matrix @ V``, on the BLAS's own threads from :data:`PASS_THREADS_FROM`
    unknowns (:func:`threads`)."""
    if len(matrix) < PASS_THREADS_FROM:
        return lambda v: matrix @ v

    def product(v: NDArray) -> NDArray:
        with blas_threads(len(matrix)):
            return matrix @ v

    return product


def _steady_iterate(matrix: NDArray[np.complex128], rhs: NDArray) -> NDArray[np.complex128]:
    """The k = 0 system on the Krylov path: where it is real, a single-precision real LU
    refined by block GMRES in double precision (half the time of the double LU, which is
    a tenth of a 6,400-box sweep), the passes over the complex matrix itself (a real copy
    costs more than they do); else, or where that does not converge, as
    :func:`_steady_solve`. (The segments' complex factorizations do not serve k = 0: from
    the middle of [0.03, 0.6] its iteration took over 24 blocks on the bench's wing.)"""
    if not _real(matrix, rhs):
        return _solve_in_place(matrix, rhs)
    x, ok = _iterate(matrix, _single_lu(matrix, real=True), np.real(rhs), None)
    return x.astype(complex) if ok else _real_solve(matrix, rhs)


def _steady_solve(matrix: NDArray[np.complex128], rhs: NDArray) -> NDArray[np.complex128]:
    """The k = 0 system: real whenever its matrix and right-hand sides are."""
    return _real_solve(matrix, rhs) if _real(matrix, rhs) else _solve_in_place(matrix, rhs)


def _real(matrix: NDArray[np.complex128], rhs: NDArray) -> bool:
    """Whether the system has no imaginary part (k = 0 with real modes)."""
    return not (np.imag(matrix).any() or np.imag(rhs).any())


def _real_solve(matrix: NDArray[np.complex128], rhs: NDArray) -> NDArray[np.complex128]:
    """A real system by a real double LU of ``matrix``'s real part."""
    from scipy.linalg import lu_factor, lu_solve

    lu = lu_factor(matrix.real.T, check_finite=False)
    return lu_solve(lu, np.real(rhs), trans=1, check_finite=False).astype(complex)

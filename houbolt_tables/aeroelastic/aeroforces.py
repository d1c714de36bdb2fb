"""Generalized aerodynamic forces of modes over lists of Mach numbers and frequencies.

For modes Z_i on a grid, the pressure of mode j's motion at (M, k) is
``dCp_j = A(M, k)^-1 w_j`` with ``w_j/U = dZ_j/dx + i (2k/ref_chord) Z_j`` (eq 24b), and

    Q_ij(M, k) = sum over the grid's boxes of Z_i(load point) dCp_j area

(eq 27: the work of concentrated loads through the deflections at the load points), per
unit dynamic pressure: the generalized force is ``q Q xi``.

**On a grid with a symmetry plane, Q is the work on the modelled boxes** (the starboard
half), as in Nastran with SYMXZ = +-1: the mirror image shapes the pressures through the
matrix, but adds no work. A half model's structure (mass and stiffness of the half
wing) pairs with this Q without a factor. On a full-span or two-dimensional grid the
grid's boxes are the whole surface (per unit span for an airfoil).
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from houbolt_tables import _validate
from houbolt_tables._memory import check_matrices
from houbolt_tables.aero import sweep
from houbolt_tables.aero.lattices import check_unloaded
from houbolt_tables.aero.modes import Modes
from houbolt_tables.aero.normalwash import MatrixAssembly
from houbolt_tables.lookup.strip.table import KernelTable

__all__ = ["generalized_aero_forces", "modelled_work"]


def modelled_work(modes: Modes, dcp: NDArray) -> NDArray[np.complex128]:
    """``sum_boxes Z_i dCp_j area`` over the grid's own boxes, shape (m, columns of dcp)."""
    weights = modes.load_z * modes.grid.areas[:, None]
    return np.tensordot(weights, dcp, axes=(0, 0))


def generalized_aero_forces(
    modes: Modes,
    table: KernelTable,
    *,
    mach: float | Sequence[float],
    k: float | Sequence[float],
    ref_chord: float,
    client: Any = None,
    solver: sweep.Solver = "auto",
) -> NDArray[np.complex128]:
    """Generalized aerodynamic forces ``Q`` of ``modes`` (module docstring), per unit q.

    Parameters
    ----------
    modes : Modes
        m modes on the grid; on a grid with a symmetry plane their symmetry chooses the
        matrix (images added for ``SYMMETRIC``, subtracted for ``ANTISYMMETRIC``).
    table : KernelTable
        From :func:`houbolt_tables.load_table`.
    mach : float or 1-D sequence
        Mach number(s), 0 <= M < 1.
    k : float or 1-D sequence
        Reduced frequency(ies) ``omega ref_chord / (2 U)``, >= 0.
    ref_chord : float
        Reference chord of ``k``, in the grid's length unit.
    client : dask.distributed.Client, optional
        Compute the (M, k) pairs on a Dask cluster: split into one batch per worker
        thread, the modes sent once, each worker opening the table (and its 2-D table)
        from their files once and keeping it for later calls. The same numbers as in one
        process. The table's files must be readable where the workers run.

    Returns
    -------
    ndarray of complex
        (m, m) for scalar ``mach`` and ``k``; (len(k), m, m) for a sequence of k and a
        scalar Mach number; (len(mach), len(k), m, m) for a sequence of Mach numbers.
        Per unit dynamic pressure and per unit amplitude of each coordinate: area times
        Z_i's deflection per unit of coordinate i (m^2 for a heave shape Z = 1 per metre of
        heave, m^3 per radian for a pitch Z = -(x - x_axis)); ``q Q_ij xi_j`` is the force
        that does work through ``xi_i``. On a half grid, the modelled half's work.

    Notes
    -----
    Each (M, k) costs one set of table lookups (one matrix); below
    :data:`~houbolt_tables.aero.sweep.KRYLOV_FROM` boxes one LU factorization too, whose m
    right-hand sides share it, and above, a few passes of block GMRES over the matrix (the
    factorizations shared along the k list). Only one matrix is held at a time.
    """
    if not isinstance(modes, Modes):
        raise ValueError(f"modes must be houbolt_tables.Modes, got {type(modes).__name__}")
    machs = _validate.machs(np.atleast_1d(_plain("mach", mach)))
    ks = _validate.frequencies(np.atleast_1d(_plain("k", k)), name="k")
    ref_chord = _validate.positive("ref_chord", ref_chord)
    sweep.check_solver(solver)  # before any work, here or on a cluster
    if client is None:
        out = _forces(modes, table, machs, ks, ref_chord, solver)
    else:
        out = _on_cluster(client, modes, table, machs, ks, ref_chord, solver)
    if np.ndim(mach) == 0:
        out = out[0]
        if np.ndim(k) == 0:
            out = out[0]
    return out


def _forces(
    modes: Modes,
    table: KernelTable,
    machs: NDArray,
    ks: NDArray,
    ref_chord: float,
    solver: sweep.Solver,
    advise: bool = True,
) -> NDArray[np.complex128]:
    """Q (len(machs), len(ks), m, m): one matrix per (M, k), solved by
    :func:`houbolt_tables.aero.sweep.solve_sweep`, in this process."""
    motion = np.hstack([modes.load_z, modes.downwash_z, modes.downwash_slope])
    check_unloaded(modes.grid, modes.symmetry, motion)
    # The grid's geometry and the whole domain once; then one matrix at a time.
    assembly = MatrixAssembly(
        modes.grid, table, mach=machs, k=ks, ref_chord=ref_chord, advise=advise
    )
    out = np.empty((len(machs), len(ks), modes.count, modes.count), dtype=complex)
    grid = modes.grid
    held = sweep.matrices_held(grid.size, modes.count, solver)
    check_matrices(held, grid.size, "generalized_aero_forces", grid)
    with sweep.threads(grid.size, solver):
        for a, m in enumerate(machs):
            solutions = sweep.solve_sweep(
                assembly, float(m), ks, lambda kk: modes.downwash(kk, ref_chord), solver=solver
            )
            for where, dcp in solutions:
                out[a, where] = modelled_work(modes, dcp)
    return out


def _on_cluster(
    client: Any,
    modes: Modes,
    table: KernelTable,
    machs: NDArray,
    ks: NDArray,
    ref_chord: float,
    solver: sweep.Solver,
) -> NDArray[np.complex128]:
    """:func:`_forces` with the Mach numbers (or, for one, the k: whole segments of the
    sweep's plan each, so that a batch solves them as one process would) split over the
    workers."""
    for name in ("submit", "gather", "scatter", "nthreads"):
        if not callable(getattr(client, name, None)):
            raise ValueError(
                f"client must be a dask.distributed.Client, got {type(client).__name__} "
                f"(it has no {name}()): pass client=Client(...) or leave it out"
            )
    # The whole domain checked, and Section VII's advice given, here rather than on the
    # workers (whose warnings would come once per batch, in their logs).
    MatrixAssembly(modes.grid, table, mach=machs, k=ks, ref_chord=ref_chord)
    workers = max(1, sum(client.nthreads().values()))
    files = (str(table.source), None if table.airfoil is None else str(table.airfoil.source))
    shared = client.scatter(modes, broadcast=True)
    by_mach = len(machs) > 1
    if by_mach:
        parts = [p for p in np.array_split(np.arange(len(machs)), workers) if len(p)]
    else:
        parts = sweep.batches(
            modes.grid, ks, workers, ref_chord=ref_chord, mach=float(machs[0]), solver=solver
        )
    futures = [
        client.submit(
            _batch, shared, files, machs[part] if by_mach else machs,
            ks if by_mach else ks[part], ref_chord, solver, pure=False,
        )
        for part in parts
    ]  # fmt: skip
    out = np.empty((len(machs), len(ks), modes.count, modes.count), dtype=complex)
    for part, result in zip(parts, client.gather(futures), strict=True):
        if by_mach:
            out[part] = result
        else:
            out[:, part] = result
    return out


def _batch(
    modes: Modes,
    files: tuple[str, str | None],
    machs: NDArray,
    ks: NDArray,
    ref_chord: float,
    solver: sweep.Solver,
) -> NDArray[np.complex128]:
    """One worker's share of :func:`_on_cluster`."""
    return _forces(modes, _worker_table(*files), machs, ks, ref_chord, solver, advise=False)


@lru_cache(maxsize=4)
def _worker_table(path: str, airfoil: str | None) -> KernelTable:
    """The table a worker opens once and keeps (its verdict cached like any load)."""
    from houbolt_tables.lookup.shipped import load_table

    return load_table(path, airfoil=airfoil)


def _plain(name: str, value: object) -> NDArray:
    arr = np.asarray(value)
    if arr.ndim > 1:
        raise ValueError(f"{name} must be a number or a 1-D sequence, got shape {arr.shape}")
    if arr.size == 0:
        raise ValueError(f"{name} is empty: give at least one value")
    return arr

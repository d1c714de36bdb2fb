"""Loads from downwash (Scheme I, eq 27): solving and coefficients.

Conventions: ``dCp`` is the lifting pressure coefficient of each box (positive
up), ``w/U`` the downwash (positive up) at each box's 3/4-chord point. For a
deflection Z(x, y) (positive up, time factor exp(+i omega t)) the boundary
condition (eq 24b) is ``w/U = dZ/dx + i (2 k / ref_chord) Z``; a steady angle of
attack alpha (nose up) is ``Z = -alpha (x - x_ref)``, i.e. ``w/U = -alpha``.
On a grid with a symmetry plane, integrals over the grid are doubled to give
the whole wing (symmetric motion) or the starboard half's share (antisymmetric).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from houbolt_tables.geometry import BoxGrid
from houbolt_tables.matrix import normalwash_matrix
from houbolt_tables.modes import Modes, generalized_forces
from houbolt_tables.table import KernelTable

__all__ = ["AeroMatrix", "lift_coefficient", "moment_coefficient", "solve", "span_loading"]


class AeroMatrix:
    """The normalwash matrix of one (M, k), factorized once for many downwash vectors.

    Parameters
    ----------
    grid, table, mach, k, ref_chord, antisymmetric
        As for :func:`houbolt_tables.normalwash_matrix` (scalar ``mach`` and ``k``).
    """

    def __init__(
        self,
        grid: BoxGrid,
        table: KernelTable,
        *,
        mach: float,
        k: float,
        ref_chord: float,
        antisymmetric: bool = False,
    ) -> None:
        from scipy.linalg import lu_factor  # the factorization only; loaded on first use

        self.grid = grid
        self.mach, self.k, self.ref_chord = mach, k, ref_chord
        self.matrix = normalwash_matrix(
            grid, table, mach=mach, k=k, ref_chord=ref_chord, antisymmetric=antisymmetric
        )
        self._lu = lu_factor(self.matrix)

    def solve(self, w_over_u: ArrayLike) -> NDArray[np.complex128]:
        """dCp for downwash ``w/U``, shape (N,) or (N, m) for m right-hand sides."""
        from scipy.linalg import lu_solve

        w = np.asarray(w_over_u, dtype=complex)
        if w.shape[0] != self.grid.size:
            raise ValueError(f"w/U has {w.shape[0]} rows, the grid {self.grid.size} boxes")
        return lu_solve(self._lu, w)

    def generalized_forces(self, modes: Modes) -> NDArray[np.complex128]:
        """Generalized aerodynamic forces ``Q`` (m, m) of ``modes`` at this (M, k).

        Column j holds the work done through every mode by the pressure of
        mode j's motion: ``Q_ij = sum_boxes Z_i dCp_j area``
        (:func:`houbolt_tables.modes.generalized_forces`).
        """
        if modes.grid is not self.grid:
            raise ValueError("the modes belong to another grid than this matrix")
        dcp = self.solve(modes.downwash(self.k, self.ref_chord))
        return generalized_forces(modes, dcp)


def solve(
    grid: BoxGrid,
    table: KernelTable,
    w_over_u: ArrayLike,
    *,
    mach: float,
    k: float,
    ref_chord: float,
    antisymmetric: bool = False,
) -> NDArray[np.complex128]:
    """Lifting pressure coefficients dCp from downwash ``w/U`` (eq 27).

    ``w_over_u`` may hold several right-hand sides as columns (N, m); they
    share one factorization. To solve again later, keep an :class:`AeroMatrix`.
    """
    aero = AeroMatrix(grid, table, mach=mach, k=k, ref_chord=ref_chord, antisymmetric=antisymmetric)
    return aero.solve(w_over_u)


def _whole(grid: BoxGrid) -> float:
    return 2.0 if grid.symmetric else 1.0


def _area(grid: BoxGrid, ref_area: float | None) -> float:
    return _whole(grid) * float(grid.areas.sum()) if ref_area is None else ref_area


def lift_coefficient(grid: BoxGrid, dcp: ArrayLike, ref_area: float | None = None) -> NDArray:
    """``CL = sum(dCp area) / ref_area`` (the whole wing for a symmetric grid).

    ``ref_area`` defaults to the area of the boxes (both halves for a grid with a
    symmetry plane; per unit span, the chord, for an airfoil).
    """
    return (
        _whole(grid)
        * np.tensordot(grid.areas, np.asarray(dcp), axes=(0, 0))
        / _area(grid, ref_area)
    )


def moment_coefficient(
    grid: BoxGrid, dcp: ArrayLike, ref_area: float | None, ref_chord: float, x_axis: float
) -> NDArray:
    """Pitching moment about the axis x = ``x_axis``, nose up positive.

    ``CM = sum(dCp area (x_axis - x_load)) / (ref_area ref_chord)``; ``ref_area``
    None: the area of the boxes, as for :func:`lift_coefficient`.
    """
    arm = x_axis - grid.load_points[:, 0]
    return (
        _whole(grid)
        * np.tensordot(grid.areas * arm, np.asarray(dcp), axes=(0, 0))
        / (_area(grid, ref_area) * ref_chord)
    )


def span_loading(grid: BoxGrid, dcp: ArrayLike) -> tuple[NDArray, NDArray]:
    """Section lift times chord ``cl c`` per strip: (strip centre y, cl c)."""
    dcp = np.asarray(dcp)
    strips, index = np.unique(grid.strip, return_inverse=True)
    loading = np.zeros((len(strips), *dcp.shape[1:]), dtype=np.result_type(dcp, float))
    np.add.at(loading, index, (grid.areas * dcp.T).T / grid.strip_width)
    return (strips + 0.5) * grid.strip_width, loading

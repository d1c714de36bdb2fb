"""Structural modes on a box grid, their downwash, and generalized aerodynamic forces.

A mode is a deflection shape Z(x, y) (positive up, time factor exp(+i omega t)).
Its downwash at each box's 3/4-chord point follows from the boundary
condition of eq 24b,

    w/U = dZ/dx + i (2 k / ref_chord) Z,

and the generalized aerodynamic force of mode i on the pressure of mode j
is the work of that pressure through the deflection of mode i at the load
points (eq 27 sums over concentrated loads):

    Q_ij = sum_boxes Z_i(load point) dCp_j area,

in units of area times the deflection unit; the force is ``q Q`` for dynamic
pressure ``q``. On a grid with a symmetry plane the sum is doubled: for
symmetric (antisymmetric) modes the port half does the same work.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from houbolt_tables.geometry import BoxGrid

__all__ = ["Modes", "generalized_forces", "rigid_modes"]

RIGID_MOTIONS = ("heave", "pitch", "roll")


@dataclass(frozen=True)
class Modes:
    """Deflections of m modes at the box points of a grid.

    Attributes
    ----------
    grid : BoxGrid
        The boxes.
    load_z : ndarray, shape (N, m)
        Z at the load points (1/4 chord): the weights of the generalized forces.
    downwash_z, downwash_slope : ndarray, shape (N, m)
        Z and dZ/dx at the downwash points (3/4 chord): the boundary condition.
    names : tuple of str
        One per mode.
    """

    grid: BoxGrid
    load_z: NDArray[np.float64]
    downwash_z: NDArray[np.float64]
    downwash_slope: NDArray[np.float64]
    names: tuple[str, ...]

    def __post_init__(self) -> None:
        shape = (self.grid.size, len(self.names))
        for name in ("load_z", "downwash_z", "downwash_slope"):
            value = getattr(self, name)
            if value.shape != shape:
                raise ValueError(
                    f"{name} has shape {value.shape}; {len(self.names)} modes on "
                    f"{self.grid.size} boxes need {shape}"
                )
            if not np.all(np.isfinite(value)):
                raise ValueError(f"{name} must be finite (got NaN or infinity)")

    @classmethod
    def from_values(
        cls,
        grid: BoxGrid,
        load_z: ArrayLike,
        downwash_z: ArrayLike,
        downwash_slope: ArrayLike | None = None,
        names: Sequence[str] | None = None,
    ) -> Modes:
        """Modes from deflections at the box points.

        Parameters
        ----------
        grid : BoxGrid
            The boxes.
        load_z, downwash_z : array_like, shape (N,) or (N, m)
            Z at the load points and at the downwash points.
        downwash_slope : array_like, shape (N,) or (N, m), optional
            dZ/dx at the downwash points. If omitted, it is differentiated
            from the Z values along each strip (second-order finite differences
            over the strip's load and downwash points in x order): exact for Z
            quadratic in x, and first order in the box length otherwise.
        names : sequence of str, optional
            Mode names (default ``mode0``, ``mode1``, ...).
        """
        load_z, downwash_z = _columns(load_z), _columns(downwash_z)
        if load_z.shape != downwash_z.shape or load_z.shape[0] != grid.size:
            raise ValueError(
                f"load_z and downwash_z have shapes {load_z.shape} and {downwash_z.shape}; "
                f"the grid has {grid.size} boxes: both need ({grid.size}, modes)"
            )
        slope = (
            _strip_slope(grid, load_z, downwash_z)
            if downwash_slope is None
            else _columns(downwash_slope)
        )
        if names is None:
            names = [f"mode{i}" for i in range(load_z.shape[1])]
        return cls(grid, load_z, downwash_z, slope, tuple(names))

    @classmethod
    def from_function(
        cls,
        grid: BoxGrid,
        z: Callable[[NDArray, NDArray], ArrayLike],
        slope: Callable[[NDArray, NDArray], ArrayLike] | None = None,
        names: Sequence[str] | None = None,
    ) -> Modes:
        """Modes from functions ``z(x, y)`` (and optionally ``slope(x, y) = dZ/dx``).

        The functions take the x and y arrays of the points, shape (N,), and
        return shape (N,) (one mode) or (N, m).
        """
        (xl, yl), (xd, yd) = grid.load_points.T, grid.downwash_points.T
        return cls.from_values(
            grid,
            z(xl, yl),
            z(xd, yd),
            None if slope is None else slope(xd, yd),
            names,
        )

    @property
    def count(self) -> int:
        """Number of modes m."""
        return len(self.names)

    def downwash(self, k: float, ref_chord: float) -> NDArray[np.complex128]:
        """``w/U = dZ/dx + i (2k/ref_chord) Z`` at the downwash points (eq 24b), shape (N, m)."""
        return self.downwash_slope + 1j * (2.0 * k / ref_chord) * self.downwash_z


def rigid_modes(grid: BoxGrid, x_axis: float, motions: Sequence[str] = ("heave", "pitch")) -> Modes:
    """Rigid-body modes of unit amplitude.

    Parameters
    ----------
    grid : BoxGrid
        The boxes.
    x_axis : float
        Pitch axis (x, same unit as the grid).
    motions : sequence of {"heave", "pitch", "roll"}
        ``heave``: Z = 1 (up). ``pitch``: nose up by one radian about
        x = ``x_axis``, Z = -(x - x_axis). ``roll``: starboard wing down by
        one radian, Z = -y (antisymmetric: on a grid with a symmetry plane,
        use it with ``antisymmetric=True`` matrices).

    Returns
    -------
    Modes
    """
    unknown = sorted(set(motions) - set(RIGID_MOTIONS))
    if unknown:
        raise ValueError(f"unknown rigid motions {unknown}; choose from {list(RIGID_MOTIONS)}")
    shapes = {
        "heave": (lambda x, y: np.ones_like(x), lambda x, y: np.zeros_like(x)),
        "pitch": (lambda x, y: -(x - x_axis), lambda x, y: -np.ones_like(x)),
        "roll": (lambda x, y: -y, lambda x, y: np.zeros_like(x)),
    }

    def z(x, y):
        return np.column_stack([shapes[m][0](x, y) for m in motions])

    def slope(x, y):
        return np.column_stack([shapes[m][1](x, y) for m in motions])

    return Modes.from_function(grid, z, slope, tuple(motions))


def generalized_forces(modes: Modes, dcp: ArrayLike) -> NDArray[np.complex128]:
    """``Q_ij = sum_boxes Z_i(load point) dCp_j area``, shape (m, columns of dcp).

    ``dcp`` is (N,) or (N, p): pressures of p cases, typically the solutions
    for the downwash of each mode (:meth:`houbolt_tables.AeroMatrix.generalized_forces`).
    On a grid with a symmetry plane the sum covers both halves.
    """
    dcp = np.asarray(dcp)
    if dcp.shape[0] != modes.grid.size:
        raise ValueError(f"dcp has {dcp.shape[0]} rows, the grid {modes.grid.size} boxes")
    whole = 2.0 if modes.grid.symmetric else 1.0
    weights = modes.load_z * modes.grid.areas[:, None]
    return whole * np.tensordot(weights, dcp, axes=(0, 0))


def _columns(values: ArrayLike) -> NDArray[np.float64]:
    arr = np.asarray(values, dtype=float)
    return arr[:, None] if arr.ndim == 1 else arr


def _strip_slope(grid: BoxGrid, load_z: NDArray, downwash_z: NDArray) -> NDArray[np.float64]:
    """dZ/dx at the downwash points from Z at all points of each strip."""
    slope = np.empty_like(downwash_z)
    n = grid.size
    x = np.concatenate([grid.load_points[:, 0], grid.downwash_points[:, 0]])
    z = np.concatenate([load_z, downwash_z])
    strips = np.concatenate([grid.strip, grid.strip])
    for s in np.unique(grid.strip):
        points = np.flatnonzero(strips == s)
        points = points[np.argsort(x[points], kind="stable")]
        if len(points) < 3:
            raise ValueError(
                f"strip {s} has one box: dZ/dx cannot be differenced from two points; "
                "pass downwash_slope"
            )
        gradient = np.gradient(z[points], x[points], axis=0, edge_order=2)
        downwash = points >= n
        slope[points[downwash] - n] = gradient[downwash]
    return slope

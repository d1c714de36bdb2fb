"""Matrices of grids whose surfaces lie in several planes (docs/theory.md §12).

The boxes of each plane (one :class:`~houbolt_tables.SurfaceFrame`) form a planar grid
in that plane's coordinates (x, eta), and their block of the matrix is Scheme I's, by
table lookup, with the plane's own mirror image where the plane is its own mirror: a
horizontal plane (image strip -s - 1, as on any half grid) or a fin on the plane of
symmetry (image: the same strip with the normal reversed, so the block is doubled in
antisymmetric motion and vanishes in symmetric motion). Every other pair of planes, and
every other image, is computed by the exact non-planar kernel
(:mod:`houbolt_tables.kernels.nonplanar`).

In symmetric motion a surface on the plane of symmetry carries no load (its load and its
image cancel, and so does the normalwash of every symmetric load on it): its rows and
columns are those of the identity, so that its pressures come out zero for the zero
normalwash that symmetric modes give it.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from houbolt_tables.surfaces.grid import BoxGrid
from houbolt_tables.surfaces.symmetry import Symmetry

__all__ = ["NonPlanarAssembly", "check_unloaded", "unloaded"]


def unloaded(grid: BoxGrid, symmetry: Symmetry) -> NDArray[np.bool_]:
    """The boxes that carry no load in ``symmetry``'s motion: on a grid with a symmetry
    plane in symmetric motion, those of surfaces on the plane (a fin at y = 0)."""
    if symmetry is not Symmetry.SYMMETRIC or not grid.symmetric or grid.planar:
        return np.zeros(grid.size, dtype=bool)
    on_plane = np.array([frame.on_symmetry_plane for frame in grid.frames])
    return on_plane[grid.surface]


def check_unloaded(grid: BoxGrid, symmetry: Symmetry, w_over_u: NDArray) -> None:
    """ValueError if a downwash moves a surface that symmetric motion leaves unloaded.

    A fin on the plane of symmetry has no normalwash in symmetric motion (its sideways
    motion would be antisymmetric); its rows of the matrix are the identity's, so a
    downwash there would come back as its pressure, a number without meaning.
    """
    boxes = unloaded(grid, symmetry)
    if not boxes.any():
        return
    w = np.abs(np.asarray(w_over_u)).reshape(grid.size, -1)
    worst = w[boxes].max()
    if worst > 1e-9 * max(w.max(), 1e-300):
        box = int(np.flatnonzero(boxes)[np.argmax(w[boxes].max(axis=1))])
        raise ValueError(
            f"w/U = {worst:.3g} at box {box}, on surface {grid.surface[box]} in the plane of "
            "symmetry, in symmetric motion: symmetric motion cannot move a surface on the "
            "plane sideways (its load and its image cancel); such a motion is "
            "antisymmetric (antisymmetric=True, Symmetry.ANTISYMMETRIC modes)"
        )


class _Senders:
    """The boxes of one plane as the compiled kernel sends from them: strip by strip,
    each strip's boxes in increasing x, with the strip's centre line and normal (mirrored
    about y = 0 for the image)."""

    def __init__(self, grid: BoxGrid, boxes: NDArray[np.int64], mirror: bool) -> None:
        strips = grid.strip[boxes]
        order = np.lexsort((grid.load_points[boxes, 0], strips))
        boxes = boxes[order]
        strips = strips[order]
        starts = np.flatnonzero(np.r_[True, strips[1:] != strips[:-1]])
        centre = grid.load_points_3d[boxes[starts]]
        normal = grid.normals[boxes[starts]]
        flip = -1.0 if mirror else 1.0
        self.first = np.r_[starts, len(boxes)].astype(np.int64)
        self.y = np.ascontiguousarray(flip * centre[:, 1])
        self.z = np.ascontiguousarray(centre[:, 2])
        self.ny = np.ascontiguousarray(flip * normal[:, 1])
        self.nz = np.ascontiguousarray(normal[:, 2])
        self.x = np.ascontiguousarray(grid.load_points[boxes, 0])
        self.coeff = grid.chords[boxes] / (8.0 * math.pi)
        self.col = boxes.astype(np.int64)


class NonPlanarAssembly:
    """The matrix of a grid in several planes at any (M, k) of checked lists.

    Parameters
    ----------
    grid : BoxGrid
        A grid that is not planar (``grid.planar`` False).
    planar : callable
        ``planar(subgrid, antisymmetric)`` -> an object with ``fill(out, mach, k)``: the
        Scheme I assembly of one plane's boxes (``MatrixAssembly`` with the caller's
        table and lists: its domain checks and warnings).
    ref_chord : float
        Reference chord of k.
    antisymmetric : bool
        Antisymmetric motion on a grid with a symmetry plane.
    """

    def __init__(
        self,
        grid: BoxGrid,
        planar: Callable[[BoxGrid, bool], object],
        *,
        ref_chord: float,
        antisymmetric: bool,
    ) -> None:
        self._grid = grid
        self._ref_chord = ref_chord
        sign = -1.0 if antisymmetric or grid.symmetry is Symmetry.ANTISYMMETRIC else 1.0
        groups = [np.flatnonzero(grid.surface == f) for f in range(len(grid.frames))]
        # In symmetric motion a surface on the plane of symmetry is its own image with the
        # normal reversed: its loads cancel, and so does every symmetric load's normalwash
        # on it, so none of its entries is built.
        self._unloaded = unloaded(grid, Symmetry.SYMMETRIC if sign > 0 else Symmetry.NONE)
        idle = [bool(self._unloaded[boxes[0]]) for boxes in groups]
        self._blocks = []  # (boxes, factor, assembly) of each plane's own block
        self._pairs = []  # (receivers, senders, sign) for the compiled kernel
        for f, (frame, boxes) in enumerate(zip(grid.frames, groups, strict=True)):
            if idle[f]:
                continue
            image_by_table = grid.symmetric and frame.horizontal
            sub = grid.in_plane(boxes, grid.symmetry if image_by_table else Symmetry.NONE)
            # A fin on the plane in antisymmetric motion: its image doubles it.
            factor = 2.0 if grid.symmetric and frame.on_symmetry_plane else 1.0
            self._blocks.append((boxes, factor, planar(sub, image_by_table and sign < 0)))
            for g, others in enumerate(groups):
                if idle[g]:
                    continue
                if g != f:
                    self._pairs.append((boxes, _Senders(grid, others, False), 1.0))
                mirrored_elsewhere = not (frame.horizontal or frame.on_symmetry_plane)
                if grid.symmetric and (g != f or mirrored_elsewhere):
                    self._pairs.append((boxes, _Senders(grid, others, True), sign))
        points, normals = grid.downwash_points_3d, grid.normals
        self._receivers = tuple(
            np.ascontiguousarray(a)
            for a in (points[:, 0], points[:, 1], points[:, 2], normals[:, 1], normals[:, 2])
        )

    def fill(self, out: NDArray[np.complex128], mach: float, k: float) -> None:
        """The matrix at one (M, k) of the lists into ``out`` (N, N), every entry set."""
        from houbolt_tables.kernels import nonplanar

        out[...] = 0.0
        for boxes, factor, assembly in self._blocks:
            block = np.empty((len(boxes), len(boxes)), dtype=complex)
            assembly.fill(block, mach, k)
            out[np.ix_(boxes, boxes)] = factor * block
        rx, ry, rz, rny, rnz = self._receivers
        omega_over_u = 2.0 * k / self._ref_chord
        for rows, s, sign in self._pairs:
            nonplanar.add_block(
                out, rows, rx[rows], ry[rows], rz[rows], rny[rows], rnz[rows],
                s.first, s.y, s.z, s.ny, s.nz, s.x, s.coeff, s.col,
                0.5 * self._grid.strip_width, omega_over_u, float(mach), sign,
                nonplanar.NO_COVER, nonplanar.SPAN_NODES, nonplanar.SPAN_WEIGHTS,
                nonplanar.SPAN_ORDERS, nonplanar.NODES, nonplanar.WEIGHTS,
            )  # fmt: skip
        # The unloaded boxes' rows and columns are the identity's (the rest is still 0).
        out[self._unloaded, self._unloaded] = 1.0

"""Box grids: the boxes of Scheme I (eqs 25-27) on spanwise strips of equal width.

Every box carries a concentrated load at its 1/4 chord and a downwash point at its
3/4 chord, both on the strip centre line. Planforms make grids
(:mod:`houbolt_tables.surfaces.planform`).

Coordinates: x downstream, y to starboard, z up. Each box lies in the plane of one
:class:`~houbolt_tables.surfaces.frame.SurfaceFrame` (``BoxGrid.frames``, the box's
``surface`` index), and its points are held as in-plane coordinates (x, eta), eta the
distance along the frame's span direction from its root line. Strip ``s`` (an integer,
negative on the port side) has its centre at ``eta = (s + 1/2) lambda``, so the strip
offset of two boxes in one frame is the difference of their strip indices. On the
default frame, the plane z = 0 with its root on y = 0, eta is y: the planar grids of
Scheme I, where the mirror image of strip ``s`` is strip ``-s - 1``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from houbolt_tables.surfaces.frame import TOLERANCE, SurfaceFrame
from houbolt_tables.surfaces.symmetry import Symmetry

__all__ = ["AirfoilGrid", "BoxGrid"]

_BOX_FIELDS = ("load_points", "downwash_points", "areas", "chords", "strip", "surface")


@dataclass(frozen=True)
class BoxGrid:
    """Boxes of one or several surfaces, strip by strip, leading to trailing edge.

    Attributes
    ----------
    load_points : ndarray, shape (N, 2)
        (x, eta) of each box's load point in its surface's frame: 1/4 of its chord,
        strip centre (on the default frame eta is y).
    downwash_points : ndarray, shape (N, 2)
        (x, eta) of each box's downwash point: 3/4 of its chord, strip centre.
    areas : ndarray, shape (N,)
        Box areas.
    chords : ndarray, shape (N,)
        Box chordwise lengths (eps).
    strip : ndarray of int, shape (N,)
        Strip index s, centre at ``eta = (s + 1/2) strip_width`` (s, not k: k is the
        reduced frequency).
    strip_width : float
        lambda, the common width of all strips.
    symmetry : Symmetry
        As Nastran's AERO ``SYMXZ``: ``SYMMETRIC`` or ``ANTISYMMETRIC``, the
        starboard half of a wing with a symmetry plane at y = 0 (matrices add, or
        subtract, the mirror images of the loads); ``NONE``, the boxes as given and
        nothing else (a full span, or a half wing analysed without its image).
    surface : ndarray of int, shape (N,)
        Index into ``frames`` of each box's plane (default: all 0). With one frame, zeros
        of any length are taken as all 0, so that ``dataclasses.replace`` with a subset
        of the boxes keeps working on a single-frame grid.
    frames : tuple of SurfaceFrame
        The planes of the surfaces, pairwise not coplanar (coplanar surfaces share one
        frame and strip lattice), canonical (horizontal ones with ``y0 = 0``), each used
        by some box. Default: the plane z = 0 with eta = y, the planar grid.
    two_dimensional : bool
        Class attribute: False here, True for :class:`AirfoilGrid`.

    Notes
    -----
    On a grid with a symmetry plane every box lies on the starboard side or on the
    plane (y >= 0) and has strip >= 0.
    """

    load_points: NDArray[np.float64]
    downwash_points: NDArray[np.float64]
    areas: NDArray[np.float64]
    chords: NDArray[np.float64]
    strip: NDArray[np.int64]
    strip_width: float
    symmetry: Symmetry = Symmetry.NONE
    # None stands for all 0 (a field default cannot be an array of the grid's length).
    surface: NDArray[np.int64] | None = None
    frames: tuple[SurfaceFrame, ...] = (SurfaceFrame(),)

    two_dimensional: ClassVar[bool] = False

    def __post_init__(self) -> None:
        """Check the fields and keep read-only copies of the arrays.

        Every check here guards a silent wrong answer: the matrix quantizes offsets to
        integers (a NaN there changes every entry), looks strips up by index within a
        frame, and weights loads by chord and area; modes read the points. The arrays
        are copied and made read-only so that the checked grid cannot change afterwards.

        Raises
        ------
        ValueError
            Naming the field, the first bad box and what it must be.
        """
        object.__setattr__(self, "symmetry", Symmetry.of(self.symmetry, "BoxGrid symmetry"))
        if self.symmetric and self.two_dimensional:
            raise ValueError(
                f"an AirfoilGrid (infinite span) has no symmetry plane, got symmetry "
                f"{self.symmetry.name}: use Symmetry.NONE"
            )
        arrays = {
            name: _real_field(name, getattr(self, name))
            for name in ("load_points", "downwash_points", "areas", "chords", "strip")
        }
        n = len(arrays["areas"]) if arrays["areas"].ndim == 1 else -1
        for name, arr in arrays.items():
            shape = (n, 2) if name.endswith("points") else (n,)
            if n < 1 or arr.shape != shape:
                raise ValueError(
                    "BoxGrid fields must hold one row per box: (N, 2) load_points and "
                    "downwash_points, (N,) areas, chords and strip, N >= 1; got shapes "
                    + ", ".join(f"{k} {v.shape}" for k, v in arrays.items())
                )
        frames = _frames(self.frames, self.two_dimensional)
        arrays["surface"] = _surface(self.surface, n, len(frames))
        for name, arr in arrays.items():
            bad = ~np.isfinite(arr)
            if bad.any():
                i = _first(bad)
                raise ValueError(
                    f"BoxGrid {name}[{i}] = {_show(arr[i])} is not finite (box {i} of {n}): "
                    "every point, area, chord, strip and surface index must be a finite "
                    "number; check the geometry that made the grid"
                )
        for name in ("areas", "chords"):
            bad = arrays[name] <= 0
            if bad.any():
                i = _first(bad)
                raise ValueError(
                    f"BoxGrid {name}[{i}] = {arrays[name][i]:g} (box {i} of {n}): box {name} "
                    "must be > 0; remove empty or inverted boxes"
                )
        strip = arrays["strip"]
        bad = strip != np.round(strip)
        if bad.any():
            i = _first(bad)
            raise ValueError(
                f"BoxGrid strip[{i}] = {strip[i]:g} (box {i} of {n}): strip indices must be "
                "whole numbers (strip s is centred at y = (s + 1/2) strip_width)"
            )
        surface = _surface_indices(arrays["surface"], n, frames)
        if self.symmetric and strip.min() < 0:
            i = _first(strip < 0)
            raise ValueError(
                f"BoxGrid strip[{i}] = {strip[i]:g} on a grid with a symmetry plane "
                f"(symmetry {self.symmetry.name}), which holds the starboard half only: "
                "strips must be >= 0 (the image of strip s is strip -s - 1); use "
                "Symmetry.NONE for a full span"
            )
        width = self.strip_width
        if isinstance(width, bool) or np.ndim(width) != 0:
            raise ValueError(f"BoxGrid strip_width must be one number, got {width!r}")
        try:
            width = float(width)
        except (TypeError, ValueError):
            raise ValueError(f"BoxGrid strip_width must be a number, got {width!r}") from None
        if not np.isfinite(width) or width <= 0:
            raise ValueError(
                f"BoxGrid strip_width = {width:g}: it must be finite and > 0 "
                "(the common width of all strips)"
            )
        if not self.two_dimensional:
            # The matrix places strips by index, modes (roll) by the points: they must agree.
            centre = (strip + 0.5) * width
            along = "y" if all(f.horizontal for f in frames) else "eta"
            for name in ("load_points", "downwash_points"):
                bad = np.abs(arrays[name][:, 1] - centre) > 1e-9 * width
                if bad.any():
                    i = _first(bad)
                    raise ValueError(
                        f"BoxGrid {name}[{i}] has {along} = {arrays[name][i, 1]:g}, but its "
                        f"strip {strip[i]:g} is centred at {along} = {centre[i]:g} (box {i} of "
                        f"{n}): points lie on their strip's centre line, (strip + 1/2) "
                        "strip_width"
                    )
        if self.symmetric and not all(f.horizontal for f in frames):
            # Horizontal frames have y0 = 0, so strips >= 0 put them at y > 0 already.
            _check_starboard(self.symmetry, arrays, surface, frames, width)
        arrays["strip"] = strip.astype(np.int64)
        arrays["surface"] = surface
        for name, arr in arrays.items():
            arr.flags.writeable = False
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "strip_width", width)
        object.__setattr__(self, "frames", frames)

    def __eq__(self, other: object) -> bool:
        """The same boxes: equal arrays (exactly), frames, strip width and flags."""
        if not isinstance(other, BoxGrid):
            return NotImplemented
        return self is other or (
            (type(self), self.strip_width, self.symmetry, self.frames)
            == (type(other), other.strip_width, other.symmetry, other.frames)
            and all(
                np.array_equal(getattr(self, name), getattr(other, name)) for name in _BOX_FIELDS
            )
        )

    def __repr__(self) -> str:
        if self.two_dimensional:
            layout = "two-dimensional airfoil, per unit span"
        else:
            half = (
                f"half span with symmetry plane y = 0 ({self.symmetry.name.lower()} motion)"
                if self.symmetric
                else "full span"
                if self.strip.min() < 0
                else "half span alone, no images"
            )
            strips = len(np.unique(np.column_stack([self.surface, self.strip]), axis=0))
            layout = f"{strips} strips of width {self.strip_width:g}, {half}"
            if len(self.frames) > 1:
                layout += f", {len(self.frames)} surfaces in {_plane_count(self.frames)} planes"
        return f"{type(self).__name__}({self.size} boxes, {layout})"

    @property
    def symmetric(self) -> bool:
        """Whether the grid has a symmetry plane: its matrices add (``SYMMETRIC``) or
        subtract (``ANTISYMMETRIC``) the mirror images of the loads."""
        return self.symmetry is not Symmetry.NONE

    @property
    def planar(self) -> bool:
        """Whether every box lies in the plane z = 0 with eta = y (the default frame)."""
        return self.frames == (SurfaceFrame(),)

    def with_symmetry(self, symmetry: Symmetry | int) -> BoxGrid:
        """The same boxes with another symmetry (a half grid's other motion, or the
        half alone with ``NONE``).

        Raises
        ------
        ValueError
            If the boxes cannot have it (a symmetry plane needs strips >= 0 and y >= 0).
        """
        return replace(self, symmetry=Symmetry.of(symmetry))

    @property
    def size(self) -> int:
        """Number of boxes N."""
        return len(self.areas)

    @cached_property
    def span_directions(self) -> NDArray[np.float64]:
        """(N, 3) unit span direction of each box's frame (eta runs along it)."""
        return _read_only(np.array([f.span_direction for f in self.frames])[self.surface])

    @cached_property
    def normals(self) -> NDArray[np.float64]:
        """(N, 3) unit normal of each box's frame (x axis cross span direction): the
        direction of its deflections and of its lifting pressure."""
        return _read_only(np.array([f.normal for f in self.frames])[self.surface])

    @cached_property
    def load_points_3d(self) -> NDArray[np.float64]:
        """(N, 3) global (x, y, z) of the load points."""
        return self._global(self.load_points)

    @cached_property
    def downwash_points_3d(self) -> NDArray[np.float64]:
        """(N, 3) global (x, y, z) of the downwash points."""
        return self._global(self.downwash_points)

    def _global(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """(x, y0 + eta cos G, z0 + eta sin G), as :meth:`SurfaceFrame.to_global`."""
        root = np.array([[0.0, f.y0, f.z0] for f in self.frames])[self.surface]
        span = self.span_directions
        out = root + points[:, 1:2] * span
        out[:, 0] = points[:, 0]
        return _read_only(out)

    def panelaero_aerogrid(self) -> dict:
        """Deprecated alias of :func:`houbolt_tables.interop.panelaero.aerogrid` (one
        tool's dict layout belongs at the package's edge, not on the data model).

        .. deprecated:: 0.1.0
            Use ``houbolt_tables.interop.panelaero.aerogrid(grid)``.
        """
        # Imported on call: the interop module imports this one (a cycle otherwise), and
        # this alias is the file's only use of warnings (both go when the alias does).
        import warnings

        from houbolt_tables.interop.panelaero import aerogrid

        warnings.warn(
            "BoxGrid.panelaero_aerogrid() is deprecated: use "
            "houbolt_tables.interop.panelaero.aerogrid(grid)",
            DeprecationWarning,
            stacklevel=2,
        )
        return aerogrid(self)

    def in_plane(
        self, boxes: NDArray[np.integer], symmetry: Symmetry | int = Symmetry.NONE
    ) -> BoxGrid:
        """The boxes ``boxes`` (indices, all of one frame) as a planar grid of their own in
        their plane's coordinates (x, eta) on the default frame: what Scheme I's table
        and the splines work on."""
        return BoxGrid(
            load_points=self.load_points[boxes],
            downwash_points=self.downwash_points[boxes],
            areas=self.areas[boxes],
            chords=self.chords[boxes],
            strip=self.strip[boxes],
            strip_width=self.strip_width,
            symmetry=symmetry,
        )

    def translated(self, dx: float) -> BoxGrid:
        """The same grid moved downstream by ``dx`` (to place a tail behind a wing)."""
        shift = np.array([dx, 0.0])
        return replace(
            self, load_points=self.load_points + shift, downwash_points=self.downwash_points + shift
        )

    @classmethod
    def combine(cls, grids: Sequence[BoxGrid]) -> BoxGrid:
        """Several surfaces (a wing and a tail, a fin) in one grid.

        Coplanar frames become one: the later grid's strips are renumbered (and its eta
        moved) by :meth:`SurfaceFrame.lattice_shift` onto the lattice of the frame seen
        first. The result's frames are in order of first appearance.

        Raises
        ------
        ValueError
            If the grids differ in strip width, symmetry or kind (the strip-averaged
            kernel needs one strip width for all surfaces), or two coplanar surfaces'
            strip lattices do not line up.
        """
        if not grids:
            raise ValueError("combine needs at least one grid")
        first = grids[0]
        for g in grids[1:]:
            if not np.isclose(g.strip_width, first.strip_width, rtol=1e-12, atol=0.0):
                raise ValueError(
                    f"surfaces must share one strip width to be combined: {first.strip_width:g} "
                    f"and {g.strip_width:g}; choose spanwise counts that make the strip "
                    "widths equal (unequal strips are not supported)"
                )
            if g.symmetry is not first.symmetry or type(g) is not type(first):
                raise ValueError(
                    "surfaces to combine must share one symmetry (all without images, all "
                    "symmetric or all antisymmetric) and one grid kind, got "
                    f"{type(first).__name__} {first.symmetry.name} and "
                    f"{type(g).__name__} {g.symmetry.name}"
                )
        width = first.strip_width
        frames: list[SurfaceFrame] = []
        parts: dict[str, list[NDArray]] = {name: [] for name in _BOX_FIELDS}
        for number, g in enumerate(grids):
            index = np.empty(len(g.frames), dtype=np.int64)
            shift = np.zeros(len(g.frames), dtype=np.int64)
            for i, frame in enumerate(g.frames):
                match = next((j for j, f in enumerate(frames) if f.coplanar(frame)), None)
                if match is None:
                    index[i] = len(frames)
                    frames.append(frame)
                    continue
                index[i] = match
                try:
                    shift[i] = frames[match].lattice_shift(frame, width)
                except ValueError as err:
                    raise ValueError(
                        f"grid {number} of combine has a surface coplanar with an earlier one "
                        f"whose strips do not line up with it: {err}"
                    ) from None
            parts["surface"].append(index[g.surface])
            parts["areas"].append(g.areas)
            parts["chords"].append(g.chords)
            if shift.any():
                moved = shift[g.surface]
                along = np.column_stack([np.zeros(g.size), moved * width])
                parts["strip"].append(g.strip + moved)
                parts["load_points"].append(g.load_points + along)
                parts["downwash_points"].append(g.downwash_points + along)
            else:
                for name in ("strip", "load_points", "downwash_points"):
                    parts[name].append(getattr(g, name))
        combined = {name: np.concatenate(arrays) for name, arrays in parts.items()}
        if first.symmetric and combined["strip"].min() < 0:
            raise ValueError(
                "combining these grids puts a surface on strips < 0 of a coplanar one that "
                "a grid with a symmetry plane cannot hold: list the surface whose root is "
                "lowest along the span first"
            )
        return type(first)(
            strip_width=width, symmetry=first.symmetry, frames=tuple(frames), **combined
        )


def _frames(value: object, two_dimensional: bool) -> tuple[SurfaceFrame, ...]:
    """``BoxGrid.frames`` checked: a non-empty tuple of canonical, pairwise non-coplanar
    frames (the default alone on a two-dimensional grid)."""
    frames = tuple(value) if isinstance(value, list | tuple) else None
    if not frames or not all(isinstance(f, SurfaceFrame) for f in frames):
        raise ValueError(f"BoxGrid frames must be a non-empty tuple of SurfaceFrame, got {value!r}")
    if two_dimensional and frames != (SurfaceFrame(),):
        raise ValueError(
            f"an AirfoilGrid (two-dimensional, per unit span) lies in the plane z = 0, got "
            f"frames {frames!r}: leave frames at its default"
        )
    for i, f in enumerate(frames):
        if f.horizontal and f.y0 != 0.0:
            raise ValueError(
                f"BoxGrid frames[{i}] = {f!r} is horizontal with y0 != 0, not canonical: a "
                "horizontal surface's spanwise position is held by its strip indices; use "
                "y0 = 0 and add y0 / strip_width to the strips (Planform.grid does that)"
            )
    for i, f in enumerate(frames):
        for j in range(i + 1, len(frames)):
            if f.coplanar(frames[j]):
                raise ValueError(
                    f"BoxGrid frames[{i}] = {f!r} and frames[{j}] = {frames[j]!r} are "
                    "coplanar: surfaces in one plane share one frame and one strip lattice "
                    "(BoxGrid.combine merges them)"
                )
    return frames


def _surface(value: object, n: int, count: int) -> NDArray[np.float64]:
    """``BoxGrid.surface`` as a float array of one entry per box, all 0 if not given."""
    if value is None:
        return np.zeros(n)
    arr = _real_field("surface", value)
    if count == 1 and arr.ndim == 1 and not np.any(arr):
        # With one frame the indices carry nothing: a grid made from another by
        # dataclasses.replace with fewer boxes keeps the other's zeros, of its length.
        return np.zeros(n)
    if arr.shape != (n,):
        raise ValueError(
            f"BoxGrid surface has shape {arr.shape}, but the grid has {n} boxes: give the "
            f"frame index of every box, shape ({n},)"
        )
    return arr


def _surface_indices(
    surface: NDArray[np.float64], n: int, frames: tuple[SurfaceFrame, ...]
) -> NDArray[np.int64]:
    """The surface indices checked: whole numbers indexing ``frames``, every frame used."""
    bad = (surface != np.round(surface)) | (surface < 0) | (surface >= len(frames))
    if bad.any():
        i = _first(bad)
        raise ValueError(
            f"BoxGrid surface[{i}] = {surface[i]:g} (box {i} of {n}): surface indices must be "
            f"whole numbers from 0 to {len(frames) - 1}, one of the {len(frames)} frames"
        )
    surface = surface.astype(np.int64)
    unused = np.flatnonzero(np.bincount(surface, minlength=len(frames)) == 0)
    if len(unused):
        raise ValueError(
            f"BoxGrid frames[{unused[0]}] = {frames[unused[0]]!r} holds no box (surface "
            "never takes that index): remove the frame and renumber the surface indices"
        )
    return surface


def _check_starboard(
    symmetry: Symmetry,
    arrays: dict[str, NDArray],
    surface: NDArray[np.int64],
    frames: tuple[SurfaceFrame, ...],
    width: float,
) -> None:
    """On a grid with a symmetry plane, every box on the starboard side or on the plane:
    the images are the port side, and a box there would overlap one."""
    y0 = np.array([f.y0 for f in frames])[surface]
    cos = np.array([f.span_direction[1] for f in frames])[surface]
    for name in ("load_points", "downwash_points"):
        y = y0 + arrays[name][:, 1] * cos
        bad = y < -TOLERANCE * np.maximum(width, np.abs(y0))
        if bad.any():
            i = _first(bad)
            raise ValueError(
                f"BoxGrid {name}[{i}] lies at y = {y[i]:g} on {frames[surface[i]]!r} (box "
                f"{i} of {len(y)}), but a grid with a symmetry plane (symmetry "
                f"{symmetry.name}) holds the starboard side only (y >= 0; the images are the "
                "port side): move the surface to y >= 0, or use Symmetry.NONE with the full "
                "span"
            )


def _plane_count(frames: tuple[SurfaceFrame, ...]) -> int:
    """The number of geometric planes: frames are pairwise not coplanar, but a fin going up
    and a ventral fin in one vertical plane (opposite normals) share it."""
    vertical = [f.y0 for f in frames if f.dihedral_deg == 90.0]
    shared = sum(
        any(abs(f.y0 - y) <= TOLERANCE * max(abs(f.y0), abs(y)) for y in vertical)
        for f in frames
        if f.dihedral_deg == -90.0
    )
    return len(frames) - shared


def _read_only(arr: NDArray) -> NDArray:
    arr.flags.writeable = False
    return arr


def _real_field(name: str, value: object) -> NDArray[np.float64]:
    """A BoxGrid field as a float array of its own (copied, so it can be made read-only)."""
    arr = np.array(value)
    if arr.dtype.kind not in "biuf":
        raise ValueError(f"BoxGrid {name} must hold real numbers, got dtype {arr.dtype}")
    return arr.astype(float, copy=False)


def _first(bad: NDArray[np.bool_]) -> int:
    """The first box (row) with a bad value."""
    return int(np.flatnonzero(bad.reshape(len(bad), -1).any(axis=1))[0])


def _show(row: NDArray) -> str:
    return f"({', '.join(f'{v:g}' for v in row)})" if np.ndim(row) else f"{row:g}"


@dataclass(frozen=True, eq=False, repr=False)
class AirfoilGrid(BoxGrid):
    """The boxes of a flat airfoil in two-dimensional flow (infinite span): one strip,
    per unit span (``strip_width`` 1, ``areas`` the box chords), in the default frame;
    matrices use the 2-D kernel (:class:`houbolt_tables.Airfoil` makes them)."""

    two_dimensional: ClassVar[bool] = True

"""A Nastran aeroelastic model on this package's box grid: :func:`load_model` and
:class:`NastranModel` (splines, control surfaces, modes from an op2 or from arrays)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from houbolt_tables import _validate
from houbolt_tables.aero.modes import Modes
from houbolt_tables.aeroelastic.splines import Spline
from houbolt_tables.aeroelastic.structure import StructuralModel
from houbolt_tables.interop.nastran.cards import (
    TOLERANCE,
    Deck,
    FlutterCase,
    Panel,
    import_pynastran,
    read_deck,
)
from houbolt_tables.surfaces.frame import SurfaceFrame
from houbolt_tables.surfaces.grid import BoxGrid
from houbolt_tables.surfaces.symmetry import Symmetry

if TYPE_CHECKING:
    from houbolt_tables.interop.nastran.output import QHH, FlutterCaseResult, Normalwash
    from houbolt_tables.lookup.strip.table import KernelTable

__all__ = ["DeckSpline", "NastranModel", "NastranModes", "load_model"]

#: Components of a grid point's displacement, as Nastran orders them.
COMPONENTS = ("T1", "T2", "T3", "R1", "R2", "R3")


@dataclass(frozen=True, eq=False)
class NastranModes:
    """Real eigenvectors by grid ID: what an op2 holds, or eigenvectors from elsewhere.

    Attributes
    ----------
    ids : ndarray of int (n,)
        Grid IDs.
    shapes : ndarray (m, n, 6)
        T1, T2, T3, R1, R2, R3 of each mode at each grid, in the grid's displacement frame
        (its CD; the basic frame for CD = 0), as Nastran prints them.
    eigenvalues : ndarray (m,)
        omega^2 (rad^2/s^2).
    generalized_mass : ndarray (m,)
        ``phi^T M phi`` (1 for Nastran's default mass normalization).
    names : tuple of str
    """

    ids: NDArray[np.int64]
    shapes: NDArray[np.float64]
    eigenvalues: NDArray[np.float64]
    generalized_mass: NDArray[np.float64] | None = None
    names: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        ids = np.asarray(self.ids)
        if ids.ndim != 1 or ids.dtype.kind not in "iu" or len(set(ids.tolist())) != len(ids):
            raise ValueError(f"ids must be distinct whole grid IDs (n,), got {self.ids!r}")
        shapes = _validate.real_array("shapes", self.shapes).copy()
        if shapes.ndim != 3 or shapes.shape[1:] != (len(ids), 6):
            raise ValueError(
                f"shapes has shape {shapes.shape}: give (modes, {len(ids)} grids, 6), the "
                "components T1 T2 T3 R1 R2 R3 of each mode at each grid"
            )
        m = shapes.shape[0]
        eig = _validate.real_array("eigenvalues", np.atleast_1d(self.eigenvalues)).copy()
        mass = np.ones(m) if self.generalized_mass is None else self.generalized_mass
        mass = _validate.real_array("generalized_mass", np.atleast_1d(mass)).copy()
        if eig.shape != (m,) or mass.shape != (m,) or np.any(mass <= 0):
            raise ValueError(
                f"eigenvalues {eig.shape} and generalized_mass {mass.shape} need one value per "
                f"mode ({m},), masses > 0"
            )
        names = tuple(f"mode {j + 1}" for j in range(m)) if self.names is None else self.names
        if len(names) != m:
            raise ValueError(f"names has {len(names)} entries for {m} modes")
        for name, value in (("ids", ids.astype(np.int64)), ("shapes", shapes),
                            ("eigenvalues", eig), ("generalized_mass", mass)):  # fmt: skip
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        object.__setattr__(self, "names", tuple(names))

    @property
    def count(self) -> int:
        return self.shapes.shape[0]

    @classmethod
    def from_op2(cls, path: str | Path, *, norm: str | None = "MASS") -> NastranModes:
        """The real eigenvectors (table BOPHIG/OUGV1, analysis code 2) of an op2.

        Generalized masses come from the op2's real eigenvalue table (LAMA) when it has one
        for the same modes; otherwise the eigenvectors must be mass-normalized
        (``norm="MASS"``, EIGRL's default) and the masses are 1.

        Raises
        ------
        ValueError
            Without real eigenvectors, with several subcases of them, or without
            generalized masses for vectors that are not mass-normalized.
        """
        read_op2 = import_pynastran("op2.op2").read_op2
        op2 = read_op2(str(path), debug=None)
        real = {key: vec for key, vec in op2.eigenvectors.items() if vec.analysis_code == 2}
        if len(real) != 1:
            raise ValueError(
                f"{Path(path).name} holds {len(real)} tables of real eigenvectors (analysis "
                "code 2): the reader needs exactly one (one subcase of normal modes)"
            )
        vectors = next(iter(real.values()))
        modes = np.asarray(vectors.modes, dtype=int)
        eig = np.asarray(vectors.eigns, dtype=float)
        mass = None
        for table in op2.eigenvalues.values():
            if hasattr(table, "generalized_mass"):
                numbers = np.asarray(table.mode, dtype=int)
                if set(modes.tolist()) <= set(numbers.tolist()):
                    order = [numbers.tolist().index(n) for n in modes]
                    mass = np.asarray(table.generalized_mass, dtype=float)[order]
        if mass is None and norm != "MASS":
            raise ValueError(
                f"{Path(path).name} has no real eigenvalue table (LAMA) with generalized "
                f"masses and the eigenvectors are normalized {norm!r}, not by mass: write the "
                "LAMA table (PARAM,POST,-2 with the modes) or use NORM=MASS on EIGRL"
            )
        grids = vectors.node_gridtype[:, 1] == 1
        return cls(
            ids=np.asarray(vectors.node_gridtype[grids, 0], dtype=np.int64),
            shapes=np.asarray(vectors.data[:, grids, :], dtype=float),
            eigenvalues=eig,
            generalized_mass=mass,
            names=tuple(f"mode {n}" for n in modes),
        )


@dataclass(frozen=True, eq=False)
class DeckSpline:
    """A SPLINE1 or SPLINE2 card as a linear map from grid values to its boxes.

    The spline works in the plane of its CAERO1 (``frame``), in the plane's coordinates
    (x, eta): the grids are projected onto the plane, and their displacement along the
    plane's normal is interpolated (T3 on a horizontal panel; the boxes' deflections of
    :class:`houbolt_tables.Modes` are along the same normal).

    Attributes
    ----------
    eid : int
    kind : str
        ``SPLINE1`` (surface: the grids' displacement along the normal) or ``SPLINE2``
        (beam: that displacement and the rotation about the axis).
    grid_ids : tuple of int
        The SET1/SET2 grids, in the order of the spline's inputs.
    rows : ndarray of int
        The grid's boxes (rows) it moves: its CAERO's boxes BOX1 to BOX2.
    spline : Spline
        On the boxes ``rows`` alone (row i of its matrices is box ``rows[i]``), as a grid
        in the plane's coordinates (x, eta).
    axis : ndarray (2,) or None
        SPLINE2: the unit vector along the elastic axis in the plane's coordinates
        (x, eta), pointing outboard (eta increasing); (x, y) on a horizontal panel.
    order : ndarray of int or None
        SPLINE2: the grids in the outboard order of :meth:`Spline.beam`'s inputs.
    frame : SurfaceFrame
        The plane of the spline's CAERO1.
    """

    eid: int
    kind: str
    grid_ids: tuple[int, ...]
    rows: NDArray[np.int64]
    spline: Spline
    axis: NDArray[np.float64] | None = None
    order: NDArray[np.int64] | None = None
    frame: SurfaceFrame = field(default_factory=SurfaceFrame)

    def values(self, frame_values: Mapping[int, NDArray]) -> NDArray[np.float64]:
        """The spline's inputs (p, m) from each grid's (m, 6) values in the aero frame:
        (T1, T2, T3) . normal, and for SPLINE2 then (R1, R2, R3) . axis (nose up about the
        axis pointing outboard, as :meth:`Spline.beam` takes it)."""
        normal = self.frame.normal
        deflection = np.array([frame_values[g][:, :3] @ normal for g in self.grid_ids])
        if self.axis is None:
            return deflection
        axis = self.axis[0] * np.array([1.0, 0.0, 0.0]) + self.axis[1] * self.frame.span_direction
        twist = np.array([frame_values[g][:, 3:] @ axis for g in self.grid_ids])
        return np.concatenate([deflection[self.order], twist[self.order]])


@dataclass(frozen=True, eq=False)
class NastranModel:
    """A deck's aeroelastic model on this package's box grid (:func:`load_model`).

    Attributes
    ----------
    grid : BoxGrid
        The CAERO1 boxes in the aerodynamic frame, panels in card order, each strip by
        strip from its point-1 side, leading to trailing edge; a frame per plane
        (``Panel.frame``), the boxes' deflections along its normal.
    box_ids : ndarray of int (N,)
        The Nastran box holding each grid box (its own number, on Nastran's layout).
    panels : tuple of Panel
    ref_chord : float
        REFC of AERO (AEROS without AERO).
    density : float or None
        RHOREF of AERO.
    symmetry : Symmetry
        SYMXZ.
    mkaero : ndarray (n, 2)
        The (M, k) pairs of MKAERO1 and MKAERO2, sorted.
    flutter_cases : mapping int -> FlutterCase
    controls : mapping str -> Modes
        AESURF label -> its control mode (1 rad about the hinge line, trailing edge down).
    splines : tuple of DeckSpline
    eigenvectors : NastranModes or None
    structure : StructuralModel or None
        With modes: diagonal generalized mass and ``omega^2`` times it, the modes splined
        to the boxes.
    unsplined : ndarray of int
        Nastran boxes no spline moves (they stay still, as in Nastran).
    source : Path
    """

    grid: BoxGrid
    box_ids: NDArray[np.int64]
    panels: tuple[Panel, ...]
    ref_chord: float
    density: float | None
    symmetry: Symmetry
    mkaero: NDArray[np.float64]
    flutter_cases: Mapping[int, FlutterCase]
    controls: Mapping[str, Modes]
    splines: tuple[DeckSpline, ...]
    eigenvectors: NastranModes | None
    structure: StructuralModel | None
    unsplined: NDArray[np.int64]
    source: Path
    _bdf: Any = field(repr=False, default=None)

    def flutter(
        self, case: int | None = None, *, table: KernelTable | None = None
    ) -> FlutterCaseResult | tuple[FlutterCaseResult, ...]:
        """Run FLUTTER case ``case`` (its SID) with this package's aerodynamics; None: every
        case, a tuple in SID order (see :func:`houbolt_tables.interop.nastran.output.run_case`).
        """
        from houbolt_tables.interop.nastran.output import run_case

        if self.structure is None:
            raise ValueError("the model has no modes: load it with op2= or modes=")
        if not self.flutter_cases:
            raise ValueError(f"{self.source.name} has no FLUTTER card")
        if case is None:
            return tuple(run_case(self, sid, table) for sid in sorted(self.flutter_cases))
        if case not in self.flutter_cases:
            raise ValueError(
                f"case = {case!r}: the deck's FLUTTER cases are {sorted(self.flutter_cases)}"
            )
        return run_case(self, case, table)

    def qhh(self, *, table: KernelTable | None = None, modes: Modes | None = None) -> QHH:
        """Q over the MKAERO list (:func:`houbolt_tables.interop.nastran.output.qhh`)."""
        from houbolt_tables.interop.nastran.output import qhh

        return qhh(self, table=table, modes=modes)

    def normalwash(self, *, table: KernelTable | None = None) -> Normalwash:
        """The normalwash matrices (AJJ) of the grid over the MKAERO list, each computed
        when used (:func:`houbolt_tables.interop.nastran.output.normalwash`)."""
        from houbolt_tables.interop.nastran.output import normalwash

        return normalwash(self, table=table)

    def spline_modes(self, eigenvectors: NastranModes) -> Modes:
        """``eigenvectors`` carried to the boxes by the deck's splines."""
        values = _frame_values(self._bdf, eigenvectors, self._acsid)
        n, m = self.grid.size, eigenvectors.count
        arrays = [np.zeros((n, m)) for _ in range(3)]
        for sp in self.splines:
            missing = sorted(set(sp.grid_ids) - set(values))
            if missing:
                raise ValueError(
                    f"{sp.kind} {sp.eid} uses grids {missing[:5]} that the eigenvectors lack"
                )
            inputs = sp.values(values)
            for out, matrix in zip(arrays, (sp.spline.load, sp.spline.downwash, sp.spline.slope),
                                   strict=True):  # fmt: skip
                out[sp.rows] = matrix @ inputs
        return Modes.from_values(self.grid, *arrays, names=eigenvectors.names)

    @property
    def _acsid(self) -> int:
        return int((self._bdf.aero or self._bdf.aeros).acsid or 0)


def load_model(
    bdf_path: str | Path,
    *,
    op2: str | Path | None = None,
    modes: NastranModes | None = None,
    regrid: bool = False,
) -> NastranModel:
    """Read a Nastran bulk-data deck (and its modes) into a :class:`NastranModel`.

    Parameters
    ----------
    bdf_path : path
        The deck (INCLUDEs followed); an executive and case control deck may precede
        BEGIN BULK, or the file may hold bulk data only.
    op2 : path, optional
        An op2 with the real eigenvectors (SOL 103 or 145 with PARAM,POST,-2).
    modes : NastranModes, optional
        Eigenvectors from elsewhere (instead of ``op2``).
    regrid : bool
        False: Nastran's own boxes, which must lie on equal-width strips of one common
        width (a ValueError naming the card otherwise). True: the same planform cut into
        equal strips no wider than the deck's narrowest (chordwise divisions kept); AESURF
        and SPLINE box ranges then select the new boxes whose centres lie in the listed
        Nastran boxes.

    Returns
    -------
    NastranModel

    Raises
    ------
    ImportError
        Without pyNastran (``pip install "houbolt-tables[nastran]"``, numpy < 2).
    ValueError
        For cards the reader cannot honour (naming the card, its ID and what is
        supported), and for a layout that breaks Scheme I's equal strips.
    """
    if op2 is not None and modes is not None:
        raise ValueError("give op2= or modes=, not both")
    if modes is not None and not isinstance(modes, NastranModes):
        raise ValueError(f"modes must be a NastranModes, got {type(modes).__name__}")
    deck = read_deck(bdf_path, regrid=regrid)
    if op2 is not None:
        modes = NastranModes.from_op2(op2, norm=_eigrl_norm(deck.bdf))
    splines = tuple(_spline(deck, eid, card) for eid, card in sorted(deck.bdf.splines.items()))
    covered = np.zeros(deck.grid.size, dtype=int)
    for sp in splines:
        covered[sp.rows] += 1
    if np.any(covered > 1):
        box = int(deck.box_ids[np.argmax(covered > 1)])
        raise ValueError(f"box {box} is moved by more than one spline: each box takes one")
    model = NastranModel(
        grid=deck.grid,
        box_ids=_readonly(deck.box_ids),
        panels=deck.panels,
        ref_chord=deck.ref_chord,
        density=deck.density,
        symmetry=deck.symmetry,
        mkaero=deck.mkaero,
        flutter_cases=MappingProxyType(dict(deck.flutter_cases)),
        controls=MappingProxyType(_controls(deck)),
        splines=splines,
        eigenvectors=modes,
        structure=None,
        unsplined=_readonly(np.unique(deck.box_ids[covered == 0])),
        source=Path(bdf_path),
        _bdf=deck.bdf,
    )
    if modes is None:
        return model
    if not splines:
        raise ValueError("modes were given, but the deck has no SPLINE1/SPLINE2 to carry them")
    shapes = model.spline_modes(modes)
    eig = modes.eigenvalues.copy()
    floor = TOLERANCE * max(float(np.abs(eig).max()), 1.0)
    if np.any(eig < -floor):
        raise ValueError(f"eigenvalues {eig[eig < -floor].tolist()} are negative: unstable modes")
    eig = np.maximum(eig, 0.0)  # rigid-body modes' round-off
    structure = StructuralModel(
        np.diag(modes.generalized_mass), np.diag(eig * modes.generalized_mass), shapes
    )
    object.__setattr__(model, "structure", structure)
    return model


def _readonly(arr: NDArray) -> NDArray:
    arr = np.array(arr)
    arr.flags.writeable = False
    return arr


def _eigrl_norm(bdf: Any) -> str | None:
    norms = {str(m.norm or "MASS").upper() for m in bdf.methods.values() if m.type == "EIGRL"}
    norms |= {str(m.norm or "MAX").upper() for m in bdf.methods.values() if m.type == "EIGR"}
    return norms.pop() if len(norms) == 1 else None


def _frame(bdf: Any, cid: int, what: str) -> NDArray[np.float64]:
    """The rotation (rows: local unit vectors in basic) of a rectangular system."""
    if cid not in bdf.coords:
        raise ValueError(f"{what} refers to coordinate system {cid}, which the deck lacks")
    coord = bdf.coords[cid]
    if cid != 0 and coord.type not in ("CORD1R", "CORD2R"):
        raise ValueError(
            f"{what} uses {coord.type} {cid}: only rectangular systems (CORD1R, CORD2R) are read"
        )
    return np.asarray(coord.beta(), dtype=float)


def _frame_values(bdf: Any, modes: NastranModes, acsid: int) -> dict[int, NDArray]:
    """Each grid's (m, 6) values rotated from its CD frame into the aerodynamic frame."""
    aero = _frame(bdf, acsid, "AERO ACSID")
    out = {}
    for i, gid in enumerate(modes.ids.tolist()):
        node = bdf.nodes.get(gid)
        cd = 0 if node is None else int(node.cd or 0)
        rotation = aero @ _frame(bdf, cd, f"GRID {gid} CD").T
        shape = modes.shapes[:, i, :]
        out[gid] = np.hstack([shape[:, :3] @ rotation.T, shape[:, 3:] @ rotation.T])
    return out


def _positions(bdf: Any, ids: Sequence[int], acsid: int, what: str) -> NDArray[np.float64]:
    """(x, y, z) of the grids in the aerodynamic frame."""
    frame = bdf.coords[acsid]
    missing = [g for g in ids if g not in bdf.nodes]
    if missing:
        raise ValueError(f"{what} lists grids {missing[:5]} that the deck lacks")
    return np.array([frame.transform_node_to_local(bdf.nodes[g].get_position()) for g in ids])


def _set_ids(deck: Deck, sid: int, what: str) -> list[int]:
    bdf = deck.bdf
    if sid not in bdf.sets:
        raise ValueError(f"{what} refers to SET {sid}, which the deck lacks")
    card = bdf.sets[sid]
    if card.type == "SET1":
        return [int(g) for g in card.ids]
    if card.type == "SET2":
        panel = next((p for p in deck.panels if p.eid == card.macro), None)
        if panel is None:
            raise ValueError(f"SET2 {sid} refers to CAERO1 {card.macro}, which the deck lacks")
        ids = sorted(bdf.nodes)
        eta, xi = panel.locate(panel.in_plane(_positions(bdf, ids, deck.acsid, f"SET2 {sid}")))
        inside = (card.sp1 <= eta) & (eta <= card.sp2) & (card.ch1 <= xi) & (xi <= card.ch2)
        return [g for g, keep in zip(ids, inside, strict=True) if keep]
    raise ValueError(f"{what} refers to {card.type} {sid}: only SET1 and SET2 are read")


def _spline(deck: Deck, eid: int, card: Any) -> DeckSpline:
    what = f"{card.type} {eid}"
    caero = int(card.caero if isinstance(card.caero, int | np.integer) else card.caero.eid)
    panel = next((p for p in deck.panels if p.eid == caero), None)
    if panel is None:
        raise ValueError(f"{what} refers to CAERO1 {caero}, which the deck lacks")
    usage = str(getattr(card, "usage", "BOTH") or "BOTH").upper()
    if usage != "BOTH":
        raise ValueError(f"{what} USAGE = {usage}: only BOTH (forces and displacements) is read")
    if card.dz not in (None, 0, 0.0):
        raise ValueError(f"{what} DZ = {card.dz}: only DZ = 0 (interpolation) is read")
    last = panel.eid + (len(panel.span_fractions) - 1) * panel.nchord - 1
    lo, hi = max(int(card.box1), panel.eid), min(int(card.box2), last)
    rows = np.flatnonzero((deck.box_ids >= lo) & (deck.box_ids <= hi))
    if not rows.size:
        raise ValueError(
            f"{what} BOX1 = {card.box1}, BOX2 = {card.box2} select no box of CAERO1 {caero} "
            f"(boxes {panel.eid} to {last}): give a box range within the panel"
        )
    setg = int(card.setg if isinstance(card.setg, int | np.integer) else card.setg.sid)
    ids = _set_ids(deck, setg, what)
    points = panel.in_plane(_positions(deck.bdf, ids, deck.acsid, what))
    boxes = deck.grid.in_plane(rows)  # the plane the splines interpolate in
    if card.type == "SPLINE1":
        method = str(getattr(card, "method", "IPS") or "IPS").upper()
        if method not in ("IPS", "TPS"):
            raise ValueError(f"{what} METHOD = {method}: only IPS and TPS are read")
        spline = Spline.surface(points, boxes)
        return DeckSpline(eid, "SPLINE1", tuple(ids), rows, spline, frame=panel.frame)
    cid = int(card.cid or 0)
    rotation = _frame(deck.bdf, cid, f"{what} CID")
    aero = _frame(deck.bdf, deck.acsid, "AERO ACSID")
    axis = aero @ rotation[1]
    if abs(float(axis @ panel.frame.normal)) > TOLERANCE:
        raise ValueError(
            f"{what}: the y axis of CID {cid}, {axis.round(6).tolist()} in the aerodynamic "
            f"frame, leaves the plane of CAERO1 {caero} (normal "
            f"{panel.frame.normal.round(6).tolist()}): the elastic axis must lie in the "
            "panel's plane"
        )
    along = np.array([axis[0], axis @ panel.frame.span_direction])
    # Spline.beam's torsion is nose up about the axis pointing outboard (increasing eta),
    # whichever way the y axis of CID points.
    along *= math.copysign(1.0 / np.hypot(*along), along[1])
    origin = panel.in_plane(
        deck.bdf.coords[deck.acsid].transform_node_to_local(deck.bdf.coords[cid].origin)[None]
    )[0]
    stations = origin + np.outer((points - origin) @ along, along)
    # Spline.beam takes its stations outboard (stable order in eta): the inputs likewise.
    order = np.argsort(stations[:, 1], kind="stable")
    spline = Spline.beam(stations, boxes)
    return DeckSpline(eid, "SPLINE2", tuple(ids), rows, spline, along, order, panel.frame)


def _controls(deck: Deck) -> dict[str, Modes]:
    """AESURF: the boxes of ALID1 (and ALID2) rotate by 1 rad about the y axis of CID1
    (CID2), trailing edge down: ``Z = (h x r) . n`` (``h`` the hinge direction, ``r`` from
    its origin, ``n`` the box normal; ``h_x r_y - h_y r_x`` on a horizontal box), the rigid
    rotation, slope ``-h . e`` (``e`` the box's span direction; ``-h_y`` horizontal)."""
    bdf, out, grid = deck.bdf, {}, deck.grid
    frame = bdf.coords[deck.acsid]
    aero = _frame(bdf, deck.acsid, "AERO ACSID")
    for sid, card in sorted(bdf.aesurf.items()):
        what = f"AESURF {sid} ({card.label})"
        if card.eff not in (None, 1.0):
            raise ValueError(f"{what} EFF = {card.eff}: only EFF = 1 is read")
        z, slope = np.zeros((2, grid.size)), np.zeros(grid.size)
        for cid, alid in ((card.cid1, card.aelist_id1), (card.cid2, card.aelist_id2)):
            if alid is None or cid is None:
                continue
            alid = int(alid if isinstance(alid, int | np.integer) else alid.sid)
            if alid not in bdf.aelists:
                raise ValueError(f"{what} refers to AELIST {alid}, which the deck lacks")
            rows = np.flatnonzero(np.isin(deck.box_ids, bdf.aelists[alid].elements))
            cid = int(cid if isinstance(cid, int | np.integer) else cid.cid)
            hinge = aero @ _frame(bdf, cid, f"{what} CID")[1]
            normals = grid.normals[rows]
            if rows.size and np.abs(normals @ hinge).max() > TOLERANCE:
                box = int(deck.box_ids[rows[np.argmax(np.abs(normals @ hinge))]])
                raise ValueError(
                    f"{what}: the hinge (y axis of CID {cid}) leaves the plane of its box "
                    f"{box}: the hinge must lie in the plane of the boxes it turns"
                )
            o = frame.transform_node_to_local(bdf.coords[cid].origin)
            for row_z, points in zip(z, (grid.load_points_3d, grid.downwash_points_3d),
                                     strict=True):  # fmt: skip
                turned = np.cross(hinge, points[rows] - o)
                row_z[rows] = np.einsum("ij,ij->i", turned, normals)
            slope[rows] = -(grid.span_directions[rows] @ hinge)
        out[str(card.label)] = Modes.from_values(deck.grid, z[0], z[1], slope, (str(card.label),))
    return out

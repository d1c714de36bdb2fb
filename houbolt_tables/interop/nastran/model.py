"""A Nastran aeroelastic model on this package's box grid: :func:`load_model` and
:class:`NastranModel` (splines, control surfaces, modes from an op2 or from arrays)."""

from __future__ import annotations

import contextlib
import io
import math
import re
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from houbolt_tables import _validate
from houbolt_tables.aero.modes import Modes
from houbolt_tables.aeroelastic.splines import Spline
from houbolt_tables.aeroelastic.structure import StructuralModel
from houbolt_tables.interop.nastran.beam import beam_spline
from houbolt_tables.interop.nastran.cards import (
    PLANE_TOLERANCE,
    TOLERANCE,
    Deck,
    FlutterCase,
    ModalParameters,
    Panel,
    import_pynastran,
    read_deck,
)
from houbolt_tables.interop.nastran.source import (
    NastranDeckError,
    parse_deck,
    pynastran_message,
    quiet_logger,
)
from houbolt_tables.surfaces.frame import SurfaceFrame
from houbolt_tables.surfaces.grid import BoxGrid
from houbolt_tables.surfaces.symmetry import Symmetry

if TYPE_CHECKING:
    from houbolt_tables.aeroelastic.trim import TrimResult
    from houbolt_tables.interop.nastran.output import QHH, FlutterCaseResult, Normalwash
    from houbolt_tables.lookup.strip.table import KernelTable

__all__ = ["DeckSpline", "NastranModel", "NastranModes", "load_model"]

#: Relative tolerance of an eigenvalue printed with its vector against the eigenvalue table
#: (the f06 prints 7 digits; residual-vector augmentation moves the last one).
EIGENVALUE_TOLERANCE = 1e-5
#: Relative tolerance (of the deck's extent) of a grid's position in the modes' file
#: against the deck's: op2 geometry is single precision, decks print 8 digits.
POSITION_TOLERANCE = 1e-5

#: Components of a grid point's displacement, as Nastran orders them.
COMPONENTS = ("T1", "T2", "T3", "R1", "R2", "R3")


class _MassesMissing(NastranDeckError):
    """Eigenvectors not normalized by mass, and no generalized masses with them."""


@dataclass(frozen=True, eq=False)
class NastranModes:
    """Real eigenvectors by grid ID: what an op2, f06 or punch file holds, or eigenvectors
    from elsewhere.

    Attributes
    ----------
    ids : ndarray of int (n,)
        Grid IDs; none (n = 0) for a file with eigenvalues but no eigenvectors.
    shapes : ndarray (m, n, 6)
        T1, T2, T3, R1, R2, R3 of each mode at each grid, in the grid's displacement frame
        (its CD; the basic frame for CD = 0), as Nastran prints them.
    eigenvalues : ndarray (m,)
        omega^2 (rad^2/s^2).
    generalized_mass : ndarray (m,)
        ``phi^T M phi`` (1 for Nastran's default mass normalization).
    names : tuple of str
    source : Path or None
        The file they were read from (named in refusals).
    positions : mapping int -> ndarray (3,), or None
        The grids' positions in the basic frame where the file holds the model's geometry
        (an op2 of PARAM,POST,-1 or -2): checked against the deck's.
    """

    ids: NDArray[np.int64]
    shapes: NDArray[np.float64]
    eigenvalues: NDArray[np.float64]
    generalized_mass: NDArray[np.float64] | None = None
    names: tuple[str, ...] | None = None
    source: Path | None = None
    positions: Mapping[int, NDArray[np.float64]] | None = None

    def __post_init__(self) -> None:
        ids = np.asarray(self.ids)
        if ids.size == 0:
            ids = ids.astype(np.int64)
        if ids.ndim != 1 or ids.dtype.kind not in "iu" or len(set(ids.tolist())) != len(ids):
            raise ValueError(f"ids must be distinct whole grid IDs (n,), got {self.ids!r}")
        shapes = _validate.real_array("shapes", self.shapes).copy()
        if shapes.ndim != 3 or shapes.shape[1:] != (len(ids), 6):
            raise ValueError(
                f"shapes has shape {shapes.shape}: give (modes, {len(ids)} grids, 6), the "
                "components T1 T2 T3 R1 R2 R3 of each mode at each grid"
            )
        m = shapes.shape[0]
        eig = np.atleast_1d(np.asarray(self.eigenvalues, dtype=float))
        eig = _validate.real_array("eigenvalues", eig).copy() if eig.size else eig.copy()
        mass = np.ones(m) if self.generalized_mass is None else self.generalized_mass
        mass = np.atleast_1d(np.asarray(mass, dtype=float))
        mass = _validate.real_array("generalized_mass", mass).copy() if mass.size else mass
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
        if self.source is not None:
            object.__setattr__(self, "source", Path(self.source))
        if self.positions is not None:
            object.__setattr__(self, "positions", MappingProxyType(dict(self.positions)))

    @property
    def count(self) -> int:
        return self.shapes.shape[0]

    @property
    def has_vectors(self) -> bool:
        """Whether there are eigenvectors (not only eigenvalues)."""
        return self.count > 0 and self.ids.size > 0

    @property
    def origin(self) -> str:
        """Where the modes come from, for messages."""
        return "the modes given" if self.source is None else self.source.name

    @classmethod
    def read(cls, path: str | Path, *, norm: str | None = "MASS") -> NastranModes:
        """The eigenvectors of an op2 (binary), an f06 (``.f06``) or a punch file (``.pch``,
        ``.punch``): :meth:`from_op2`, :meth:`from_f06`, :meth:`from_punch`."""
        path = Path(path)
        if not path.is_file():
            raise NastranDeckError(path, "no such file: give an op2, f06 or punch file of modes")
        suffix = path.suffix.lower()
        if suffix == ".f06":
            return cls.from_f06(path, norm=norm)
        if suffix in (".pch", ".punch"):
            return cls.from_punch(path, norm=norm)
        with open(path, "rb") as handle:
            head = handle.read(4096)
        if suffix == ".op2" or b"\0" in head:
            return cls.from_op2(path, norm=norm)
        text = head.decode("latin-1")
        if "$EIGENVECTOR" in text.upper() or "$REAL OUTPUT" in text.upper():
            return cls.from_punch(path, norm=norm)
        return cls.from_f06(path, norm=norm)

    @classmethod
    def from_deck(
        cls, path: str | Path, *, count: int | None = None, spc: int | None = None
    ) -> NastranModes:
        """The lowest modes of the deck's own stick model (CBAR, CBEAM, CROD, CONROD,
        CONM1/2, CMASS1/2, CELAS1/2, RBE2, RBAR with SPC1/SPC/SPCADD and PS), solved here with scipy
        (:mod:`houbolt_tables.interop.nastran.structure`), normalized as its EIGRL/EIGR.

        Parameters
        ----------
        path : path
            The deck.
        count : int, optional
            How many modes (default: PARAM LMODES, else the ND of the deck's one method).
        spc : int, optional
            The SPC set (default: the one case control selects, or the deck's one set).

        Raises
        ------
        NastranDeckError
            For structural cards the solver does not read (naming them), a deck without
            a mode count, or an eigenproblem that does not solve.
        """
        from houbolt_tables.interop.nastran.structure import solve_deck

        return cls(**solve_deck(parse_deck(path), count, spc), source=Path(path))

    @classmethod
    def from_op2(cls, path: str | Path, *, norm: str | None = "MASS") -> NastranModes:
        """The real eigenvectors (table BOPHIG/OUGV1, analysis code 2) of an op2.

        Generalized masses come from the op2's real eigenvalue table (LAMA) when it has one
        for the same modes; otherwise the eigenvectors must be mass-normalized
        (``norm="MASS"``, EIGRL's default) and the masses are 1. An op2 without real
        eigenvectors gives the eigenvalues of its LAMA table and no grids (``ids`` empty):
        a model loaded with it has no structure. The grids' positions come with the modes
        where the op2 holds the geometry.

        Raises
        ------
        NastranDeckError
            For a file pyNastran cannot read, several subcases of real eigenvectors,
            eigenvalues that disagree with the LAMA table, or no generalized masses for
            vectors that are not mass-normalized.
        """
        path = Path(path)
        op2, geometry = _read_op2(path)
        real = {key: vec for key, vec in op2.eigenvectors.items() if vec.analysis_code == 2}
        lama = next((t for t in op2.eigenvalues.values() if hasattr(t, "generalized_mass")), None)
        if len(real) > 1:
            raise NastranDeckError(path, f"holds {len(real)} subcases of real eigenvectors "
                                   f"({sorted(map(str, real))}): the reader takes one; give "
                                   "modes= the subcase's vectors")  # fmt: skip
        if not real:
            if lama is None:
                return cls(np.zeros(0, np.int64), np.zeros((0, 0, 6)), np.zeros(0), source=path)
            numbers = np.asarray(lama.mode, dtype=int)
            return cls(np.zeros(0, np.int64), np.zeros((len(numbers), 0, 6)),
                       np.asarray(lama.eigenvalues, dtype=float),
                       np.asarray(lama.generalized_mass, dtype=float),
                       tuple(f"mode {n}" for n in numbers), source=path)  # fmt: skip
        vectors = next(iter(real.values()))
        modes = np.asarray(vectors.modes, dtype=int)
        eig = np.asarray(vectors.eigns, dtype=float)
        mass = None
        if lama is not None:
            numbers = np.asarray(lama.mode, dtype=int).tolist()
            if set(modes.tolist()) <= set(numbers):
                order = [numbers.index(n) for n in modes]
                mass = np.asarray(lama.generalized_mass, dtype=float)[order]
                table = np.asarray(lama.eigenvalues, dtype=float)[order]
                _same_eigenvalues(path, modes, eig, table, "its eigenvalue table (LAMA)")
        if mass is None and norm != "MASS":
            raise _MassesMissing(
                path,
                "has no real eigenvalue table (LAMA) with generalized masses and the "
                f"eigenvectors are normalized {norm!r}, not by mass: write the LAMA table "
                "(PARAM,POST,-2 with the modes) or use NORM=MASS on EIGRL",
            )
        grids = vectors.node_gridtype[:, 1] == 1
        return cls(
            ids=np.asarray(vectors.node_gridtype[grids, 0], dtype=np.int64),
            shapes=np.asarray(vectors.data[:, grids, :], dtype=float),
            eigenvalues=eig,
            generalized_mass=mass,
            names=tuple(f"mode {n}" for n in modes),
            source=path,
            positions=geometry,
        )

    @classmethod
    def from_f06(cls, path: str | Path, *, norm: str | None = "MASS") -> NastranModes:
        """The REAL EIGENVECTOR tables of an f06 (grid points, type G), with the
        eigenvalues printed above each and the generalized masses of the REAL EIGENVALUES
        table printed before them (the last such table; without it the vectors must be
        mass-normalized, ``norm="MASS"``).

        Raises
        ------
        NastranDeckError
            Without real eigenvectors, with several subcases of them, or with a table line
            that does not read.
        """
        path = Path(path)
        return _from_listing(cls, path, _f06_tables(path), norm)

    @classmethod
    def from_punch(cls, path: str | Path, *, norm: str | None = "MASS") -> NastranModes:
        """The eigenvectors of a punch file (``DISP(PUNCH)`` of the modes): ``$EIGENVECTOR``
        blocks, each with its ``$EIGENVALUE = ... MODE = n`` line and a grid's T1-T3 on one
        line and R1-R3 on its ``-CONT-`` line. A punch file holds no generalized masses:
        the vectors must be mass-normalized (``norm="MASS"``, EIGRL's default).

        Raises
        ------
        NastranDeckError
            Without eigenvectors, with several subcases of them, with a line that does not
            read, or for vectors that are not mass-normalized.
        """
        path = Path(path)
        return _from_listing(cls, path, _punch_tables(path), norm)


def _same_eigenvalues(path: Path, modes: NDArray, eig: NDArray, table: NDArray, what: str) -> None:
    """Eigenvalues printed with the vectors against the file's eigenvalue table: another
    run's table (or vectors) would pair frequencies with the wrong shapes."""
    scale = max(float(np.abs(table).max(initial=0.0)), 1e-30)
    off = np.abs(eig - table) > EIGENVALUE_TOLERANCE * np.maximum(np.abs(table), 1e-9 * scale)
    if np.any(off):
        j = int(np.argmax(off))
        raise NastranDeckError(
            path,
            f"mode {int(modes[j])}'s eigenvalue {eig[j]:.7g} with its eigenvector differs from "
            f"{table[j]:.7g} in {what}: the vectors and the table come from different runs; "
            "give the modes of one run",
        )


def _read_op2(path: Path) -> tuple[Any, dict[int, NDArray] | None]:
    """pyNastran's op2 (silenced), with the grids' basic positions where it holds them."""
    if not path.is_file():
        raise NastranDeckError(path, "no such file: give the op2 of the modes")
    geom = import_pynastran("op2.op2_geom")
    printed = io.StringIO()
    op2 = None
    with contextlib.redirect_stdout(printed):  # pyNastran prints what it cannot read
        try:
            # With the geometry (GEOM1) where the op2 has it: the grids' positions.
            op2 = geom.read_op2_geom(str(path), log=quiet_logger(), debug=None)
        except Exception:  # an unreadable geometry table: the results alone
            op2 = None
        if op2 is None:
            try:
                op2 = import_pynastran("op2.op2").read_op2(str(path), log=quiet_logger(),
                                                           debug=None)  # fmt: skip
            except Exception as err:  # pyNastran's failure, in one line
                raise NastranDeckError(path, "pyNastran cannot read it as an op2: "
                                       f"{pynastran_message(err)}") from None  # fmt: skip
    nodes = getattr(op2, "nodes", None) or {}
    positions = {}
    for gid, node in nodes.items():
        try:
            cp = int(node.cp or 0)
            xyz = np.asarray(node.xyz, dtype=float)
            if cp != 0:
                xyz = np.asarray(op2.coords[cp].transform_node_to_global(xyz), dtype=float)
            positions[int(gid)] = xyz
        except Exception:  # a grid in a system the op2 does not define: not compared
            continue
    return op2, positions or None


def _f06_tables(path: Path) -> tuple[dict, dict]:
    """{subcase: {mode: (eigenvalue, {grid: 6 values})}} and {mode: (eigenvalue, mass)} of
    an f06's REAL EIGENVECTOR and (last) REAL EIGENVALUES tables."""
    vectors: dict[int, dict[int, tuple[float, dict[int, list[float]]]]] = {}
    table: dict[int, tuple[float, float]] = {}
    subcase, eigenvalue, current, state = 1, math.nan, None, None
    number = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[EeDd]?[-+]\d+)?"
    with open(path, errors="replace") as handle:
        for n, line in enumerate(handle, start=1):
            upper = line.upper()
            if upper.startswith("1"):  # a new page: its header lines follow
                # A table runs on over the page break; its header is printed again.
                state = {"vector": "page", "page": "page", "values": "values page"}.get(state)
                continue
            found = re.search(r"SUBCASE\s+(\d+)\s*$", upper)
            if found and upper.startswith("0"):
                subcase = int(found.group(1))
                continue
            if "R E A L   E I G E N V A L U E S" in upper:
                if state != "values page":  # a new table, not the same one on a new page
                    table = {}
                state = "values"
                continue
            found = re.match(r"\s*EIGENVALUE\s*=\s*(" + number + r")", upper)
            if found:
                eigenvalue = float(found.group(1).replace("D", "E"))
                continue
            found = re.search(r"R E A L   E I G E N V E C T O R   N O \.\s*(\d+)", upper)
            if found:
                mode = int(found.group(1))
                current = vectors.setdefault(subcase, {}).setdefault(mode, (eigenvalue, {}))[1]
                state = "vector"
                continue
            fields = line.split()
            if state == "values" and len(fields) == 7 and fields[0].isdigit():
                try:
                    table[int(fields[0])] = (float(fields[2]), float(fields[5]))
                except ValueError:
                    raise NastranDeckError(path, "a REAL EIGENVALUES line does not read: "
                                           f"{line.strip()!r}", line=n) from None  # fmt: skip
            elif state in ("vector", "page") and current is not None and len(fields) == 8:
                if not fields[0].isdigit() or fields[1] not in ("G", "S", "E"):
                    continue
                if fields[1] != "G":  # scalar and extra points: no grid motion to spline
                    continue
                try:
                    current[int(fields[0])] = [float(v) for v in fields[2:]]
                except ValueError:
                    raise NastranDeckError(path, "a REAL EIGENVECTOR line does not read: "
                                           f"{line.strip()!r}", line=n) from None  # fmt: skip
    return vectors, table


def _punch_tables(path: Path) -> tuple[dict, dict]:
    """{subcase: {mode: (eigenvalue, {grid: 6 values})}} of a punch file, and no table."""
    vectors: dict[int, dict[int, tuple[float, dict[int, list[float]]]]] = {}
    subcase, current, kind, pending = 1, None, None, None
    with open(path, errors="replace") as handle:
        for n, raw in enumerate(handle, start=1):
            line = raw[:72].rstrip()  # columns 73-80 hold the card's sequence number
            upper = line.upper().strip()
            if upper.startswith("$"):
                found = re.match(r"\$SUBCASE ID\s*=\s*(\d+)", upper)
                if found:
                    subcase = int(found.group(1))
                if upper.startswith("$EIGENVECTOR") or upper.startswith("$DISPLACEMENT"):
                    kind = upper[1:].split()[0]
                if upper.startswith("$COMPLEX") or upper.startswith("$REAL-IMAG"):
                    kind = "COMPLEX"
                found = re.match(r"\$EIGENVALUE\s*=\s*(\S+)\s+MODE\s*=\s*(\d+)", upper)
                if found and kind == "EIGENVECTOR":
                    try:
                        value = float(found.group(1))
                    except ValueError:
                        raise NastranDeckError(path, f"an $EIGENVALUE line does not read: "
                                               f"{line.strip()!r}", line=n) from None  # fmt: skip
                    mode = int(found.group(2))
                    current = vectors.setdefault(subcase, {}).setdefault(mode, (value, {}))[1]
                continue
            if kind != "EIGENVECTOR" or current is None or not upper:
                continue
            fields = upper.split()
            try:
                if fields[0] == "-CONT-":
                    if pending is None:
                        raise ValueError
                    gid, values = pending
                    if values is not None:
                        current[gid] = values + [float(v) for v in fields[1:4]]
                    pending = None
                else:
                    gid, point = int(fields[0]), fields[1]
                    # Scalar and extra points (S, E) have one value and no rotations.
                    pending = (gid, [float(v) for v in fields[2:5]] if point == "G" else None)
                    if point != "G":
                        pending = None
            except (ValueError, IndexError):
                raise NastranDeckError(path, f"a punch line does not read as an eigenvector's: "
                                       f"{line.strip()!r}", line=n) from None  # fmt: skip
    return vectors, {}


def _from_listing(cls: type, path: Path, tables: tuple[dict, dict], norm: str | None) -> Any:
    """NastranModes from parsed f06 or punch tables."""
    vectors, table = tables
    if not vectors:
        raise NastranDeckError(path, "holds no real eigenvectors: print them with DISP = ALL "
                               "(or DISP(PUNCH) = ALL) in the normal modes subcase")  # fmt: skip
    if len(vectors) > 1:
        raise NastranDeckError(path, f"holds real eigenvectors of {len(vectors)} subcases "
                               f"({sorted(vectors)}): the reader takes one; give modes= the "
                               "subcase's vectors")  # fmt: skip
    modes = next(iter(vectors.values()))
    numbers = sorted(modes)
    ids = sorted(modes[numbers[0]][1])
    for mode in numbers:
        if sorted(modes[mode][1]) != ids:
            raise NastranDeckError(path, f"mode {mode} is printed at other grids than mode "
                                   f"{numbers[0]}: give every mode at the same grids")  # fmt: skip
    shapes = np.array([[modes[m][1][g] for g in ids] for m in numbers], dtype=float)
    eig = np.array([modes[m][0] for m in numbers], dtype=float)
    mass = None
    if table and set(numbers) <= set(table):
        mass = np.array([table[m][1] for m in numbers])
        listed = np.array([table[m][0] for m in numbers])
        _same_eigenvalues(path, np.array(numbers), eig, listed, "its REAL EIGENVALUES table")
    if mass is None and norm != "MASS":
        raise _MassesMissing(path, f"gives no generalized masses and the eigenvectors are "
                               f"normalized {norm!r}, not by mass: use NORM=MASS on EIGRL or "
                               "give modes= with the masses")  # fmt: skip
    return cls(np.array(ids, dtype=np.int64), shapes, eig, mass,
               tuple(f"mode {m}" for m in numbers), source=path)  # fmt: skip


@dataclass(frozen=True, eq=False)
class DeckSpline:
    """A SPLINE1/SPLINE4 or SPLINE2/SPLINE5 card as a linear map from grid values to its
    boxes.

    The spline works in the plane of its CAERO1 (``frame``), in the plane's coordinates
    (x, eta): the grids are projected onto the plane, and their displacement along the
    plane's normal is interpolated (T3 on a horizontal panel; the boxes' deflections of
    :class:`houbolt_tables.Modes` are along the same normal).

    Attributes
    ----------
    eid : int
    kind : str
        ``SPLINE1``, ``SPLINE4`` (surface: the grids' displacement along the normal) or
        ``SPLINE2``, ``SPLINE5`` (beam: that displacement, and the rotations its DTHX and
        DTHY attach; :mod:`houbolt_tables.interop.nastran.beam`).
    grid_ids : tuple of int
        The SET1/SET2 grids, in the order of the spline's inputs.
    rows : ndarray of int
        The grid's boxes (rows) it moves: its CAERO's boxes BOX1 to BOX2, or its AELIST's.
    spline : Spline
        On the boxes ``rows`` alone (row i of its matrices is box ``rows[i]``), as a grid
        in the plane's coordinates (x, eta).
    axis : ndarray (2,) or None
        Beam: the unit vector along the elastic axis in the plane's coordinates (x, eta),
        pointing outboard (eta increasing); (x, y) on a horizontal panel.
    rotations : tuple of str
        Beam: the rotations among the inputs after the deflections, in order: ``"slope"``
        (about the spline's x axis, aft of the axis in the plane: DTHX >= 0) and
        ``"twist"`` (about the axis, nose up: DTHY >= 0).
    frame : SurfaceFrame
        The plane of the spline's CAERO1.
    unread : str or None
        Why ``spline`` is None: a method of Nastran's the reader does not implement
        (``"SPLINE4 2 METH = FPS (the finite plate spline) is not read"``). The deck's
        aerodynamics still load; what needs the spline (modes on the boxes, flutter, Q of
        the structure's modes, trim, loads on its grids) refuses, naming it.
    """

    eid: int
    kind: str
    grid_ids: tuple[int, ...]
    rows: NDArray[np.int64]
    spline: Spline | None
    axis: NDArray[np.float64] | None = None
    rotations: tuple[str, ...] = ()
    frame: SurfaceFrame = field(default_factory=SurfaceFrame)
    unread: str | None = None

    def values(self, frame_values: Mapping[int, NDArray]) -> NDArray[np.float64]:
        """The spline's inputs (p, m) from each grid's (m, 6) values in the aero frame:
        (T1, T2, T3) . normal, and for a beam then the rotations (R1, R2, R3) . (axis x
        normal) (the slope along the axis) and (R1, R2, R3) . axis (the twist, nose up
        about the axis pointing outboard), as :attr:`rotations` lists them."""
        normal = self.frame.normal
        deflection = np.array([frame_values[g][:, :3] @ normal for g in self.grid_ids])
        if self.axis is None:
            return deflection
        axis = self.axis[0] * np.array([1.0, 0.0, 0.0]) + self.axis[1] * self.frame.span_direction
        about = {"slope": np.cross(axis, normal), "twist": axis}
        parts = [deflection]
        for name in self.rotations:
            parts.append(np.array([frame_values[g][:, 3:] @ about[name] for g in self.grid_ids]))
        return np.concatenate(parts)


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
        to the boxes: the lowest PARAM LMODES of the modes given (LMODES 0: those from
        LFREQ to HFREQ Hz), damped as case control's SDAMP TABDMP1 says (``g(f)``; PARAM
        KDAMP 1, the default: viscous ``b = g omega m``; -1: structural ``g``). None
        without modes, or while a spline is not implemented (:meth:`unread_splines`; the
        modes are then kept in ``eigenvectors``); :meth:`no_structure` says which.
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
    _text: Any = field(repr=False, default=None)
    #: Why the deck's own structure was not solved, where no modes were given.
    unsolved: str | None = field(repr=False, default=None)

    def flutter(
        self, case: int | None = None, *, table: KernelTable | None = None
    ) -> FlutterCaseResult | tuple[FlutterCaseResult, ...]:
        """Run FLUTTER case ``case`` (its SID) with this package's aerodynamics; None: every
        case, a tuple in SID order (see :func:`houbolt_tables.interop.nastran.output.run_case`).
        """
        from houbolt_tables.interop.nastran.output import run_case, subsonic

        if not self.flutter_cases:
            raise NastranDeckError(self.source, "has no FLUTTER card: there is no case to run")
        if case is None:
            runs, refused = [], []
            for sid in sorted(self.flutter_cases):
                try:
                    subsonic(self, sid)
                except NastranDeckError as err:
                    refused.append(err)
                    continue
                runs.append(sid)
            if not runs:
                raise refused[0]
            if self.structure is None:
                raise self.no_structure()
            for err in refused:  # the subsonic cases run; each other one named in a line
                warnings.warn(str(err), RuntimeWarning, stacklevel=2)
            return tuple(run_case(self, sid, table) for sid in runs)
        if case not in self.flutter_cases:
            raise ValueError(
                f"case = {case!r}: the deck's FLUTTER cases are {sorted(self.flutter_cases)}"
            )
        subsonic(self, case)  # the deck's own problem first, before the modes'
        if self.structure is None:
            raise self.no_structure()
        return run_case(self, case, table)

    def trim(
        self, subcase: int | None = None, *, table: KernelTable | None = None
    ) -> TrimResult | tuple[TrimResult, ...]:
        """Trim SOL 144 subcase ``subcase`` (its case control ID) with this package's
        steady aerodynamics; None: every subcase with a TRIM, a tuple in subcase order, each
        supersonic one named in a warning (:func:`houbolt_tables.interop.nastran.trim.run_trim`).
        """
        from houbolt_tables.interop.nastran.trim import run_trim, subsonic_trim, trim_subcases

        if subcase is not None:
            return run_trim(self, subcase, table)
        cases = trim_subcases(self)
        if not cases:
            raise NastranDeckError(
                self.source, "selects no TRIM in case control: there is no subcase to trim"
            )
        runs, refused = [], []
        for sub in sorted(cases):
            try:
                subsonic_trim(self, sub)
            except NastranDeckError as err:
                refused.append(err)
                continue
            runs.append(sub)
        if not runs:
            raise refused[0]
        for err in refused:  # the subsonic subcases run; each other one named in a line
            warnings.warn(str(err), RuntimeWarning, stacklevel=2)
        return tuple(run_trim(self, sub, table) for sub in runs)

    def error(self, message: str) -> NastranDeckError:
        """A refusal naming the deck and the line of the card ``message`` starts with."""
        if self._text is None:
            return NastranDeckError(self.source, message)
        return self._text.error(message)

    def no_structure(self) -> NastranDeckError:
        """What is missing for flutter and Q of the structure's modes, in one line: the
        splines the reader does not implement (:attr:`DeckSpline.unread`, at the first
        one's line), and the modes (none given, and why the deck's own were not solved;
        or a file of eigenvalues without eigenvectors)."""
        splines = self.unread_splines()
        modes = self.eigenvectors
        if modes is not None and modes.has_vectors and splines is not None:
            return self.error(f"{splines}, so {_whose(modes)} cannot be carried to the boxes")
        if modes is None:
            why = (
                f" and its own structure was not solved ({self.unsolved})" if self.unsolved else ""
            )
            missing = (
                f"no modes were given{why}: load the deck with op2= or modes= (an op2, "
                "f06 or punch file with the real eigenvectors, or a NastranModes)"
            )
            if splines is None:
                return NastranDeckError(self.source, missing)
            return self.error(f"{splines}, and {missing}")
        held = (f"{modes.count} real eigenvalues but no real eigenvectors" if modes.count
                else "no real eigenvectors (nor real eigenvalues)")  # fmt: skip
        own = f" and its own structure was not solved ({self.unsolved})" if self.unsolved else ""
        missing = (
            f"{modes.origin} holds {held}{own}: give the modes of a normal modes run with "
            "DISP = ALL (PARAM,POST,-2 for an op2), or its f06 or punch file"
        )
        if splines is not None:
            return self.error(f"{splines}, and {missing}")
        return NastranDeckError(
            modes.source or self.source,
            f"holds {held}, so {self.source.name} has no structure to run{own}: give the "
            "modes of a normal modes run with DISP = ALL (PARAM,POST,-2 for an op2), or its "
            "f06 or punch file",
        )

    def unread_splines(self) -> str | None:
        """The splines that are read but not implemented (:attr:`DeckSpline.unread`), as a
        clause naming the first and counting the others, with what to use instead; None
        when every spline is implemented."""
        deferred = [sp for sp in self.splines if sp.unread is not None]
        if not deferred:
            return None
        others = ""
        if len(deferred) > 1:
            names = [f"{sp.kind} {sp.eid}" for sp in deferred[1:]]
            shown = ", ".join(names[:4]) + (", ..." if len(names) > 4 else "")
            others = f" (nor {len(names)} other spline{'s' if len(names) > 1 else ''}: {shown})"
        instead = sorted({"METH = BEAM" if sp.kind == "SPLINE5" else "METH = IPS"
                          for sp in deferred})  # fmt: skip
        return f"{deferred[0].unread}{others}; use {' or '.join(instead)}"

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
        """``eigenvectors`` carried to the boxes by the deck's splines.

        Raises
        ------
        NastranDeckError
            Where a spline is not implemented (:meth:`unread_splines`), naming it.
        """
        splines = self.unread_splines()
        if splines is not None:
            raise self.error(f"{splines}, so {_whose(eigenvectors)} cannot be carried to the boxes")
        values = _frame_values(self._bdf, eigenvectors, self._acsid)
        n, m = self.grid.size, eigenvectors.count
        arrays = [np.zeros((n, m)) for _ in range(3)]
        for sp in self.splines:
            missing = sorted(set(sp.grid_ids) - set(values))
            if missing:
                raise NastranDeckError(
                    eigenvectors.source or self.source,
                    f"the eigenvectors lack grids {missing[:5]} that {sp.kind} {sp.eid} uses",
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
    modes: NastranModes | str | Path | None = None,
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
    modes : NastranModes or path, optional
        Eigenvectors from elsewhere (instead of ``op2``): a :class:`NastranModes`, or the
        path of an op2, an f06 (its REAL EIGENVECTOR tables) or a punch file
        (:meth:`NastranModes.read`).
    regrid : bool
        False: Nastran's own boxes, strips of any widths as the cards cut them. True: the
        same planform cut into equal strips no wider than the deck's narrowest (chordwise
        divisions kept); AESURF and SPLINE box ranges then select the new boxes whose
        centres lie in the listed Nastran boxes.

    Returns
    -------
    NastranModel
        Given neither ``op2`` nor ``modes``, or modes without eigenvectors (an op2 of
        eigenvalues or of complex flutter results only), the deck's own structure solved
        (:meth:`NastranModes.from_deck`: a stick model of the cards it reads; the file's
        eigenvalues, where it holds some, must be the solved ones within
        :data:`EIGENVALUE_MATCH`); where it cannot be (cards it does not read, no EIGRL),
        ``structure`` is None and ``unsolved`` says why. ``structure`` is None too where a
        spline's method is not implemented
        (SPLINE1/SPLINE4 METH = FPS, SPLINE5 METH = RIS: the boxes and matrices load, and
        ``flutter()``, ``qhh()`` and ``trim()`` name the spline).

    Raises
    ------
    ImportError
        Without pyNastran (``pip install "houbolt-tables[nastran]"``, numpy < 2).
    NastranDeckError
        A ValueError of one line ``FILE[:LINE]: message`` for cards the reader cannot
        honour (naming the card, its ID and what is supported), for a layout that breaks
        Scheme I's equal strips, and for modes that are not the deck's (grids missing,
        positions or eigenvalue tables that differ).
    """
    if op2 is not None and modes is not None:
        raise ValueError("give op2= or modes=, not both")
    if modes is not None and not isinstance(modes, NastranModes | str | Path):
        raise ValueError(
            f"modes must be a NastranModes or the path of an op2, f06 or punch file, got "
            f"{type(modes).__name__}"
        )
    deck = read_deck(bdf_path, regrid=regrid)
    try:
        unsolved = None
        if op2 is not None or isinstance(modes, str | Path):
            modes = _read_modes(deck, Path(op2 if op2 is not None else modes))  # type: ignore[arg-type]
        if modes is None or not modes.has_vectors:
            # A file of eigenvalues (or of complex results only) gives no shapes: the
            # deck's own structure gives them where the solver reads it.
            modes, unsolved = _own_modes(deck, bdf_path, held=modes)
        model = _model(deck, modes, Path(bdf_path))
        return model if unsolved is None else replace(model, unsolved=unsolved)
    except NastranDeckError:
        raise
    except ValueError as err:  # the checks name the card first: find its line
        raise deck.error(str(err)) from None
    except (AssertionError, KeyError) as err:  # pyNastran's, on a card it holds
        raise deck.error(f"pyNastran: {pynastran_message(err)}") from None


def _own_modes(
    deck: Deck, bdf_path: str | Path, held: NastranModes | None = None
) -> tuple[NastranModes | None, str | None]:
    """The deck's own stick model solved (as :meth:`NastranModes.from_deck`, on the deck
    already read rather than parsing it again), or ``held`` (modes without eigenvectors,
    or None) and why not: a deck without a structure the solver reads still loads, for
    its matrices. Where ``held`` has eigenvalues, the solved ones must be them."""
    from houbolt_tables.interop.nastran.structure import solve_deck

    try:
        own = NastranModes(**solve_deck(deck), source=Path(bdf_path))
    except ValueError as err:  # NastranDeckError's message is without the file and line
        return held, getattr(err, "message", str(err))
    if held is not None and held.count:
        _solved_as_held(own, held)
    return own, None


#: How far the deck's solved eigenvalues may lie from those of a file given with it (the
#: stick solver's own difference from Nastran's: 0.21 % on fmondsp's CBEAM model).
EIGENVALUE_MATCH = 0.02


def _solved_as_held(own: NastranModes, held: NastranModes) -> None:
    """Refuse ``held``'s eigenvalues (omega^2) where the deck's own structure's lowest
    ones differ from them by more than :data:`EIGENVALUE_MATCH` (rigid-body modes, below
    1e-6 of the largest, compared as zero): the file is then another model's."""
    count = min(own.count, held.count)
    mine, theirs = np.sort(own.eigenvalues)[:count], np.sort(held.eigenvalues)[:count]
    floor = 1e-6 * max(float(np.abs(theirs).max(initial=0.0)), 1.0)
    differ = np.abs(mine - theirs) > EIGENVALUE_MATCH * np.maximum(np.abs(theirs), floor)
    if np.any(differ):
        j = int(np.argmax(differ))
        raise NastranDeckError(
            held.source or own.source,
            f"eigenvalue {j + 1} is {theirs[j]:.6g} there and {mine[j]:.6g} in "
            f"{own.origin}'s own structure (more than {EIGENVALUE_MATCH:.0%} apart): the "
            "file comes from another model; give the deck's own modes",
        )


def _read_modes(deck: Deck, path: Path) -> NastranModes:
    """The modes of ``path`` (:meth:`NastranModes.read`) for the deck's EIGR/EIGRL norm;
    where their masses are missing, refused for not being the deck's modes first, if
    they are not (that is the more telling of the two)."""
    try:
        return NastranModes.read(path, norm=_eigrl_norm(deck.bdf))
    except _MassesMissing as missing:
        loose = NastranModes.read(path, norm="MASS")
        if loose.has_vectors:
            _belongs(
                deck, loose, [_spline(deck, e, c) for e, c in sorted(deck.bdf.splines.items())]
            )
        raise missing from None


def _model(deck: Deck, modes: NastranModes | None, source: Path) -> NastranModel:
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
        source=source,
        _bdf=deck.bdf,
        _text=deck.text,
    )
    if modes is None or not modes.has_vectors:
        return model
    if not splines:
        raise ValueError(
            "modes were given, but the deck has no SPLINE1, SPLINE2, SPLINE4 or SPLINE5 to "
            "carry them"
        )
    _belongs(deck, modes, splines)
    if any(sp.unread is not None for sp in splines):
        return model  # the modes kept; what needs them says which spline is missing
    eig = modes.eigenvalues.copy()
    floor = TOLERANCE * max(float(np.abs(eig).max()), 1.0)
    if np.any(eig < -floor):
        raise NastranDeckError(
            modes.source or source,
            f"eigenvalues {eig[eig < -floor].tolist()} are negative: unstable modes",
        )
    modal = deck.modal or ModalParameters()
    keep = _kept(modes, modal, deck)
    modes = NastranModes(modes.ids, modes.shapes[keep], modes.eigenvalues[keep],
                         modes.generalized_mass[keep], tuple(modes.names[i] for i in keep),
                         modes.source, modes.positions)  # fmt: skip
    shapes = model.spline_modes(modes)
    eig = np.maximum(eig[keep], 0.0)  # rigid-body modes' round-off
    mass = modes.generalized_mass
    damping = None
    if modal.sdamp is not None:
        omega = np.sqrt(eig)
        g = modal.g(omega / (2 * math.pi))
        # KDAMP = 1: viscous b = g omega m (Nastran's default); -1: complex stiffness g.
        damping = np.diag(g * omega * mass) if modal.kdamp == 1 else g
    structure = StructuralModel(np.diag(mass), np.diag(eig * mass), shapes, damping=damping)
    object.__setattr__(model, "structure", structure)
    return model


def _whose(modes: NastranModes) -> str:
    """``the modes given`` or ``the modes of FILE``, for messages."""
    return modes.origin if modes.source is None else f"the modes of {modes.origin}"


def _kept(modes: NastranModes, modal: ModalParameters, deck: Deck) -> NDArray[np.int64]:
    """The modes flutter uses, in their order: the lowest PARAM LMODES of them, or (LMODES
    0) those of frequency from LFREQ to HFREQ (Hz), as Nastran's modal formulation."""
    eig = np.maximum(modes.eigenvalues, 0.0)
    if modal.lmodes > 0:
        lowest = np.argsort(eig, kind="stable")[: modal.lmodes]
        return np.sort(lowest)
    hz = np.sqrt(eig) / (2 * math.pi)
    keep = np.flatnonzero((hz >= modal.lfreq) & (hz <= modal.hfreq))
    if not keep.size:
        raise deck.error(
            f"PARAM LFREQ {modal.lfreq:g} and HFREQ {modal.hfreq:g} (Hz) keep none of the "
            f"{modes.count} modes of {modes.origin} (from {hz.min():.4g} to {hz.max():.4g} Hz): "
            "widen the range or give PARAM LMODES"
        )
    return keep


def _belongs(deck: Deck, modes: NastranModes, splines: Sequence[DeckSpline]) -> None:
    """Refuse eigenvectors that are not the deck's: grids the splines use that they lack,
    or (where their file holds the geometry) grids at other positions than the deck's."""
    origin = modes.source or (deck.text.path if deck.text is not None else "deck")
    have = set(modes.ids.tolist())
    for sp in splines:
        missing = [g for g in sp.grid_ids if g not in have]
        if missing:
            raise NastranDeckError(
                origin,
                f"the eigenvectors lack grids {missing[:5]} ({len(missing)} of the "
                f"{len(sp.grid_ids)} grids of {sp.kind} {sp.eid} of {deck.text.path.name}; "
                f"they have {len(have)} grids, IDs {int(modes.ids.min())}-"
                f"{int(modes.ids.max())}): they are not this deck's modes; give the modes of "
                "the deck's own structural model",
            )
    if not modes.positions:
        return
    used = sorted({g for sp in splines for g in sp.grid_ids})
    mine = {g: np.asarray(deck.bdf.nodes[g].get_position(), dtype=float) for g in used}
    scale = max(float(np.abs(np.array(list(mine.values()))).max()), 1e-30)
    for g in used:
        theirs = modes.positions.get(g)
        if theirs is None:
            continue
        if np.abs(theirs - mine[g]).max() > POSITION_TOLERANCE * scale:
            raise NastranDeckError(
                origin,
                f"GRID {g} lies at {_point(theirs)} (basic frame) there and at "
                f"{_point(mine[g])} in {deck.text.path.name}: the eigenvectors come from "
                "another model; give the modes of the deck's own structural model",
            )


def _point(xyz: NDArray) -> str:
    return "(" + ", ".join(f"{v:.6g}" for v in xyz) + ")"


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
    """A SPLINE1/SPLINE4 (surface) or SPLINE2/SPLINE5 (beam) card on its boxes: BOX1 to
    BOX2 of its CAERO1, or (SPLINE4, SPLINE5) the boxes its AELIST lists."""
    what = f"{card.type} {eid}"
    caero = int(card.caero if isinstance(card.caero, int | np.integer) else card.caero.eid)
    panel = next((p for p in deck.panels if p.eid == caero), None)
    if panel is None:
        raise ValueError(f"{what} refers to CAERO1 {caero}, which the deck lacks")
    usage = str(getattr(card, "usage", "BOTH") or "BOTH").upper()
    if usage != "BOTH":
        raise ValueError(f"{what} USAGE = {usage}: only BOTH (forces and displacements) is read")
    surface = card.type in ("SPLINE1", "SPLINE4")
    if surface and card.dz not in (None, 0, 0.0):
        raise ValueError(
            f"{what} DZ = {card.dz}: a surface spline is read with DZ = 0 (interpolation) "
            "only; use DZ = 0, or a beam spline (SPLINE2) whose DZ is read"
        )
    last = panel.eid + (len(panel.span_fractions) - 1) * panel.nchord - 1
    if card.type in ("SPLINE4", "SPLINE5"):
        alid = int(card.aelist if isinstance(card.aelist, int | np.integer) else card.aelist.sid)
        if alid not in deck.bdf.aelists:
            raise ValueError(f"{what} refers to AELIST {alid}, which the deck lacks")
        listed = np.unique(np.asarray(deck.bdf.aelists[alid].elements, dtype=np.int64))
        outside = listed[(listed < panel.eid) | (listed > last)]
        if outside.size:
            raise ValueError(
                f"{what} AELIST {alid} lists boxes {outside[:5].tolist()} outside CAERO1 "
                f"{caero} (boxes {panel.eid} to {last}): list the panel's own boxes"
            )
        rows = np.flatnonzero(np.isin(deck.box_ids, listed))
        chosen = f"AELIST {alid}"
    else:
        # BOX1 and BOX2 are opposite corners of a rectangular array of the panel's boxes
        # (strips by chordwise boxes), as Nastran reads them, not a range of numbers.
        lo, hi = max(int(card.box1), panel.eid), min(int(card.box2), last)
        corners = [divmod(box - panel.eid, panel.nchord) for box in (lo, hi)]
        (s1, s2), (c1, c2) = (sorted(pair) for pair in zip(*corners, strict=True))
        strip, chord = np.divmod(deck.box_ids - panel.eid, panel.nchord)
        mine = (deck.box_ids >= panel.eid) & (deck.box_ids <= last)
        rows = np.flatnonzero(mine & (s1 <= strip) & (strip <= s2) & (c1 <= chord) & (chord <= c2))
        chosen = f"BOX1 = {card.box1}, BOX2 = {card.box2}"
    if not rows.size:
        raise ValueError(
            f"{what} {chosen} selects no box of CAERO1 {caero} (boxes {panel.eid} to "
            f"{last}): give boxes within the panel"
        )
    setg = int(card.setg if isinstance(card.setg, int | np.integer) else card.setg.sid)
    ids = _set_ids(deck, setg, what)
    points = panel.in_plane(_positions(deck.bdf, ids, deck.acsid, what))
    boxes = deck.grid.in_plane(rows)  # the plane the splines interpolate in
    if surface:
        method = str(getattr(card, "method", "IPS") or "IPS").upper()
        if method not in ("IPS", "TPS"):
            # FPS, the one other method pyNastran's checks let through: its boxes and grids
            # are known, so the aerodynamics load; the spline itself is refused when used.
            return DeckSpline(eid, card.type, tuple(ids), rows, None, frame=panel.frame,
                              unread=f"{what} METH = {method} (the finite plate spline) is "
                              "not read")  # fmt: skip
        try:
            spline = Spline.surface(points, boxes)
        except ValueError as err:  # coincident grids and the like: name the card
            raise ValueError(f"{what} on SET {setg}: {err}") from None
        return DeckSpline(eid, card.type, tuple(ids), rows, spline, frame=panel.frame)
    if card.type == "SPLINE5":
        method = str(getattr(card, "method", "BEAM") or "BEAM").upper()
        if method != "BEAM":  # RIS: deferred as FPS is above
            return DeckSpline(eid, card.type, tuple(ids), rows, None, frame=panel.frame,
                              unread=f"{what} METH = {method} (the radial interpolation "
                              "spline) is not read")  # fmt: skip
        dthx, dthy = card.thx, card.thy
    else:
        dthx, dthy = card.dthx, card.dthy
    dz, dtor = (float(v) for v in (card.dz or 0.0, 1.0 if card.dtor is None else card.dtor))
    dthx, dthy = (0.0 if v is None else float(v) for v in (dthx, dthy))
    if dz < 0 or dtor <= 0:
        raise ValueError(f"{what} DZ = {dz:g}, DTOR = {dtor:g}: give DZ >= 0 and DTOR > 0")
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
    # Torsion is nose up about the axis pointing outboard (increasing eta), whichever way
    # the y axis of CID points; the spline's x axis then points aft.
    along *= math.copysign(1.0 / np.hypot(*along), along[1])
    origin = panel.in_plane(
        deck.bdf.coords[deck.acsid].transform_node_to_local(deck.bdf.coords[cid].origin)[None]
    )[0]
    try:
        spline, rotations = beam_spline(points, boxes, origin, along, dz=dz, dtor=dtor,
                                        dthx=dthx, dthy=dthy)  # fmt: skip
    except ValueError as err:
        raise ValueError(
            f"{what} on SET {setg} (DZ {dz:g}, DTHX {dthx:g}, DTHY {dthy:g}): {err}"
        ) from None
    return DeckSpline(eid, card.type, tuple(ids), rows, spline, along, rotations, panel.frame)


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
            # To PLANE_TOLERANCE, as the panels' planes: a CORD2R printed in 8-column
            # fields gives its axes to about 1e-5 (freedlm's aileron hinges, 3.4e-5 out of
            # the wing's plane). A hinge component along the normal turns no box anyway.
            if rows.size and np.abs(normals @ hinge).max() > PLANE_TOLERANCE:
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

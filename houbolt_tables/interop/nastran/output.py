"""A deck's flutter cases run with this package's aerodynamics, Q (QHH) and the normalwash
matrices (AJJ) over the MKAERO list to HDF5 and OP4, and the command-line functions.

Q is computed at each case's own Mach number on the MKAERO reduced frequencies (those of
that Mach number where MKAERO lists it, all of them otherwise), as far as the kernel
table reaches: strip reduced frequency ``2 k lambda / REFC <= kappa_max``. Higher k of
the list are left out with a ``RuntimeWarning`` naming them (the p-k spline then holds Q
at the last k, and says so if a root needs more).
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import io
import itertools
import math
import sys
import warnings
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from houbolt_tables.aero.modes import Modes
from houbolt_tables.aero.normalwash import normalwash_matrix
from houbolt_tables.aeroelastic.aeroforces import generalized_aero_forces
from houbolt_tables.aeroelastic.flutter import FlutterResult, flutter_from_forces
from houbolt_tables.interop.nastran.cards import FlutterCase, import_pynastran
from houbolt_tables.interop.nastran.source import NastranDeckError
from houbolt_tables.surfaces.grid import BoxGrid
from houbolt_tables.surfaces.symmetry import Symmetry

if TYPE_CHECKING:
    from houbolt_tables.interop.nastran.model import NastranModel
    from houbolt_tables.lookup.strip.table import KernelTable

__all__ = [
    "QHH",
    "FlutterCaseResult",
    "MatrixFormat",
    "MatrixList",
    "Normalwash",
    "flutter_command",
    "normalwash",
    "qhh",
    "qhh_command",
    "run_case",
]

#: Fewest k values a case needs (Q linear between two).
MIN_KS = 2
#: Fewest k values below which the flutter points are flagged as only as good as Q's
#: interpolation (a cubic in k needs four).
FEW_KS = 4
#: IMETH = L: Q sampled on the straight lines between the listed k, at fractions of each
#: interval graded geometrically (ratio 2) from 1e-6 at its ends, so that
#: flutter_from_forces's cubic spline in k follows the lines: its ringing at a listed k is
#: about 0.34 of the sample spacing there times the change of slope, 1e-6 of the interval
#: (measured: 4.0e-7 for a slope change of 12.5 on an interval of 0.1, 41 samples).
LINEAR_GRADING = (2.0, 1e-6)
CSV_FIELDS = ("sid", "method", "point", "mode", "name", "density", "mach", "velocity",
              "kfreq", "damping", "frequency_hz", "eigenvalue_real", "eigenvalue_imag")  # fmt: skip


@dataclass(frozen=True, eq=False)
class FlutterCaseResult:
    """One FLUTTER case: a :class:`houbolt_tables.FlutterResult` per (density, Mach)
    (PK, K, KE) or per listed point (PKNL, each with its one velocity).

    Attributes
    ----------
    case : FlutterCase
    results : tuple of FlutterResult
    densities, machs : tuple of float
        Of each result.
    ref_chord : float
    flutter_speed, flutter_frequency : float
        The lowest flutter speed over the results (PKNL: the first zero crossing of a
        branch's damping from one point to the next, interpolated linearly) and its
        frequency in rad/s; nan when none.
    flutter_density, flutter_mach : float
        Where it was found.
    """

    case: FlutterCase
    results: tuple[FlutterResult, ...]
    densities: tuple[float, ...]
    machs: tuple[float, ...]
    ref_chord: float
    flutter_speed: float = math.nan
    flutter_frequency: float = math.nan
    flutter_density: float = math.nan
    flutter_mach: float = math.nan

    def rows(self) -> list[dict[str, Any]]:
        """Every (point, mode, velocity) as a dict of :data:`CSV_FIELDS`."""
        out = []
        for point, (res, rho, mach) in enumerate(
            zip(self.results, self.densities, self.machs, strict=True), start=1
        ):
            count = res.damping.shape[1]
            names = res.names if len(res.names) == count else tuple(map(str, range(count)))
            for i in range(res.damping.shape[0]):
                for j in range(count):
                    speed = res.velocities[i, j] if res.velocities.ndim == 2 else res.velocities[i]
                    g, omega = float(res.damping[i, j]), float(res.frequencies[i, j])
                    real = g * omega / 2 if omega > 0 else g * speed / self.ref_chord
                    out.append({
                        "sid": self.case.sid, "method": self.case.method,
                        "point": point, "mode": j + 1, "name": names[j],
                        "density": rho, "mach": mach, "velocity": float(speed),
                        "kfreq": omega * self.ref_chord / (2 * speed), "damping": g,
                        "frequency_hz": omega / (2 * math.pi),
                        "eigenvalue_real": real, "eigenvalue_imag": omega,
                    })  # fmt: skip
        return out

    def summary(self) -> str:
        """The flutter summary laid out as Nastran's f06 prints it: per mode (POINT) and
        (density, Mach) a table (PKNL: per mode, one row per listed point) whose every row
        gives KFREQ, 1./KFREQ, DENSITY, MACH NO., VELOCITY, DAMPING, FREQUENCY (Hz) and
        the complex eigenvalue (real, imaginary), the columns of Nastran's PKNL table."""
        rows = self.rows()
        head = (f"{'KFREQ':>12}{'1./KFREQ':>13}{'DENSITY':>13}{'MACH NO.':>10}"
                f"{'VELOCITY':>13}{'DAMPING':>13}{'FREQUENCY':>13}{'COMPLEX':>15}"
                f"{'EIGENVALUE':>13}")  # fmt: skip
        lines = [
            f"{'FLUTTER  SUMMARY':^115}",
            f"  FLUTTER SID = {self.case.sid}   METHOD = {self.case.method}   "
            f"(houbolt-tables: Houbolt's Scheme I, REFC = {self.ref_chord:g})",
        ]
        pknl = self.case.method == "PKNL"
        blocks: dict[tuple, list[dict]] = {}
        for row in rows:
            key = (row["mode"],) if pknl else (row["point"], row["mode"])
            blocks.setdefault(key, []).append(row)
        for block in blocks.values():
            first = block[0]
            lines.append("")
            where = (
                f"MACH NUMBER = {first['mach']:.4f}"
                if pknl
                else f"MACH NUMBER = {first['mach']:.4f}     DENSITY = {first['density']:.4E}"
            )
            lines.append(
                f"  POINT = {first['mode']:3d} ({first['name']})     {where}     METHOD = "
                f"{self.case.method}"
            )
            lines.append(head)
            for r in block:
                inverse = 1.0 / r["kfreq"] if r["kfreq"] > 0 else math.inf
                lines.append(
                    f"{r['kfreq']:12.4f}{inverse:13.4E}{r['density']:13.4E}{r['mach']:10.4f}"
                    f"{r['velocity']:13.4E}{r['damping']:13.4E}{r['frequency_hz']:13.4E}"
                    f"{r['eigenvalue_real']:15.4E}{r['eigenvalue_imag']:13.4E}"
                )
        lines.append("")
        if math.isnan(self.flutter_speed):
            lines.append("  Flutter: none in the case's range")
        else:
            lines.append(
                f"  Flutter: V = {self.flutter_speed:.6g}, frequency = "
                f"{self.flutter_frequency / (2 * math.pi):.6g} Hz "
                f"({self.flutter_frequency:.6g} rad/s), density = {self.flutter_density:.6g}, "
                f"M = {self.flutter_mach:.4g}"
            )
        return "\n".join(lines)

    def to_csv(self, path: str | Path | None = None) -> str:
        """The rows as CSV text (written to ``path`` if given)."""
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, fieldnames=CSV_FIELDS, lineterminator="\n")
        writer.writeheader()
        writer.writerows(self.rows())
        if path is not None:
            Path(path).write_text(buffer.getvalue())
        return buffer.getvalue()

    def plot(self, ax: Any = None) -> Any:
        """V-g and V-f (Hz) of every branch, the flutter point marked; returns the axes.

        Raises
        ------
        ImportError
            Without matplotlib (``houbolt-tables[plot]``).
        """
        try:
            import matplotlib.pyplot as plt
        except ImportError as err:
            raise ImportError("plot needs matplotlib: pip install 'houbolt-tables[plot]'") from err
        if ax is None:
            _, ax = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.4))
        ax_g, ax_f = ax
        rows = self.rows()
        key = "mode" if self.case.method == "PKNL" else None
        groups: dict[tuple, list[dict]] = {}
        for r in rows:
            groups.setdefault((r["mode"],) if key else (r["point"], r["mode"]), []).append(r)
        for g in groups.values():
            label = g[0]["name"] if key else f"{g[0]['name']}, rho {g[0]['density']:.4g}"
            v = [r["velocity"] for r in g]
            ax_g.plot(v, [r["damping"] for r in g], ".-", ms=3, label=label)
            ax_f.plot(v, [r["frequency_hz"] for r in g], ".-", ms=3, label=label)
        if not math.isnan(self.flutter_speed):
            ax_g.plot([self.flutter_speed], [0.0], "kx", ms=8, label="flutter")
            ax_f.plot([self.flutter_speed], [self.flutter_frequency / (2 * math.pi)], "kx", ms=8)
        ax_g.axhline(0.0, color="0.5", lw=0.8)
        ax_g.set_ylabel("damping g")
        ax_f.set_ylabel("frequency (Hz)")
        ax_f.set_xlabel("velocity")
        ax_g.set_title(f"FLUTTER {self.case.sid} ({self.case.method})")
        ax_g.legend(fontsize="small")
        return ax


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """numba, typing numpy 1.26's broadcast arrays, warns that future numpy will make them
    read-only (numpy's FutureWarning): nothing the user can act on, so not shown."""
    with warnings.catch_warnings():
        warnings.filterwarnings(
            "ignore",
            message="future versions will not create a writeable array from broadcast",
            category=FutureWarning,
        )
        yield


def subsonic(model: NastranModel, sid: int) -> None:
    """Refuse FLUTTER ``sid`` in one line if it lists a Mach number >= 1 (Scheme I's
    kernel is the subsonic one)."""
    case = model.flutter_cases[sid]
    fast = sorted({m for m in case.machs if m >= 1.0})
    if fast:
        raise model.error(
            f"FLUTTER {sid} lists M = {', '.join(f'{m:g}' for m in fast)}: Scheme I is "
            "subsonic (M < 1); the reader runs the deck's subsonic cases only, so give this "
            "case subsonic Mach numbers (FLFACT) or leave it out"
        )


def _table(table: KernelTable | None) -> KernelTable:
    if table is not None:
        return table
    from houbolt_tables.lookup.shipped import load_table

    return load_table()


def _k_limit(model: NastranModel, table: KernelTable) -> float:
    return table.reach(model.grid, ref_chord=model.ref_chord).k_max


def _reachable(model: NastranModel, ks: NDArray, table: KernelTable, what: str) -> NDArray:
    """``ks`` within the table's reach (module docstring), the rest named in a warning."""
    limit = _k_limit(model, table)
    far = ks[ks > limit * (1 + 1e-12)]
    if far.size:
        warnings.warn(
            f"{what}: k = {far.tolist()} lie beyond this grid's table domain (k <= {limit:.4g}, "
            f"strip width {model.grid.strip_width:g}, REFC {model.ref_chord:g}) and are left "
            "out; a finer spanwise division (narrower strips) reaches higher k",
            RuntimeWarning,
            stacklevel=4,
        )
    return ks[ks <= limit * (1 + 1e-12)]


def _mkaero_ks(model: NastranModel, mach: float) -> NDArray[np.float64]:
    pairs = model.mkaero
    if not len(pairs):
        raise NastranDeckError(model.source, "has no MKAERO1 or MKAERO2: the k list is missing; "
                               "add one")  # fmt: skip
    same = pairs[np.isclose(pairs[:, 0], mach, rtol=0.0, atol=1e-9), 1]
    return np.unique(same if same.size else pairs[:, 1])


def run_case(model: NastranModel, sid: int, table: KernelTable | None = None) -> FlutterCaseResult:
    """FLUTTER ``sid`` of ``model`` with Q from :func:`houbolt_tables.generalized_aero_forces`
    at the case's Mach numbers and :func:`houbolt_tables.flutter_from_forces` per density.

    PK: every (Mach, density) over the sorted velocities. PKNL: each listed (density, Mach,
    velocity) point alone. K, KE: the k method on the FLFACT reduced frequencies (Q computed
    at those k) per (Mach, density), over speeds spanning the modes' frequencies.
    """
    subsonic(model, sid)
    table = _table(table)
    case = model.flutter_cases[sid]
    structure = model.structure
    if structure is None:
        raise model.no_structure()
    forces: dict[float, tuple[NDArray, NDArray]] = {}

    def at(mach: float) -> tuple[NDArray, NDArray]:
        if mach not in forces:
            if case.method.startswith("PK"):
                ks = _reachable(model, _mkaero_ks(model, mach), table, f"FLUTTER {sid}")
            else:
                ks = np.unique(np.asarray(case.ks))
                ks = _reachable(model, ks[ks > 0], table, f"FLUTTER {sid} FLFACT")
            if len(ks) < MIN_KS:
                raise ValueError(
                    f"FLUTTER {sid} at M = {mach:g}: {len(ks)} k values within the table's "
                    f"reach, {MIN_KS} needed; add MKAERO (or FLFACT) k values below "
                    f"{_k_limit(model, table):.4g}"
                )
            with _quiet():
                q = generalized_aero_forces(
                    structure.modes, table, mach=mach, k=ks, ref_chord=model.ref_chord
                )
            if case.method.startswith("PK"):
                ks, q = _interpolated(case, mach, ks, q)
            forces[mach] = (ks, q)
        return forces[mach]

    common = {"ref_chord": model.ref_chord}
    results, rhos, machs = [], [], []
    if case.method == "PKNL":
        for rho, mach, speed in zip(case.densities, case.machs, case.velocities, strict=True):
            ks, q = at(mach)
            results.append(flutter_from_forces(structure, ks, q, density=rho, velocities=[speed],
                                               method="pk", mach=mach, **common))  # fmt: skip
            rhos.append(rho)
            machs.append(mach)
    else:
        for mach in case.machs:
            ks, q = at(mach)
            if case.method == "PK":
                speeds = np.unique(np.asarray(case.velocities))
                method = "pk"
            else:
                omega = structure.natural_frequencies
                omega = omega[omega > 0]
                c = model.ref_chord
                speeds = np.array([0.5 * omega.min() * c / (2 * ks.max()),
                                   2.0 * omega.max() * c / (2 * ks.min())])  # fmt: skip
                method = "k"
            for rho in case.densities:
                results.append(flutter_from_forces(structure, ks, q, density=rho,
                                                   velocities=speeds, method=method, mach=mach,
                                                   **common))  # fmt: skip
                rhos.append(rho)
                machs.append(mach)
    point = (
        _pknl_crossing(results, rhos, machs)
        if case.method == "PKNL"
        else _lowest(results, rhos, machs)
    )
    return FlutterCaseResult(case, tuple(results), tuple(rhos), tuple(machs), model.ref_chord,
                             *point)  # fmt: skip


def _interpolated(
    case: FlutterCase, mach: float, ks: NDArray, q: NDArray
) -> tuple[NDArray, NDArray]:
    """Q between the MKAERO k as the case's IMETH says: L (Nastran's default) on straight
    lines between the listed k, sampled as LINEAR_GRADING says for flutter_from_forces's
    cubic spline to follow them; TCUB the cubic spline through the listed k (from four;
    linear below). Fewer than FEW_KS listed k: a warning on the accuracy."""
    if len(ks) < FEW_KS:
        warnings.warn(
            f"FLUTTER {case.sid} at M = {mach:g}: Q at {len(ks)} MKAERO reduced frequencies "
            f"only (k = {[float(k) for k in ks]}), interpolated linearly between them and "
            "held beyond: a flutter point is only as good as that line (its k between the "
            f"listed ones, Q's curvature missed); list {FEW_KS} or more k spanning the "
            "flutter k",
            RuntimeWarning,
            stacklevel=4,
        )
    elif case.imeth == "TCUB":
        return ks, q
    ratio, first = LINEAR_GRADING
    half = first * ratio ** np.arange(math.ceil(math.log(0.5 / first) / math.log(ratio)))
    half = half[half < 0.5]
    fractions = np.concatenate([[0.0], half, [0.5], 1.0 - half[::-1], [1.0]])
    dense = np.unique(np.concatenate([a + (b - a) * fractions for a, b in itertools.pairwise(ks)]))
    flat = q.reshape(len(ks), -1)
    sampled = np.column_stack([np.interp(dense, ks, flat[:, j].real)
                               + 1j * np.interp(dense, ks, flat[:, j].imag)
                               for j in range(flat.shape[1])])  # fmt: skip
    return dense, sampled.reshape(len(dense), *q.shape[1:])


def _lowest(results, rhos, machs) -> tuple[float, float, float, float]:
    found = [(r.flutter_speed, r.flutter_frequency, rho, m)
             for r, rho, m in zip(results, rhos, machs, strict=True) if r.has_flutter]  # fmt: skip
    return min(found) if found else (math.nan,) * 4


def _pknl_crossing(results, rhos, machs) -> tuple[float, float, float, float]:
    g = np.array([r.damping[0] for r in results])
    omega = np.array([r.frequencies[0] for r in results])
    speed = np.array([float(r.velocities[0]) for r in results])
    for i in range(1, len(results)):
        up = (g[i - 1] < 0) & (g[i] >= 0) & (omega[i - 1] > 0) & (omega[i] > 0)
        if up.any():
            j = int(np.argmax(up))
            t = -g[i - 1, j] / (g[i, j] - g[i - 1, j])

            def lerp(a: float, b: float, t: float = t) -> float:
                return float(a + t * (b - a))

            return (lerp(speed[i - 1], speed[i]), lerp(omega[i - 1, j], omega[i, j]),
                    lerp(rhos[i - 1], rhos[i]), lerp(machs[i - 1], machs[i]))  # fmt: skip
    return (math.nan,) * 4


@dataclass(frozen=True)
class MatrixFormat:
    """How a list of matrices over (M, k) pairs lies in HDF5 and OP4 files: the one
    definition that the writers and readers of :class:`QHH` and :class:`Normalwash` share.

    HDF5 (h5py): dataset ``name`` (n, rows, columns) complex, written and read one matrix
    at a time, with attributes ``mach`` and ``k`` (the pairs, (n,)), the rows' (and
    columns') labels under the attribute named ``labels``, ``ref_chord``, ``symxz`` and
    ``definition``.

    OP4 (pyNastran's writer, ASCII, double precision, each matrix written as it comes):
    ``name`` + ``0001`` ... one complex matrix per pair (form 1, square), ``name`` + ``MK``
    (n, 2) the pairs, ``name`` + ``REF`` (1, 2) REFC and SYMXZ, and, for numeric labels,
    ``name`` + ``ID`` (rows, 1) the labels.

    Attributes
    ----------
    name : str
        Nastran's name of the matrix (``QHH``, ``AJJ``), at most 4 characters.
    field : str
        The attribute of the object holding the labels (``names``, ``box_ids``).
    labels : str
        The HDF5 attribute of the labels (``modes``, ``box_ids``).
    numeric : bool
        Integer labels (box IDs; stored in the OP4 too), else text (mode names).
    definition : str
        What the matrices are, stored with them.
    """

    name: str
    field: str
    labels: str
    numeric: bool
    definition: str

    def op4_name(self, i: int) -> str:
        """The OP4 name of matrix ``i`` (0-based); OP4 names have at most 8 characters."""
        if not 0 <= i < 9999:
            raise ValueError(f"{self.name}: {i + 1} matrices do not fit OP4's 8-character names")
        return f"{self.name}{i + 1:04d}"

    def write_hdf5(self, path: str | Path, data: MatrixList) -> None:
        import h5py

        labels = getattr(data, self.field)
        n, shape = len(data.machs), (len(labels),) * 2
        with h5py.File(path, "w") as f:
            out = f.create_dataset(self.name, shape=(n, *shape), dtype=np.complex128)
            for i, matrix in enumerate(data.matrices):
                out[i] = matrix
            out.attrs["mach"] = data.machs
            out.attrs["k"] = data.ks
            out.attrs[self.labels] = (
                np.asarray(labels, dtype=np.int64)
                if self.numeric
                else np.array(labels, dtype=h5py.string_dtype())
            )
            out.attrs["ref_chord"] = data.ref_chord
            out.attrs["symxz"] = int(data.symmetry)
            out.attrs["definition"] = self.definition

    def read_hdf5(self, path: str | Path) -> dict[str, Any]:
        """The fields of :meth:`write_hdf5`'s file (the matrices read into memory)."""
        import h5py

        with h5py.File(path, "r") as f:
            if self.name not in f:
                raise ValueError(f"{Path(path).name} has no dataset {self.name!r}: {list(f)}")
            data = f[self.name]
            matrices = np.empty(data.shape, dtype=np.complex128)
            for i in range(len(matrices)):
                matrices[i] = data[i]
            labels = data.attrs[self.labels]
            return {
                "machs": data.attrs["mach"],
                "ks": data.attrs["k"],
                "matrices": matrices,
                self.field: np.asarray(labels) if self.numeric else tuple(map(_text, labels)),
                "ref_chord": float(data.attrs["ref_chord"]),
                "symmetry": int(data.attrs["symxz"]),
            }

    def write_op4(self, path: str | Path, data: MatrixList) -> None:
        write_op4 = import_pynastran("op4.op4").write_op4

        def put(handle: Any, name: str, form: int, matrix: NDArray) -> None:
            write_op4(handle, {name: (form, matrix)}, precision="double", is_binary=False)

        with open(path, "w") as handle:
            put(handle, f"{self.name}MK", 2, np.column_stack([data.machs, data.ks]))
            put(handle, f"{self.name}REF", 2, np.array([[data.ref_chord, int(data.symmetry)]]))
            if self.numeric:
                ids = np.asarray(getattr(data, self.field), dtype=float)[:, None]
                put(handle, f"{self.name}ID", 2, ids)
            for i, matrix in enumerate(data.matrices):
                put(handle, self.op4_name(i), 1, np.asarray(matrix, dtype=np.complex128))

    def read_op4(self, path: str | Path) -> dict[str, Any]:
        """The fields of :meth:`write_op4`'s file; text labels are not in it (None)."""
        found = import_pynastran("op4.op4").read_op4(str(path))
        if f"{self.name}MK" not in found:
            raise ValueError(f"{Path(path).name} has no {self.name}MK matrix: {sorted(found)}")
        axes = np.asarray(found[f"{self.name}MK"].data, dtype=float)
        ref_chord, symxz = np.asarray(found[f"{self.name}REF"].data, dtype=float)[0]
        matrices = np.array(
            [np.asarray(found[self.op4_name(i)].data) for i in range(len(axes))],
            dtype=np.complex128,
        )
        labels = None
        if self.numeric:
            labels = np.rint(np.asarray(found[f"{self.name}ID"].data)[:, 0]).astype(np.int64)
        return {
            "machs": axes[:, 0],
            "ks": axes[:, 1],
            "matrices": matrices,
            self.field: labels,
            "ref_chord": float(ref_chord),
            "symmetry": int(symxz),
        }


class MatrixList:
    """Matrices over (M, k) pairs (:class:`QHH`, :class:`Normalwash`) and their files in
    the layout of their :class:`MatrixFormat` ``FORMAT``."""

    FORMAT: ClassVar[MatrixFormat]
    machs: NDArray[np.float64]
    ks: NDArray[np.float64]
    matrices: Sequence[NDArray[np.complex128]]
    ref_chord: float
    symmetry: Symmetry

    def to_hdf5(self, path: str | Path) -> None:
        """HDF5 in the layout of :class:`MatrixFormat`, one matrix at a time."""
        self.FORMAT.write_hdf5(path, self)

    def to_op4(self, path: str | Path) -> None:
        """OP4 in the layout of :class:`MatrixFormat`, one matrix at a time."""
        self.FORMAT.write_op4(path, self)

    @classmethod
    def from_hdf5(cls, path: str | Path) -> Any:
        """Read :meth:`to_hdf5`'s file back (into memory)."""
        return cls(**cls.FORMAT.read_hdf5(path))

    @classmethod
    def from_op4(cls, path: str | Path) -> Any:
        """Read :meth:`to_op4`'s file back (into memory)."""
        return cls(**cls.FORMAT.read_op4(path))


def _pairs(machs: ArrayLike, ks: ArrayLike) -> tuple[NDArray, NDArray]:
    machs, ks = (np.array(v, dtype=float) for v in (machs, ks))
    if machs.ndim != 1 or ks.shape != machs.shape:
        raise ValueError(f"machs {machs.shape} and ks {ks.shape} must be 1-D, one per pair")
    for value in (machs, ks):
        value.flags.writeable = False
    return machs, ks


@dataclass(frozen=True, eq=False)
class QHH(MatrixList):
    """Generalized aerodynamic forces over (M, k) pairs, per unit dynamic pressure.

    Files: :class:`MatrixFormat` ``QHH`` (HDF5 attribute ``modes``, the names).

    Attributes
    ----------
    machs, ks : ndarray (n,)
        The pairs, sorted by Mach then k.
    matrices : ndarray (n, m, m) complex
        ``Q_ij`` (:func:`houbolt_tables.generalized_aero_forces`).
    names : tuple of str
        The modes.
    ref_chord : float
    symmetry : Symmetry
    """

    FORMAT: ClassVar[MatrixFormat] = MatrixFormat(
        "QHH", "names", "modes", False, "Q_ij = sum_boxes Z_i(load point) dCp_j area, per unit q"
    )
    machs: NDArray[np.float64]
    ks: NDArray[np.float64]
    matrices: NDArray[np.complex128]
    names: tuple[str, ...]
    ref_chord: float
    symmetry: Symmetry = Symmetry.NONE

    def __post_init__(self) -> None:
        machs, ks = _pairs(self.machs, self.ks)
        matrices = np.array(self.matrices, dtype=complex)
        matrices.flags.writeable = False
        n, m = len(machs), len(self.names)
        if matrices.shape != (n, m, m):
            raise ValueError(
                f"QHH needs matrices (n, m, m) for {n} pairs and {m} names; got {matrices.shape}"
            )
        for name, value in (("machs", machs), ("ks", ks), ("matrices", matrices),
                            ("names", tuple(self.names)),
                            ("symmetry", Symmetry.of(self.symmetry))):  # fmt: skip
            object.__setattr__(self, name, value)

    @classmethod
    def from_op4(cls, path: str | Path, *, names: Sequence[str] | None = None) -> QHH:
        """Read :meth:`to_op4`'s file back (OP4 holds no text: ``names`` default to
        ``mode 1``, ...)."""
        fields = cls.FORMAT.read_op4(path)
        m = fields["matrices"].shape[1]
        fields["names"] = (
            tuple(f"mode {j + 1}" for j in range(m)) if names is None else tuple(names)
        )
        return cls(**fields)


class _Computed(Sequence):
    """The normalwash matrices of a grid over (M, k) pairs, each computed when asked for
    (nothing held: a large grid's list would not fit in memory at once)."""

    def __init__(self, grid: BoxGrid, table: KernelTable, machs: NDArray, ks: NDArray,
                 ref_chord: float) -> None:  # fmt: skip
        self._args = grid, table, machs, ks, ref_chord

    def __len__(self) -> int:
        return len(self._args[2])

    def __getitem__(self, i: int) -> NDArray[np.complex128]:  # type: ignore[override]
        grid, table, machs, ks, ref_chord = self._args
        if not isinstance(i, int | np.integer):
            raise TypeError(f"index the normalwash matrices one at a time, got {i!r}")
        if not -len(self) <= i < len(self):
            raise IndexError(f"pair {i} of {len(self)}")
        i = int(i) % len(self)
        with _quiet():
            a = normalwash_matrix(grid, table, mach=float(machs[i]), k=float(ks[i]),
                                  ref_chord=ref_chord)  # fmt: skip
        a.flags.writeable = False
        return a


@dataclass(frozen=True, eq=False)
class Normalwash(MatrixList):
    """The normalwash matrices ``w/U = A dCp`` (:func:`houbolt_tables.normalwash_matrix`,
    eqs 25-27; Nastran's AJJ) of a grid over (M, k) pairs.

    Rows and columns are the grid's boxes: row i's normalwash at box i's downwash point
    per unit lifting-pressure coefficient (positive up) on box j, this package's
    convention (docs/theory.md section 7). Files: :class:`MatrixFormat` ``AJJ`` (HDF5
    attribute ``box_ids``).

    Attributes
    ----------
    machs, ks : ndarray (n,)
        The pairs, sorted by Mach then k.
    matrices : sequence of n ndarray (N, N) complex
        From :meth:`NastranModel.normalwash`: computed one at a time when indexed or
        iterated (and written so); read from a file: an ndarray (n, N, N).
    box_ids : ndarray of int (N,)
        The Nastran box holding each row's box (repeated on a re-gridded model).
    ref_chord : float
    symmetry : Symmetry
        The grid's: ``SYMMETRIC`` and ``ANTISYMMETRIC`` include the image's normalwash.
    """

    FORMAT: ClassVar[MatrixFormat] = MatrixFormat(
        "AJJ", "box_ids", "box_ids", True, "w/U at the downwash points = AJJ @ dCp (up)"
    )
    machs: NDArray[np.float64]
    ks: NDArray[np.float64]
    matrices: Sequence[NDArray[np.complex128]]
    box_ids: NDArray[np.int64]
    ref_chord: float
    symmetry: Symmetry = Symmetry.NONE

    def __post_init__(self) -> None:
        machs, ks = _pairs(self.machs, self.ks)
        ids = np.array(self.box_ids)
        if ids.ndim != 1 or ids.dtype.kind not in "iu":
            raise ValueError(f"box_ids must be whole box IDs (N,), got shape {ids.shape}")
        ids = ids.astype(np.int64)
        ids.flags.writeable = False
        matrices = self.matrices
        if not isinstance(matrices, _Computed):
            matrices = np.array(matrices, dtype=complex)
            matrices.flags.writeable = False
            if matrices.shape != (len(machs), len(ids), len(ids)):
                raise ValueError(
                    f"Normalwash needs matrices (n, N, N) for {len(machs)} pairs and "
                    f"{len(ids)} boxes; got {matrices.shape}"
                )
        symmetry = Symmetry.of(self.symmetry)
        for name, value in (("machs", machs), ("ks", ks), ("matrices", matrices),
                            ("box_ids", ids), ("symmetry", symmetry)):  # fmt: skip
            object.__setattr__(self, name, value)


def _text(value: bytes | str) -> str:
    return value.decode() if isinstance(value, bytes) else str(value)


def _mkaero_pairs(model: NastranModel, table: KernelTable) -> list[tuple[float, NDArray]]:
    """Per MKAERO Mach number, its k values within the table's reach (module docstring)."""
    if not len(model.mkaero):
        # A static aeroelastic deck (SOL 144) lists none: its steady matrix is
        # normalwash_matrix(model.grid, table, mach=M, k=0, ref_chord=model.ref_chord).
        raise NastranDeckError(model.source, "has no MKAERO1 or MKAERO2 card: the matrices' "
                               "(M, k) pairs are missing; add one")  # fmt: skip
    out = []
    machs = np.unique(model.mkaero[:, 0])
    if np.any(machs >= 1.0):
        warnings.warn(
            f"{model.source.name}: MKAERO M = {machs[machs >= 1.0].tolist()} left out: "
            "Scheme I is subsonic (M < 1)",
            RuntimeWarning,
            stacklevel=4,  # the caller of model.qhh() or model.normalwash()
        )
    for mach in machs[machs < 1.0]:
        k = _reachable(model, _mkaero_ks(model, mach), table, "MKAERO")
        if k.size:
            out.append((float(mach), k))
    if not out:
        raise model.error("no MKAERO (M < 1, k) pair lies within the table's reach")
    return out


def qhh(
    model: NastranModel, *, table: KernelTable | None = None, modes: Modes | None = None
) -> QHH:
    """Q of ``modes`` (default: the model's structural modes) at every MKAERO (M, k) pair
    within the table's reach (module docstring)."""
    table = _table(table)
    if modes is None:
        if model.structure is None:
            raise model.no_structure()
        modes = model.structure.modes
    machs, ks, blocks = [], [], []
    for mach, k in _mkaero_pairs(model, table):
        with _quiet():
            blocks.append(generalized_aero_forces(modes, table, mach=mach, k=k,
                                                  ref_chord=model.ref_chord))  # fmt: skip
        machs += [mach] * len(k)
        ks += k.tolist()
    return QHH(np.array(machs), np.array(ks), np.concatenate(blocks), modes.names,
               model.ref_chord, model.symmetry)  # fmt: skip


def normalwash(model: NastranModel, *, table: KernelTable | None = None) -> Normalwash:
    """The normalwash matrices of the model's grid at every MKAERO (M, k) pair within the
    table's reach (module docstring), computed one at a time as they are used."""
    table = _table(table)
    pairs = _mkaero_pairs(model, table)
    machs = np.concatenate([np.full(len(k), mach) for mach, k in pairs])
    ks = np.concatenate([k for _, k in pairs])
    computed = _Computed(model.grid, table, machs, ks, model.ref_chord)
    return Normalwash(machs, ks, computed, model.box_ids, model.ref_chord, model.symmetry)


def _parser(prog: str, description: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog=prog, description=description)
    parser.add_argument("deck", type=Path, help="the Nastran bulk-data deck (.bdf)")
    modes = parser.add_mutually_exclusive_group()
    modes.add_argument("--op2", type=Path, help="an op2 with the real eigenvectors")
    modes.add_argument(
        "--modes", type=Path, help="the real eigenvectors from an op2, f06 or punch file"
    )
    modes.add_argument(
        "--solve",
        action="store_true",
        help="the modes of the deck's own stick model (CBAR, CBEAM, CROD, CONM1/2, CMASS1/2, "
        "CELAS1/2, RBE2, RBAR)",
    )
    parser.add_argument("--regrid", action="store_true", help="cut the planform into equal strips")
    return parser


def _modes(args: argparse.Namespace) -> Any:
    """--modes F, or with --solve the modes of the deck's own structure."""
    if not args.solve:
        return args.modes
    from houbolt_tables.interop.nastran.model import NastranModes

    return NastranModes.from_deck(args.deck)


@contextlib.contextmanager
def _warnings_as_lines() -> Iterator[None]:
    """On the command line, each warning as one line ``houbolt-tables: warning: ...`` on
    stderr, as errors are printed, instead of Python's two (file, line and source)."""

    def show(message: Any, category: Any, filename: str, lineno: int, file: Any = None,
             line: Any = None) -> None:  # fmt: skip
        print(f"houbolt-tables: warning: {' '.join(str(message).split())}", file=sys.stderr)

    with warnings.catch_warnings():
        warnings.showwarning = show
        yield


def flutter_command(argv: Sequence[str] | None = None) -> int:
    """``houbolt-tables flutter DECK.bdf [--op2 F | --modes F | --solve] [--case SID]
    [--out DIR]``:
    prints each case's summary and, with ``--out``, writes ``flutter_<SID>.csv`` and
    ``flutter_<SID>.png`` there (nothing is written without it)."""
    from houbolt_tables.interop.nastran.model import load_model

    parser = _parser("houbolt-tables flutter", "Run a Nastran deck's FLUTTER cases.")
    parser.add_argument("--case", type=int, help="the FLUTTER SID (default: every case)")
    parser.add_argument("--out", type=Path, help="directory for flutter_<SID>.csv and .png")
    args = parser.parse_args(argv)
    with _warnings_as_lines():
        model = load_model(args.deck, op2=args.op2, modes=_modes(args), regrid=args.regrid)
        results = model.flutter(args.case)
    results = results if isinstance(results, tuple) else (results,)
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
    for result in results:
        print(result.summary())
        if args.out is None:
            continue
        result.to_csv(args.out / f"flutter_{result.case.sid}.csv")
        try:
            import matplotlib

            matplotlib.use("Agg")
            ax = result.plot()
            ax[0].figure.savefig(args.out / f"flutter_{result.case.sid}.png", dpi=120)
        except ImportError:
            print("(matplotlib missing: no plot; pip install 'houbolt-tables[plot]')")
    return 0


def qhh_command(argv: Sequence[str] | None = None) -> int:
    """``houbolt-tables qhh DECK.bdf [--op2 F | --modes F | --solve] --out Q.op4 [--ajj
    AJJ.op4]`` (or
    ``.h5``): Q over the MKAERO list, and optionally the normalwash matrices."""
    from houbolt_tables.interop.nastran.model import load_model

    parser = _parser("houbolt-tables qhh", "Write Q over a Nastran deck's MKAERO list.")
    parser.add_argument("--out", type=Path, required=True, help="Q.op4, or Q.h5 / Q.hdf5")
    parser.add_argument("--ajj", type=Path, help="also the normalwash matrices: AJJ.op4 / .h5")
    args = parser.parse_args(argv)
    for path in (args.out, args.ajj):
        if path is not None and path.suffix.lower() not in (".op4", ".h5", ".hdf5"):
            parser.error(f"{path}: give a .op4, .h5 or .hdf5 file")
    with _warnings_as_lines():
        model = load_model(args.deck, op2=args.op2, modes=_modes(args), regrid=args.regrid)
        q = model.qhh()
    _write(q, args.out)
    print(f"QHH: {len(q.machs)} (M, k) pairs of {len(q.names)} x {len(q.names)} -> {args.out}")
    if args.ajj is not None:
        ajj = model.normalwash()
        with _warnings_as_lines():
            _write(ajj, args.ajj)
        n = len(ajj.box_ids)
        print(f"AJJ: {len(ajj.machs)} (M, k) pairs of {n} x {n} -> {args.ajj}")
    return 0


def _write(matrices: MatrixList, path: Path) -> None:
    (matrices.to_op4 if path.suffix.lower() == ".op4" else matrices.to_hdf5)(path)

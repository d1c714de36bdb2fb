"""Opening a kernel table and looking the kernel up in it."""

from __future__ import annotations

import hashlib
import json
from importlib import resources
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from houbolt_tables import _validate, interp, schema, transform
from houbolt_tables.schema import TableFormatError

DEFAULT_TABLE = "houbolt-kbar-1.2.0.h5"
MANIFEST = "MANIFEST.json"

__all__ = ["DEFAULT_TABLE", "KernelTable", "TableFormatError", "TableNotFoundError", "load_table"]


class TableNotFoundError(FileNotFoundError):
    """No table file where one was asked for or expected."""


def _shipped_directories() -> list[Path]:
    """Where the shipped tables live: inside an installed wheel, or the
    ``tables/`` folder of a source checkout (editable installs included)."""
    places = [Path(str(resources.files("houbolt_tables") / "_tables"))]
    places.append(Path(__file__).resolve().parent.parent / "tables")
    return places


def default_table_path() -> Path:
    """Path of the shipped default table.

    Raises
    ------
    TableNotFoundError
        If neither an installed package nor the source checkout has it.
    """
    for folder in _shipped_directories():
        if (folder / DEFAULT_TABLE).is_file():
            return folder / DEFAULT_TABLE
    searched = ", ".join(str(p) for p in _shipped_directories())
    raise TableNotFoundError(
        f"the default table {DEFAULT_TABLE} is not installed (searched {searched}); "
        "build it with `make tables` or pass a path"
    )


def file_sha256(path: Path) -> str:
    """SHA-256 of a file's bytes."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _check_manifest(path: Path) -> None:
    """Compare a file with its manifest entry, where the folder has a manifest."""
    manifest = path.parent / MANIFEST
    if not manifest.is_file():
        return
    entry = json.loads(manifest.read_text()).get("files", {}).get(path.name)
    if entry is None:
        return
    if path.stat().st_size != entry["size"] or file_sha256(path) != entry["sha256"]:
        raise TableFormatError(
            f"{path}: does not match its entry in {manifest} (size or sha256 differ): "
            "the file is damaged or was replaced; rebuild it with `make tables`"
        )


def load_table(path: str | Path | None = None, *, verify: bool = True) -> KernelTable:
    """Open a kernel table.

    Parameters
    ----------
    path : str or Path, optional
        A table file; by default the shipped default table.
    verify : bool
        Check the file's SHA-256 against the manifest beside it (if it has an
        entry there). The checksums of the data arrays stored in the file are
        checked always.

    Returns
    -------
    KernelTable

    Raises
    ------
    TableNotFoundError
        If the file does not exist.
    TableFormatError
        If it is damaged, foreign, or of another format major version.
    """
    path = checked_path(default_table_path() if path is None else Path(path), verify)
    return KernelTable(schema.read(path), source=path)


def checked_path(path: Path, verify: bool) -> Path:
    """``path``, which must exist; with ``verify``, checked against its manifest entry.

    Raises
    ------
    TableNotFoundError
        If there is no file at ``path``.
    TableFormatError
        If the file differs from its manifest entry.
    """
    if not path.is_file():
        raise TableNotFoundError(f"{path}: no such table file")
    if verify:
        _check_manifest(path)
    return path


class KernelTable:
    """A tabulated strip-averaged kernel ``F = rho U lambda^2 Kbar``.

    Parameters
    ----------
    contents : schema.TableContents
        The table's arrays and attributes (from :func:`load_table`).
    source : Path, optional
        The file it came from, for messages.
    """

    def __init__(self, contents: schema.TableContents, source: Path | None = None) -> None:
        self._c = contents
        self.source = source
        self._table2d = None
        scheme = json.loads(contents.attrs["interpolation"])
        if scheme.get("scheme") != "lagrange-uniform":
            raise TableFormatError(f"{source}: unknown interpolation scheme {scheme!r}")
        self._order = scheme["order"]
        # Contents not yet written (the generator's own check) are of the current version.
        self._handover = transform.HANDOVERS[contents.attrs.get("transform", transform.CURRENT)]
        self._axes = {
            name: (float(v[0]), float(v[1] - v[0]), len(v))
            for name, v in (("u", contents.u), ("tau", contents.tau), ("sigma", contents.sigma))
        }
        if contents.has_bridge:
            xb = contents.x_bridge
            self._axes["x_bridge"] = (float(xb[0]), float(xb[1] - xb[0]), len(xb))
        w = contents.tau_wake
        self._wake_axis = (float(w[0]), float(w[1] - w[0]), len(w))
        self._domain = json.loads(contents.attrs["domain"])

    @property
    def table2d(self):
        """The 2-D (infinite-span, Possio) kernel table that goes with this one, for
        :class:`houbolt_tables.Airfoil` grids: the shipped 2-D table beside this
        file, else the installed one (loaded on first use).

        Returns
        -------
        houbolt_tables.table2d.AirfoilKernelTable

        Raises
        ------
        TableNotFoundError
            If there is none (build it with ``make tables``).
        """
        if self._table2d is None:
            from houbolt_tables.table2d import default_airfoil_table_path, load_airfoil_table

            beside = self.source.parent if self.source is not None else None
            self._table2d = load_airfoil_table(default_airfoil_table_path(beside))
        return self._table2d

    @property
    def version(self) -> str:
        """Version of the table's data (not of the file format)."""
        return str(self._c.attrs["table_version"])

    @property
    def attrs(self) -> dict:
        """The file's attributes."""
        return dict(self._c.attrs)

    @property
    def domain(self) -> dict[str, tuple[float, float]]:
        """Bounds of each argument of :meth:`kbar`: |x|, |n|, kappa, mach, and, for a
        table with a bridge, ``x_bridge``: the |x| it covers for n != 0 (from 0)."""
        return {k: (float(lo), float(hi)) for k, (lo, hi) in self._domain.items()}

    def _check_domain(self, name: str, values: NDArray, lo: float, hi: float) -> None:
        # Node values computed through the axis maps (exp(u), tanh(sigma), ...)
        # miss the bounds by a few ulps; the pad nodes beyond the edges cover that.
        slack = 1e-12 * max(abs(lo), abs(hi), 1.0)
        if values.size and (values.min() < lo - slack or values.max() > hi + slack):
            raise ValueError(
                f"{name} outside the table's domain [{lo:g}, {hi:g}] "
                f"(got range [{values.min():g}, {values.max():g}]); "
                "the table never extrapolates: use a larger table or the direct kernel"
            )

    def kbar(
        self, x: ArrayLike, n: ArrayLike, kappa: ArrayLike, mach: ArrayLike
    ) -> NDArray[np.complex128]:
        """Strip-averaged kernel by table lookup.

        Same arguments, broadcasting and result as :func:`tablegen.kernel.kbar`;
        with a bridge (:attr:`domain` has ``x_bridge``), x = 0 and small |x| are
        allowed for n != 0, where the kernel is smooth.

        Raises
        ------
        ValueError
            For invalid arguments, or arguments outside :attr:`domain`
            (|x|, |n|, kappa, mach), which are never extrapolated.
        """
        n = np.abs(_validate.strips(n))
        x = _validate.real_array("x", x)
        kappa, mach = _validate.frequencies(kappa), _validate.machs(mach)
        x, n, kappa, mach = np.broadcast_arrays(x, n, kappa, mach)
        shape = x.shape
        x, n, kappa, mach = (a.ravel() for a in (x, n, kappa, mach))
        x = _validate.offsets(x, n)
        dom = self.domain
        near = (np.abs(x) < dom["x"][0]) & (n > 0) if "x_bridge" in dom else np.zeros(x.shape, bool)
        self._check_domain("|x|", np.abs(x[~near]), *dom["x"])
        self._check_domain("|n|", n, *dom["n"])
        self._check_domain("kappa", kappa, *dom["kappa"])
        self._check_domain("mach", mach, *dom["mach"])

        shared = bool(kappa.size) and np.all(kappa == kappa[0]) and np.all(mach == mach[0])
        # One (kappa, M) for all points, as in a matrix: interpolate the table to
        # that (kappa, M) once, then along X per point.
        c = self._c
        plane = None
        if shared:
            tau = schema.kappa_coordinate(kappa[:1], c.kappa0, c.kappa1)
            plane = (tau, *self._plane(tau, schema.mach_coordinate(mach[:1])))
        out = np.empty(x.shape, dtype=complex)
        # In blocks, so that the stencils' temporaries stay small for any number of points.
        for i in range(0, len(x), _POINTS_PER_BLOCK):
            part = slice(i, i + _POINTS_PER_BLOCK)
            out[part] = self._lookup(x[part], n[part], kappa[part], mach[part], near[part], plane)
        return out.reshape(shape)

    def _lookup(self, x, n, kappa, mach, near, plane) -> NDArray[np.complex128]:
        """Checked points, looked up: on the log|X| axis or, where ``near``, in the
        bridge; ``plane`` = (tau, table, bridge) at a (kappa, M) shared by all."""
        c = self._c
        if plane is None:
            tau = schema.kappa_coordinate(kappa, c.kappa0, c.kappa1)
            values, bridge = c.values, c.bridge
            kappa_stencils = [
                interp.stencil(tau, *self._axes["tau"], self._order["tau"]),
                interp.stencil(
                    schema.mach_coordinate(mach), *self._axes["sigma"], self._order["sigma"]
                ),
            ]
        else:
            tau, values, bridge = plane
            kappa_stencils = []
            # A shared (kappa, M) enters the decoding as scalars (fewer array operations).
            kappa, mach = kappa[0], mach[0]
        out = np.empty(x.shape, dtype=complex)
        far = ~near
        if np.any(far):
            xf, nf = x[far], n[far]
            u_stencil = interp.stencil(np.log(np.abs(xf)), *self._axes["u"], self._order["u"])
            lead = (xf > 0).astype(np.intp) * len(c.n) + nf
            t = interp.tensor(values, lead, [*_take(kappa_stencils, far), u_stencil])
            wake = self._wake(tau if plane is not None else tau[far], nf)
            kf, mf = (kappa, mach) if plane is not None else (kappa[far], mach[far])
            out[far] = transform.decode(t, xf, nf, kf, mf, wake, self._handover)
        if np.any(near):
            xn, nn = x[near], n[near]
            x_stencil = interp.stencil(xn, *self._axes["x_bridge"], self._order["x_bridge"])
            t = interp.tensor(bridge, nn - 1, [*_take(kappa_stencils, near), x_stencil])
            kn, mn = (kappa, mach) if plane is not None else (kappa[near], mach[near])
            out[near] = transform.decode_bridge(t, xn, nn, kn, mn)
        return out

    def _wake(self, tau: NDArray, n: NDArray) -> NDArray[np.float64]:
        """C_n(kappa) at each (tau, n) pair (tau of length 1 broadcasts)."""
        stencil = interp.stencil(tau, *self._wake_axis, self._order["tau"])
        if len(tau) == 1:
            stencil = (np.repeat(stencil[0], len(n)), np.repeat(stencil[1], len(n), axis=0))
        return interp.tensor(self._c.wake, n, [stencil]).real

    def _plane(self, tau: NDArray, sigma: NDArray) -> tuple[NDArray, NDArray | None]:
        """The table and its bridge interpolated to one (kappa, M):
        shapes (side, n, u) and (n_bridge, x_bridge)."""
        (j, wt), (k, ws) = (
            interp.stencil(tau, *self._axes["tau"], self._order["tau"]),
            interp.stencil(sigma, *self._axes["sigma"], self._order["sigma"]),
        )
        rows, cols = slice(j[0], j[0] + len(wt[0])), slice(k[0], k[0] + len(ws[0]))
        plane = np.einsum("snabu,a,b->snu", self._c.values[:, :, rows, cols], wt[0], ws[0])
        if not self._c.has_bridge:
            return plane, None
        bridge = np.einsum("nabx,a,b->nx", self._c.bridge[:, rows, cols], wt[0], ws[0])
        return plane, bridge


_POINTS_PER_BLOCK = 1 << 14


def _take(stencils: list[tuple[NDArray, NDArray]], mask: NDArray) -> list[tuple[NDArray, NDArray]]:
    """The stencils of the points selected by ``mask``."""
    return [(first[mask], weights[mask]) for first, weights in stencils]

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

DEFAULT_TABLE = "houbolt-kbar-1.0.0.h5"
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
    path = default_table_path() if path is None else Path(path)
    if not path.is_file():
        raise TableNotFoundError(f"{path}: no such table file")
    if verify:
        _check_manifest(path)
    return KernelTable(schema.read(path), source=path)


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
        scheme = json.loads(contents.attrs["interpolation"])
        if scheme.get("scheme") != "lagrange-uniform":
            raise TableFormatError(f"{source}: unknown interpolation scheme {scheme!r}")
        self._order = scheme["order"]
        self._axes = {
            name: (float(v[0]), float(v[1] - v[0]), len(v))
            for name, v in (("u", contents.u), ("tau", contents.tau), ("sigma", contents.sigma))
        }
        w = contents.tau_wake
        self._wake_axis = (float(w[0]), float(w[1] - w[0]), len(w))
        self._domain = json.loads(contents.attrs["domain"])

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
        """Bounds of each argument of :meth:`kbar`: |x|, |n|, kappa, mach."""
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

        Same arguments, broadcasting and result as :func:`tablegen.kernel.kbar`.

        Raises
        ------
        ValueError
            For invalid arguments, or arguments outside :attr:`domain`
            (|x|, |n|, kappa, mach), which are never extrapolated.
        """
        x = _validate.offsets(x)
        n = np.abs(_validate.strips(n))
        kappa, mach = _validate.frequencies(kappa), _validate.machs(mach)
        x, n, kappa, mach = np.broadcast_arrays(x, n, kappa, mach)
        shape = x.shape
        x, n, kappa, mach = (a.ravel() for a in (x, n, kappa, mach))
        dom = self.domain
        self._check_domain("|x|", np.abs(x), *dom["x"])
        self._check_domain("|n|", n, *dom["n"])
        self._check_domain("kappa", kappa, *dom["kappa"])
        self._check_domain("mach", mach, *dom["mach"])

        c = self._c
        tau = schema.kappa_coordinate(kappa, c.kappa0, c.kappa1)
        sigma = schema.mach_coordinate(mach)
        u_stencil = interp.stencil(np.log(np.abs(x)), *self._axes["u"], self._order["u"])
        lead = (x > 0).astype(np.intp) * len(c.n) + n
        if kappa.size and np.all(kappa == kappa[0]) and np.all(mach == mach[0]):
            # One (kappa, M) for all points, as in a matrix: interpolate the
            # table to that (kappa, M) once, then along log|X| per point.
            plane = self._plane(tau[:1], sigma[:1])
            t = interp.tensor(plane, lead, [u_stencil])
            wake = self._wake(tau[:1], np.arange(len(c.n)))[n]
        else:
            stencils = [
                interp.stencil(tau, *self._axes["tau"], self._order["tau"]),
                interp.stencil(sigma, *self._axes["sigma"], self._order["sigma"]),
                u_stencil,
            ]
            t = interp.tensor(c.values, lead, stencils)
            wake = self._wake(tau, n)
        return transform.decode(t, x, n, kappa, mach, wake).reshape(shape)

    def _wake(self, tau: NDArray, n: NDArray) -> NDArray[np.float64]:
        """C_n(kappa) at each (tau, n) pair (tau of length 1 broadcasts)."""
        stencil = interp.stencil(tau, *self._wake_axis, self._order["tau"])
        if len(tau) == 1:
            stencil = (np.repeat(stencil[0], len(n)), np.repeat(stencil[1], len(n), axis=0))
        return interp.tensor(self._c.wake, n, [stencil]).real

    def _plane(self, tau: NDArray, sigma: NDArray) -> NDArray[np.complex128]:
        """The table interpolated to one (kappa, M): shape (side, n, u)."""
        (j, wt), (k, ws) = (
            interp.stencil(tau, *self._axes["tau"], self._order["tau"]),
            interp.stencil(sigma, *self._axes["sigma"], self._order["sigma"]),
        )
        block = self._c.values[:, :, j[0] : j[0] + len(wt[0]), k[0] : k[0] + len(ws[0]), :]
        return np.einsum("snabu,a,b->snu", block, wt[0], ws[0])

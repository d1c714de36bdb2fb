"""The table file format: the one definition that the writer and the reader follow.

A table file is HDF5 (read and written through h5py) holding, for one grid of
nodes, the tabulated quantity ``T`` of :mod:`houbolt_tables.lookup.strip.transform` and the
wake constant ``C_n(kappa)``. Its layout, format version ``FORMAT_VERSION``:

datasets (axes are HDF5 dimension scales, so xarray shows named dimensions)
    ``side`` (2,) int8            -1 upstream (X < 0), +1 downstream (X > 0)
    ``n`` (n,) int32              strip offsets 0 .. n_max
    ``u`` (u,) float64            log|X|, uniform nodes
    ``tau`` (tau,) float64        kappa coordinate ``asinh(kappa/kappa0) + kappa/kappa1``, uniform
    ``sigma`` (sigma,) float64    Mach coordinate ``atanh(M)``, uniform
    ``kappa`` (tau,), ``mach`` (sigma,), ``x_abs`` (u,): the physical node values
    ``t_real``, ``t_imag`` (side, n, tau, sigma, u) float32: ``T`` at the nodes
    ``tau_wake`` (tau_wake,) float64, ``wake`` (n, tau_wake) float64: ``C_n`` on a
        finer uniform tau grid (it is one-dimensional, so it costs nothing)
    ``n_bridge`` (nb,) int32, ``x_bridge`` (xb,) float64, ``bridge_real``,
        ``bridge_imag`` (n_bridge, tau, sigma, x_bridge) float32 (since 1.1.0,
        optional): ``T_bridge`` of :mod:`houbolt_tables.lookup.strip.transform` for the
        strips n = 1 .. n_max on uniform nodes of X through X = 0, where the
        log|X| axis cannot go (attribute ``bridge_transform`` names it)

root attributes
    ``format`` (``FORMAT_NAME``), ``format_version`` (semver), ``table_version``,
    ``conventions``, ``spec`` (JSON of the generating spec), ``package_version``,
    ``interpolation`` (JSON: scheme and order the reader must use), ``transform``
    (name of the tabulated quantity), ``kappa_coordinate`` and
    ``mach_coordinate`` (the axis maps, by formula), ``kappa0``, ``kappa1``,
    ``interpolation_error`` (JSON: measured against the direct kernel),
    ``domain`` (JSON: bounds of |x|, |n|, kappa, mach that lookups may use; the
    nodes extend beyond them so that every stencil inside is centred),
    ``data_sha256`` (JSON: SHA-256 of each data array's little-endian bytes),
    ``attrs_sha256`` (SHA-256 of all other attributes as canonical JSON).

Strings are stored as fixed-length attributes and object headers in HDF5's
1.10 format (which checksums them), so damage is detected, not followed.

The reader refuses a file whose format major version, tabulated quantity or
axis maps differ from its own. Minor versions add optional datasets: a 1.0
file (no bridge) reads as a table whose domain leaves out |X| < x_min.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from houbolt_tables.lookup import container
from houbolt_tables.lookup.container import (
    ATTRS_DIGEST,
    STORAGE,
    TableFormatError,
    create,
    read_checked,
    signed_attrs,
    write_attrs,
)
from houbolt_tables.lookup.strip import transform

FORMAT_NAME = "houbolt-kbar-table"
FORMAT_VERSION = "1.1.0"
TRANSFORM = transform.CURRENT  # the one written; a reader knows transform.HANDOVERS
BRIDGE_TRANSFORM = "phase-steady-v1"
KAPPA_COORDINATE = "asinh(kappa/kappa0) + kappa/kappa1"
MACH_COORDINATE = "atanh(M)"
CONVENTIONS = (
    "F = rho U lambda^2 Kbar (complex, time factor exp(+i omega t)); "
    "X = (x_downwash - x_load)/lambda, downstream positive; n = receiving minus loaded strip; "
    "kappa = omega lambda / U; beta^2 = 1 - M^2"
)

AXES = ("side", "n", "tau", "sigma", "u")
AUX_AXES = {"kappa": "tau", "mach": "sigma", "x_abs": "u"}
DATA = ("t_real", "t_imag")
WAKE_AXIS = "tau_wake"
WAKE = "wake"
BRIDGE_AXES = ("n_bridge", "tau", "sigma", "x_bridge")
BRIDGE_DATA = ("bridge_real", "bridge_imag")
BRIDGE = ("n_bridge", "x_bridge", *BRIDGE_DATA)
CHECKED = (*AXES, *AUX_AXES, *DATA, WAKE_AXIS, WAKE)
REQUIRED_ATTRS = (
    "format",
    "format_version",
    "table_version",
    "transform",
    "kappa_coordinate",
    "mach_coordinate",
    "conventions",
    "spec",
    "package_version",
    "interpolation",
    "interpolation_error",
    "domain",
    "kappa0",
    "kappa1",
    "data_sha256",
    ATTRS_DIGEST,
)


def kappa_coordinate(kappa: ArrayLike, kappa0: float, kappa1: float) -> NDArray[np.float64]:
    """``tau = asinh(kappa/kappa0) + kappa/kappa1``: logarithmic spacing between
    kappa0 and kappa1 (features at kappa ~ 1/|X| and 1/n), uniform above."""
    kappa = np.asarray(kappa, dtype=float)
    return np.arcsinh(kappa / kappa0) + kappa / kappa1


def mach_coordinate(mach: ArrayLike) -> NDArray[np.float64]:
    """``sigma = atanh(M)``: terms like 1/(1 - M) and 1/(1 + M), both in the
    kernel, become exponentials in sigma, so pad nodes below M = 0 are as
    smooth as those near the top."""
    return np.arctanh(np.asarray(mach, dtype=float))


@dataclass(frozen=True)
class TableContents:
    """Everything a table file holds, in memory (what is written and what is read)."""

    n: NDArray[np.int32]
    u: NDArray[np.float64]
    tau: NDArray[np.float64]
    sigma: NDArray[np.float64]
    x_abs: NDArray[np.float64]  # |X| = exp(u) at the u nodes
    kappa: NDArray[np.float64]  # kappa at the tau nodes
    mach: NDArray[np.float64]  # M = tanh(sigma) at the sigma nodes
    values: NDArray[np.complex64] | None  # (side, n, tau, sigma, u); None: not read
    tau_wake: NDArray[np.float64]
    wake: NDArray[np.float64]  # (n, tau_wake)
    attrs: dict[str, Any]
    x_bridge: NDArray[np.float64] | None = None
    bridge: NDArray[np.complex64] | None = None  # (n_bridge = 1.., tau, sigma, x_bridge)

    @property
    def has_bridge(self) -> bool:
        return self.x_bridge is not None

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of ``values``: (side, n, tau, sigma, u)."""
        return (2, len(self.n), len(self.tau), len(self.sigma), len(self.u))

    @property
    def bridge_shape(self) -> tuple[int, ...]:
        """Shape of ``bridge``: (n_bridge, tau, sigma, x_bridge); n_bridge = 1 .. n_max."""
        return (len(self.n) - 1, len(self.tau), len(self.sigma), len(self.x_bridge))

    @property
    def checked(self) -> tuple[str, ...]:
        """Names of the datasets in the file, each with a checksum."""
        return (*CHECKED, *BRIDGE) if self.has_bridge else CHECKED

    @property
    def kappa0(self) -> float:
        return float(self.attrs["kappa0"])

    @property
    def kappa1(self) -> float:
        return float(self.attrs["kappa1"])

    def arrays(self) -> dict[str, NDArray]:
        """The datasets of the file, by name."""
        arrays = {
            "side": np.array([-1, 1], dtype=np.int8),
            "n": self.n.astype(np.int32),
            "tau": self.tau,
            "sigma": self.sigma,
            "u": self.u,
            "kappa": self.kappa,
            "mach": self.mach,
            "x_abs": self.x_abs,
            "t_real": self.values.real.astype(np.float32),
            "t_imag": self.values.imag.astype(np.float32),
            WAKE_AXIS: self.tau_wake,
            WAKE: self.wake,
        }
        if self.has_bridge:
            arrays.update(
                n_bridge=np.arange(1, len(self.n), dtype=np.int32),
                x_bridge=self.x_bridge,
                bridge_real=self.bridge.real.astype(np.float32),
                bridge_imag=self.bridge.imag.astype(np.float32),
            )
        return arrays


def write(path, contents: TableContents) -> None:
    """Write ``contents`` to ``path`` (the caller makes the write atomic).

    No timestamps are stored, so the same contents give the same bytes.
    Object headers are of HDF5's 1.10 format, which checksums them, and
    string attributes are fixed-length (no heap to follow).
    """
    arrays = contents.arrays()
    bridge = {"bridge_transform": BRIDGE_TRANSFORM} if contents.has_bridge else {}
    attrs = signed_attrs(
        contents.attrs,
        arrays,
        contents.checked,
        format=FORMAT_NAME,
        format_version=FORMAT_VERSION,
        transform=TRANSFORM,
        kappa_coordinate=KAPPA_COORDINATE,
        mach_coordinate=MACH_COORDINATE,
        conventions=CONVENTIONS,
        **bridge,
    )
    with create(path) as f:
        for name in (*AXES, *AUX_AXES, WAKE_AXIS):
            f.create_dataset(name, data=arrays[name], track_times=False)
        for name in (*AXES, WAKE_AXIS):
            f[name].make_scale(name)
        data = [(name, AXES) for name in DATA]
        if contents.has_bridge:
            for name in ("n_bridge", "x_bridge"):
                f.create_dataset(name, data=arrays[name], track_times=False).make_scale(name)
            data += [(name, BRIDGE_AXES) for name in BRIDGE_DATA]
        for name, axes in data:
            dset = f.create_dataset(
                name,
                data=arrays[name],
                chunks=(1, 1, *arrays[name].shape[2:]),
                **STORAGE,
            )
            for i, axis in enumerate(axes):
                dset.dims[i].attach_scale(f[axis])
        wake = f.create_dataset(WAKE, data=arrays[WAKE], fletcher32=True, track_times=False)
        wake.dims[0].attach_scale(f["n"])
        wake.dims[1].attach_scale(f[WAKE_AXIS])
        for aux, axis in AUX_AXES.items():
            f[aux].dims[0].attach_scale(f[axis])
        write_attrs(f, attrs)


#: The large arrays: read as lookups need them (``read(path, data=False)``), and
#: checked whole by :func:`check_data`.
DEFERRED = (*DATA, *BRIDGE_DATA)


def read(path, *, data: bool = True) -> TableContents:
    """Read and check a table file.

    Parameters
    ----------
    path : str or Path
        The file.
    data : bool
        Read and check the tabulated arrays (``values``, ``bridge``). False: read
        the attributes, axes and wake only (each checked against its checksum),
        and leave ``values`` and ``bridge`` None, for :func:`read_values` and
        :func:`read_bridge` to read as needed and :func:`check_data` to check.

    Raises
    ------
    TableFormatError
        If the file is not HDF5, not a table, of another format major
        version or tabulated quantity, incomplete, or if its attributes or
        any array read fail their checksums.
    FileNotFoundError
        If there is no file at ``path``.
    """
    expected = {"kappa_coordinate": KAPPA_COORDINATE, "mach_coordinate": MACH_COORDINATE}

    def datasets(attrs: dict[str, Any]) -> tuple[str, ...]:
        if attrs["transform"] not in transform.HANDOVERS:
            raise TableFormatError(
                f"{path}: the table's transform is {attrs['transform']!r}; this reader "
                f"knows {sorted(transform.HANDOVERS)}"
            )
        if "bridge_transform" in attrs:
            expected["bridge_transform"] = BRIDGE_TRANSFORM
            return (*CHECKED, *BRIDGE)
        return CHECKED

    attrs, arrays = read_checked(
        path,
        FORMAT_NAME,
        FORMAT_VERSION,
        REQUIRED_ATTRS,
        expected,
        datasets,
        (*CHECKED, *BRIDGE),
        deferred=() if data else DEFERRED,
    )
    values = bridge = None
    if data:
        values = (arrays["t_real"] + 1j * arrays["t_imag"]).astype(np.complex64)
        if "bridge_real" in arrays:
            bridge = (arrays["bridge_real"] + 1j * arrays["bridge_imag"]).astype(np.complex64)
    return TableContents(
        n=arrays["n"],
        u=arrays["u"],
        tau=arrays["tau"],
        sigma=arrays["sigma"],
        x_abs=arrays["x_abs"],
        kappa=arrays["kappa"],
        mach=arrays["mach"],
        values=values,
        tau_wake=arrays[WAKE_AXIS],
        wake=arrays[WAKE],
        attrs=attrs,
        x_bridge=arrays.get("x_bridge"),
        bridge=bridge,
    )


def read_values(path, out: NDArray[np.complex64], first: int) -> None:
    """Read ``T`` of the strip offsets ``first .. first + out.shape[1] - 1`` into ``out``
    (shape (side, count, tau, sigma, u)), one stored chunk (side, n) at a time, so that
    nothing larger than a chunk is held twice.

    Raises
    ------
    TableFormatError
        If a chunk fails HDF5's checksum or cannot be read.
    """
    import h5py

    with container.reading(path, "t_real, t_imag"), h5py.File(path, "r") as f:
        real, imag = f["t_real"], f["t_imag"]
        for side in range(out.shape[0]):
            for i in range(out.shape[1]):
                out[side, i].real = real[side, first + i]
                out[side, i].imag = imag[side, first + i]


def read_bridge(path, shape: tuple[int, ...]) -> NDArray[np.complex64]:
    """``T_bridge`` of a file whose attributes name a bridge, shape ``shape``.

    Raises
    ------
    TableFormatError
        If a chunk fails HDF5's checksum or cannot be read.
    """
    import h5py

    bridge = np.empty(shape, dtype=np.complex64)
    with container.reading(path, "bridge_real, bridge_imag"), h5py.File(path, "r") as f:
        bridge.real = f["bridge_real"][()]
        bridge.imag = f["bridge_imag"][()]
    return bridge


def check_data(path) -> None:
    """Check the large arrays of a table file (those :func:`read` with ``data=False``
    leaves out) against their stored checksums, reading them piece by piece.

    Raises
    ------
    TableFormatError
        If one fails its checksum or cannot be read.
    """
    container.check_digests(path, DEFERRED)

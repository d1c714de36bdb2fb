"""The file format of the two-dimensional (Possio) kernel table: one definition
for the writer and the reader.

The table holds :mod:`houbolt_tables.lookup.airfoil.transform`'s ``T2`` of
``P(q, M) = X F2D`` on uniform nodes of ``u = log|q|`` (each side of the load)
and of the Mach coordinate ``s = sqrt(atanh M)``, which starts at M = 0: the
Possio kernel carries ``M^2 log M`` terms there, smooth in s (``s^4 log s``)
but not in M. Format version ``FORMAT_VERSION``:

datasets (axes are HDF5 dimension scales)
    ``side`` (2,) int8         -1 upstream (X < 0), +1 downstream
    ``s`` (s,) float64         Mach coordinate, uniform from 0
    ``u`` (u,) float64         log|q|, uniform (``q = kappa X``)
    ``mach`` (s,), ``q_abs`` (u,): the physical node values
    ``t_real``, ``t_imag`` (side, s, u) float64: ``T2`` at the nodes

root attributes
    ``format``, ``format_version``, ``table_version``, ``conventions``,
    ``spec`` (JSON), ``package_version``, ``transform``, ``mach_coordinate``,
    ``interpolation`` (JSON: scheme, order per axis, and the rule below
    ``q_min``), ``interpolation_error`` (JSON, measured against the direct
    kernel), ``domain`` (JSON: |q| and mach bounds), ``q_min`` (below it the
    node value at ``q_min`` is used: ``T2`` is constant there to within the
    stored ``interpolation_error["below_q_min"]``), ``data_sha256``,
    ``attrs_sha256`` -- stored and checked as in :mod:`houbolt_tables.lookup.strip.layout`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from houbolt_tables.lookup.container import (
    ATTRS_DIGEST,
    STORAGE,
    create,
    read_checked,
    signed_attrs,
    write_attrs,
)

FORMAT_NAME = "houbolt-kbar2d-table"
FORMAT_VERSION = "1.0.0"
TRANSFORM = "possio-phase-wake-v1"
MACH_COORDINATE = "sqrt(atanh(M))"
CONVENTIONS = (
    "P = X F2D(X) with F2D the 2-D kernel per unit span (steady: -beta/(2 pi X)), "
    "q = kappa X, kappa = omega/U, X = x_downwash - x_load (downstream positive), "
    "time factor exp(+i omega t), beta^2 = 1 - M^2"
)
AXES = ("side", "s", "u")
AUX_AXES = {"mach": "s", "q_abs": "u"}
DATA = ("t_real", "t_imag")
CHECKED = (*AXES, *AUX_AXES, *DATA)
REQUIRED_ATTRS = (
    "format",
    "format_version",
    "table_version",
    "transform",
    "mach_coordinate",
    "conventions",
    "spec",
    "package_version",
    "interpolation",
    "interpolation_error",
    "domain",
    "q_min",
    "data_sha256",
    ATTRS_DIGEST,
)


def mach_coordinate(mach) -> NDArray[np.float64]:
    """``s = sqrt(atanh M)`` (M >= 0)."""
    return np.sqrt(np.arctanh(np.asarray(mach, dtype=float)))


@dataclass(frozen=True)
class AirfoilTableContents:
    """Everything a 2-D table file holds, in memory."""

    s: NDArray[np.float64]
    u: NDArray[np.float64]
    mach: NDArray[np.float64]  # M = tanh(s^2) at the s nodes
    q_abs: NDArray[np.float64]  # |q| = exp(u) at the u nodes
    values: NDArray[np.complex128]  # (side, s, u)
    attrs: dict[str, Any]

    def arrays(self) -> dict[str, NDArray]:
        """The datasets of the file, by name."""
        return {
            "side": np.array([-1, 1], dtype=np.int8),
            "s": self.s,
            "u": self.u,
            "mach": self.mach,
            "q_abs": self.q_abs,
            "t_real": np.ascontiguousarray(self.values.real),
            "t_imag": np.ascontiguousarray(self.values.imag),
        }


def write(path, contents: AirfoilTableContents) -> None:
    """Write ``contents`` to ``path`` (the caller makes the write atomic); no
    timestamps, so equal contents give equal bytes."""
    arrays = contents.arrays()
    attrs = signed_attrs(
        contents.attrs,
        arrays,
        CHECKED,
        format=FORMAT_NAME,
        format_version=FORMAT_VERSION,
        transform=TRANSFORM,
        mach_coordinate=MACH_COORDINATE,
        conventions=CONVENTIONS,
    )
    with create(path) as f:
        for name in (*AXES, *AUX_AXES):
            f.create_dataset(name, data=arrays[name], track_times=False)
        for name in AXES:
            f[name].make_scale(name)
        for aux, axis in AUX_AXES.items():
            f[aux].dims[0].attach_scale(f[axis])
        for name in DATA:
            dset = f.create_dataset(name, data=arrays[name], **STORAGE)
            for i, axis in enumerate(AXES):
                dset.dims[i].attach_scale(f[axis])
        write_attrs(f, attrs)


def read(path) -> AirfoilTableContents:
    """Read and check a 2-D table file.

    Raises
    ------
    TableFormatError
        If the file is not HDF5, not a 2-D kernel table, of another format
        major version or tabulated quantity, incomplete, or fails a checksum.
    FileNotFoundError
        If there is no file at ``path``.
    """
    expected = {"transform": TRANSFORM, "mach_coordinate": MACH_COORDINATE}
    attrs, arrays = read_checked(
        path, FORMAT_NAME, FORMAT_VERSION, REQUIRED_ATTRS, expected, lambda _: CHECKED, CHECKED
    )
    return AirfoilTableContents(
        s=arrays["s"],
        u=arrays["u"],
        mach=arrays["mach"],
        q_abs=arrays["q_abs"],
        values=arrays["t_real"] + 1j * arrays["t_imag"],
        attrs=attrs,
    )

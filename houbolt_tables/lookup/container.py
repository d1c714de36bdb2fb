"""What every table format of the package shares: HDF5 storage, checksums, and the
checked opening of a file.

A table file is HDF5 (read and written through h5py) whose root attributes name its
format and version, and carry ``data_sha256`` (the SHA-256 of each dataset's values
as little-endian, C-ordered bytes) and ``attrs_sha256`` (of all other attributes as
canonical JSON). Strings are stored as fixed-length attributes and object headers in
HDF5's 1.10 format (which checksums them), so damage is detected, not followed. Each
format declares its own layout (:mod:`houbolt_tables.lookup.strip.layout`,
:mod:`houbolt_tables.lookup.airfoil.layout`) on top of this.
"""

from __future__ import annotations

import hashlib
import json
import re
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np
from numpy.typing import NDArray

ATTRS_DIGEST = "attrs_sha256"
#: The interpolation every format uses (``interpolation`` attribute): tensor-product
#: Lagrange on uniform axes (:mod:`houbolt_tables.lookup.interp`).
INTERPOLATION_SCHEME = "lagrange-uniform"


def interpolation_attr(orders: dict[str, int], **rules: str) -> str:
    """The ``interpolation`` attribute: the scheme, the stencil order of each axis, and
    any further rule a kind's reader implements (as JSON)."""
    return json.dumps({"scheme": INTERPOLATION_SCHEME, "order": orders, **rules}, sort_keys=True)


#: How the data arrays of both table formats are stored: compressed, each chunk
#: checksummed, no timestamps (equal contents give equal bytes).
STORAGE = {
    "compression": "gzip",
    "compression_opts": 6,
    "shuffle": True,
    "fletcher32": True,
    "track_times": False,
}


class TableFormatError(ValueError):
    """A table file is damaged, foreign, or of another format version."""


def array_digest(values: NDArray) -> str:
    """SHA-256 of an array's values in little-endian, C-ordered bytes."""
    arr = np.ascontiguousarray(values)
    return hashlib.sha256(arr.astype(arr.dtype.newbyteorder("<"), copy=False).tobytes()).hexdigest()


def signed_attrs(
    attrs: dict[str, Any], arrays: dict[str, NDArray], names: tuple[str, ...], **tags: str
) -> dict[str, Any]:
    """The attributes a writer stores: ``attrs`` with the format's ``tags``, the SHA-256
    of each dataset in ``names`` (``data_sha256``) and of the attributes themselves
    (``attrs_sha256``)."""
    digests = {name: array_digest(arrays[name]) for name in names}
    out = {**attrs, **tags, "data_sha256": json.dumps(digests, sort_keys=True)}
    out[ATTRS_DIGEST] = attrs_digest(out)
    return out


def create(path):
    """An HDF5 file opened for writing as every format writes: object headers of HDF5's
    1.10 format (checksummed), creation order kept."""
    import h5py

    return h5py.File(path, "w", libver=("v110", "v110"), track_order=True)


def write_attrs(obj, attrs: dict[str, Any]) -> None:
    """Store attributes on an h5py object as the format does: strings fixed-length."""
    for key in sorted(attrs):
        value = attrs[key]
        obj.attrs[key] = np.bytes_(value.encode()) if isinstance(value, str) else value


def attrs_digest(attrs: dict[str, Any]) -> str:
    """SHA-256 of the attributes (all but the digest itself) as canonical JSON."""
    payload = {k: v for k, v in attrs.items() if k != ATTRS_DIGEST}
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


_PIECE = 8 << 20


def format_tag(path) -> str | None:
    """The ``format`` attribute of the HDF5 file ``path``, or None if it has none or
    cannot be read (the reader that opens it names the damage)."""
    import h5py

    try:
        with h5py.File(path, "r") as f:
            tag = f.attrs.get("format")
    # A damaged file makes h5py raise OSError, KeyError (a damaged object header),
    # RuntimeError or others.
    except Exception:
        return None
    if isinstance(tag, bytes):
        return tag.decode(errors="replace")
    return tag if isinstance(tag, str) else None


def check_digests(path, names: tuple[str, ...]) -> None:
    """Check the datasets ``names`` of a table file (those its ``data_sha256`` lists)
    against their stored checksums, reading them piece by piece.

    Raises
    ------
    TableFormatError
        If one fails its checksum or cannot be read.
    """
    import h5py

    with reading(path, "data arrays"), h5py.File(path, "r") as f:
        digests = json.loads(read_attrs(f)["data_sha256"])
        for name in names:
            if name not in digests:
                continue
            dset = f[name]
            digest = hashlib.sha256()
            # Read in C-ordered pieces of whole chunks (leading axes of chunk length 1),
            # of at most _PIECE bytes where chunks allow: the running digest is that of
            # array_digest(dset[()]).
            lead = next(i for i, c in enumerate(dset.chunks or (0,)) if c != 1)
            while lead and np.prod(dset.shape[lead - 1 :]) * dset.dtype.itemsize <= _PIECE:
                lead -= 1
            for index in np.ndindex(*dset.shape[:lead]):
                piece = np.ascontiguousarray(dset[index])
                digest.update(piece.astype(piece.dtype.newbyteorder("<"), copy=False))
            if digest.hexdigest() != digests[name]:
                raise TableFormatError(f"{path}: checksum mismatch in dataset '{name}'")


@contextmanager
def reading(path, what: str) -> Iterator[None]:
    """Turn whatever a damaged file makes h5py raise into a TableFormatError."""
    try:
        yield
    except (TableFormatError, FileNotFoundError):
        raise
    except Exception as exc:
        raise TableFormatError(
            f"{path}: damaged table: cannot read {what} ({type(exc).__name__}: {exc})"
        ) from exc


def read_checked(
    path,
    format_name: str,
    format_version: str,
    required: tuple[str, ...],
    expected: dict[str, str],
    datasets: Callable[[dict[str, Any]], tuple[str, ...]],
    known: tuple[str, ...] = (),
    *,
    deferred: tuple[str, ...] = (),
) -> tuple[dict[str, Any], dict[str, NDArray]]:
    """Open a table file of any of the package's formats and check it whole.

    ``datasets(attrs)`` names the arrays to read; each must have its checksum in
    ``data_sha256``. Checksums of other datasets are allowed (a newer minor
    version's additions) unless they name one of ``known``, the datasets this
    reader knows but was not told to read (the file contradicts itself).
    ``expected`` holds attribute values the reader insists on, compared after
    ``datasets`` was called. Of the named arrays, those in ``deferred`` are
    neither read nor checked here (the caller reads and checks them later).

    Raises
    ------
    TableFormatError
        If the file is not HDF5, carries another format tag or major version,
        lacks a required attribute, or fails a checksum.
    FileNotFoundError
        If there is no file at ``path``.
    """
    import h5py

    try:
        f = h5py.File(path, "r")
    except FileNotFoundError:
        raise
    except Exception as exc:  # h5py raises OSError, and others on damaged superblocks
        raise TableFormatError(f"{path}: not a readable HDF5 file ({exc})") from exc
    try:
        with f:
            attrs = read_attrs(f)
            _check_format(path, attrs, format_name, format_version, required)
            names = datasets(attrs)
            _check_values(path, attrs, expected)
            arrays = {name: f[name][()] for name in names if name not in deferred}
            missing = [name for name in names if name in deferred and name not in f]
    except TableFormatError:
        raise
    except Exception as exc:  # whatever a damaged file makes h5py raise
        raise TableFormatError(
            f"{path}: damaged or incomplete table ({type(exc).__name__}: {exc})"
        ) from exc
    digests = json.loads(attrs["data_sha256"])
    if missing or not set(names) <= set(digests) or set(digests) - set(names) & set(known):
        raise TableFormatError(
            f"{path}: damaged or incomplete table (checksums listed for {sorted(digests)}, "
            f"datasets {sorted(names)}{', missing ' + str(missing) if missing else ''})"
        )
    for name in arrays:
        if digests[name] != array_digest(arrays[name]):
            raise TableFormatError(f"{path}: checksum mismatch in dataset '{name}'")
    return attrs, arrays


def _check_format(
    path, attrs: dict[str, Any], format_name: str, format_version: str, required: tuple[str, ...]
) -> None:
    """Refuse foreign, damaged or other-major-version attributes."""
    if attrs.get("format") != format_name:
        raise TableFormatError(f"{path}: not a houbolt-tables {format_name} file (no format tag)")
    version = str(attrs.get("format_version", "?"))
    match = re.fullmatch(r"(\d+)\.(\d+)\.(\d+)", version)
    if match is None or int(match.group(1)) != int(format_version.split(".")[0]):
        raise TableFormatError(
            f"{path}: table format version {version} cannot be read by this reader "
            f"(format version {format_version}); rebuild the table or use a matching package"
        )
    missing = sorted(set(required) - set(attrs))
    if missing:
        raise TableFormatError(f"{path}: damaged or incomplete table (no attribute {missing})")
    if attrs[ATTRS_DIGEST] != attrs_digest(attrs):
        raise TableFormatError(f"{path}: checksum mismatch in the file's attributes")


def _check_values(path, attrs: dict[str, Any], expected: dict[str, str]) -> None:
    """Refuse a tabulated quantity or axis map this reader does not know."""
    for key, value in expected.items():
        if attrs.get(key) != value:
            raise TableFormatError(
                f"{path}: the table's {key} is {attrs.get(key)!r}; this reader knows {value!r}"
            )


def read_attrs(obj) -> dict[str, Any]:
    """The attributes of an h5py object as plain Python values (str, float, int)."""
    return {key: _plain(obj.attrs[key]) for key in obj.attrs}


def _plain(value: Any) -> Any:
    """HDF5 attribute values as plain Python objects."""
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.generic):
        return value.item()
    return value

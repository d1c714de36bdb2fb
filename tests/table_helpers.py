"""What the table tests share (``test_table_*.py``, and the ``table_kind`` fixture of
``conftest.py``): copies of the session's tables, points that touch every part of a
table, the two table kinds, and the tools that damage a file and judge its loading.

The session's tables are only ever read: a test that damages a file damages a copy
(:func:`table_copy`).
"""

from __future__ import annotations

import json
import re
import shutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

import h5py
import numpy as np
import pytest

from houbolt_tables import TableFormatError, load_airfoil_table, load_table
from houbolt_tables.lookup import container
from houbolt_tables.lookup.airfoil import layout as airfoil_layout
from houbolt_tables.lookup.strip import layout as strip_layout

#: The opener of each table kind, by the kind's name (the ids of parametrized tests).
OPENERS: dict[str, Callable[..., Any]] = {"strip": load_table, "airfoil": load_airfoil_table}
LAYOUTS: dict[str, ModuleType] = {"strip": strip_layout, "airfoil": airfoil_layout}
KINDS = tuple(OPENERS)


# --------------------------------------------------------------------------
# Copies and probe points
# --------------------------------------------------------------------------


def table_copy(src: Path, folder: Path, name: str = "copy.h5") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    dst = folder / name
    shutil.copyfile(src, dst)
    return dst


def domain_nodes(spec) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The spec's |x|, kappa and M nodes inside the table's domain (a table may hold
    more nodes beyond it, for its interpolation stencils)."""
    x_abs = np.exp(spec.u)
    x_abs = x_abs[(x_abs >= spec.x_min * (1 - 1e-12)) & (x_abs <= spec.x_max * (1 + 1e-12))]
    kappa = spec.kappa[(spec.kappa >= 0) & (spec.kappa <= spec.kappa_max * (1 + 1e-12))]
    mach = spec.mach[(spec.mach >= 0) & (spec.mach <= spec.mach_max * (1 + 1e-12))]
    assert (len(x_abs), len(kappa), len(mach)) == (spec.x_nodes, spec.kappa_nodes, spec.mach_nodes)
    return x_abs, kappa, mach


def probe_points(spec) -> tuple[np.ndarray, ...]:
    """Points that touch every part of a table: all |x| nodes on both sides and every n
    at a few (kappa, M) nodes, and random points in between (negative n too)."""
    x_abs, kappa, mach = domain_nodes(spec)
    x = np.concatenate([-x_abs, x_abs])
    grid = np.meshgrid(x, spec.n, kappa[[0, 3, -1]], mach[[0, 4, -1]], indexing="ij")
    rng = np.random.default_rng(99)
    count = 300
    rand = (
        np.exp(rng.uniform(np.log(spec.x_min), np.log(spec.x_max), count))
        * rng.choice([-1.0, 1.0], count),
        rng.integers(-spec.n_max, spec.n_max + 1, count),
        rng.uniform(0.0, spec.kappa_max, count),
        rng.uniform(0.0, spec.mach_max, count),
    )
    return tuple(np.concatenate([g.ravel(), r]) for g, r in zip(grid, rand, strict=True))


def airfoil_probe_points(spec) -> tuple[np.ndarray, ...]:
    """The same for a 2-D table, whose axes are q = kappa X and M: at kappa = 1 every |q|
    node of the domain on both sides, and |q| below q_min (where the node at q_min is
    used), at the first, a middle and the last M node above 0 (at M = 0 the closed form
    serves, not the table); and random points in between."""
    q = spec.q_abs
    q = q[(q >= spec.q_min * (1 - 1e-12)) & (q <= spec.q_max * (1 + 1e-12))]
    mach = spec.mach
    mach = mach[(mach > 0) & (mach <= spec.mach_max * (1 + 1e-12))]
    x = np.concatenate([-q, q, 1e-3 * spec.q_min * np.array([-1.0, 1.0])])
    grid = np.meshgrid(x, [1.0], mach[[0, len(mach) // 2, -1]], indexing="ij")
    rng = np.random.default_rng(99)
    count = 300
    q_rand = np.exp(rng.uniform(np.log(spec.q_min), np.log(spec.q_max), count))
    kappa = rng.uniform(0.01, 2.0, count)
    rand = (
        q_rand / kappa * rng.choice([-1.0, 1.0], count),
        kappa,
        rng.uniform(0.0, spec.mach_max, count),
    )
    return tuple(np.concatenate([g.ravel(), r]) for g, r in zip(grid, rand, strict=True))


# --------------------------------------------------------------------------
# The table kinds
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class TableKind:
    """One kind of table file, for the tests that hold for every kind.

    ``name`` is ``"strip"`` (the 3-D strip-averaged kernel) or ``"airfoil"`` (the 2-D
    kernel); ``path`` is the session's small table of that kind (never modified) and
    ``table`` that table loaded; ``open`` opens a file of the kind, and ``lookup_name``
    is the table's lookup method; ``points`` are :func:`probe_points` of the kind, and
    ``few_points`` four points for a child process (JSON: lists and numbers).
    """

    name: str
    path: Path
    table: Any
    open: Callable[..., Any]
    lookup_name: str
    layout: ModuleType
    points: tuple[np.ndarray, ...]
    few_points: list

    def lookup(self, table, points=None) -> np.ndarray:
        """``table``'s lookup at ``points`` (by default the probe points)."""
        return getattr(table, self.lookup_name)(*(self.points if points is None else points))


def table_kind(name: str, path: Path) -> TableKind:
    """The :class:`TableKind` ``name`` of the table file ``path``."""
    table = OPENERS[name](path)
    if name == "strip":
        from tablegen.strip.spec import TableSpec

        points = probe_points(TableSpec.from_json(table.attrs["spec"]))
        few = [[-2.0, -0.3, 0.5, 3.0], [0, 1, 2, 3], 0.4, 0.3]
        lookup = "kbar"
    else:
        from tablegen.airfoil.spec import AirfoilTableSpec

        points = airfoil_probe_points(AirfoilTableSpec.from_json(table.attrs["spec"]))
        few = [[-2.0, -0.3, 0.5, 3.0], 0.4, 0.3]
        lookup = "kbar2d"
    return TableKind(name, path, table, OPENERS[name], lookup, LAYOUTS[name], points, few)


def per_kind(values: dict[str, tuple]) -> list:
    """``(kind, value)`` parameters for every value of every kind (with
    ``indirect=["table_kind"]``: the fixture then gives that kind)."""
    return [pytest.param(k, v, id=f"{k}-{v}") for k, vs in values.items() for v in vs]


# --------------------------------------------------------------------------
# Damage, and how a damaged file must load
# --------------------------------------------------------------------------


def assert_refused(
    path: Path, opener: Callable[..., Any] = load_table, **kwargs
) -> TableFormatError:
    """``opener(path, **kwargs)`` raises a TableFormatError naming the file."""
    with pytest.raises(TableFormatError) as info:
        opener(path, **kwargs)
    assert isinstance(info.value, ValueError)
    assert str(path) in str(info.value), "the message must name the file"
    return info.value


def flip_bytes(path: Path, position: int, count: int = 4, mask: int = 0xA5) -> None:
    """XOR ``count`` bytes from ``position`` with ``mask`` (0x01: one bit each)."""
    with open(path, "r+b") as f:
        f.seek(position)
        chunk = bytearray(f.read(count))
        f.seek(position)
        f.write(bytes(b ^ mask for b in chunk))


def refused_or_identical(path: Path, kind: TableKind) -> str:
    """Load a damaged copy of ``kind.path``: it must be refused, or give bit-identical
    results at the kind's probe points."""
    try:
        table = kind.open(path)
        got = kind.lookup(table)
    except TableFormatError as exc:
        assert str(path) in str(exc)
        return "refused"
    expected = kind.lookup(kind.table)
    if not np.array_equal(got, expected):
        worst = np.max(np.abs(got - expected) / (np.abs(expected) + 0.01))
        pytest.fail(f"{path}: loaded although damaged, and gave other numbers (up to {worst:.2g})")
    assert table.domain == kind.table.domain, "a damaged file loaded with another domain"
    assert table.attrs == kind.table.attrs, "a damaged file loaded with other attributes"
    return "identical"


def attribute_byte(path: Path, name: str, offset: int = 0) -> int:
    """Position in the file of byte ``offset`` of the stored value of root attribute
    ``name``: the occurrence of the value's bytes whose change h5py sees there."""
    with h5py.File(path, "r") as f:
        value = f.attrs[name]
    if isinstance(value, bytes | str):
        raw = value if isinstance(value, bytes) else value.encode()
    else:
        raw = np.float64(value).tobytes()
    data = path.read_bytes()
    hits = [m.start() + offset for m in re.finditer(re.escape(raw), data)]
    assert hits, f"{name} not found"
    if len(hits) == 1:
        return hits[0]
    probe = path.with_name("probe.h5")
    for pos in hits:
        damaged = bytearray(data)
        damaged[pos] ^= 0x01
        probe.write_bytes(bytes(damaged))
        with h5py.File(probe, "r") as f:
            try:
                changed = f.attrs[name] != value
            except Exception:  # the attribute's checksummed header caught the flip
                changed = True
            if changed:
                return pos
    raise AssertionError(f"no occurrence of {name} found")


def json_attribute_byte(path: Path, name: str, pattern: str) -> int:
    """Position of the first group of regex ``pattern`` in a JSON attribute."""
    with h5py.File(path, "r") as f:
        match = re.search(pattern, container.read_attrs(f)[name])
    assert match, (name, pattern)
    return attribute_byte(path, name, match.start(1))


def metadata_positions(path: Path, count: int) -> list[int]:
    """``count`` positions spread over the file's bytes outside the datasets' raw
    chunks: superblock, object headers, attribute storage, B-trees, heaps."""
    with h5py.File(path, "r") as f:
        spans = []
        for name in f:
            dset = f[name]
            if dset.chunks is None:
                offset = dset.id.get_offset()
                if offset is not None:
                    spans.append((offset, offset + dset.id.get_storage_size()))
                continue
            for i in range(dset.id.get_num_chunks()):
                info = dset.id.get_chunk_info(i)
                spans.append((info.byte_offset, info.byte_offset + info.size))
    raw = np.zeros(path.stat().st_size, dtype=bool)
    for lo, hi in spans:
        raw[lo:hi] = True
    meta = np.flatnonzero(~raw)
    return [int(p) for p in meta[np.linspace(0, len(meta) - 1, count).astype(int)]]


def rewrite_attrs(path: Path, **changes) -> None:
    """Change attributes as a genuine writer would: with a valid attribute checksum."""
    with h5py.File(path, "r+") as f:
        container.write_attrs(f, changes)
        digest = container.attrs_digest(container.read_attrs(f))
        container.write_attrs(f, {container.ATTRS_DIGEST: digest})


def write_manifest(path: Path, sha256: str, size: int) -> None:
    manifest = {"files": {path.name: {"sha256": sha256, "size": size}}}
    (path.parent / "MANIFEST.json").write_text(json.dumps(manifest))

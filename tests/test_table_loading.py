"""Opening a table: values read as lookups need them, the whole-file check done once per
file version (its verdict cached), and damage still refused."""

from __future__ import annotations

import json
import os
import shutil
import time
from pathlib import Path

import numpy as np
import pytest

from houbolt_tables import KernelTable, TableFormatError, load_table
from houbolt_tables.lookup import integrity
from houbolt_tables.lookup.strip import layout

DAY_NS = 86_400 * 10**9


def settled_copy(src: Path, folder: Path) -> Path:
    """A copy of ``src`` whose modification time lies a day back (a settled file, as a
    shipped table is, whose verdict may be kept)."""
    folder.mkdir(parents=True, exist_ok=True)
    path = Path(shutil.copy(src, folder / src.name))
    past = time.time_ns() - DAY_NS
    os.utime(path, ns=(past, past))
    return path


def test_values_are_read_as_lookups_need_them(ci_table_path, ci_spec):
    table = load_table(ci_table_path)
    eager = KernelTable(layout.read(ci_table_path), source=ci_table_path)
    assert table._strips_read == 0 and table._bridge is None
    x = np.array([-3.0, -0.5, 0.7, 4.0])
    assert np.array_equal(table.kbar(x, 1, 0.4, 0.3), eager.kbar(x, 1, 0.4, 0.3))
    assert table._strips_read == 2 and table._bridge is None
    assert np.array_equal(table.kbar(0.01, 2, 0.4, 0.3), eager.kbar(0.01, 2, 0.4, 0.3))
    assert table._bridge is not None and table._strips_read == 2
    n = np.arange(ci_spec.n_max + 1)
    assert np.array_equal(table.kbar(2.5, n, 0.9, 0.5), eager.kbar(2.5, n, 0.9, 0.5))
    assert table._strips_read == ci_spec.n_max + 1


def test_a_damaged_chunk_is_refused_when_read(ci_table_path, tmp_path):
    """Without the whole-file check (verdict kept from before the damage), HDF5's
    per-chunk checksum still refuses the damaged strip when a lookup reads it."""
    path = settled_copy(ci_table_path, tmp_path / "t")
    load_table(path)  # checked whole; the verdict is kept
    import h5py

    with h5py.File(path, "r") as f:
        info = f["t_real"].id.get_chunk_info_by_coord((1, 3, 0, 0, 0))
    stat = path.stat()
    with open(path, "r+b") as f:  # one byte of the chunk (side +1, n = 3), size kept
        f.seek(info.byte_offset + info.size // 2)
        byte = f.read(1)
        f.seek(-1, os.SEEK_CUR)
        f.write(bytes([byte[0] ^ 0xFF]))
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))  # as if damaged behind our back
    table = load_table(path)  # the stale verdict is trusted: no whole-file check
    table.kbar(1.0, 2, 0.4, 0.3)  # strips 0..2 are intact
    with pytest.raises(TableFormatError, match=r"damaged table: cannot read t_real"):
        table.kbar(1.0, 3, 0.4, 0.3)


def test_verdict_spares_the_whole_file_check(ci_table_path, tmp_path, monkeypatch):
    path = settled_copy(ci_table_path, tmp_path / "t")
    load_table(path)
    calls = []
    monkeypatch.setattr(integrity, "file_sha256", lambda p: calls.append(p))
    monkeypatch.setattr(layout, "check_data", lambda p: calls.append(p))
    load_table(path).kbar(1.0, 1, 0.3, 0.3)
    assert calls == []


def test_a_changed_file_is_checked_whole_again(ci_table_path, tmp_path):
    path = settled_copy(ci_table_path, tmp_path / "t")
    load_table(path)
    with open(path, "r+b") as f:  # the data checksums see this; the chunk checksums too
        import h5py

        with h5py.File(path, "r") as h5:
            info = h5["t_imag"].id.get_chunk_info_by_coord((0, 1, 0, 0, 0))
        f.seek(info.byte_offset + 7)
        f.write(b"\x00\x01")
    with pytest.raises(TableFormatError):
        load_table(path)


def test_fresh_files_get_no_verdict(ci_table_path, tmp_path):
    """A file modified within the last seconds is checked whole at every load: its
    time stamp cannot tell it from a copy damaged within the same clock tick."""
    path = Path(shutil.copy(ci_table_path, tmp_path / "fresh.h5"))
    load_table(path)
    verdicts_file = integrity._cache_file()
    verdicts = json.loads(verdicts_file.read_text()) if verdicts_file.is_file() else {}
    assert str(path.resolve()) not in verdicts


def test_manifest_checked_against_the_kept_verdict(ci_table_path, tmp_path):
    path = settled_copy(ci_table_path, tmp_path / "shipped")
    entry = {"sha256": integrity.file_sha256(path), "size": path.stat().st_size}
    manifest = path.parent / integrity.MANIFEST
    manifest.write_text(json.dumps({"files": {path.name: entry}}))
    load_table(path)
    manifest.write_text(json.dumps({"files": {path.name: {**entry, "sha256": "0" * 64}}}))
    with pytest.raises(TableFormatError, match="does not match its entry"):
        load_table(path)
    load_table(path, verify=False)


def test_unwritable_cache_is_no_error(ci_table_path, tmp_path, monkeypatch):
    blocker = tmp_path / "file-not-folder"
    blocker.write_text("")
    monkeypatch.setenv(integrity.CACHE_ENV, str(blocker / "cache"))
    path = settled_copy(ci_table_path, tmp_path / "t")
    assert load_table(path).kbar(1.0, 1, 0.3, 0.3).shape == ()


def test_damaged_cache_is_ignored(ci_table_path, tmp_path, monkeypatch):
    monkeypatch.setenv(integrity.CACHE_ENV, str(tmp_path / "cache"))
    (tmp_path / "cache").mkdir()
    integrity._cache_file().write_text("{not json")
    path = settled_copy(ci_table_path, tmp_path / "t")
    load_table(path)
    assert str(path.resolve()) in json.loads(integrity._cache_file().read_text())


def test_reprs_say_version_source_and_domain(ci_table_path, airfoil_ci_path, ci_spec):
    from houbolt_tables import load_airfoil_table

    table = load_table(ci_table_path)
    text = repr(table)
    for words in (
        f"version {ci_spec.version}",
        str(ci_table_path),
        f"|x| in [{ci_spec.x_min:g}, {ci_spec.x_max:g}]",
        "bridge",
        f"|n| <= {ci_spec.n_max}",
        f"kappa in [0, {ci_spec.kappa_max:g}]",
        f"M in [0, {ci_spec.mach_max:g}]",
        f"strips read 0 of {ci_spec.n_max + 1}",
    ):
        assert words in text, words
    table.kbar(1.0, 1, 0.2, 0.2)
    assert f"strips read 2 of {ci_spec.n_max + 1}" in repr(table)
    text = repr(load_airfoil_table(airfoil_ci_path))
    assert "AirfoilKernelTable(version 1.0.0" in text and "omega/U |x| <= 8" in text


def test_open_table_chooses_the_kind_by_its_format_tag(ci_table_path, airfoil_ci_path, tmp_path):
    import h5py

    from houbolt_tables import AirfoilKernelTable, KernelTable
    from houbolt_tables.lookup.shipped import open_table

    assert type(open_table(ci_table_path)) is KernelTable
    assert type(open_table(airfoil_ci_path)) is AirfoilKernelTable
    foreign = tmp_path / "foreign.h5"
    with h5py.File(foreign, "w") as f:
        f.attrs["format"] = "somebody-elses-table"
    with pytest.raises(TableFormatError, match=str(foreign)):
        open_table(foreign)
    damaged = tmp_path / "damaged.h5"
    data = bytearray(airfoil_ci_path.read_bytes())
    data[72] ^= 0xFF  # the superblock: the tag cannot be read, the reader names the damage
    damaged.write_bytes(bytes(data))
    with pytest.raises(TableFormatError, match=str(damaged)):
        open_table(damaged)

"""Damaged, foreign and mismatched table files, for every table kind.

Each test that holds for any table file runs for both kinds (the ``table_kind`` fixture
of ``conftest.py``: the 3-D strip table, ``load_table``, and the 2-D airfoil table,
``load_airfoil_table``), each on a copy of the session's small table of that kind. The
rule is the same for both: a damaged file is refused with a TableFormatError that names
the file, or it gives bit-identical numbers (``table_helpers.refused_or_identical``). The
2-D table is read whole and every array checked at every load; the 3-D table's large
arrays are checked whole on a file's first load (a fresh copy: at every load,
``test_table_loading.py``) and HDF5 checks each chunk as it is read. Tests of 3-D-only
features (the bridge, the versions of the tabulated quantity) run for the 3-D table only.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import subprocess
import sys

import h5py
import numpy as np
import pytest
from table_helpers import (
    OPENERS,
    assert_refused,
    attribute_byte,
    flip_bytes,
    json_attribute_byte,
    metadata_positions,
    per_kind,
    refused_or_identical,
    rewrite_attrs,
    table_copy,
    write_manifest,
)

from houbolt_tables import TableFormatError, TableNotFoundError, load_table
from houbolt_tables.lookup import container
from houbolt_tables.lookup.airfoil import layout as airfoil_layout
from houbolt_tables.lookup.shipped import load_airfoil_table
from houbolt_tables.lookup.strip import layout as strip_layout

# Every dataset of each layout (the 3-D table's bridge included): changed or missing,
# each must be refused.
DATASETS = {
    "strip": (*strip_layout.CHECKED, *strip_layout.BRIDGE),
    "airfoil": airfoil_layout.CHECKED,
}
# Every attribute each reader needs (the 3-D table's bridge names its own tabulated
# quantity in one more).
ATTRIBUTES = {
    "strip": (*strip_layout.REQUIRED_ATTRS, "bridge_transform"),
    "airfoil": airfoil_layout.REQUIRED_ATTRS,
}
# A numeric attribute the lookup depends on, and another value for it.
EDITED = {"strip": ("kappa1", 0.75), "airfoil": ("q_min", 2e-9)}

# Both kinds are written in HDF5's 1.10 format: superblock version 3 (bytes 0-47,
# checksummed; byte 8 is its version), then, from byte 48, the root group's object
# header, version 2 (checksummed too).
HDF5_STRUCTURES = {"superblock": lambda p: 8, "root group object header": lambda p: 100}
METADATA = {
    # One bit of a value the lookup depends on, besides the checksummed arrays.
    "strip": {
        "interpolation order": lambda p: json_attribute_byte(p, "interpolation", r'"sigma": (\d)'),
        "interpolation scheme": lambda p: json_attribute_byte(p, "interpolation", r"(lagrange)"),
        "domain": lambda p: json_attribute_byte(p, "domain", r'"x": \[[^,]+, (\d)'),
        "data_sha256": lambda p: json_attribute_byte(p, "data_sha256", r'"t_real": "(\w)'),
        "format_version": lambda p: attribute_byte(p, "format_version"),
        "kappa0": lambda p: attribute_byte(p, "kappa0"),
        "kappa1": lambda p: attribute_byte(p, "kappa1"),
        **HDF5_STRUCTURES,
    },
    "airfoil": {
        "interpolation order": lambda p: json_attribute_byte(p, "interpolation", r'"s": (\d)'),
        "interpolation scheme": lambda p: json_attribute_byte(p, "interpolation", r"(lagrange)"),
        "domain": lambda p: json_attribute_byte(p, "domain", r'"q": \[[^,]+, (\d)'),
        "data_sha256": lambda p: json_attribute_byte(p, "data_sha256", r'"t_real": "(\w)'),
        "format_version": lambda p: attribute_byte(p, "format_version"),
        "q_min": lambda p: attribute_byte(p, "q_min"),
        **HDF5_STRUCTURES,
    },
}

each_opener = pytest.mark.parametrize("opener", OPENERS.values(), ids=list(OPENERS))


# --------------------------------------------------------------------------
# 1. No table: missing, not HDF5, foreign
# --------------------------------------------------------------------------


@each_opener
def test_missing_file(tmp_path, opener):
    path = tmp_path / "no-such-table.h5"
    with pytest.raises(TableNotFoundError) as info:
        opener(path)
    assert isinstance(info.value, FileNotFoundError)
    assert str(path) in str(info.value)


@each_opener
@pytest.mark.parametrize("content", ["random-bytes", "empty", "text"])
def test_not_hdf5(tmp_path, opener, content):
    path = tmp_path / "junk.h5"
    data = {
        "random-bytes": np.random.default_rng(5).integers(0, 256, 4096, dtype=np.uint8).tobytes(),
        "empty": b"",
        "text": b"this is not a table\n" * 50,
    }[content]
    path.write_bytes(data)
    assert_refused(path, opener)


@each_opener
def test_foreign_hdf5_file(tmp_path, opener):
    path = tmp_path / "foreign.h5"
    with h5py.File(path, "w") as f:
        f.create_dataset("data", data=np.random.default_rng(1).standard_normal((4, 5)))
        f.attrs["title"] = "somebody else's file"
    assert_refused(path, opener)


def test_damaged_and_foreign_files(airfoil_ci_path, ci_table_path, tmp_path):
    copy = tmp_path / "damaged.h5"
    shutil.copyfile(airfoil_ci_path, copy)
    with h5py.File(copy, "r+") as f:
        f["t_imag"][0, 3, 5] += 1e-3
    with pytest.raises(TableFormatError, match="checksum mismatch in dataset 't_imag'"):
        load_airfoil_table(copy)
    with pytest.raises(TableFormatError, match="houbolt-kbar2d-table"):
        load_airfoil_table(ci_table_path)  # a 3-D table is not a 2-D one
    with pytest.raises(TableFormatError, match="houbolt-kbar-table"):
        load_table(airfoil_ci_path)  # nor the other way round
    shutil.copyfile(airfoil_ci_path, copy)
    with h5py.File(copy, "r+") as f:
        f.attrs["format_version"] = np.bytes_(b"2.0.0")
    with pytest.raises(TableFormatError, match=r"format version 2\.0\.0"):
        load_airfoil_table(copy)
    with pytest.raises(TableNotFoundError):
        load_airfoil_table(tmp_path / "missing.h5")


# --------------------------------------------------------------------------
# 2. Damaged bytes
# --------------------------------------------------------------------------


@pytest.mark.parametrize("fraction", [0.5, 0.1, 0.9, 0.999])
def test_truncated(table_kind, tmp_path, fraction):
    path = table_copy(table_kind.path, tmp_path)
    size = path.stat().st_size
    with open(path, "r+b") as f:
        f.truncate(int(size * fraction))
    assert_refused(path, table_kind.open)


@pytest.mark.parametrize("fraction", np.round(np.linspace(0.2, 0.8, 13), 3))
def test_flipped_bytes_in_data_region(table_kind, tmp_path, fraction):
    path = table_copy(table_kind.path, tmp_path)
    flip_bytes(path, int(path.stat().st_size * fraction))
    refused_or_identical(path, table_kind)


@pytest.mark.parametrize(("table_kind", "where"), per_kind(METADATA), indirect=["table_kind"])
def test_flipped_bit_in_metadata(table_kind, tmp_path, where):
    """Metadata damage (one bit: an order digit 6 becomes 7, the largest |x| 8 becomes
    9, ...) must also be refused with a TableFormatError or be harmless: any other
    exception, other numbers or another domain is a failure."""
    path = table_copy(table_kind.path, tmp_path)
    flip_bytes(path, METADATA[table_kind.name][where](path), count=1, mask=0x01)
    refused_or_identical(path, table_kind)


def test_flipped_metadata_bytes_never_hang_or_mislead(table_kind, tmp_path, repo_env):
    """Single flipped bytes spread over all the file's metadata (headers, attribute
    storage, B-trees): each load must end, refused with TableFormatError or giving
    the same numbers, and the whole sweep within the timeout (a child process: a
    hang inside libhdf5 cannot be interrupted otherwise)."""
    path = table_copy(table_kind.path, tmp_path)
    positions = metadata_positions(path, 150)
    code = (
        "import sys, json, shutil\n"
        "import numpy as np\n"
        "import houbolt_tables\n"
        "from houbolt_tables import TableFormatError, TableNotFoundError\n"
        "src, work = sys.argv[1], sys.argv[2]\n"
        "load, lookup = getattr(houbolt_tables, sys.argv[4]), sys.argv[5]\n"
        "pts = tuple(np.asarray(p) for p in json.loads(sys.argv[6]))\n"
        "def values(table):\n"
        "    return getattr(table, lookup)(*pts)\n"
        "good = load(src)\n"
        "ref = values(good)\n"
        "data = open(src, 'rb').read()\n"
        "bad = []\n"
        "for pos in json.loads(sys.argv[3]):\n"
        "    d = bytearray(data); d[pos] ^= 0xFF; open(work, 'wb').write(bytes(d))\n"
        "    try:\n"
        "        t = load(work)\n"
        "        if not (np.array_equal(values(t), ref) and t.domain == good.domain):\n"
        "            bad.append(pos)\n"
        "    except (TableFormatError, TableNotFoundError):\n"
        "        pass\n"
        "    except Exception as exc:\n"
        "        bad.append((pos, type(exc).__name__))\n"
        "print(json.dumps(bad))\n"
    )
    try:
        result = subprocess.run(
            [
                sys.executable,
                "-c",
                code,
                str(path),
                str(tmp_path / "work.h5"),
                json.dumps(positions),
                table_kind.open.__name__,
                table_kind.lookup_name,
                json.dumps(table_kind.few_points),
            ],
            capture_output=True,
            text=True,
            env=repo_env,
            timeout=240,
        )
    except subprocess.TimeoutExpired:
        pytest.fail(f"{path}: loading damaged copies still running after 240 s (a hang)")
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout) == [], "flips that misled or raised another error"


# --------------------------------------------------------------------------
# 3. Versions and attributes
# --------------------------------------------------------------------------


def test_wrong_format_major_version(table_kind, tmp_path):
    path = table_copy(table_kind.path, tmp_path)
    with h5py.File(path, "r+") as f:
        f.attrs["format_version"] = "2.0.0"
    message = str(assert_refused(path, table_kind.open))
    assert "2.0.0" in message
    assert table_kind.layout.FORMAT_VERSION in message


def test_attribute_edited_without_checksum_refused(table_kind, tmp_path):
    path = table_copy(table_kind.path, tmp_path)
    name, value = EDITED[table_kind.name]
    with h5py.File(path, "r+") as f:
        f.attrs[name] = value
    assert "attributes" in str(assert_refused(path, table_kind.open))


def test_newer_minor_version_is_read(table_kind, tmp_path):
    major = table_kind.layout.FORMAT_VERSION.split(".")[0]
    path = table_copy(table_kind.path, tmp_path)
    rewrite_attrs(path, format_version=f"{major}.7.3")
    assert np.array_equal(
        table_kind.lookup(table_kind.open(path)), table_kind.lookup(table_kind.table)
    )


def test_newer_minor_version_with_a_new_dataset_is_read(table_kind, tmp_path):
    """A later 1.x may add a checksummed dataset this reader does not know: it reads."""
    major = table_kind.layout.FORMAT_VERSION.split(".")[0]
    path = table_copy(table_kind.path, tmp_path)
    extra = np.arange(5.0)
    with h5py.File(path, "r+") as f:
        f.create_dataset("future_axis", data=extra)
        digests = json.loads(container.read_attrs(f)["data_sha256"])
    digests["future_axis"] = container.array_digest(extra)
    rewrite_attrs(path, format_version=f"{major}.9.0", data_sha256=json.dumps(digests))
    assert np.array_equal(
        table_kind.lookup(table_kind.open(path)), table_kind.lookup(table_kind.table)
    )


def test_bridge_checksums_without_its_attribute_refused(ci_table_path, tmp_path):
    """Checksums of the bridge in a file that (re-signed) says it has none contradict.
    (The 3-D table only: the bridge serves |X| < x_min off the load strip.)"""
    path = table_copy(ci_table_path, tmp_path)
    with h5py.File(path, "r+") as f:
        del f.attrs["bridge_transform"]
        f.attrs[container.ATTRS_DIGEST] = np.bytes_(
            container.attrs_digest(container.read_attrs(f)).encode()
        )
    assert "incomplete" in str(assert_refused(path))


def test_other_tabulated_quantity_refused(table_kind, tmp_path):
    """``transform`` names the quantity the arrays hold; a reader that decodes another
    one gives wrong numbers, so a file of another transform must be refused."""
    path = table_copy(table_kind.path, tmp_path)
    rewrite_attrs(path, transform="phase-steady-v0")
    message = str(assert_refused(path, table_kind.open))
    assert "phase-steady-v0" in message


def test_recorded_transform_version_is_the_one_decoded(ci_table_path, ci_table, tmp_path):
    """Tables of the first version (hand-over at 0.7 n) still read, decoded with their
    own hand-over: relabelling a current file as v1 moves its numbers exactly where
    the two hand-overs differ (downstream, n != 0) and nowhere else. (The 3-D table
    only: the 2-D table has one transform.)"""
    assert ci_table.attrs["transform"] == "phase-steady-wake-handover-v2"
    path = table_copy(ci_table_path, tmp_path)
    rewrite_attrs(path, transform="phase-steady-wake-handover-v1")
    relabelled = load_table(path)
    x = np.array([-3.0, -0.5, 0.5, 1.0, 3.0])
    for n in (0, 1, 2):
        same = np.isclose(relabelled.kbar(x, n, 0.6, 0.4), ci_table.kbar(x, n, 0.6, 0.4),
                          rtol=1e-12, atol=0)  # fmt: skip
        expected = (x < 0) | (n == 0)
        assert np.array_equal(same, expected), n


def test_unknown_interpolation_scheme_refused(table_kind, tmp_path):
    path = table_copy(table_kind.path, tmp_path)
    with h5py.File(path, "r") as f:
        scheme = json.loads(container.read_attrs(f)["interpolation"])
    rewrite_attrs(path, interpolation=json.dumps({**scheme, "scheme": "cubic-spline"}))
    assert "cubic-spline" in str(assert_refused(path, table_kind.open))


@pytest.mark.parametrize(("table_kind", "attribute"), per_kind(ATTRIBUTES), indirect=["table_kind"])
def test_attribute_missing(table_kind, tmp_path, attribute):
    """An incomplete file (an attribute the reader needs deleted) is a TableFormatError
    at load, not a KeyError or a bare ValueError at load or at the first lookup."""
    path = table_copy(table_kind.path, tmp_path)
    with h5py.File(path, "r+") as f:
        del f.attrs[attribute]
    assert_refused(path, table_kind.open)


# --------------------------------------------------------------------------
# 4. Datasets, and the manifest
# --------------------------------------------------------------------------


@pytest.mark.parametrize(("table_kind", "name"), per_kind(DATASETS), indirect=["table_kind"])
def test_dataset_changed_in_place(table_kind, tmp_path, name):
    path = table_copy(table_kind.path, tmp_path)
    with h5py.File(path, "r+") as f:
        dset = f[name]
        index = (0,) * (dset.ndim - 1) + (1,)
        dset[index] = dset[index] + 1
    message = str(assert_refused(path, table_kind.open))
    assert f"'{name}'" in message
    assert "checksum" in message


@pytest.mark.parametrize(("table_kind", "name"), per_kind(DATASETS), indirect=["table_kind"])
def test_dataset_missing(table_kind, tmp_path, name):
    path = table_copy(table_kind.path, tmp_path)
    with h5py.File(path, "r+") as f:
        del f[name]
    assert_refused(path, table_kind.open)


def test_manifest(table_kind, tmp_path):
    path = table_copy(table_kind.path, tmp_path / "shipped", name=table_kind.path.name)
    sha = hashlib.sha256(path.read_bytes()).hexdigest()
    size = path.stat().st_size
    expected = table_kind.lookup(table_kind.table)

    write_manifest(path, sha, size)  # matching entry: loads
    assert np.array_equal(table_kind.lookup(table_kind.open(path)), expected)

    wrong_sha = ("0" if sha[0] != "0" else "1") + sha[1:]
    write_manifest(path, wrong_sha, size)
    assert_refused(path, table_kind.open)
    assert_refused(path, table_kind.open, verify=True)
    assert np.array_equal(table_kind.lookup(table_kind.open(path, verify=False)), expected)

    write_manifest(path, sha, size + 1)
    assert_refused(path, table_kind.open)

"""The wheel carries the shipped tables, and an installed wheel finds its default table."""

from __future__ import annotations

import json
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from houbolt_tables.table import DEFAULT_TABLE, MANIFEST
from houbolt_tables.table2d import DEFAULT_TABLE_2D

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--quiet", "-w", str(out), str(ROOT)],
        check=True,
    )
    (path,) = out.glob("houbolt_tables-*.whl")
    return path


def test_wheel_holds_the_tables_and_both_packages(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    assert f"houbolt_tables/_tables/{DEFAULT_TABLE}" in names
    assert f"houbolt_tables/_tables/{MANIFEST}" in names
    assert "houbolt_tables/table.py" in names
    assert "tablegen/kernel.py" in names
    manifest = json.loads(zipfile.ZipFile(wheel).read(f"houbolt_tables/_tables/{MANIFEST}"))
    for table in (DEFAULT_TABLE, DEFAULT_TABLE_2D):
        info = zipfile.ZipFile(wheel).getinfo(f"houbolt_tables/_tables/{table}")
        assert info.file_size == manifest["files"][table]["size"]
    assert set(manifest["files"]) == {DEFAULT_TABLE, DEFAULT_TABLE_2D}


def test_installed_wheel_finds_its_default_table(wheel, tmp_path):
    """Unpacked into a bare folder (what an install does), far from the checkout."""
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    code = (
        "import houbolt_tables, json\n"
        "from houbolt_tables.table import default_table_path\n"
        "t = houbolt_tables.load_table()\n"
        "t2 = str(t.table2d.source)\n"
        "print(json.dumps([str(default_table_path()), houbolt_tables.__file__, t.version, t2]))\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env={"PYTHONPATH": str(site), "PATH": "/usr/bin:/bin"},
        check=True,
    )
    table_path, module, version, table2d = json.loads(result.stdout)
    assert table_path.startswith(str(site)) and module.startswith(str(site))
    assert table2d.startswith(str(site))
    assert version == "1.2.0"

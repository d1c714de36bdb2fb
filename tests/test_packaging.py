"""The wheel and sdist carry exactly the shipped tables, never build leftovers, and an
installed wheel finds its default table from anywhere."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import tarfile
import venv
import zipfile
from pathlib import Path

import pytest

from houbolt_tables.lookup.integrity import MANIFEST
from houbolt_tables.lookup.shipped import DEFAULT_TABLE, DEFAULT_TABLE_2D

ROOT = Path(__file__).resolve().parent.parent
#: What a wheel build reads: the packages, the tables, the docs and the build configuration.
SOURCES = ("pyproject.toml", "hatch_build.py", "README.md", "houbolt_tables", "tablegen", "tables",
           "docs")  # fmt: skip
MAX_WHEEL_BYTES = 70_000_000


@pytest.fixture(scope="module")
def after_rebuild(tmp_path_factory) -> Path:
    """A copy of the project as ``make tables`` and an interrupted build leave it: with a
    rebuilt table in ``tables/.build/`` and a chunk cache ``tables/*.parts/``."""
    root = tmp_path_factory.mktemp("project")
    for name in SOURCES:
        source = ROOT / name
        if source.is_dir():
            shutil.copytree(source, root / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy(source, root / name)
    leftovers = root / "tables" / ".build"
    leftovers.mkdir(exist_ok=True)
    shutil.copy(root / "tables" / DEFAULT_TABLE, leftovers / DEFAULT_TABLE)
    parts = root / "tables" / "big.h5.parts"
    parts.mkdir(exist_ok=True)
    (parts / "chunk-n0000-k0002.npy").write_bytes(b"\0" * 1000)
    (root / "tables" / "big.h5.tmp").write_bytes(b"\0" * 1000)
    return root


def build(project: Path, target: str, out: Path) -> Path:
    subprocess.run(
        [sys.executable, "-m", "hatchling", "build", "-t", target, "-d", str(out)],
        cwd=project,
        check=True,
        capture_output=True,
    )
    (path,) = out.iterdir()
    return path


@pytest.fixture(scope="module")
def wheel(after_rebuild, tmp_path_factory) -> Path:
    return build(after_rebuild, "wheel", tmp_path_factory.mktemp("wheel"))


def shipped_names() -> set[str]:
    return set(json.loads((ROOT / "tables" / MANIFEST).read_text())["files"])


def test_wheel_holds_exactly_the_manifests_tables(wheel):
    archive = zipfile.ZipFile(wheel)
    tables = {Path(n).name for n in archive.namelist() if n.startswith("houbolt_tables/_tables/")}
    assert tables == shipped_names() | {MANIFEST, "README.md"}
    assert shipped_names() == {DEFAULT_TABLE, DEFAULT_TABLE_2D}
    names = archive.namelist()
    assert not [n for n in names if ".build" in n or ".parts" in n or n.endswith(".tmp")]
    assert "houbolt_tables/lookup/strip/table.py" in names and "tablegen/strip/kernel.py" in names
    # The pages error messages cite, and their figures.
    docs = ROOT / "docs"
    pages = {p.name for p in [*docs.glob("*.md"), *docs.glob("*.png")]}
    assert {n.split("/")[-1] for n in names if n.startswith("houbolt_tables/_docs/")} == pages
    assert "theory.md" in pages
    manifest = json.loads(archive.read(f"houbolt_tables/_tables/{MANIFEST}"))
    for table, entry in manifest["files"].items():
        assert archive.getinfo(f"houbolt_tables/_tables/{table}").file_size == entry["size"]
    assert wheel.stat().st_size <= MAX_WHEEL_BYTES


def test_sdist_has_no_build_leftovers(after_rebuild, tmp_path):
    sdist = build(after_rebuild, "sdist", tmp_path)
    with tarfile.open(sdist) as archive:
        names = archive.getnames()
    tables = {Path(n).name for n in names if "/tables/" in n}
    assert tables == shipped_names() | {MANIFEST, "README.md"}
    assert any(n.endswith("/hatch_build.py") for n in names)


def test_installed_wheel_loads_its_table_from_another_folder(wheel, tmp_path):
    """A fresh virtual environment, the wheel installed with its dependencies, and
    ``load_table()`` called from a folder far from the checkout."""
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    python = env_dir / "bin" / "python"
    subprocess.run(
        [python, "-m", "pip", "install", "--quiet", "--disable-pip-version-check", wheel],
        check=True,
        capture_output=True,
        timeout=600,
    )
    code = (
        "import json, houbolt_tables\n"
        "t = houbolt_tables.load_table()\n"
        "x = t.kbar(0.5, 1, 0.3, 0.5)\n"
        "print(json.dumps([str(t.source), str(t.airfoil.source), houbolt_tables.__file__,"
        " t.version, float(x.real), float(x.imag)]))\n"
    )
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    result = subprocess.run(
        [python, "-c", code],
        capture_output=True,
        text=True,
        cwd=elsewhere,
        env={"PATH": "/usr/bin:/bin", "HOUBOLT_TABLES_CACHE": str(tmp_path / "cache")},
    )
    assert result.returncode == 0, result.stderr
    table, table2d, module, version, real, imag = json.loads(result.stdout)
    site = str(env_dir)
    assert table.startswith(site) and table2d.startswith(site) and module.startswith(site)
    assert Path(table).name == DEFAULT_TABLE and version == "1.3.0"
    # numba's compiled lookup went to the user's cache folder, nothing into site-packages
    # (which may not be writable, and whose uninstall removes only what pip installed).
    assert list((tmp_path / "cache" / "numba").rglob("*.nbi"))
    assert not list(Path(module).parent.rglob("*.nbi"))
    from houbolt_tables import load_table

    assert complex(real, imag) == load_table().kbar(0.5, 1, 0.3, 0.5)
    # The docs the messages cite are installed with it.
    page = subprocess.run([env_dir / "bin" / "houbolt-tables", "docs", "nastran"],
                          capture_output=True, text=True, cwd=elsewhere)  # fmt: skip
    assert page.returncode == 0, page.stderr
    assert Path(page.stdout.strip()).is_file() and page.stdout.startswith(site)


def test_import_loads_no_compiler(repo_env):
    """``import houbolt_tables`` stays light (issue 25: at most 0.5 s): numba, and with
    it LLVM, load on the first call that compiles, not at import; nor does the generator."""
    heavy = "('numba', 'tablegen', 'mpmath', 'joblib')"
    code = f"import sys, houbolt_tables; print(sorted(m for m in {heavy} if m in sys.modules))"
    done = subprocess.run([sys.executable, "-c", code], env=repo_env, capture_output=True,
                          text=True, check=True)  # fmt: skip
    assert done.stdout.strip() == "[]"


def test_a_checkout_keeps_numbas_cache_beside_its_sources(monkeypatch, tmp_path):
    from houbolt_tables import _compiled_cache, _data

    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    assert _compiled_cache.folder() is None  # this checkout: numba's own __pycache__
    monkeypatch.setattr(_data, "PACKAGE", tmp_path / "site-packages" / "pkg")
    monkeypatch.setenv("HOUBOLT_TABLES_CACHE", str(tmp_path / "cache"))
    assert _compiled_cache.folder() == tmp_path / "cache" / "numba"
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "mine"))
    assert _compiled_cache.folder() is None  # the user's choice stands

"""Rebuilds compared with the shipped tables value by value, and ``make tables``' check
(``tablegen.shipped``): identical bytes, agreement to the stored precision, or a
failure that says which dataset, where, by how much and what to do."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import re
import shutil
from pathlib import Path

import mpmath
import numpy as np
import pytest

from houbolt_tables.lookup.strip import layout
from tablegen import nodes
from tablegen.airfoil.spec import AirfoilTableSpec
from tablegen.compare import compare_tables
from tablegen.shipped import BUILD, build_shipped
from tablegen.strip.spec import TableSpec


def sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def rewritten(src: Path, dst: Path, change) -> Path:
    """``src`` read, changed by ``change(contents) -> contents`` and written as the
    generator writes (every checksum valid)."""
    layout.write(dst, change(layout.read(src)))
    return dst


def nudge_values(contents, amount=None):
    """T at one node moved by one float32 ulp (``amount`` None) or by ``amount``."""
    values = contents.values.copy()
    index = (1, 2, 3, 2, 30)
    real = np.float32(values[index].real)
    moved = np.nextafter(real, np.float32(np.inf)) if amount is None else real + amount
    values[index] = np.complex64(moved + 1j * values[index].imag)
    return dataclasses.replace(contents, values=values)


def test_identical_copy(ci_table_path, tmp_path):
    copy = shutil.copy(ci_table_path, tmp_path / "copy.h5")
    result = compare_tables(ci_table_path, copy)
    assert result.identical and result.agrees
    assert result.verdict == "identical bytes"


def test_one_float32_ulp_and_float64_ulps_pass(ci_table_path, tmp_path):
    def change(c):
        wake = c.wake.copy()
        wake[1, 5] = np.nextafter(np.nextafter(wake[1, 5], np.inf), np.inf)  # 2 float64 ulp
        return dataclasses.replace(nudge_values(c), wake=wake)

    rebuilt = rewritten(ci_table_path, tmp_path / "rebuilt.h5", change)
    result = compare_tables(ci_table_path, rebuilt)
    assert not result.identical and result.agrees, result.problems
    assert result.float32_ulps == 1.0
    assert result.differing == 2
    assert result.verdict.startswith("values agree to 1 float32 ulp")
    assert "bytes differ by platform rounding" in result.verdict


def test_a_value_off_by_1e6_fails_naming_dataset_place_and_size(ci_table_path, tmp_path):
    rebuilt = rewritten(ci_table_path, tmp_path / "rebuilt.h5", lambda c: nudge_values(c, 1e-6))
    result = compare_tables(ci_table_path, rebuilt)
    assert not result.agrees
    (problem,) = result.problems
    assert "dataset 't_real' differs beyond its stored precision (1 float32 ulp)" in problem
    assert "at 1 of" in problem
    # Where: the dimension scales of the worst value, side +1, n = 2 and so on.
    spec = TableSpec.ci()
    assert f"side=1, n=2, tau={spec.tau[3]:.6g}, sigma={spec.sigma[2]:.6g}" in problem
    assert f"u={spec.u[30]:.6g}" in problem
    difference = float(re.search(r"difference ([-+.e\d]+),", problem).group(1))
    assert 0.9e-6 < difference < 1.1e-6


def test_axes_must_be_bit_identical(ci_table_path, tmp_path):
    def change(c):
        u = c.u.copy()
        u[4] = np.nextafter(u[4], np.inf)
        return dataclasses.replace(c, u=u)

    result = compare_tables(ci_table_path, rewritten(ci_table_path, tmp_path / "r.h5", change))
    assert not result.agrees
    assert "dataset 'u' must be reproduced exactly and differs at 1 values" in result.verdict


def test_measured_error_may_move_one_unit_of_its_last_digit(ci_table_path, tmp_path):
    stored = json.loads(layout.read(ci_table_path, data=False).attrs["interpolation_error"])

    def with_error(maximum):
        def change(c):
            attrs = {**c.attrs, "interpolation_error": json.dumps({**stored, "max": maximum})}
            return dataclasses.replace(c, attrs=attrs)

        return change

    unit = 10.0 ** (np.floor(np.log10(stored["max"])) - 2)
    near = rewritten(ci_table_path, tmp_path / "near.h5", with_error(stored["max"] + unit))
    assert compare_tables(ci_table_path, near).agrees
    far = rewritten(ci_table_path, tmp_path / "far.h5", with_error(stored["max"] + 3 * unit))
    assert "attribute 'interpolation_error'" in compare_tables(ci_table_path, far).verdict


def test_package_version_is_reported_not_refused(ci_table_path, tmp_path):
    def change(c):
        return dataclasses.replace(c, attrs={**c.attrs, "package_version": "9.9.9"})

    result = compare_tables(ci_table_path, rewritten(ci_table_path, tmp_path / "r.h5", change))
    assert result.agrees
    assert "(shipped) and 9.9.9 (rebuilt)" in result.verdict


# --------------------------------------------------------------------------
# make tables' check: the shipped files are the reference and are never overwritten
# --------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class Prepared:
    """A stand-in spec whose build copies a prepared file (the check, not the build,
    is under test here)."""

    filename: str
    source: Path


def copy_build(spec: Prepared, path: Path) -> Path:
    return Path(shutil.copy(spec.source, path))


@pytest.fixture
def shipped(ci_table_path, tmp_path) -> Path:
    """A tables folder holding the ci table and its manifest entry."""
    folder = tmp_path / "tables"
    folder.mkdir()
    target = Path(shutil.copy(ci_table_path, folder / ci_table_path.name))
    manifest = {"files": {target.name: {"sha256": sha(target), "size": target.stat().st_size}}}
    (folder / "MANIFEST.json").write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    return folder


def state(folder: Path) -> dict[str, str]:
    return {p.name: sha(p) for p in folder.iterdir() if p.is_file()}


def test_identical_rebuild(shipped, ci_table_path):
    before = state(shipped)
    status, summary = build_shipped(
        shipped, [Prepared(ci_table_path.name, ci_table_path)], copy_build
    )
    assert status == 0
    assert summary.startswith(f"tables: rebuilt {ci_table_path.name} in ")
    assert summary.endswith(": identical bytes to the shipped files")
    assert state(shipped) == before
    assert not (shipped / BUILD).exists()


def test_rebuild_within_one_ulp_keeps_the_shipped_file(shipped, ci_table_path, tmp_path):
    before = state(shipped)
    rebuilt = rewritten(ci_table_path, tmp_path / "rebuilt.h5", nudge_values)
    status, summary = build_shipped(shipped, [Prepared(ci_table_path.name, rebuilt)], copy_build)
    assert status == 0, summary
    assert "values agree to 1 float32 ulp" in summary
    assert summary.endswith("the shipped files are kept")
    assert state(shipped) == before


def test_rebuild_beyond_rounding_fails_and_is_kept(shipped, ci_table_path, tmp_path):
    before = state(shipped)
    rebuilt = rewritten(ci_table_path, tmp_path / "rebuilt.h5", lambda c: nudge_values(c, 1e-6))
    status, summary = build_shipped(shipped, [Prepared(ci_table_path.name, rebuilt)], copy_build)
    assert status == 1
    assert f"FAILED for {ci_table_path.name}" in summary
    assert state(shipped) == before
    kept = shipped / BUILD / ci_table_path.name
    assert sha(kept) == sha(rebuilt)


def test_missing_shipped_file_is_restored_only_if_identical(shipped, ci_table_path, tmp_path):
    (shipped / ci_table_path.name).unlink()
    status, _ = build_shipped(shipped, [Prepared(ci_table_path.name, ci_table_path)], copy_build)
    assert status == 0
    assert sha(shipped / ci_table_path.name) == sha(ci_table_path)

    (shipped / ci_table_path.name).unlink()
    rebuilt = rewritten(ci_table_path, tmp_path / "rebuilt.h5", nudge_values)
    status, summary = build_shipped(shipped, [Prepared(ci_table_path.name, rebuilt)], copy_build)
    assert status == 1
    assert f"FAILED for {ci_table_path.name}" in summary
    assert not (shipped / ci_table_path.name).exists()


def test_damaged_shipped_file_says_restore_it(shipped, ci_table_path, caplog):
    target = shipped / ci_table_path.name
    data = bytearray(target.read_bytes())
    data[len(data) // 2] ^= 0xFF
    target.write_bytes(bytes(data))
    status, _ = build_shipped(shipped, [Prepared(ci_table_path.name, ci_table_path)], copy_build)
    assert status == 1
    assert f"restore it (git checkout {target})" in caplog.text


def test_new_table_is_added_to_the_manifest(shipped, airfoil_ci_path):
    status, summary = build_shipped(
        shipped, [Prepared(airfoil_ci_path.name, airfoil_ci_path)], copy_build
    )
    assert status == 0, summary
    entry = json.loads((shipped / "MANIFEST.json").read_text())["files"][airfoil_ci_path.name]
    assert entry == {"sha256": sha(airfoil_ci_path), "size": airfoil_ci_path.stat().st_size}


# --------------------------------------------------------------------------
# Axis nodes: correctly rounded, so the same on every machine
# --------------------------------------------------------------------------


def closest_float(exact: mpmath.mpf) -> float:
    """The float64 nearest to ``exact`` (mpmath's conversion rounds to nearest)."""
    return float(exact)


@pytest.mark.parametrize("spec", [TableSpec.default(), TableSpec.ci()], ids=["default", "ci"])
def test_physical_node_values_are_correctly_rounded(spec):
    """Independently, at 60 digits: exp of each u node, tanh of each sigma node, and the
    root of asinh(kappa/kappa0) + kappa/kappa1 = tau at each tau node."""
    with mpmath.workdps(60):
        x_abs = [closest_float(mpmath.exp(mpmath.mpf(u))) for u in spec.u]
        mach = [closest_float(mpmath.tanh(mpmath.mpf(s))) for s in spec.sigma]
        k0, k1 = mpmath.mpf(spec.kappa0), mpmath.mpf(spec.kappa1)
        kappa = []
        for tau in spec.tau:
            t = mpmath.mpf(abs(tau))
            root = mpmath.findroot(lambda k, t=t: mpmath.asinh(k / k0) + k / k1 - t, k1 * t)
            kappa.append(closest_float(mpmath.sign(tau) * root))
    assert np.array_equal(spec.x_abs, x_abs)
    assert np.array_equal(spec.mach, mach)
    assert np.array_equal(spec.kappa, kappa)


def test_uniform_nodes_use_ieee_arithmetic_only():
    lo, hi = float(nodes.log(0.05)), float(nodes.log(64.0))
    step = (hi - lo) / 61
    expected = [lo + step * i for i in range(-2, 64)]  # Python floats: IEEE, one rounding each
    assert np.array_equal(nodes.uniform(lo, hi, 62, 2), expected)
    assert lo == float(mpmath.log(mpmath.mpf(0.05)))


def test_shipped_axes_are_the_specs(ci_table_path):
    """The shipped tables' coordinate axes are the specs' to the bit; their physical
    node values (written before they were computed correctly rounded) within 2 ulp."""
    root = Path(__file__).resolve().parent.parent / "tables"
    for spec, path, exact, rounded in (
        (TableSpec.default(), root / TableSpec.default().filename,
         ("u", "tau", "sigma", "tau_wake", "x_bridge"), ("x_abs", "kappa", "mach")),
        (AirfoilTableSpec.default(), root / AirfoilTableSpec.default().filename,
         ("s", "u"), ("mach", "q_abs")),
    ):  # fmt: skip
        import h5py

        with h5py.File(path, "r") as f:
            for name in exact:
                assert np.array_equal(f[name][()], getattr(spec, name)), name
            for name in rounded:
                stored, computed = f[name][()], getattr(spec, name)
                ulps = np.abs(stored - computed) / np.spacing(np.abs(computed) + 1e-300)
                assert ulps.max() <= 2, name


@pytest.mark.parametrize(("relative", "agrees"), [(1e-12, True), (1e-9, False)])
def test_2d_table_float64_values_within_the_generators_precision(
    airfoil_ci_path, tmp_path, relative, agrees
):
    """The 2-D table's float64 T2 carries its quadrature's noise (a few 1e-12 of its
    scale): agreement to 1e-11 of the scale passes, a 1e-9 difference fails."""
    from houbolt_tables.lookup.airfoil import layout as airfoil_layout

    contents = airfoil_layout.read(airfoil_ci_path)
    values = contents.values.copy()
    values[1, 10, 20] += relative * np.max(np.abs(values.real))
    rebuilt = tmp_path / "rebuilt.h5"
    airfoil_layout.write(rebuilt, dataclasses.replace(contents, values=values))
    result = compare_tables(airfoil_ci_path, rebuilt)
    assert result.agrees is agrees, result.verdict
    if agrees:
        assert result.verdict.startswith("values agree to float64 within 1e-12 of their scale")
    else:
        assert "dataset 't_real' differs beyond its stored precision" in result.verdict

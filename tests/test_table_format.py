"""The table file format (3-D strip table): writing and reading back, version and domain.

The table under test is the session's ``TableSpec.ci()`` build (``conftest.py``), which
is only ever read here. Damaged files, of both table kinds: ``test_table_damage.py``;
reading without this package: ``test_table_reading.py``; the 2-D table:
``test_table2d.py``.
"""

from __future__ import annotations

import json

import h5py
import numpy as np

from houbolt_tables import KernelTable
from houbolt_tables.lookup.strip import layout

# --------------------------------------------------------------------------
# Round trip, version, domain
# --------------------------------------------------------------------------


def synthetic_contents(seed: int = 3) -> layout.TableContents:
    """Contents unrelated to the generator: random values on small uniform axes."""
    rng = np.random.default_rng(seed)
    shape = (2, 3, 5, 4, 6)
    values = (rng.standard_normal(shape) + 1j * rng.standard_normal(shape)).astype(np.complex64)
    attrs = {
        "table_version": "9.8.7",
        "spec": '{"synthetic": true}',
        "package_version": "0.0.test",
        "interpolation": json.dumps({"scheme": "lagrange-uniform", "order": 4}),
        "interpolation_error": json.dumps({"max": 0.5}),
        "domain": json.dumps({"x": [0.5, 2.0], "n": [0, 2], "kappa": [0.0, 1.0], "mach": [0, 0.5]}),
        "kappa0": 0.02,
        "kappa1": 0.75,
    }
    return layout.TableContents(
        n=np.arange(3, dtype=np.int32),
        u=np.linspace(-1.0, 2.0, 6),
        tau=np.linspace(0.0, 3.0, 5),
        sigma=np.linspace(0.0, 0.8, 4),
        x_abs=np.exp(np.linspace(-1.0, 2.0, 6)),
        kappa=np.linspace(0.0, 1.2, 5),
        mach=np.tanh(np.linspace(0.0, 0.8, 4)),
        values=values,
        tau_wake=np.linspace(0.0, 3.0, 9),
        wake=rng.standard_normal((3, 9)),
        attrs=attrs,
    )


def test_write_read_round_trip_is_exact(tmp_path):
    original = synthetic_contents()
    path = tmp_path / "synthetic.h5"
    layout.write(path, original)
    back = layout.read(path)
    for name in ("n", "u", "tau", "sigma", "x_abs", "kappa", "mach", "values", "tau_wake", "wake"):
        a, b = getattr(original, name), getattr(back, name)
        assert b.dtype == a.dtype, name
        assert b.shape == a.shape, name
        assert np.array_equal(a, b), name
    for key, value in original.attrs.items():
        assert back.attrs[key] == value, key
    assert back.attrs["format"] == layout.FORMAT_NAME
    assert back.attrs["format_version"] == layout.FORMAT_VERSION
    assert set(json.loads(back.attrs["data_sha256"])) == set(layout.CHECKED)
    with h5py.File(path, "r") as f:
        assert np.array_equal(f["side"][()], [-1, 1])


def test_rewriting_a_read_table_changes_nothing(ci_table_path, tmp_path):
    first = layout.read(ci_table_path)
    layout.write(tmp_path / "again.h5", first)
    second = layout.read(tmp_path / "again.h5")
    for name in ("n", "u", "tau", "sigma", "values", "tau_wake", "wake"):
        assert np.array_equal(getattr(first, name), getattr(second, name)), name
    assert first.attrs == second.attrs


def test_version_and_domain(ci_table, ci_spec):
    assert isinstance(ci_table, KernelTable)
    assert ci_table.version == ci_spec.version
    dom = ci_table.tabulated
    assert set(dom) == {"x", "n", "kappa", "mach", "x_bridge"}
    expected = {
        "x": (ci_spec.x_min, ci_spec.x_max),
        "x_bridge": (0.0, ci_spec.x_min),
        "n": (0.0, ci_spec.n_max),
        "kappa": (0.0, ci_spec.kappa_max),
        "mach": (0.0, ci_spec.mach_max),
    }
    for axis, (lo, hi) in expected.items():
        got_lo, got_hi = dom[axis]
        assert abs(got_lo - lo) <= 1e-12 * abs(lo) + 1e-300, axis  # 0 must be exactly 0
        assert abs(got_hi - hi) <= 1e-12 * abs(hi), axis

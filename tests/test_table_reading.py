"""The 3-D strip table read without this package (plain h5py, xarray), and the runtime
without the generator.

The table under test is the session's ``TableSpec.ci()`` build (``conftest.py``), which
is only ever read here.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

from houbolt_tables.lookup.strip import layout

REPO = Path(__file__).resolve().parent.parent


# --------------------------------------------------------------------------
# 1. Readable without this package
# --------------------------------------------------------------------------


def test_plain_h5py_layout(ci_table_path, ci_spec):
    axes = ("side", "n", "tau", "sigma", "u")
    with h5py.File(ci_table_path, "r") as f:
        for name in axes:
            assert h5py.h5ds.is_scale(f[name].id), name
        for name in ("t_real", "t_imag"):
            dset = f[name]
            assert dset.ndim == 5
            assert dset.dtype == np.float32
            assert dset.shape == ci_spec.shape
            for i, axis in enumerate(axes):
                assert [s.name for s in dset.dims[i].values()] == [f"/{axis}"], (name, i)
        assert np.array_equal(f["side"][()], [-1, 1])
        assert np.array_equal(f["n"][()], np.arange(ci_spec.n_max + 1))
        assert np.array_equal(f["u"][()], ci_spec.u)
        assert np.array_equal(f["tau"][()], ci_spec.tau)
        assert np.array_equal(f["sigma"][()], ci_spec.sigma)
        # The physical node values, each on its axis, covering the domain.
        for aux, axis, lo, hi in [
            ("x_abs", "u", ci_spec.x_min, ci_spec.x_max),
            ("kappa", "tau", 0.0, ci_spec.kappa_max),
            ("mach", "sigma", 0.0, ci_spec.mach_max),
        ]:
            assert [s.name for s in f[aux].dims[0].values()] == [f"/{axis}"], aux
            values = f[aux][()]
            assert values.shape == f[axis].shape
            assert np.all(np.diff(values) > 0), aux
            assert values[0] <= lo * (1 + 1e-12) and values[-1] >= hi * (1 - 1e-12), aux
        np.testing.assert_allclose(f["x_abs"][()], np.exp(ci_spec.u), rtol=1e-15)
        np.testing.assert_allclose(f["kappa"][()], ci_spec.kappa, rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(f["mach"][()], ci_spec.mach, rtol=1e-13, atol=1e-15)
        assert np.all(np.isfinite(f["t_real"][()])) and np.all(np.isfinite(f["t_imag"][()]))
        # The bridge: strips 1..n_max on uniform X nodes through X = 0.
        for name in ("bridge_real", "bridge_imag"):
            dset = f[name]
            assert dset.shape == ci_spec.bridge_shape
            for i, axis in enumerate(("n_bridge", "tau", "sigma", "x_bridge")):
                assert [s.name for s in dset.dims[i].values()] == [f"/{axis}"], (name, i)
            assert np.all(np.isfinite(dset[()]))
        assert np.array_equal(f["n_bridge"][()], np.arange(1, ci_spec.n_max + 1))
        x_bridge = f["x_bridge"][()]
        np.testing.assert_allclose(np.diff(x_bridge), ci_spec.x_min / ci_spec.bridge_nodes)
        assert x_bridge[0] < -ci_spec.x_min and x_bridge[-1] > ci_spec.x_min


def test_xarray_h5netcdf(ci_table_path, ci_spec):
    xr = pytest.importorskip("xarray")
    pytest.importorskip("h5netcdf")
    with xr.open_dataset(ci_table_path, engine="h5netcdf") as ds:
        for name in ("t_real", "t_imag"):
            assert ds[name].dims == ("side", "n", "tau", "sigma", "u")
            assert ds[name].shape == ci_spec.shape
        assert np.array_equal(ds["side"].values, [-1, 1])
        assert np.array_equal(ds["n"].values, np.arange(ci_spec.n_max + 1))
        assert np.array_equal(ds["u"].values, ci_spec.u)
        assert np.array_equal(ds["tau"].values, ci_spec.tau)
        assert np.array_equal(ds["sigma"].values, ci_spec.sigma)
        assert ds["kappa"].dims == ("tau",)
        assert ds["mach"].dims == ("sigma",)
        assert ds["x_abs"].dims == ("u",)
        assert ds["wake"].dims == ("n", "tau_wake")
        assert ds["bridge_real"].dims == ("n_bridge", "tau", "sigma", "x_bridge")
        # Label-based selection works on the named coordinates.
        cell = ds["t_real"].sel(side=1, n=2).isel(tau=3, sigma=4, u=5)
        with h5py.File(ci_table_path, "r") as f:
            assert float(cell) == f["t_real"][1, 2, 3, 4, 5]
        assert ds.attrs["format"] == layout.FORMAT_NAME


# --------------------------------------------------------------------------
# 2. The runtime stands alone
# --------------------------------------------------------------------------


def test_runtime_imports_neither_tablegen_nor_quadrature(ci_table_path, repo_env):
    """Lookups need no generator and no quadrature (scipy.integrate, mpmath); scipy's
    linear algebra and special functions are the runtime's (and numba loads scipy)."""
    code = (
        "import sys\n"
        "import houbolt_tables\n"
        "table = houbolt_tables.load_table(sys.argv[1])\n"
        "value = table.kbar([-1.5, 2.0], [0, -2], 0.3, 0.4)\n"
        "assert value.shape == (2,) and all(v == v for v in value)\n"
        "bad = sorted(m for m in sys.modules"
        " if m.startswith(('tablegen', 'scipy.integrate', 'mpmath')))\n"
        "assert not bad, bad\n"
        "print('ok')\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code, str(ci_table_path)],
        capture_output=True,
        text=True,
        env=repo_env,
        cwd=REPO,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "ok"

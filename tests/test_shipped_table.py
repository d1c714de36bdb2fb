"""The shipped default table: found without a path, intact, and as accurate as stated.

Accuracy is the issue's: 1e-5 relative with an absolute floor of 1e-7, i.e.
``|F_table - F| <= 1e-5 |F| + 1e-7``, against the direct kernel at random
points off the nodes (drawn here, independently of the points the generator
checked), over the whole default domain including negative n.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from houbolt_tables import load_table
from houbolt_tables.lookup.integrity import MANIFEST, file_sha256
from houbolt_tables.lookup.shipped import DEFAULT_TABLE, shipped_path
from tablegen import TableSpec
from tablegen.kernel import kbar, kbar_row


@pytest.fixture(scope="module")
def table():
    return load_table()


def test_found_and_matches_manifest(table):
    path = shipped_path(DEFAULT_TABLE)
    assert path.name == DEFAULT_TABLE
    entry = json.loads((path.parent / MANIFEST).read_text())["files"][DEFAULT_TABLE]
    assert file_sha256(path) == entry["sha256"]
    assert path.stat().st_size == entry["size"] <= 64 * 2**20
    assert table.version == "1.3.0"


def test_stored_check_has_dense_rows(table):
    """Table 1.3.0 states its error along dense rows too (tablegen.strip.generate), and a
    new measurement finds what it states."""
    from tablegen.strip.generate import dense_rows, measure_dense_rows

    stated = table.stated_error["dense_rows"]
    assert stated["rows"] == len(dense_rows(TableSpec.default())) == 468
    assert stated["max"] <= 1e-5
    again = measure_dense_rows(table, TableSpec.default())
    assert again["max"] == pytest.approx(stated["max"], rel=1e-2)
    assert again["points"] == stated["points"]


def test_domain_is_the_default_spec(table):
    spec = TableSpec.default()
    assert table.tabulated == {
        "x": (spec.x_min, spec.x_max),
        "n": (0.0, float(spec.n_max)),
        "kappa": (0.0, spec.kappa_max),
        "mach": (0.0, spec.mach_max),
        "x_bridge": (0.0, spec.x_min),
    }
    assert TableSpec.from_json(table.attrs["spec"]) == spec


def test_accuracy_at_random_points(table):
    rng = np.random.default_rng(20261213)
    count = 2400
    x = np.exp(rng.uniform(np.log(0.05), np.log(64.0), count)) * rng.choice([-1.0, 1.0], count)
    n = rng.integers(-64, 65, count)
    # Half uniform in kappa, half crowding kappa -> 0 where the log terms live.
    kappa = np.concatenate([rng.uniform(0, 2, count // 2), 2 * rng.uniform(0, 1, count // 2) ** 3])
    mach = rng.uniform(0, 0.9, count)
    exact = kbar(x, n, kappa, mach)
    error = np.abs(table.kbar(x, n, kappa, mach) - exact)
    ratio = error / (1e-5 * np.abs(exact) + 1e-7)
    worst = int(np.argmax(ratio))
    assert ratio.max() <= 1.0, (
        f"worst at x={x[worst]}, n={n[worst]}, kappa={kappa[worst]}, M={mach[worst]}: "
        f"error {error[worst]:.3g}, |F| {abs(exact[worst]):.3g}"
    )
    stated = json.loads(table.attrs["interpolation_error"])["max"]
    assert stated <= 1e-5


def test_bridge_accuracy_at_random_points(table):
    """Off the load strip, |X| < 0.05 and X = 0 (swept and tapered layouts)."""
    rng = np.random.default_rng(77)
    count = 1200
    x = np.concatenate([rng.uniform(-0.05, 0.05, count - 2), [-0.05, 0.05]])
    n = rng.choice([-1, 1], count) * rng.integers(1, 65, count)
    kappa = np.concatenate([rng.uniform(0, 2, count // 2), 2 * rng.uniform(0, 1, count // 2) ** 3])
    mach = rng.uniform(0, 0.9, count)
    exact = kbar(x, n, kappa, mach)
    ratio = np.abs(table.kbar(x, n, kappa, mach) - exact) / (1e-5 * np.abs(exact) + 1e-7)
    assert ratio.max() <= 1.0
    at_zero = table.kbar(0.0, [1, 5, 64], 1.3, 0.85)
    limit = kbar(1e-10, [1, 5, 64], 1.3, 0.85)
    assert np.all(np.abs(at_zero - limit) <= 1e-5 * np.abs(limit) + 1e-7)


def test_downstream_wake_tail_at_high_kappa(table):
    """The hard point of table 1.1.0 (transform v1): n = 2-3 downstream, X 4-21,
    kappa 1.5-2, low M, where the wake term's tail oscillates faster than the log|X|
    nodes resolve (2.8e-5 there). Dense rows, 1e-5 relative with a 1e-7 floor."""
    x = np.linspace(2.0, 30.0, 400)
    for n in (1, 2, 3, 4):
        for kappa in (1.5, 1.8, 2.0):
            for mach in (0.0, 0.3):
                exact = kbar_row(x, n, kappa, mach)
                error = np.abs(table.kbar(x, n, kappa, mach) - exact)
                assert np.all(error <= 1e-5 * np.abs(exact) + 1e-7), (n, kappa, mach)


def test_edges_of_the_domain(table):
    x = np.array([-64.0, -0.05, 0.05, 64.0])
    for n, kappa, mach in [(0, 0.0, 0.0), (64, 2.0, 0.9), (1, 2.0, 0.0), (0, 0.0, 0.9)]:
        exact = kbar(x, n, kappa, mach)
        assert np.all(np.abs(table.kbar(x, n, kappa, mach) - exact) <= 1e-5 * np.abs(exact) + 1e-7)


def test_shared_kappa_mach_path_matches_general_path(table):
    """One (kappa, M) for all points takes a faster path; it must give the same numbers."""
    rng = np.random.default_rng(4)
    x = np.exp(rng.uniform(np.log(0.05), np.log(64.0), 500)) * rng.choice([-1.0, 1.0], 500)
    n = rng.integers(0, 65, 500)
    shared = table.kbar(x, n, 0.83, 0.61)
    # A second (kappa, M) pair forces the per-point path for the same 500 points.
    general = table.kbar(np.r_[x, 1.0], np.r_[n, 0], np.r_[np.full(500, 0.83), 0.1], 0.61)[:500]
    np.testing.assert_allclose(shared, general, rtol=1e-12, atol=1e-15)

"""The compiled lookup (``houbolt_tables.lookup.compiled``) against the numpy reference path
(``houbolt_tables.lookup.interp`` and ``transform``), and the choice between the paths."""

from __future__ import annotations

import numpy as np
import pytest

from houbolt_tables import load_table
from houbolt_tables.lookup.strip.table import EXACT_BELOW


def random_points(spec, count: int, seed: int, *, bridge: bool = False):
    rng = np.random.default_rng(seed)
    if bridge:
        x = rng.uniform(-spec.x_min, spec.x_min, count)
        n = rng.integers(1, spec.n_max + 1, count)
    else:
        x = np.exp(rng.uniform(np.log(spec.x_min), np.log(spec.x_max), count))
        x *= rng.choice([-1.0, 1.0], count)
        n = rng.integers(0, spec.n_max + 1, count)
    # Above EXACT_BELOW: below it lookups take the exact kernel (tests/test_reach.py).
    kappa = EXACT_BELOW + (spec.kappa_max - EXACT_BELOW) * rng.uniform(0, 1, count) ** 2
    mach = rng.uniform(0, spec.mach_max, count)
    return x, n.astype(np.int64), kappa, mach


def numpy_reference(table, x, n, kappa, mach):
    """The numpy path of the table, point by point (no shared plane)."""
    values, bridge = table._strips(int(n.max()) + 1), table._bridge_values()
    near = (np.abs(x) < table.domain["x"][0]) & (n > 0)
    return table._lookup(x, n, kappa, mach, near, values, bridge, None)


@pytest.fixture(scope="module")
def shipped():
    return load_table()


@pytest.mark.parametrize("bridge", [False, True], ids=["log-x axis", "bridge"])
@pytest.mark.parametrize("which", ["ci", "shipped"])
def test_compiled_equals_numpy_reference(which, bridge, ci_table, ci_spec, shipped):
    from tablegen import TableSpec

    table, spec = (ci_table, ci_spec) if which == "ci" else (shipped, TableSpec.default())
    points = random_points(spec, 3000, seed=7, bridge=bridge)
    compiled = table.kbar(*points)
    reference = numpy_reference(table, *points)
    error = np.abs(compiled - reference) / np.abs(reference)
    assert error.max() < 1e-12, error.max()


def test_one_point_and_many_agree(ci_table, ci_spec):
    """Sorted in table order above a few thousand points, one at a time below: the same
    arithmetic per point, so the same bits."""
    points = random_points(ci_spec, 6000, seed=11)
    together = ci_table.kbar(*points)
    alone = np.array([ci_table.kbar(*(p[i] for p in points)) for i in range(0, 6000, 97)])
    assert np.array_equal(together[::97], alone)


def test_scattered_points_with_exact_ones_agree_with_each_alone(ci_table, ci_spec):
    """Above a few thousand scattered points the table's are sorted into table order and
    those the exact kernel answers (below EXACT_BELOW, or beyond the table) are put last:
    each point still gets its own value, bit for bit."""
    x, n, kappa, mach = random_points(ci_spec, 6000, seed=13)
    kappa[::7] = EXACT_BELOW / 3
    n[3::11] = ci_spec.n_max + 2
    together = ci_table.kbar(x, n, kappa, mach)
    picked = np.r_[0:6000:89, 3:6000:99, 0:6000:91]
    alone = np.array([ci_table.kbar(x[i], n[i], kappa[i], mach[i]) for i in picked])
    assert np.array_equal(together[picked], alone)


def test_shared_frequency_plane_path_agrees(ci_table, ci_spec):
    """Many points at one (kappa, M) take the plane path (the table interpolated to that
    (kappa, M) first), few the general one: the same kernel to round-off."""
    x, n, _, _ = random_points(ci_spec, 5000, seed=3)
    many = ci_table.kbar(x, n, 0.45, 0.35)
    few = np.concatenate([ci_table.kbar(x[i : i + 1000], n[i : i + 1000], 0.45, 0.35)
                          for i in range(0, 5000, 1000)])  # fmt: skip
    assert np.max(np.abs(many - few) / np.abs(few)) < 1e-12


@pytest.mark.parametrize(
    ("arg", "value", "words"),
    [
        ("x", np.nan, "x must be finite"),
        ("kappa", np.inf, "kappa must be finite"),
        ("kappa", -0.1, "kappa must be >= 0"),
        ("mach", 1.0, "mach must satisfy 0 <= mach < 1"),
        ("mach", 0.96, "mach outside the table's domain"),
        ("n", 2000, "|n| outside the table's domain"),
    ],
)
def test_compiled_gate_refuses_with_the_checks_message(shipped, arg, value, words):
    args = {"x": np.array([0.5, 1.0]), "n": 1, "kappa": 0.3, "mach": 0.5}
    args[arg] = value
    with pytest.raises(ValueError, match=words.replace("|", r"\|")):
        shipped.kbar(**args)


def test_x_zero_on_the_load_strip_is_refused(shipped):
    with pytest.raises(ValueError, match="x must be nonzero"):
        shipped.kbar(np.array([0.5, 0.0]), np.array([1, 0]), 0.3, 0.5)
    assert np.isfinite(shipped.kbar(0.0, 1, 0.3, 0.5))


def test_tables_of_other_stencils_take_the_numpy_path(tmp_path):
    """The compiled loop's stencils are of six points; a table of four-point stencils is
    looked up by the numpy path, within the error it measured against the direct kernel
    and stored (a wrong order would miss it by orders of magnitude)."""
    import json

    from tablegen import TableSpec, generate
    from tablegen.kernel import kbar

    spec = TableSpec(
        name="order4", x_min=0.2, x_max=4.0, x_nodes=24, n_max=1, kappa_max=0.5,
        kappa_nodes=8, mach_max=0.4, mach_nodes=6, order=4, kappa_block=4, check_points=200,
    )  # fmt: skip
    table = load_table(generate(spec, tmp_path / spec.filename, 2, "loky", progress=False))
    assert not table._six_point
    points = random_points(spec, 60, seed=5)
    got, want = table.kbar(*points), kbar(*points)
    stored = json.loads(table.attrs["interpolation_error"])
    worst = max(stored["max"], stored.get("bridge_max", 0.0))
    assert np.max(np.abs(got - want) / (np.abs(want) + 0.01)) <= 1.5 * worst

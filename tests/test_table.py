"""The runtime reader: file format, lookup accuracy, argument checks, damaged files.

The truth for every number is the direct kernel ``tablegen.kernel.kbar``
(quadrature, ~1e-12); the table under test is the session's ``TableSpec.ci()``
build (``conftest.py``), which is only ever read here: tests that damage a
file damage a copy.
"""

from __future__ import annotations

import hashlib
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

from houbolt_tables import KernelTable, TableFormatError, TableNotFoundError, load_table
from houbolt_tables.lookup import container
from houbolt_tables.lookup.strip import layout
from tablegen import kernel

REPO = Path(__file__).resolve().parent.parent

# One float32 rounding: |fl(v) - v| <= 2^-24 |v| for each of Re T and Im T.
F32_UNIT = 2.0**-24


# --------------------------------------------------------------------------
# Helpers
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


def numbers_in(message: str) -> list[float]:
    return [float(s) for s in re.findall(r"[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?", message)]


def shows_number(message: str, value: float) -> bool:
    return any(np.isclose(v, value, rtol=1e-5, atol=1e-12) for v in numbers_in(message))


def names_word(message: str, word: str) -> bool:
    return re.search(rf"(?<![\w|]){re.escape(word)}(?!\w)", message) is not None


# --------------------------------------------------------------------------
# 1. Round trip, version, domain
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
    dom = ci_table.domain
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


# --------------------------------------------------------------------------
# 2. Lookup accuracy
# --------------------------------------------------------------------------


def test_lookup_at_nodes_is_exact_to_float32_storage(ci_table, ci_spec):
    """At a node the interpolation returns the stored ``T`` (Lagrange weights 0 and 1),
    so the only error left is its float32 rounding, ``|dT| <= 2^-24 |T|`` (each of Re T
    and Im T rounded once). Decoding multiplies ``T`` by ``scale / rotate`` with
    ``|rotate| = 1``, and ``T scale`` is the tabulated part of the kernel: ``F`` upstream,
    ``F - w C_n exp(-i kappa X)`` (0 <= w <= 1) downstream, of size at most ``|F|`` and
    ``|F| + |C_n|``. So the kernel error is at most 2^-24 times that; the test allows
    twice that, plus 1e-12 relative for the float64 arithmetic of lookup and truth."""
    x_abs, kappa, mach = domain_nodes(ci_spec)
    x = np.concatenate([-x_abs, x_abs])
    grid = np.meshgrid(x, ci_spec.n, kappa, mach, indexing="ij")
    x, n, kappa, mach = (g.ravel() for g in grid)
    exact = kernel.kbar(x, n, kappa, mach)
    looked_up = ci_table.kbar(x, n, kappa, mach)
    tabulated = np.abs(exact) + np.where(x > 0, np.abs(kernel.wake_constant(n, kappa)), 0.0)
    bound = 2 * F32_UNIT * tabulated + 1e-12 * np.abs(exact)
    err = np.abs(looked_up - exact)
    worst = np.argmax(err / bound)
    assert np.all(err <= bound), (
        f"node error {err[worst]:.3g} > bound {bound[worst]:.3g} at x={x[worst]}, "
        f"n={n[worst]}, kappa={kappa[worst]}, mach={mach[worst]}"
    )
    # Not an empty check: the float32 rounding is visible.
    assert np.max(err / np.abs(exact)) > 1e-9


def test_stored_interpolation_error_is_small(ci_table, ci_spec):
    error = json.loads(ci_table.attrs["interpolation_error"])
    assert error["points"] == ci_spec.check_points
    assert 0.0 < error["max"] < 1e-3


def test_lookup_error_off_nodes_within_stored_max(ci_table, ci_spec):
    """The stored ``max`` of ``|F_table - F| / (|F| + 0.01)`` must describe the table:
    2000 random points of its domain (drawn independently of the generator's
    check points, uniform in log|X|, n, kappa and M) stay within 1.5 times it."""
    stored = json.loads(ci_table.attrs["interpolation_error"])
    assert stored["metric"] == "|F_table - F| / (|F| + 0.01)"
    rng = np.random.default_rng(2024)
    count = 2000
    x = np.exp(rng.uniform(np.log(ci_spec.x_min), np.log(ci_spec.x_max), count))
    x *= rng.choice([-1.0, 1.0], count)
    n = rng.integers(-ci_spec.n_max, ci_spec.n_max + 1, count)
    kappa = rng.uniform(0.0, ci_spec.kappa_max, count)
    mach = rng.uniform(0.0, ci_spec.mach_max, count)
    exact = kernel.kbar(x, n, kappa, mach)
    metric = np.abs(ci_table.kbar(x, n, kappa, mach) - exact) / (np.abs(exact) + 0.01)
    worst = int(np.argmax(metric))
    assert metric[worst] < 1.5 * stored["max"], (
        f"error {metric[worst]:.3g} at x={x[worst]:.6g}, n={n[worst]}, "
        f"kappa={kappa[worst]:.6g}, mach={mach[worst]:.6g} exceeds 1.5 x the stored "
        f"max {stored['max']:.3g} (measured at {stored['points']} points)"
    )


def bridge_points(spec, count: int, seed: int) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    return (
        rng.uniform(-spec.x_min, spec.x_min, count),
        rng.choice([-1, 1], count) * rng.integers(1, spec.n_max + 1, count),
        rng.uniform(0.0, spec.kappa_max, count),
        rng.uniform(0.0, spec.mach_max, count),
    )


def test_bridge_error_within_stored_max(ci_table, ci_spec):
    """Off the load strip, |X| < x_min (swept and tapered layouts) is looked up in the
    bridge; its stored error describes 1000 independent random points there."""
    stored = json.loads(ci_table.attrs["interpolation_error"])["bridge_max"]
    points = bridge_points(ci_spec, 1000, 7)
    exact = kernel.kbar(*points)
    metric = np.abs(ci_table.kbar(*points) - exact) / (np.abs(exact) + 0.01)
    assert 0 < metric.max() < 1.5 * stored
    assert stored < 1e-3


def test_bridge_is_continuous_through_x_zero(ci_table, ci_spec):
    """At X = 0 (allowed for n != 0) the lookup is the kernel's limit from both sides,
    and where the bridge hands over to the log|X| axis the two agree."""
    for n in range(1, ci_spec.n_max + 1):
        limit = 0.5 * (kernel.kbar(-1e-9, n, 0.6, 0.5) + kernel.kbar(1e-9, n, 0.6, 0.5))
        at_zero = ci_table.kbar(0.0, n, 0.6, 0.5)
        assert abs(at_zero - limit) < 1e-4 * (abs(limit) + 0.01), n
        edge = ci_spec.x_min * np.array([-1.0, 1.0])
        below = ci_table.kbar(edge * (1 - 1e-9), n, 0.6, 0.5)
        at = ci_table.kbar(edge, n, 0.6, 0.5)
        assert np.all(np.abs(below - at) < 2e-4 * (np.abs(at) + 0.01)), n


def test_bridge_shared_frequency_path_equals_general_path(ci_table, ci_spec):
    """A matrix looks up many (X, n) at one (kappa, M): that path interpolates the
    table to (kappa, M) first; it must give the general path's numbers."""
    x, n, _, _ = bridge_points(ci_spec, 200, 3)
    x = np.concatenate([x, [0.0, 0.5, -2.0]])
    n = np.concatenate([n, [1, 0, 2]])
    shared = ci_table.kbar(x, n, 0.45, 0.35)
    one_by_one = np.array([ci_table.kbar(a, b, 0.45, 0.35) for a, b in zip(x, n, strict=True)])
    np.testing.assert_allclose(shared, one_by_one, rtol=1e-12, atol=1e-15)


def test_table_without_bridge_refuses_small_x(tmp_path):
    """A table built without a bridge (bridge_nodes = 0, as format 1.0 files are)
    reads, and says |X| < x_min is outside it for every n."""
    from tablegen.strip.generate import generate
    from tablegen.strip.spec import TableSpec

    spec = TableSpec(
        name="nobridge", x_min=0.2, x_max=2.0, x_nodes=8, n_max=1, kappa_max=0.5,
        kappa_nodes=6, mach_max=0.3, mach_nodes=6, check_points=20, bridge_nodes=0,
    )  # fmt: skip
    table = load_table(generate(spec, tmp_path / spec.filename, n_jobs=1, progress=False))
    assert "x_bridge" not in table.domain
    with h5py.File(tmp_path / spec.filename) as f:
        assert "bridge_real" not in f and "bridge_transform" not in f.attrs
    with pytest.raises(ValueError, match=r"\|x\| outside"):
        table.kbar(0.1, 1, 0.2, 0.1)
    with pytest.raises(ValueError, match="nonzero"):
        table.kbar(0.0, 0, 0.2, 0.1)


# --------------------------------------------------------------------------
# 3. Broadcasting, shapes, evenness in n
# --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("x", "n", "kappa", "mach"),
    [
        (1.5, 2, 0.4, 0.3),
        ([-0.5, 0.5, 3.0], 1, 0.2, 0.1),
        (np.array([[-2.0], [0.3]]), np.array([0, 1, 3]), 0.7, np.array([[0.0], [0.5]])),
        (np.linspace(0.2, 6.0, 5)[:, None, None], [[1], [-2]], [0.0, 0.9], 0.45),
        (-1.0, np.array([1.0, -3.0]), np.float32(0.5), 0.2),
    ],
)
def test_broadcasting_matches_direct_kernel(ci_table, x, n, kappa, mach):
    exact = kernel.kbar(x, n, kappa, mach)
    got = ci_table.kbar(x, n, kappa, mach)
    assert isinstance(got, np.ndarray)
    assert (
        got.shape == exact.shape == np.broadcast_shapes(*(np.shape(a) for a in (x, n, kappa, mach)))
    )
    assert got.dtype == np.complex128
    assert np.all(np.abs(got - exact) <= 2e-3 * (np.abs(exact) + 0.01))


def test_empty_input_gives_empty_result(ci_table):
    got = ci_table.kbar(np.empty((0, 3)), 1, 0.5, 0.2)
    assert got.shape == (0, 3)


def test_negative_n_is_even(ci_table, ci_spec):
    x = np.concatenate([-np.geomspace(0.11, 7.9, 9), np.geomspace(0.11, 7.9, 9)])
    for n in range(1, ci_spec.n_max + 1):
        plus = ci_table.kbar(x, n, 0.37, 0.41)
        minus = ci_table.kbar(x, -n, 0.37, 0.41)
        assert np.array_equal(plus, minus), n
        np.testing.assert_allclose(minus, kernel.kbar(x, -n, 0.37, 0.41), rtol=2e-3, atol=1e-5)
    mixed = ci_table.kbar(2.0, np.array([-3, -1, 0, 1, 3]), 0.5, 0.2)
    assert np.array_equal(mixed[:2], mixed[[4, 3]])


# --------------------------------------------------------------------------
# 4. Outside the domain, bad input
# --------------------------------------------------------------------------

# n = 0: small |x| is outside the domain on the load strip (the bridge serves n != 0 only).
GOOD = {"x": 1.3, "n": 0, "kappa": 0.4, "mach": 0.3}


def spec_bounds(spec) -> dict[str, tuple[float, float]]:
    return {
        "x": (spec.x_min, spec.x_max),
        "n": (0, spec.n_max),
        "kappa": (0.0, spec.kappa_max),
        "mach": (0.0, spec.mach_max),
    }


def test_domain_bounds_are_inside(ci_table, ci_spec):
    """The bounds themselves are lookups like any other (no round-off rejection)."""
    bounds = spec_bounds(ci_spec)
    x_lo, x_hi = bounds["x"]
    corners = np.meshgrid(
        [-x_hi, -x_lo, x_lo, x_hi],
        [-ci_spec.n_max, 0, ci_spec.n_max],
        bounds["kappa"],
        bounds["mach"],
        indexing="ij",
    )
    x, n, kappa, mach = (c.ravel() for c in corners)
    exact = kernel.kbar(x, n, kappa, mach)
    assert np.all(np.abs(ci_table.kbar(x, n, kappa, mach) - exact) <= 1e-3 * (np.abs(exact) + 0.01))


@pytest.mark.parametrize(
    ("arg", "value", "axis", "shows"),
    [
        ("x", 0.05, "|x|", ("lo", "hi")),
        ("x", -0.09, "|x|", ("lo", "hi")),
        ("x", 8.5, "|x|", ("lo", "hi")),
        ("x", [-1.0, -9.0], "|x|", ("lo", "hi")),
        ("n", 4, "|n|", ("lo", "hi")),
        ("n", [1, -4], "|n|", ("lo", "hi")),
        ("kappa", 1.2, "kappa", ("lo", "hi")),
        ("kappa", -0.1, "kappa", ("lo",)),  # below the domain is below kappa = 0 too
        ("mach", 0.65, "mach", ("lo", "hi")),
        ("mach", -0.1, "mach", ("lo",)),  # likewise below M = 0
    ],
)
def test_outside_domain_names_axis_and_bounds(ci_table, ci_spec, arg, value, axis, shows):
    lo, hi = spec_bounds(ci_spec)[arg]
    with pytest.raises(ValueError) as info:
        ci_table.kbar(**{**GOOD, arg: value})
    message = str(info.value)
    assert axis in message
    for which in shows:
        bound = lo if which == "lo" else hi
        assert shows_number(message, bound), f"{message!r} does not show the bound {bound}"


@pytest.mark.parametrize(
    ("arg", "value"),
    [
        ("x", np.nan),
        ("x", [1.0, np.inf]),
        ("x", 0.0),
        ("x", [0.5, 0.0]),
        ("x", 1.0 + 0.5j),
        ("n", np.nan),
        ("n", 1.5),
        ("n", [1, 2.25]),
        ("kappa", np.nan),
        ("mach", np.nan),
        ("mach", 1.0),
        ("mach", 1.2),
    ],
)
def test_bad_input_names_the_argument(ci_table, arg, value):
    with pytest.raises(ValueError) as info:
        ci_table.kbar(**{**GOOD, arg: value})
    message = str(info.value)
    assert names_word(message, arg), message
    for other in GOOD.keys() - {arg}:
        assert not names_word(message, other), f"{message!r} names {other} too"


# --------------------------------------------------------------------------
# 5. Damaged, foreign and mismatched files
# --------------------------------------------------------------------------


def assert_refused(path: Path, **kwargs) -> TableFormatError:
    with pytest.raises(TableFormatError) as info:
        load_table(path, **kwargs)
    assert isinstance(info.value, ValueError)
    assert str(path) in str(info.value), "the message must name the file"
    return info.value


def test_missing_file(tmp_path):
    path = tmp_path / "no-such-table.h5"
    with pytest.raises(TableNotFoundError) as info:
        load_table(path)
    assert isinstance(info.value, FileNotFoundError)
    assert str(path) in str(info.value)


@pytest.mark.parametrize("kind", ["random-bytes", "empty", "text"])
def test_not_hdf5(tmp_path, kind):
    path = tmp_path / "junk.h5"
    data = {
        "random-bytes": np.random.default_rng(5).integers(0, 256, 4096, dtype=np.uint8).tobytes(),
        "empty": b"",
        "text": b"this is not a table\n" * 50,
    }[kind]
    path.write_bytes(data)
    assert_refused(path)


@pytest.mark.parametrize("fraction", [0.5, 0.1, 0.9, 0.999])
def test_truncated(ci_table_path, tmp_path, fraction):
    path = table_copy(ci_table_path, tmp_path)
    size = path.stat().st_size
    with open(path, "r+b") as f:
        f.truncate(int(size * fraction))
    assert_refused(path)


def flip_bytes(path: Path, position: int, count: int = 4, mask: int = 0xA5) -> None:
    """XOR ``count`` bytes from ``position`` with ``mask`` (0x01: one bit each)."""
    with open(path, "r+b") as f:
        f.seek(position)
        chunk = bytearray(f.read(count))
        f.seek(position)
        f.write(bytes(b ^ mask for b in chunk))


def refused_or_identical(path: Path, reference: KernelTable, points) -> str:
    """Load a damaged copy: it must be refused, or give bit-identical results."""
    try:
        table = load_table(path)
        got = table.kbar(*points)
    except TableFormatError as exc:
        assert str(path) in str(exc)
        return "refused"
    expected = reference.kbar(*points)
    if not np.array_equal(got, expected):
        worst = np.max(np.abs(got - expected) / (np.abs(expected) + 0.01))
        pytest.fail(f"{path}: loaded although damaged, and gave other numbers (up to {worst:.2g})")
    assert table.domain == reference.domain, "a damaged file loaded with another domain"
    assert table.attrs == reference.attrs, "a damaged file loaded with other attributes"
    return "identical"


@pytest.mark.parametrize("fraction", np.round(np.linspace(0.2, 0.8, 13), 3))
def test_flipped_bytes_in_data_region(ci_table_path, ci_table, ci_spec, tmp_path, fraction):
    path = table_copy(ci_table_path, tmp_path)
    flip_bytes(path, int(path.stat().st_size * fraction))
    refused_or_identical(path, ci_table, probe_points(ci_spec))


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


METADATA = {
    # One bit of a value the lookup depends on, besides the checksummed arrays.
    "interpolation order": lambda p: json_attribute_byte(p, "interpolation", r'"sigma": (\d)'),
    "interpolation scheme": lambda p: json_attribute_byte(p, "interpolation", r"(lagrange)"),
    "domain": lambda p: json_attribute_byte(p, "domain", r'"x": \[[^,]+, (\d)'),
    "data_sha256": lambda p: json_attribute_byte(p, "data_sha256", r'"t_real": "(\w)'),
    "format_version": lambda p: attribute_byte(p, "format_version"),
    "kappa0": lambda p: attribute_byte(p, "kappa0"),
    "kappa1": lambda p: attribute_byte(p, "kappa1"),
    # HDF5 structures: superblock version 0 (bytes 0-95), then the root group's
    # object header, version 1, which has no checksum.
    "superblock": lambda p: 8,
    "root group object header": lambda p: 100,
}


@pytest.mark.parametrize("where", list(METADATA))
def test_flipped_bit_in_metadata(ci_table_path, ci_table, ci_spec, tmp_path, where):
    """Metadata damage (one bit: an order digit 6 becomes 7, the largest |x| 8 becomes
    9, ...) must also be refused with a TableFormatError or be harmless: any other
    exception, other numbers or another domain is a failure."""
    path = table_copy(ci_table_path, tmp_path)
    flip_bytes(path, METADATA[where](path), count=1, mask=0x01)
    refused_or_identical(path, ci_table, probe_points(ci_spec))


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


def test_flipped_metadata_bytes_never_hang_or_mislead(ci_table_path, tmp_path, repo_env):
    """Single flipped bytes spread over all the file's metadata (headers, attribute
    storage, B-trees): each load must end, refused with TableFormatError or giving
    the same numbers, and the whole sweep within the timeout (a child process: a
    hang inside libhdf5 cannot be interrupted otherwise)."""
    path = table_copy(ci_table_path, tmp_path)
    positions = metadata_positions(path, 150)
    code = (
        "import sys, json, shutil\n"
        "import numpy as np\n"
        "from houbolt_tables import TableFormatError, TableNotFoundError, load_table\n"
        "src, work = sys.argv[1], sys.argv[2]\n"
        "good = load_table(src)\n"
        "pts = (np.array([-2.0, -0.3, 0.5, 3.0]), np.array([0, 1, 2, 3]), 0.4, 0.3)\n"
        "ref = good.kbar(*pts)\n"
        "data = open(src, 'rb').read()\n"
        "bad = []\n"
        "for pos in json.loads(sys.argv[3]):\n"
        "    d = bytearray(data); d[pos] ^= 0xFF; open(work, 'wb').write(bytes(d))\n"
        "    try:\n"
        "        t = load_table(work)\n"
        "        if not (np.array_equal(t.kbar(*pts), ref) and t.domain == good.domain):\n"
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


def test_foreign_hdf5_file(tmp_path):
    path = tmp_path / "foreign.h5"
    with h5py.File(path, "w") as f:
        f.create_dataset("data", data=np.random.default_rng(1).standard_normal((4, 5)))
        f.attrs["title"] = "somebody else's file"
    assert_refused(path)


def test_wrong_format_major_version(ci_table_path, tmp_path):
    path = table_copy(ci_table_path, tmp_path)
    with h5py.File(path, "r+") as f:
        f.attrs["format_version"] = "2.0.0"
    message = str(assert_refused(path))
    assert "2.0.0" in message
    assert layout.FORMAT_VERSION in message


def rewrite_attrs(path: Path, **changes) -> None:
    """Change attributes as a genuine writer would: with a valid attribute checksum."""
    with h5py.File(path, "r+") as f:
        container.write_attrs(f, changes)
        digest = container.attrs_digest(container.read_attrs(f))
        container.write_attrs(f, {container.ATTRS_DIGEST: digest})


def test_attribute_edited_without_checksum_refused(ci_table_path, tmp_path):
    path = table_copy(ci_table_path, tmp_path)
    with h5py.File(path, "r+") as f:
        f.attrs["kappa1"] = 0.75
    assert "attributes" in str(assert_refused(path))


def test_newer_minor_version_is_read(ci_table_path, ci_table, ci_spec, tmp_path):
    major = layout.FORMAT_VERSION.split(".")[0]
    path = table_copy(ci_table_path, tmp_path)
    rewrite_attrs(path, format_version=f"{major}.7.3")
    points = probe_points(ci_spec)
    assert np.array_equal(load_table(path).kbar(*points), ci_table.kbar(*points))


def test_newer_minor_version_with_a_new_dataset_is_read(ci_table_path, ci_table, ci_spec, tmp_path):
    """A later 1.x may add a checksummed dataset this reader does not know: it reads."""
    major = layout.FORMAT_VERSION.split(".")[0]
    path = table_copy(ci_table_path, tmp_path)
    extra = np.arange(5.0)
    with h5py.File(path, "r+") as f:
        f.create_dataset("future_axis", data=extra)
        digests = json.loads(container.read_attrs(f)["data_sha256"])
    digests["future_axis"] = container.array_digest(extra)
    rewrite_attrs(path, format_version=f"{major}.9.0", data_sha256=json.dumps(digests))
    points = probe_points(ci_spec)
    assert np.array_equal(load_table(path).kbar(*points), ci_table.kbar(*points))


def test_bridge_checksums_without_its_attribute_refused(ci_table_path, tmp_path):
    """Checksums of the bridge in a file that (re-signed) says it has none contradict."""
    path = table_copy(ci_table_path, tmp_path)
    with h5py.File(path, "r+") as f:
        del f.attrs["bridge_transform"]
        f.attrs[container.ATTRS_DIGEST] = np.bytes_(
            container.attrs_digest(container.read_attrs(f)).encode()
        )
    assert "incomplete" in str(assert_refused(path))


def test_other_tabulated_quantity_refused(ci_table_path, tmp_path):
    """``transform`` names the quantity the arrays hold; a reader that decodes another
    one gives wrong numbers, so a file of another transform must be refused."""
    path = table_copy(ci_table_path, tmp_path)
    rewrite_attrs(path, transform="phase-steady-v0")
    message = str(assert_refused(path))
    assert "phase-steady-v0" in message


def test_recorded_transform_version_is_the_one_decoded(ci_table_path, ci_table, tmp_path):
    """Tables of the first version (hand-over at 0.7 n) still read, decoded with their
    own hand-over: relabelling a current file as v1 moves its numbers exactly where
    the two hand-overs differ (downstream, n != 0) and nowhere else."""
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


def test_unknown_interpolation_scheme_refused(ci_table_path, tmp_path):
    path = table_copy(ci_table_path, tmp_path)
    with h5py.File(path, "r") as f:
        scheme = json.loads(container.read_attrs(f)["interpolation"])
    rewrite_attrs(path, interpolation=json.dumps({**scheme, "scheme": "cubic-spline"}))
    assert "cubic-spline" in str(assert_refused(path))


@pytest.mark.parametrize(
    "name", ["t_real", "t_imag", "wake", "u", "kappa", "n", "bridge_imag", "x_bridge"]
)
def test_dataset_changed_in_place(ci_table_path, tmp_path, name):
    path = table_copy(ci_table_path, tmp_path)
    with h5py.File(path, "r+") as f:
        dset = f[name]
        index = (0,) * (dset.ndim - 1) + (1,)
        dset[index] = dset[index] + 1
    message = str(assert_refused(path))
    assert f"'{name}'" in message
    assert "checksum" in message


@pytest.mark.parametrize(
    "attribute",
    ["format_version", "data_sha256", "interpolation", "domain", "kappa0", "bridge_transform"],
)
def test_attribute_missing(ci_table_path, tmp_path, attribute):
    """An incomplete file (an attribute the reader needs deleted) is a TableFormatError
    at load, not a KeyError or a bare ValueError at load or at the first lookup."""
    path = table_copy(ci_table_path, tmp_path)
    with h5py.File(path, "r+") as f:
        del f.attrs[attribute]
    assert_refused(path)


def test_dataset_missing(ci_table_path, tmp_path):
    path = table_copy(ci_table_path, tmp_path)
    with h5py.File(path, "r+") as f:
        del f["wake"]
    assert_refused(path)


def write_manifest(path: Path, sha256: str, size: int) -> None:
    manifest = {"files": {path.name: {"sha256": sha256, "size": size}}}
    (path.parent / "MANIFEST.json").write_text(json.dumps(manifest))


def test_manifest(ci_table_path, ci_table, ci_spec, tmp_path):
    path = table_copy(ci_table_path, tmp_path / "shipped", name=ci_spec.filename)
    sha = hashlib.sha256(path.read_bytes()).hexdigest()
    size = path.stat().st_size
    points = probe_points(ci_spec)[:4]

    write_manifest(path, sha, size)  # matching entry: loads
    assert np.array_equal(load_table(path).kbar(*points), ci_table.kbar(*points))

    wrong_sha = ("0" if sha[0] != "0" else "1") + sha[1:]
    write_manifest(path, wrong_sha, size)
    assert_refused(path)
    assert_refused(path, verify=True)
    assert np.array_equal(load_table(path, verify=False).kbar(*points), ci_table.kbar(*points))

    write_manifest(path, sha, size + 1)
    assert_refused(path)


# --------------------------------------------------------------------------
# 6. Readable without this package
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
# 7. The runtime stands alone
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

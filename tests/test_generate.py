"""The generator: determinism, resuming, the Dask backend, TableSpec, progress,
the names of custom tables.

Comparing two runs of the generator is the point of the first three groups
(builds that must agree byte for byte); the values of the table themselves are
checked against the direct kernel in ``test_table_lookup.py``.
"""

from __future__ import annotations

import dataclasses
import hashlib
import importlib
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from houbolt_tables import load_table
from houbolt_tables.lookup.shipped import DEFAULT_TABLE
from tablegen import TableSpec, generate
from tablegen.airfoil.generate import generate as generate_airfoil
from tablegen.airfoil.spec import AirfoilTableSpec
from tablegen.kernel import kbar

# The module, not the function: ``tablegen.generate`` is the function once the
# package has been imported, so ``import tablegen.generate as gen`` would give that.
gen = importlib.import_module("tablegen.strip.generate")

REPO = Path(__file__).resolve().parent.parent
ARRAYS = ("t_real", "t_imag", "wake", "n", "u", "tau", "sigma", "tau_wake")


def sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def parts_of(path: Path) -> Path:
    return path.with_name(path.name + ".parts")


def cached_chunks(path: Path) -> list[Path]:
    """Chunks complete in the cache: the checksum file is written after the chunk."""
    return sorted(p.with_suffix("") for p in parts_of(path).glob("*.npy.sha256"))


def assert_same_arrays(a: Path, b: Path) -> None:
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        assert sorted(fa) == sorted(fb)
        for name in ARRAYS:
            x, y = fa[name][()], fb[name][()]
            assert x.dtype == y.dtype and x.shape == y.shape, name
            assert np.array_equal(x, y), name  # bit for bit (no NaN in a table)
        assert dict(fa.attrs) == dict(fb.attrs)


def assert_same_file(path: Path, reference: Path) -> None:
    assert_same_arrays(path, reference)
    assert sha256(path) == sha256(reference)


class Interrupted(Exception):
    """Stands for Ctrl-C or a lost worker in an in-process build."""


def interrupted_build(
    spec: TableSpec, path: Path, monkeypatch, after: int, error: type[BaseException] = Interrupted
) -> pytest.ExceptionInfo:
    """Run ``generate`` in this process and make it fail after ``after`` chunks,
    raising ``error`` (KeyboardInterrupt: Ctrl-C) from the next one."""
    real = gen.compute_chunk
    done = []

    def failing(spec_, n, k_first):
        if len(done) >= after:
            raise error
        done.append((n, k_first))
        return real(spec_, n, k_first)

    monkeypatch.setattr(gen, "compute_chunk", failing)
    with pytest.raises(error) as info:
        generate(spec, path, n_jobs=1, backend="sequential", progress=False)
    monkeypatch.setattr(gen, "compute_chunk", real)
    assert not path.exists()
    assert len(cached_chunks(path)) == after
    return info


def count_computed(monkeypatch) -> list[tuple[int, int]]:
    """Record every chunk computed in this process from now on."""
    real = gen.compute_chunk
    calls: list[tuple[int, int]] = []

    def counting(spec_, n, k_first):
        calls.append((n, k_first))
        return real(spec_, n, k_first)

    monkeypatch.setattr(gen, "compute_chunk", counting)
    return calls


# --------------------------------------------------------------------------
# 1. Determinism
# --------------------------------------------------------------------------


def test_two_builds_are_byte_identical(ci_table_path, ci_spec, tmp_path):
    again = generate(ci_spec, tmp_path / "elsewhere" / "other-name.h5", n_jobs=2, progress=False)
    assert again == tmp_path / "elsewhere" / "other-name.h5"
    assert_same_file(again, ci_table_path)
    assert not parts_of(again).exists()
    assert list(again.parent.iterdir()) == [again]  # no temporary left behind


# --------------------------------------------------------------------------
# 2. Resuming
# --------------------------------------------------------------------------

SLOW_BUILD = """
import importlib, sys, time
from tablegen import TableSpec

gen = importlib.import_module("tablegen.strip.generate")

real = gen.compute_chunk

def slow(*args):
    time.sleep(0.25)  # time for the test to kill a build in the middle
    return real(*args)

gen.compute_chunk = slow
gen.generate(TableSpec.ci(), sys.argv[1], n_jobs=1, backend="sequential", progress=False)
"""


def test_resume_after_sigkill(ci_table_path, ci_spec, tmp_path, monkeypatch, repo_env):
    path = tmp_path / ci_spec.filename
    proc = subprocess.Popen([sys.executable, "-c", SLOW_BUILD, str(path)], env=repo_env, cwd=REPO)
    total = len(ci_spec.chunks())
    try:
        deadline = time.monotonic() + 60
        while len(cached_chunks(path)) < 3:
            assert proc.poll() is None, "the build ended before it could be interrupted"
            assert time.monotonic() < deadline, "no chunks appeared"
            time.sleep(0.01)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    assert not path.exists(), "an interrupted build left a file at the final path"
    cached = len(cached_chunks(path))
    assert 3 <= cached < total

    computed = count_computed(monkeypatch)
    generate(ci_spec, path, n_jobs=1, backend="sequential", progress=False)
    assert len(computed) == total - cached, "the resumed build recomputed cached chunks"
    assert_same_file(path, ci_table_path)
    assert not parts_of(path).exists()


def test_in_process_interruption_resumes(ci_table_path, ci_spec, tmp_path, monkeypatch):
    path = tmp_path / ci_spec.filename
    interrupted_build(ci_spec, path, monkeypatch, after=5)
    computed = count_computed(monkeypatch)
    generate(ci_spec, path, n_jobs=1, backend="sequential", progress=False)
    assert len(computed) == len(ci_spec.chunks()) - 5
    assert_same_file(path, ci_table_path)
    assert not parts_of(path).exists()


def corrupt(chunk: Path, kind: str) -> None:
    data = chunk.read_bytes()
    if kind == "truncated":
        chunk.write_bytes(data[: len(data) // 2])
    elif kind == "empty":
        chunk.write_bytes(b"")
    elif kind == "garbage":
        chunk.write_bytes(np.random.default_rng(0).integers(0, 256, len(data), np.uint8).tobytes())
    elif kind == "wrong-shape":
        np.save(chunk, np.zeros((2, 3), dtype=complex))
    elif kind == "wrong-dtype":
        np.save(chunk, np.zeros(np.load(chunk).shape, dtype=np.complex64))
    elif kind == "flipped-data":  # bit rot inside the values; the .npy header is intact
        middle = len(data) // 2
        chunk.write_bytes(
            data[:middle] + bytes(b ^ 0xA5 for b in data[middle : middle + 8]) + data[middle + 8 :]
        )
    else:
        raise AssertionError(kind)


@pytest.mark.parametrize(
    "kind", ["truncated", "empty", "garbage", "wrong-shape", "wrong-dtype", "flipped-data"]
)
def test_corrupt_chunk_is_recomputed(ci_table_path, ci_spec, tmp_path, monkeypatch, kind):
    path = tmp_path / ci_spec.filename
    interrupted_build(ci_spec, path, monkeypatch, after=4)
    corrupt(cached_chunks(path)[1], kind)
    computed = count_computed(monkeypatch)
    generate(ci_spec, path, n_jobs=1, backend="sequential", progress=False)
    assert len(computed) == len(ci_spec.chunks()) - 3, "the corrupt chunk was not recomputed"
    assert_same_file(path, ci_table_path)
    assert not parts_of(path).exists()


def test_cache_of_another_spec_is_refused(ci_spec, tmp_path, monkeypatch):
    path = tmp_path / "table.h5"
    other = dataclasses.replace(ci_spec, name="other", mach_nodes=ci_spec.mach_nodes + 1)
    interrupted_build(other, path, monkeypatch, after=2)
    with pytest.raises(ValueError) as info:
        generate(ci_spec, path, n_jobs=1, backend="sequential", progress=False)
    assert str(parts_of(path)) in str(info.value)
    assert not path.exists()
    assert len(cached_chunks(path)) == 2, "the other spec's chunks must be left alone"


def test_ctrl_c_keeps_the_chunks_and_says_so(ci_table_path, ci_spec, tmp_path, monkeypatch):
    path = tmp_path / ci_spec.filename
    info = interrupted_build(ci_spec, path, monkeypatch, after=6, error=KeyboardInterrupt)
    stop = info.value
    total = len(ci_spec.chunks())
    assert isinstance(stop, gen.BuildInterrupted)
    assert (stop.kept, stop.total, stop.parts) == (6, total, parts_of(path))
    assert str(stop) == (
        f"6 of {total} chunks kept in {parts_of(path)}/; call generate with the same spec "
        "and path to resume"
    )
    computed = count_computed(monkeypatch)
    generate(ci_spec, path, n_jobs=1, backend="sequential", progress=False)
    assert len(computed) == total - 6
    assert_same_file(path, ci_table_path)


def test_ctrl_c_in_the_error_check_keeps_every_chunk(ci_table_path, ci_spec, tmp_path, monkeypatch):
    """Ctrl-C after the last chunk (in the check against the direct kernel) leaves no
    file and no temporary; the rerun computes nothing and writes the same file."""
    path = tmp_path / ci_spec.filename

    def interrupt(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr(gen, "kbar", interrupt)
    with pytest.raises(gen.BuildInterrupted) as info:
        generate(ci_spec, path, n_jobs=1, backend="sequential", progress=False)
    total = len(ci_spec.chunks())
    assert (info.value.kept, info.value.total) == (total, total)
    assert sorted(p.name for p in tmp_path.iterdir()) == [parts_of(path).name]
    assert len(cached_chunks(path)) == total
    monkeypatch.setattr(gen, "kbar", kbar)
    computed = count_computed(monkeypatch)
    generate(ci_spec, path, n_jobs=1, backend="sequential", progress=False)
    assert computed == []
    assert_same_file(path, ci_table_path)


def test_failed_write_leaves_no_temporary(ci_spec, tmp_path, monkeypatch):
    path = tmp_path / ci_spec.filename

    def half_written(tmp, contents):
        Path(tmp).write_bytes(b"half a table")
        raise KeyboardInterrupt

    monkeypatch.setattr(gen.layout, "write", half_written)
    with pytest.raises(gen.BuildInterrupted):
        generate(ci_spec, path, n_jobs=1, backend="sequential", progress=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == [parts_of(path).name]


# --------------------------------------------------------------------------
# 3. Dask backend
# --------------------------------------------------------------------------


def test_dask_backend_matches_loky(ci_table_path, ci_spec, tmp_path, monkeypatch, repo_env):
    distributed = pytest.importorskip("distributed")
    monkeypatch.setenv("PYTHONPATH", repo_env["PYTHONPATH"])
    path = tmp_path / ci_spec.filename
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        workers = set(client.scheduler_info()["workers"])
        with distributed.get_task_stream(client) as stream:
            generate(ci_spec, path, backend="dask", client=client, progress=False)
        ran_on = {task["worker"] for task in stream.data}
    assert ran_on and ran_on <= workers, "the chunks were not computed on the cluster"
    assert_same_file(path, ci_table_path)
    assert not parts_of(path).exists()


# --------------------------------------------------------------------------
# 4. TableSpec
# --------------------------------------------------------------------------


@pytest.mark.parametrize(
    "spec",
    [
        TableSpec(),
        TableSpec.ci(),
        TableSpec(name="odd", version="0.3.1", x_min=0.2, x_nodes=17, kappa0=0.03, order=6),
    ],
)
def test_spec_json_round_trip(spec, tmp_path):
    text = spec.to_json()
    assert TableSpec.from_json(text) == spec
    data = json.loads(text)
    assert list(data) == sorted(data)
    assert set(data) == {f.name for f in dataclasses.fields(TableSpec)}
    (tmp_path / "spec.json").write_text(text)
    assert TableSpec.load(tmp_path / "spec.json") == spec


def test_spec_unknown_field_rejected():
    data = json.loads(TableSpec.ci().to_json())
    data["colour"] = "blue"
    with pytest.raises(ValueError, match="colour"):
        TableSpec.from_json(json.dumps(data))


@pytest.mark.parametrize(
    "changes",
    ids=lambda changes: ",".join(f"{k}={v}" for k, v in changes.items()),
    argvalues=[
        {"x_min": 0.0},
        {"x_min": -0.1},
        {"x_min": 64.0},  # = x_max
        {"x_min": 1.0, "x_max": 0.5},
        {"mach_max": 1.0},
        {"mach_max": 1.5},
        {"mach_max": -0.1},
        {"x_nodes": 3},
        {"kappa_nodes": 2},
        {"mach_nodes": 3},
        {"order": 6, "mach_nodes": 5},
        {"kappa_max": 0.0},
        {"kappa0": 0.0},
        {"n_max": -1},
        {"kappa_block": 0},
    ],
)
def test_invalid_spec_rejected(changes):
    with pytest.raises(ValueError):
        TableSpec(**changes)
    data = {**json.loads(TableSpec().to_json()), **changes}
    with pytest.raises(ValueError):
        TableSpec.from_json(json.dumps(data))


@pytest.mark.parametrize(
    "changes",
    ids=lambda changes: ",".join(f"{k}={v}" for k, v in changes.items()),
    argvalues=[
        {"order": 0},  # no stencil: the build fails after computing every chunk
        {"check_points": 0},  # the build fails at its very end (max of no points)
        {"wake_oversampling": 0},  # no wake grid
        {"x_nodes": 40.5},  # not a number of nodes
    ],
)
def test_spec_that_cannot_make_a_usable_table_rejected(changes):
    with pytest.raises(ValueError):
        dataclasses.replace(TableSpec.ci(), **changes)


def test_default_spec_covers_the_documented_domain():
    spec = TableSpec.default()
    assert spec == TableSpec()
    assert spec.filename == DEFAULT_TABLE  # the name the reader looks for
    assert (spec.x_min, spec.x_max, spec.n_max) == (0.05, 64.0, 64)
    assert (spec.kappa_max, spec.mach_max) == (2.0, 0.9)
    assert np.array_equal(spec.n, np.arange(65))
    # The nodes (a table may hold some beyond its domain) cover the domain.
    for nodes, lo, hi in [
        (np.exp(spec.u), 0.05, 64.0),
        (spec.kappa, 0.0, 2.0),
        (spec.mach, 0.0, 0.9),
    ]:
        assert np.all(np.diff(nodes) > 0)
        assert nodes[0] <= lo * (1 + 1e-12) and nodes[-1] >= hi * (1 - 1e-12)
        assert np.any(np.isclose(nodes, lo, rtol=1e-12, atol=1e-15))
        assert np.any(np.isclose(nodes, hi, rtol=1e-12))
    assert spec.shape == (2, 65, len(spec.tau), len(spec.sigma), len(spec.u))


def test_ci_spec_table_opens(ci_table_path, ci_spec):
    """The ci table is what the reader expects of it (its own spec and version)."""
    table = load_table(ci_table_path)
    assert TableSpec.from_json(table.attrs["spec"]) == ci_spec
    assert table.version == ci_spec.version


# --------------------------------------------------------------------------
# 5. Progress
# --------------------------------------------------------------------------

TINY = TableSpec(
    name="tiny", version="0.0.0", x_min=0.2, x_max=2.0, x_nodes=8, n_max=1, kappa_max=0.5,
    kappa_nodes=6, mach_max=0.3, mach_nodes=6, check_points=300,
)  # fmt: skip


def test_progress_on_stderr_only_when_asked(tmp_path, capsys):
    """Both phases show progress: the chunks, then the points of the error check
    (which runs after the chunk bar has reached 100 %)."""
    chunks, points = len(TINY.chunks()), 2 * TINY.check_points  # with the bridge's points
    generate(TINY, tmp_path / "tiny.h5", n_jobs=1, backend="sequential")
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.splitlines()  # tqdm redraws with \r: each redraw is a line
    assert any("tiny.h5: 100%" in line and f"{chunks}/{chunks}" in line for line in lines)
    check = [line for line in lines if line.startswith("error check:")]
    assert any(f"{points}/{points}" in line for line in check)
    generate(TINY, tmp_path / "again.h5", n_jobs=1, backend="sequential", progress=False)
    assert capsys.readouterr() == ("", "")


def test_error_check_in_blocks_equals_one_call(ci_table, ci_spec):
    """The check counts its points in blocks; the stored figures are those of one call
    of the direct kernel over all the points."""
    points = gen.random_points(ci_spec, ci_spec.check_points, 0)
    bridge = gen.random_bridge_points(ci_spec, ci_spec.check_points, 0)
    metric = gen.error_metric(ci_table.kbar(*points), kbar(*points))
    metric_bridge = gen.error_metric(ci_table.kbar(*bridge), kbar(*bridge))
    measured = gen.measure_error(ci_table, ci_spec)
    assert measured["max"] == float(f"{metric.max():.3g}")
    assert measured["p99"] == float(f"{np.quantile(metric, 0.99):.3g}")
    assert measured["bridge_max"] == float(f"{metric_bridge.max():.3g}")
    assert json.loads(ci_table.attrs["interpolation_error"]) == measured


# --------------------------------------------------------------------------
# 6. The names of custom tables
# --------------------------------------------------------------------------

SHIPPED = [TableSpec.default(), TableSpec.ci(), AirfoilTableSpec.default(), AirfoilTableSpec.ci()]


def build(spec, path: Path) -> Path:
    if isinstance(spec, AirfoilTableSpec):
        return generate_airfoil(spec, path, n_jobs=1, progress=False)
    return generate(spec, path, n_jobs=1, progress=False)


@pytest.mark.parametrize("shipped", SHIPPED, ids=lambda spec: spec.filename)
def test_other_contents_under_a_shipped_name_refused(shipped, tmp_path):
    other = dataclasses.replace(shipped, mach_nodes=shipped.mach_nodes + 1)
    with pytest.raises(ValueError) as info:
        build(other, tmp_path / "table.h5")
    message = str(info.value)
    assert f"name {shipped.name!r} version {shipped.version!r}" in message
    assert shipped.filename in message and "differs in mach_nodes" in message
    assert "give it its own name" in message
    assert list(tmp_path.iterdir()) == []  # refused before any work


def test_shipped_name_taken_by_the_other_kind_refused(tmp_path):
    shipped = AirfoilTableSpec.default()
    other = dataclasses.replace(TINY, name=shipped.name, version=shipped.version)
    with pytest.raises(ValueError) as info:
        generate(other, tmp_path / "table.h5", progress=False)
    assert "is of another kind (TableSpec, that table AirfoilTableSpec)" in str(info.value)
    assert "give it its own name" in str(info.value)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("shipped", SHIPPED, ids=lambda spec: spec.filename)
def test_shipped_file_name_refused_for_another_spec(shipped, tmp_path):
    spec = AirfoilTableSpec(name="mine", mach_nodes=40) if "2d" in shipped.name else TINY
    with pytest.raises(ValueError) as info:
        build(spec, tmp_path / shipped.filename)
    message = str(info.value)
    assert message.startswith(
        f"{tmp_path / shipped.filename}: the file name of the shipped table "
        f"{shipped.name} {shipped.version}, and this spec ({spec.filename}) is not that table's"
    )
    assert str(tmp_path / spec.filename) in message  # the name to use instead
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("shipped", SHIPPED, ids=lambda spec: spec.filename)
def test_a_shipped_spec_may_write_its_own_table(shipped, tmp_path):
    """What `make tables` does (checked without building the big tables)."""
    assert gen.refuse_shipped_name(shipped, tmp_path / shipped.filename) is None
    assert gen.refuse_shipped_name(shipped, tmp_path / "elsewhere.h5") is None

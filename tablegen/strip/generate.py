"""Building a table file: chunks of exact kernel values, in parallel, resumable.

The work is cut into chunks (one strip offset n and a block of kappa nodes,
all Mach and X nodes). Each finished chunk is saved at once into a cache
folder beside the target (``<target>.parts/``), so an interrupted build
(Ctrl-C, a killed job, a lost Dask worker) resumes with the chunks still
missing. Only when every chunk is there is the table assembled, checked
against the direct kernel at random points, written to a temporary name and
renamed to the target: a file at the target path is always complete.
Ctrl-C raises :class:`BuildInterrupted` (a ``KeyboardInterrupt``) saying how
many chunks are kept for the rerun.

Chunks are computed by joblib workers (``backend="loky"``, local processes)
or on a Dask cluster through joblib's Dask backend (``backend="dask"``);
results travel back to this process, which alone writes files, so workers
need no shared file system. The values do not depend on the backend, the
number of workers or the order in which chunks finish.
"""

from __future__ import annotations

import json
import logging
import os
import signal
import warnings
from pathlib import Path

import joblib
import numpy as np
from tqdm.auto import tqdm

from houbolt_tables._version import __version__
from houbolt_tables.lookup import container
from houbolt_tables.lookup.container import array_digest
from houbolt_tables.lookup.strip import layout, transform
from houbolt_tables.lookup.strip.table import KernelTable
from tablegen.build import in_blocks, refuse_shipped_name, write_atomic
from tablegen.strip.kernel import kbar, kbar_row, wake_constant
from tablegen.strip.spec import TableSpec

log = logging.getLogger(__name__)

_SPEC_FILE = "spec.json"


class BuildInterrupted(KeyboardInterrupt):
    """Ctrl-C during :func:`generate`: the finished chunks are kept in ``parts``.

    A ``KeyboardInterrupt``, so that it stops whatever called :func:`generate`
    as Ctrl-C does, with what a rerun needs to know.

    Attributes
    ----------
    parts : Path
        The chunk cache (``<path>.parts``).
    kept, total : int
        Chunks saved there, and chunks of the whole table.
    """

    def __init__(self, parts: Path, kept: int, total: int) -> None:
        super().__init__(
            f"{kept} of {total} chunks kept in {parts}/; call generate with the same spec "
            "and path to resume"
        )
        self.parts, self.kept, self.total = parts, kept, total


def compute_chunk(spec: TableSpec, n: int, k_first: int) -> np.ndarray:
    """Tabulated values of one chunk: shape (kappa block, mach, 2 len(u) + len(x_bridge)).

    Along the last axis: ``T`` at the X nodes upstream, then downstream, then
    (for n != 0; NaN for n = 0) ``T_bridge`` at the bridge nodes. Every
    (kappa, M) row is one call of the direct kernel over all of them, which
    shares the quadrature of the whole row.
    """
    kappas = spec.kappa[k_first : k_first + spec.kappa_block]
    x = np.concatenate([-spec.x_abs, spec.x_abs])
    bridge = spec.x_bridge if n > 0 else np.empty(0)
    out = np.full((len(kappas), len(spec.sigma), len(x) + len(spec.x_bridge)), np.nan, complex)
    for i, kappa in enumerate(kappas):
        wake = wake_constant(n, kappa)
        for j, mach in enumerate(spec.mach):
            f = kbar_row(np.concatenate([x, bridge]), n, kappa, mach)
            out[i, j, : len(x)] = transform.encode(f[: len(x)], x, n, kappa, mach, wake)
            if len(bridge):
                out[i, j, len(x) :] = transform.encode_bridge(f[len(x) :], bridge, n, kappa, mach)
    return out


def _chunk_task(spec_json: str, n: int, k_first: int) -> tuple[int, int, np.ndarray]:
    return n, k_first, compute_chunk(TableSpec.from_json(spec_json), n, k_first)


def _chunk_path(parts: Path, n: int, k_first: int) -> Path:
    return parts / f"chunk-n{n:04d}-k{k_first:04d}.npy"


def _save_atomic(path: Path, array: np.ndarray) -> None:
    """Save a chunk and, beside it, its checksum (written last: a chunk
    without a valid checksum file counts as missing)."""
    for target, write in (
        (path, lambda f: np.save(f, array)),
        (_digest_path(path), lambda f: f.write(array_digest(array).encode())),
    ):
        tmp = target.with_name(target.name + ".tmp")
        with open(tmp, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, target)


def _digest_path(path: Path) -> Path:
    return path.with_name(path.name + ".sha256")


def _load_chunk(path: Path, shape: tuple[int, ...]) -> np.ndarray | None:
    """A cached chunk, or None if it is missing, unreadable or fails its
    checksum (then it is recomputed)."""
    try:
        array = np.load(path)
        digest = _digest_path(path).read_text()
    except (OSError, ValueError, EOFError):
        return None
    if array.shape != shape or array.dtype != complex or array_digest(array) != digest:
        return None
    return array


def _open_cache(parts: Path, spec: TableSpec) -> None:
    parts.mkdir(parents=True, exist_ok=True)
    marker = parts / _SPEC_FILE
    if marker.exists():
        if marker.read_text() != spec.to_json():
            raise ValueError(
                f"{parts} holds chunks of another TableSpec; delete it to start afresh "
                "or build to another path"
            )
    else:
        marker.write_text(spec.to_json())


def _parallel_context(backend: str, client):
    if backend == "dask":
        if client is None:
            from distributed import get_client

            client = get_client()  # raises ValueError when there is no cluster
        return joblib.parallel_config(backend="dask", client=client)
    if backend == "loky":
        # Ctrl-C in a terminal signals the workers too (one process group): they leave
        # it to this process, which stops them, instead of each printing a traceback.
        return joblib.parallel_config(
            backend="loky", initializer=signal.signal, initargs=(signal.SIGINT, signal.SIG_IGN)
        )
    return joblib.parallel_config(backend=backend)


def generate(
    spec: TableSpec,
    path: str | Path,
    n_jobs: int = -1,
    backend: str = "loky",
    *,
    client=None,
    progress: bool = True,
) -> Path:
    """Build the table ``spec`` into the file ``path``.

    Parameters
    ----------
    spec : TableSpec
        What to tabulate. A spec with a shipped table's (name, version) must be
        that table's spec (:func:`refuse_shipped_name`).
    path : str or Path
        The table file to write (its folder is created if missing). Chunks are
        cached in ``<path>.parts/`` until the file is complete; a rerun after an
        interruption resumes there.
    n_jobs : int
        joblib workers (-1: all cores; for Dask, the cluster decides).
    backend : {"loky", "dask", "threading", "sequential"}
        joblib backend. ``"dask"`` uses ``client`` or the current
        ``dask.distributed`` client.
    client : dask.distributed.Client, optional
        The cluster to use with ``backend="dask"``.
    progress : bool
        Show tqdm progress bars on stderr: chunks done (with ETA), then the
        points of the error check against the direct kernel.

    Returns
    -------
    Path
        ``path``, written atomically.

    Raises
    ------
    BuildInterrupted
        On Ctrl-C, with the number of chunks kept for the rerun.
    ValueError
        If ``spec`` takes a shipped table's name, or ``<path>.parts/`` holds
        another spec's chunks.
    """
    path = Path(path)
    refuse_shipped_name(spec, path)
    parts = path.with_name(path.name + ".parts")
    _open_cache(parts, spec)
    values = np.empty(spec.shape, dtype=complex)
    bridge = np.empty(spec.bridge_shape, dtype=complex)

    def place(n: int, k: int, chunk: np.ndarray) -> None:
        size = len(spec.u)
        main = chunk[..., : 2 * size].reshape(*chunk.shape[:2], 2, size)
        values[:, n, k : k + len(chunk)] = main.transpose(2, 0, 1, 3)
        if n > 0 and spec.has_bridge:
            bridge[n - 1, k : k + len(chunk)] = chunk[..., 2 * size :]

    missing = []
    for n, k in spec.chunks():
        shape = (
            min(spec.kappa_block, spec.shape[2] - k),
            len(spec.sigma),
            2 * len(spec.u) + len(spec.x_bridge),
        )
        cached = _load_chunk(_chunk_path(parts, n, k), shape)
        if cached is None:
            missing.append((n, k))
        else:
            place(n, k, cached)
    total = len(spec.chunks())
    kept = total - len(missing)
    log.info("%s: %d of %d chunks cached, %d to compute", path, kept, total, len(missing))
    try:
        if missing:
            spec_json = spec.to_json()
            with (
                _parallel_context(backend, client),
                tqdm(
                    total=total, initial=kept, unit="chunk", desc=path.name, disable=not progress
                ) as bar,
            ):
                results = joblib.Parallel(n_jobs=n_jobs, return_as="generator_unordered")(
                    joblib.delayed(_chunk_task)(spec_json, n, k) for n, k in missing
                )
                try:
                    for n, k, chunk in results:
                        _save_atomic(_chunk_path(parts, n, k), chunk)
                        kept += 1
                        place(n, k, chunk)
                        bar.update()
                finally:
                    # Ctrl-C here rather than in joblib's wait leaves the generator open:
                    # closing it cancels the tasks still running, without joblib's
                    # warning that their results went unused (the rerun computes them).
                    with warnings.catch_warnings():
                        warnings.filterwarnings("ignore", category=UserWarning, module="joblib")
                        results.close()
        # The pad below kappa = 0 mirrors the computed nodes: T(-kappa) = conj(T(kappa)).
        pad = spec.pad
        values[:, :, :pad] = np.conj(values[:, :, 2 * pad : pad : -1])
        bridge[:, :pad] = np.conj(bridge[:, 2 * pad : pad : -1])
        contents = _assemble(spec, values, bridge, progress)
        log.info("%s: writing", path)
        write_atomic(path, layout.write, contents)
    except KeyboardInterrupt as exc:
        raise BuildInterrupted(parts, kept, total) from exc
    for chunk in parts.iterdir():
        chunk.unlink()
    parts.rmdir()
    log.info("%s: written", path)
    return path


def _assemble(
    spec: TableSpec, values: np.ndarray, bridge: np.ndarray, progress: bool = False
) -> layout.TableContents:
    """File contents from the chunk values, with the measured interpolation error."""
    wake = wake_constant(spec.n[:, None], np.abs(spec.kappa_wake)[None, :])  # even in kappa
    attrs = {
        "table_version": spec.version,
        "spec": spec.to_json(),
        "package_version": __version__,
        "interpolation": container.interpolation_attr(
            {axis: spec.order for axis in ("u", "tau", "sigma", "x_bridge")}
        ),
        "domain": json.dumps(spec.domain, sort_keys=True),
        "kappa0": spec.kappa0,
        "kappa1": spec.kappa1,
    }
    contents = layout.TableContents(
        n=spec.n.astype(np.int32),
        u=spec.u,
        tau=spec.tau,
        sigma=spec.sigma,
        x_abs=spec.x_abs,
        kappa=spec.kappa,
        mach=spec.mach,
        values=values.astype(np.complex64),
        tau_wake=spec.tau_wake,
        wake=wake,
        attrs=attrs,
        x_bridge=spec.x_bridge if spec.has_bridge else None,
        bridge=bridge.astype(np.complex64) if spec.has_bridge else None,
    )
    error = measure_error(KernelTable(contents), spec, progress=progress)
    attrs["interpolation_error"] = json.dumps(error)
    return contents


def error_metric(approx: np.ndarray, exact: np.ndarray) -> np.ndarray:
    """``|approx - exact| / (|exact| + 0.01)``: below 1e-5 exactly when the error
    is within 1e-5 relative with an absolute floor of 1e-7."""
    return np.abs(approx - exact) / (np.abs(exact) + 0.01)


def random_points(spec: TableSpec, count: int, seed: int) -> tuple[np.ndarray, ...]:
    """Random (x, n, kappa, mach) over the table's domain, off the nodes."""
    rng = np.random.default_rng(seed)
    x = np.exp(rng.uniform(np.log(spec.x_min), np.log(spec.x_max), count))
    x *= rng.choice([-1.0, 1.0], count)
    n = rng.integers(0, spec.n_max + 1, count)
    # Half uniform in kappa, half crowding kappa -> 0 where the log terms live.
    kappa = spec.kappa_max * rng.uniform(0, 1, count) ** np.where(np.arange(count) % 2, 2, 1)
    mach = rng.uniform(0, spec.mach_max, count)
    return x, n, kappa, mach


def random_bridge_points(spec: TableSpec, count: int, seed: int) -> tuple[np.ndarray, ...]:
    """Random (x, n, kappa, mach) with |x| <= x_min and n != 0: the bridge's domain."""
    _, n, kappa, mach = random_points(spec, count, seed)
    rng = np.random.default_rng(seed + 1)
    return rng.uniform(-spec.x_min, spec.x_min, count), np.maximum(n, 1), kappa, mach


def measure_error(
    table: KernelTable, spec: TableSpec, seed: int = 0, *, progress: bool = False
) -> dict:
    """Interpolation error of ``table`` against the direct kernel at random points
    (and, with a bridge, as many again in the bridge's domain).

    Parameters
    ----------
    table : KernelTable
        The table to check.
    spec : TableSpec
        Its spec: the domain the points are drawn from and their number.
    seed : int
        Seed of the random points.
    progress : bool
        Count the points on a tqdm bar (stderr): the direct kernel takes about a
        millisecond a point, seconds for a whole check.

    Returns
    -------
    dict
        The metric, the number of points, the seed, and the ``max`` and ``p99``
        of the error (and ``bridge_max``), to three digits; and ``dense_rows``
        (:func:`measure_dense_rows`).
    """
    points = random_points(spec, spec.check_points, seed)
    bridge = random_bridge_points(spec, spec.check_points, seed) if spec.has_bridge else None
    total = spec.check_points * (1 if bridge is None else 2)
    with tqdm(total=total, unit="point", desc="error check", disable=not progress) as bar:
        metric = error_metric(table.interpolate(*points), in_blocks(kbar, points, bar))
        # Three digits: enough to state the accuracy, and the file's bytes do not
        # follow round-off changes in the lookup code.
        error = {
            "metric": "|F_table - F| / (|F| + 0.01)",
            "points": spec.check_points,
            "seed": seed,
            "max": float(f"{metric.max():.3g}"),
            "p99": float(f"{np.quantile(metric, 0.99):.3g}"),
        }
        if bridge is not None:
            metric = error_metric(table.interpolate(*bridge), in_blocks(kbar, bridge, bar))
            error["bridge_max"] = float(f"{metric.max():.3g}")
    error["dense_rows"] = measure_dense_rows(table, spec, progress=progress)
    return error


#: Dense rows of the stored check (:func:`dense_rows`): strip offsets, and kappa and M
#: as fractions of the table's largest, near the ends as well as inside (where one-sided
#: stencils and fast wake phases live, which random points can miss).
DENSE_STRIPS = (0, 1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64)
DENSE_KAPPAS = (0.02, 0.1, 0.25, 0.4, 0.55, 0.7, 0.8, 0.9, 0.97)
DENSE_MACHS = (0.03, 0.35, 0.65, 0.97)
#: Log-spaced |X| of each sign on a dense row, and uniform X through the bridge.
DENSE_X, DENSE_BRIDGE_X = 200, 24


def dense_rows(spec: TableSpec) -> list[tuple[int, float, float]]:
    """The (n, kappa, M) rows of the stored dense check: every offset of
    :data:`DENSE_STRIPS` up to ``n_max`` (and ``n_max``), with every kappa and M of
    :data:`DENSE_KAPPAS` and :data:`DENSE_MACHS` times the table's largest."""
    strips = sorted({n for n in DENSE_STRIPS if n <= spec.n_max} | {spec.n_max})
    return [
        (n, spec.kappa_max * k, spec.mach_max * m)
        for n in strips
        for k in DENSE_KAPPAS
        for m in DENSE_MACHS
    ]


def measure_dense_rows(table: KernelTable, spec: TableSpec, *, progress: bool = False) -> dict:
    """The table's error along dense rows against the direct kernel (one quadrature a
    row, :func:`tablegen.strip.kernel.kbar_row`).

    Returns
    -------
    dict
        ``rows``, ``points`` (in all), the worst metric ``max`` (three digits) and
        where it is, ``at`` = [X, n, kappa, M].
    """
    side = np.geomspace(spec.x_min, spec.x_max, DENSE_X)
    x_main = np.concatenate([-side[::-1], side])
    x_bridge = np.linspace(-spec.x_min, spec.x_min, DENSE_BRIDGE_X + 2)[1:-1]
    worst, at, points = -1.0, None, 0
    rows = dense_rows(spec)
    for n, kappa, mach in tqdm(rows, unit="row", desc="dense rows", disable=not progress):
        x = np.concatenate([x_main, x_bridge]) if n > 0 and spec.has_bridge else x_main
        metric = error_metric(table.interpolate(x, n, kappa, mach), kbar_row(x, n, kappa, mach))
        points += len(x)
        if metric.max() > worst:
            worst, at = float(metric.max()), [float(x[metric.argmax()]), n, kappa, mach]
    return {
        "rows": len(rows),
        "points": points,
        "max": float(f"{worst:.3g}"),
        "at": [float(f"{v:.4g}") for v in at],
    }

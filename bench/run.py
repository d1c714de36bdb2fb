"""Benchmarks: table lookups, direct-kernel throughput, table build time.

Run with ``make bench`` (a minute or two; ``--full`` adds the default table's
build, a few minutes on 2 cores). Results go to ``bench/results.json``. Each
figure comes with a baseline measured in the same run, so the ratios mean the
same on any machine:

* lookups: 1,000,000 random points with ``KernelTable.kbar`` (target <= 0.5 s),
  each with its own (x, n, kappa, M), and with one (kappa, M) shared by all
  (as in a matrix); baseline: the direct kernel's time per random point;
* direct kernel: random single points, and whole rows of one (n, kappa, M)
  (the generator's access pattern, which shares one quadrature per row);
* matrix: ``normalwash_matrix`` of a 40 x 40 box rectangular wing at M = 0.5,
  k = 0.5, against panelaero's ``VLM.calc_Ajj + DLM.calc_Ajj(quartic)``;
* build: ``TableSpec.ci()`` with 2 workers, and with ``--full`` the default
  table with all cores (baseline: the serial time, estimated from twelve
  chunks drawn over the table; the build adds the final error check).

Uses the shipped default table when it is installed, otherwise a ci table
built on the fly (then the lookup figures are for that table).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
import time
from pathlib import Path

import numpy as np

from houbolt_tables import load_table
from houbolt_tables.table import TableNotFoundError, default_table_path
from tablegen import TableSpec, generate
from tablegen.generate import compute_chunk, random_points
from tablegen.kernel import kbar


def _timed(func, *args, **kwargs):
    start = time.perf_counter()
    result = func(*args, **kwargs)
    return time.perf_counter() - start, result


def _lookups(table, spec: TableSpec) -> dict:
    points = random_points(spec, 1_000_000, seed=1)
    random, _ = _timed(table.kbar, *points)
    kappa, mach = 0.5 * spec.kappa_max, 0.5 * spec.mach_max
    shared, _ = _timed(table.kbar, points[0], points[1], kappa, mach)
    direct, _ = _timed(kbar, *(p[:300] for p in points))
    per_point = direct / 300
    return {
        "points": 1_000_000,
        "target_seconds": 0.5,
        "random_seconds": random,
        "shared_kappa_mach_seconds": shared,
        "random_speedup_over_direct": per_point * 1e6 / random,
        "shared_speedup_over_direct": per_point * 1e6 / shared,
    }


def _direct(spec: TableSpec) -> dict:
    points = random_points(spec, 300, seed=2)
    single, _ = _timed(kbar, *points)
    x = np.concatenate([-np.exp(spec.u), np.exp(spec.u)])
    row, _ = _timed(kbar, x, 1, 0.7, 0.5)
    return {
        "random_points_per_second": 300 / single,
        "row_points_per_second": len(x) / row,
        "row_over_random": (len(x) / row) / (300 / single),
    }


def _matrix(table) -> dict:
    """normalwash_matrix against panelaero's VLM + quartic DLM (issue 3's pair of
    codes), on the 40 x 40 box full-span rectangular wing at M = 0.5, k = 0.5."""
    import copy

    from panelaero import DLM, VLM

    from houbolt_tables import Planform, normalwash_matrix

    grid = Planform.rectangle(1.0, 1.0).grid(40, 20)
    ours, _ = _timed(normalwash_matrix, grid, table, mach=0.5, k=0.5, ref_chord=1.0)
    aerogrid = grid.panelaero_aerogrid()

    def peer():
        return VLM.calc_Ajj(copy.deepcopy(aerogrid), 0.5)[0] + DLM.calc_Ajj(
            copy.deepcopy(aerogrid), 0.5, 2 * 0.5 / 1.0, "quartic"
        )

    theirs, _ = _timed(peer)
    return {
        "boxes": grid.size,
        "seconds": ours,
        "panelaero_seconds": theirs,
        "ratio": theirs / ours,
    }


def _build(spec: TableSpec, folder: Path, jobs: int) -> tuple[dict, Path]:
    chunks = spec.chunks()
    rng = np.random.default_rng(0)  # a fixed sample over every n and kappa block
    sample = [chunks[i] for i in rng.choice(len(chunks), min(12, len(chunks)), replace=False)]
    sampled, _ = _timed(lambda: [compute_chunk(spec, n, k) for n, k in sample])
    seconds, path = _timed(generate, spec, folder / spec.filename, jobs, "loky", progress=False)
    serial = sampled / len(sample) * len(chunks)
    figures = {
        "seconds": seconds,
        "jobs": jobs,
        "serial_estimate_seconds": serial,
        "speedup_over_serial": serial / seconds,
        "bytes": path.stat().st_size,
    }
    return figures, path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="also time the default table build")
    parser.add_argument("--out", default=str(Path(__file__).with_name("results.json")))
    args = parser.parse_args()
    results: dict = {
        "machine": {
            "cpus": os.cpu_count(),
            "python": platform.python_version(),
            "platform": platform.platform(),
        }
    }
    with tempfile.TemporaryDirectory() as tmp:
        results["build_ci"], path_ci = _build(TableSpec.ci(), Path(tmp), 2)
        if args.full:
            results["build_default"], _ = _build(TableSpec.default(), Path(tmp), -1)
        try:
            table, which = load_table(default_table_path()), "default"
        except TableNotFoundError:
            table, which = load_table(path_ci), "ci"
        spec = TableSpec.from_json(table.attrs["spec"])
        results["lookup"] = {"table": which, **_lookups(table, spec)}
        results["direct_kernel"] = _direct(spec)
        if which == "default":
            results["matrix_uniform_40x40"] = _matrix(table)
    Path(args.out).write_text(json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()

"""Benchmarks: table lookups, direct-kernel throughput, table build time.

Run with ``make bench``; results go to ``bench/results.json``. Each figure is
printed with a baseline measured in the same run, so the ratios mean the same
on any machine:

* lookups: 1,000,000 random points with ``KernelTable.kbar`` (target <= 0.5 s),
  against the direct kernel's time per point;
* direct kernel: random single points, and whole rows of one (n, kappa, M)
  (the generator's access pattern, which shares one quadrature per row);
* build: ``TableSpec.ci()`` with 2 workers, and the default table when
  ``--full`` is given (minutes).

Uses the shipped default table when it is installed, otherwise a ci table
built on the fly (then the lookup figure is for that table's size).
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
from tablegen.generate import random_points
from tablegen.kernel import kbar


def _timed(func, *args):
    start = time.perf_counter()
    result = func(*args)
    return time.perf_counter() - start, result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="also time the default table build")
    parser.add_argument("--out", default=str(Path(__file__).with_name("results.json")))
    args = parser.parse_args()
    results = {
        "machine": {
            "cpus": os.cpu_count(),
            "python": platform.python_version(),
            "platform": platform.platform(),
        }
    }
    with tempfile.TemporaryDirectory() as tmp:
        build_ci, path_ci = _timed(
            generate, TableSpec.ci(), Path(tmp) / "ci.h5", 2, "loky", progress=False
        )
        results["build_ci_seconds"] = build_ci
        try:
            table, which = load_table(default_table_path()), "default"
        except TableNotFoundError:
            table, which = load_table(path_ci), "ci"
        spec = TableSpec.from_json(table.attrs["spec"])

        points = random_points(spec, 1_000_000, seed=1)
        lookup, _ = _timed(table.kbar, *points)
        sample = tuple(p[:300] for p in points)
        direct, _ = _timed(kbar, *sample)
        per_point = direct / 300
        results["lookup"] = {
            "table": which,
            "points": 1_000_000,
            "seconds": lookup,
            "target_seconds": 0.5,
            "speedup_over_direct": per_point * 1e6 / lookup,
        }
        x = np.concatenate([-np.exp(spec.u), np.exp(spec.u)])
        row, _ = _timed(kbar, x, 1, 0.7, 0.5)
        results["direct_kernel"] = {
            "random_points_per_second": 1 / per_point,
            "row_points_per_second": len(x) / row,
            "row_over_random": (len(x) / row) * per_point,
        }
        if args.full:
            seconds, path = _timed(
                generate, TableSpec.default(), Path(tmp) / "default.h5", -1, "loky", progress=False
            )
            results["build_default_seconds"] = seconds
            results["build_default_bytes"] = path.stat().st_size
    Path(args.out).write_text(json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()

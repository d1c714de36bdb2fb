"""Building the two-dimensional (Possio) kernel table.

Each Mach node is one row: the direct kernel (:mod:`tablegen.kernel2d`) at
kappa = 1 over all q nodes of both signs, which shares one cumulative
quadrature (``X F2D`` depends on q = kappa X and M only). The rows are
computed by joblib workers; the whole table takes seconds, so an interrupted
build simply starts again, and the file is written to a temporary name and
renamed: a file at the target path is always complete.
"""

from __future__ import annotations

import json
import logging
import os
from pathlib import Path

import joblib
import numpy as np

from houbolt_tables import __version__, schema2d, transform2d
from houbolt_tables.kernel2d import singular_part
from houbolt_tables.table2d import AirfoilKernelTable
from tablegen.kernel2d import kbar2d, remainder_row
from tablegen.spec2d import AirfoilTableSpec

log = logging.getLogger(__name__)


def compute_row(spec: AirfoilTableSpec, mach: float) -> np.ndarray:
    """``T2`` at one Mach node: shape (side, u), upstream then downstream."""
    q_abs = np.exp(spec.u)
    q = np.concatenate([-q_abs, q_abs])
    f = singular_part(q, 1.0, mach)
    if mach > 0:
        f = f + remainder_row(q, 1.0, mach)
    return transform2d.encode(q * f, q, mach).reshape(2, len(q_abs))


def generate_airfoil(
    spec: AirfoilTableSpec, path: str | Path, n_jobs: int = -1, backend: str = "loky"
) -> Path:
    """Build the 2-D table ``spec`` into ``path`` (written atomically).

    Parameters
    ----------
    spec : AirfoilTableSpec
        What to tabulate.
    path : str or Path
        The table file to write.
    n_jobs : int
        joblib workers (-1: all cores).
    backend : str
        joblib backend.

    Returns
    -------
    Path
    """
    path = Path(path)
    with joblib.parallel_config(backend=backend):
        rows = joblib.Parallel(n_jobs=n_jobs)(
            joblib.delayed(compute_row)(spec, float(m)) for m in spec.mach
        )
    values = np.stack(rows, axis=1)  # (side, s, u)
    attrs = {
        "table_version": spec.version,
        "spec": spec.to_json(),
        "package_version": __version__,
        "interpolation": json.dumps(
            {
                "scheme": "lagrange-uniform",
                "order": {"s": spec.order, "u": spec.order},
                "below_q_min": "constant",
            },
            sort_keys=True,
        ),
        "domain": json.dumps(spec.domain, sort_keys=True),
        "q_min": spec.q_min,
    }
    contents = schema2d.AirfoilTableContents(s=spec.s, u=spec.u, values=values, attrs=attrs)
    attrs["interpolation_error"] = json.dumps(measure_error(AirfoilKernelTable(contents), spec))
    tmp = path.with_name(path.name + ".tmp")
    schema2d.write(tmp, contents)
    os.replace(tmp, path)
    log.info("%s: written", path)
    return path


def relative_error(approx: np.ndarray, exact: np.ndarray) -> np.ndarray:
    """``|approx - exact| / |exact|`` (the 2-D kernel has no zeros in the domain)."""
    return np.abs(approx - exact) / np.abs(exact)


def random_points(spec: AirfoilTableSpec, count: int, seed: int) -> tuple[np.ndarray, ...]:
    """Random (x, kappa, mach): log-uniform |q| over the log axis, both signs,
    kappa in (0, 2], M uniform in (0, mach_max]."""
    rng = np.random.default_rng(seed)
    q = np.exp(rng.uniform(np.log(spec.q_min), np.log(spec.q_max), count))
    kappa = rng.uniform(0.01, 2.0, count)
    x = q / kappa * rng.choice([-1.0, 1.0], count)
    return x, kappa, rng.uniform(0.0, spec.mach_max, count)


def measure_error(table: AirfoilKernelTable, spec: AirfoilTableSpec, seed: int = 0) -> dict:
    """Relative error of the lookup against the direct kernel: at random points, and
    below q_min (where the constant rule applies), at |q| = q_min / 1000."""
    points = random_points(spec, spec.check_points, seed)
    error = relative_error(table.kbar2d(*points), kbar2d(*points))
    x, kappa, mach = random_points(spec, 200, seed + 1)
    tiny = np.sign(x) * 1e-3 * spec.q_min / kappa
    below = relative_error(table.kbar2d(tiny, kappa, mach), kbar2d(tiny, kappa, mach))
    return {
        "metric": "|F_table - F| / |F|",
        "points": spec.check_points,
        "seed": seed,
        "max": float(f"{error.max():.3g}"),
        "p99": float(f"{np.quantile(error, 0.99):.3g}"),
        "below_q_min": float(f"{below.max():.3g}"),
    }

"""Run the validation: every case, its figure, and the report ``validation.md``."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from houbolt_tables import load_table

from . import cases, plots, report

#: Reduced sizes of every case for a quick check of the whole run (``--quick``, the smoke
#: test): a few seconds, with every number the report quotes still defined.
QUICK = {
    "kernel": {"cases": ((0.5, 0.5),), "line_points": 60},
    "table_error": {"x_cells": 8, "kappa_cells": 4, "bridge_cells": 2, "rows_per_cell": 2},
    "scan": {"kappas": (0.0, 2.0), "machs": (0.0, 0.9), "strips": (0, 1), "points": 100},
    "small_kappa": {"kappas": (1e-3,), "strips": (0,), "machs": (0.5,)},
    "reach": {"points": 5},
    # N = 4, 16, 64 and 128 are quoted; N = 2 is left out, beyond first-order behaviour.
    "airfoil": {"boxes": (4, 8, 16, 32, 64, 128), "possio_boxes": (16, 32), "curve_points": 4},
    "steady_cla": {"aspect_ratios": (2.0,), "chordwise": 4},  # A = 2 is quoted
    "oscillatory": {"boxes": 4, "ks": (0.0, 0.5, 1.0)},
    "assembly_time": {"sizes": {100: (10, 5), 400: (20, 10)}, "panelaero_up_to": 100},
    "lookup": {"points": 10_000},
    "t_tail": {"chordwise": 4, "strips": 8, "tail_chordwise": 3},
    "sinking_tail": {"heights": (1e-2, 1e-4), "dihedrals": (1e-2, 1e-4)},
    "scheme2": {
        "boxes": (2, 4),
        "wake_lengths": (5.0, 10.0),
        "wake_boxes": (2,),
        "stations": (-1, 0, 1),
    },
}


def main(argv: list[str] | None = None) -> dict:
    """Make every figure into ``--out``, measure the rest, write ``validation.md``.

    Parameters
    ----------
    argv : list of str, optional
        The command line (``sys.argv[1:]`` if None): ``--out FOLDER`` (default: docs/),
        ``--quick`` (the reduced sizes of :data:`QUICK`).

    Returns
    -------
    dict
        Case name -> its result, with ``seconds`` (figure name -> seconds of its case and
        plot) and ``paths`` (figure name -> file, and ``report``).
    """
    parser = argparse.ArgumentParser(description="Regenerate docs/validation.md and its figures.")
    parser.add_argument(
        "--out", default=str(Path(__file__).resolve().parent.parent), help="folder (default: docs)"
    )
    parser.add_argument("--quick", action="store_true", help="reduced sizes, a few seconds")
    args = parser.parse_args(argv)
    sizes = QUICK if args.quick else {}
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    table = load_table()

    def run(name: str, case, *inputs):
        return case(*inputs, **sizes.get(name, {}))

    r: dict = {}
    seconds: dict[str, float] = {}
    paths: dict[str, Path] = {}
    for name in plots.FIGURES:
        t = time.perf_counter()
        r[name] = run(name, getattr(cases, name), table)
        if name == "table_error":  # the dense scan is drawn on the map
            r["scan"] = run("scan", cases.table_edge_scan, table)
            paths[name] = plots.table_error(r[name], r["scan"], table.version, out)
        else:
            paths[name] = getattr(plots, name)(r[name], out)
        seconds[name] = time.perf_counter() - t
        print(f"{plots.FIGURES[name]}: {seconds[name]:.1f} s", flush=True)
    r["small_kappa"] = run("small_kappa", cases.small_kappa, table)
    r["reach"] = run("reach", cases.reach, table)
    r["lookup"] = run("lookup", cases.lookup_timing, table)
    r["dlm"] = cases.doublet_lattice_strips(table)
    r["errata"] = cases.errata_numbers()
    total = time.perf_counter() - start
    paths["report"] = out / "validation.md"
    paths["report"].write_text(report.render(table, r, seconds, total))
    print(f"{paths['report']}: written, {total:.0f} s in all")
    return {**r, "seconds": seconds, "paths": paths}

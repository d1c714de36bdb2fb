"""Regenerate the validation report ``docs/validation.md`` and its six figures from the code.

What it computes
----------------
1. ``fig1_kernel.png``: the strip-averaged kernel F_n(X) by direct quadrature
   (``tablegen.kernel``) and by table lookup (``houbolt_tables.load_table().kbar``) for
   n = 0, 1, 3 at two (kappa, M), -8 <= X <= 8 strip widths.
2. ``fig2_table_error.png``: the shipped 3-D table's interpolation error over its
   domain, the worst |F_table - F| / (|F| + 0.01) over random (n, M) in each
   (log|X|, kappa) cell, both signs of X and the bridge |X| < 0.05 (n >= 1), with a
   dense scan of the near strips along the edges of the (kappa, M) domain.
3. ``fig3_airfoil.png``: the 2-D airfoil, convergence in the box count to Theodorsen
   (M = 0) and loads against an independent Galerkin solution of Possio's equation
   (``tests/data/possio_lift.csv``) at M = 0.5 and 0.7.
4. ``fig4_steady_cla.png``: steady lift slope of rectangular wings against aspect
   ratio, Richardson-extrapolated over spanwise refinement, with panelaero's vortex
   lattice on the same grids and the slender-wing and lifting-line limits.
5. ``fig5_oscillatory.png``: lift and moment of a pitching AR = 2 wing at M = 0.5,
   0 <= k <= 1, against panelaero's doublet lattice on the same boxes.
6. ``fig6_assembly_time.png``: matrix assembly time against box count, this package
   and panelaero, measured in the same run.

Besides the figures it measures the table at small kappa (against the kernel's
frequency-dependent part), the lookup speed (1e6 random points), the doublet lattice's
same-strip difference and the numbers behind the report's errata, and writes
``validation.md`` from the template ``TEMPLATE`` below: every number in the report is
filled in from this run. It reuses ``bench/run.py``'s wing layouts, the Theodorsen
closed form of ``tests/reference_possio.py`` and the printed Section VII tables of
``tests/test_guidance.py`` (which imports pytest).

How long it takes
-----------------
One to two minutes on the project's 2-core machine: measured 63 s with the machine
otherwise idle and 2 minutes while it was shared with other work (the report states the
time of the run that wrote it). Most of it is figure 6: panelaero's doublet lattice at
1,600 boxes (15 to 25 s for each of the two wings) and our swept 6,400-box assembly
(10 to 14 s). The smoke test ``tests/test_validate.py`` runs two figures on reduced
sizes in a few seconds.

How to run it
-------------
From the top of a checkout (``make validate`` does this with the project's venv)::

    python docs/validate.py              # writes docs/validation.md and docs/fig*.png
    python docs/validate.py --out /tmp/v # somewhere else

Needs matplotlib and panelaero (the ``plot`` and ``dev`` extras).
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import sys
import time
import warnings
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
for _path in (REPO, REPO / "tests"):  # the packages (uninstalled checkout), bench/, tests/
    if str(_path) not in sys.path:
        sys.path.insert(0, str(_path))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402
from matplotlib.ticker import FuncFormatter  # noqa: E402

import houbolt_tables  # noqa: E402
from houbolt_tables import (  # noqa: E402
    Airfoil,
    KernelTable,
    Planform,
    lift_coefficient,
    load_table,
    moment_coefficient,
    normalwash_matrix,
    richardson,
    rigid_modes,
    solve,
)

DPI = 110
METRIC = "|F_table - F| / (|F| + 0.01)"
FIGURES = {
    "kernel": "fig1_kernel.png",
    "table_error": "fig2_table_error.png",
    "airfoil": "fig3_airfoil.png",
    "steady_cla": "fig4_steady_cla.png",
    "oscillatory": "fig5_oscillatory.png",
    "assembly_time": "fig6_assembly_time.png",
}


def _metric(table_value: np.ndarray, direct: np.ndarray) -> np.ndarray:
    return np.abs(table_value - direct) / (np.abs(direct) + 0.01)


def _save(fig, out: Path, name: str) -> Path:
    path = out / name
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


# --------------------------------------------------------------------------------------
# 1. The kernel
# --------------------------------------------------------------------------------------


def kernel_figure(
    table: KernelTable,
    out: Path,
    *,
    cases: tuple[tuple[float, float], ...] = ((0.5, 0.5), (1.5, 0.8)),
    strips: tuple[int, ...] = (0, 1, 3),
    line_points: int = 400,
    marker_points: int = 10,
) -> dict:
    """Re and Im of F_n(X), direct quadrature (lines) and table lookup (markers), one
    panel per (n, case), X on a symlog axis (linear within |X| < 0.1).

    Returns the worst error of the markers against the direct kernel at the same X (the
    bridge's X = 0 marker, where the direct kernel is not defined, left out).
    """
    from tablegen.kernel import kbar_row

    start = time.perf_counter()
    fig, axes = plt.subplots(
        len(strips), len(cases), figsize=(11, 3.1 * len(strips) + 0.8), sharex=True, squeeze=False
    )
    x_min = table.domain["x"][0]
    worst = 0.0
    for col, (kappa, mach) in enumerate(cases):
        for row, n in enumerate(strips):
            ax = axes[row, col]
            near = 0.01 if n == 0 else 1e-3  # n = 0 is singular at X = 0
            side = np.geomspace(near, 8.0, line_points // 2)
            x_line = np.concatenate([-side[::-1], side])
            f_line = kbar_row(x_line, n, kappa, mach)
            side = np.geomspace(x_min, 8.0, marker_points)
            x_mark = np.concatenate([-side[::-1], side])
            if n > 0:  # the bridge through X = 0
                x_mark = np.sort(np.concatenate([x_mark, [-0.025, 0.0, 0.025]]))
            f_mark = table.kbar(x_mark, n, kappa, mach)
            check = x_mark != 0
            direct = kbar_row(x_mark[check], n, kappa, mach)
            worst = max(worst, _metric(f_mark[check], direct).max())
            for part, colour, name in ((np.real, "C0", "Re F"), (np.imag, "C3", "Im F")):
                ax.plot(x_line, part(f_line), color=colour, lw=1.4, label=f"{name}, direct")
                ax.plot(
                    x_mark,
                    part(f_mark),
                    "o",
                    mfc="none",
                    color=colour,
                    ms=6,
                    label=f"{name}, table",
                )
            if n == 0:  # clip the 1/X singularity to the range of the rest
                far = np.abs(x_line) > 0.3
                span = np.abs(np.concatenate([f_line.real[far], f_line.imag[far]])).max()
                ax.set_ylim(-1.3 * span, 1.3 * span)
                ax.text(
                    0.5,
                    0.04,
                    f"singular at X = 0 (clipped); tabulated for |X| >= {x_min:g}",
                    transform=ax.transAxes,
                    ha="center",
                    fontsize=8,
                )
            else:
                ax.axvspan(-x_min, x_min, color="0.9", zorder=0)
            ax.set_xscale("symlog", linthresh=0.1, linscale=1.0)
            ax.axhline(0.0, color="0.6", lw=0.6)
            ax.axvline(0.0, color="0.6", lw=0.6)
            ax.grid(True, alpha=0.3)
            ax.set_ylabel(f"F_{n}  (= rho U lambda^2 Kbar)")
            ax.set_title(f"n = {n}: kappa = {kappa:g}, M = {mach:g}", fontsize=10)
        axes[-1, col].set_xlabel("X = (x_downwash - x_load) / lambda  (strip widths, symlog)")
    axes[0, 0].legend(fontsize=8, ncol=2, loc="upper left")
    axes[1, 0].text(
        0.5,
        0.04,
        "grey: the bridge |X| < 0.05 (n >= 1)",
        transform=axes[1, 0].transAxes,
        ha="center",
        fontsize=8,
    )
    fig.suptitle(
        "Strip-averaged kernel: direct quadrature (lines) and table lookup (circles)",
        fontsize=11,
    )
    fig.tight_layout()
    path = _save(fig, out, FIGURES["kernel"])
    return {
        "path": path,
        "cases": cases,
        "worst": float(worst),
        "seconds": time.perf_counter() - start,
    }


# --------------------------------------------------------------------------------------
# 2. Interpolation error of the 3-D table
# --------------------------------------------------------------------------------------


def table_error_figure(
    table: KernelTable,
    out: Path,
    *,
    x_cells: int = 40,
    kappa_cells: int = 30,
    bridge_cells: int = 10,
    rows_per_cell: int = 16,
    points_per_cell: int = 2,
    seed: int = 0,
    scan: bool = True,
) -> dict:
    """Worst table error per (log|X|, kappa) cell over random (n, M), X < 0, X > 0 and
    the bridge; with ``scan``, also :func:`table_edge_scan`, whose region above 1e-5 is
    drawn on the map.

    Each kappa cell gets ``rows_per_cell`` random (kappa, n, M) rows (kappa uniform in
    the cell, n log-uniform over 0..n_max so that the near strips, where the kernel
    varies fastest, are well sampled, M uniform); each row holds ``points_per_cell``
    random X in every log|X| cell of both signs (and in every bridge cell, for n >= 1),
    all evaluated by one quadrature (``tablegen.kernel.kbar_row``).
    """
    from tablegen.kernel import kbar_row

    start = time.perf_counter()
    rng = np.random.default_rng(seed)
    dom = table.domain
    (x_lo, x_hi), (_, n_max), (k_lo, k_hi), (_, m_hi) = (
        dom["x"],
        dom["n"],
        dom["kappa"],
        dom["mach"],
    )
    bridge = dom.get("x_bridge", (0.0, 0.0))[1]
    u_edges = np.linspace(np.log(x_lo), np.log(x_hi), x_cells + 1)
    k_edges = np.linspace(k_lo, k_hi, kappa_cells + 1)
    b_edges = np.linspace(-bridge, bridge, bridge_cells + 1)
    worst = {
        "neg": np.zeros((kappa_cells, x_cells)),
        "pos": np.zeros((kappa_cells, x_cells)),
        "bridge": np.zeros((kappa_cells, bridge_cells)),
    }
    points = 0
    top = (0.0, None)  # worst error and its (X, n, kappa, M)
    cell = np.repeat(np.arange(x_cells), points_per_cell)
    bcell = np.repeat(np.arange(bridge_cells), points_per_cell)
    for j in range(kappa_cells):
        for _ in range(rows_per_cell):
            kappa = rng.uniform(k_edges[j], k_edges[j + 1])
            n = int(np.floor(np.exp(rng.uniform(0.0, np.log(n_max + 1.0))))) - 1
            mach = rng.uniform(0.0, m_hi)
            ax = np.exp(rng.uniform(u_edges[cell], u_edges[cell + 1]))
            xb = rng.uniform(b_edges[bcell], b_edges[bcell + 1]) if n > 0 and bridge else []
            x = np.concatenate([-ax, ax, xb])
            err = _metric(table.kbar(x, n, kappa, mach), kbar_row(x, n, kappa, mach))
            points += len(x)
            if err.max() > top[0]:
                top = (float(err.max()), (float(x[err.argmax()]), n, kappa, mach))
            m = len(ax)
            np.maximum.at(worst["neg"][j], cell, err[:m])
            np.maximum.at(worst["pos"][j], cell, err[m : 2 * m])
            if len(xb):
                np.maximum.at(worst["bridge"][j], bcell, err[2 * m :])

    fig, axes = plt.subplots(
        1, 3, figsize=(12, 5), gridspec_kw={"width_ratios": [4, 1.4, 4]}, sharey=True
    )
    norm = LogNorm(vmin=1e-10, vmax=1e-4)
    x_edges = np.exp(u_edges)
    panels = (
        (axes[0], x_edges, worst["neg"], "upstream, X < 0:  -X (strip widths, log)"),
        (axes[1], b_edges, worst["bridge"], "bridge |X| < 0.05, n >= 1:\nX (strip widths)"),
        (axes[2], x_edges, worst["pos"], "downstream, X > 0:  X (strip widths, log)"),
    )
    threshold = 1e-5
    for ax, edges, err, label in panels:
        mesh = ax.pcolormesh(edges, k_edges, np.maximum(err, 1e-12), norm=norm, cmap="viridis")
        for j, i in np.argwhere(err > threshold):  # outline each cell above the threshold
            ax.add_patch(
                Rectangle(
                    (edges[i], k_edges[j]),
                    edges[i + 1] - edges[i],
                    k_edges[j + 1] - k_edges[j],
                    fill=False,
                    edgecolor="r",
                    lw=1.5,
                )
            )
        ax.set_xlabel(label, fontsize=9)
    edge_scan = table_edge_scan(table) if scan else None
    if edge_scan and edge_scan["above"] and edge_scan["above"]["x"][0] > 0:
        hot = edge_scan["above"]
        axes[2].add_patch(
            Rectangle(
                (hot["x"][0], hot["k"][0]),
                hot["x"][1] - hot["x"][0],
                max(hot["k"][1] - hot["k"][0], 0.02),
                fill=False,
                edgecolor="r",
                ls="--",
                lw=1.2,
                label=f"dense scan above 1e-5:\n{_span('n', *hot['n'])}, {_span('M', *hot['m'])}",
            )
        )
        axes[2].legend(loc="lower left", fontsize=7, framealpha=0.9)
    for ax in (axes[0], axes[2]):
        ax.set_xscale("log")
    axes[0].invert_xaxis()
    axes[0].xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"-{v:g}"))
    axes[0].set_ylabel("kappa = omega lambda / U")
    axes[1].tick_params(axis="x", labelsize=8)
    bar = fig.colorbar(mesh, ax=axes, fraction=0.05, pad=0.02)
    bar.set_label(f"worst {METRIC} over n, M in the cell (red: 1e-5)")
    bar.ax.axhline(threshold, color="r", lw=2.5)
    fig.suptitle(
        f"Shipped table {table.version}: interpolation error ({points:,} points, "
        f"{kappa_cells * rows_per_cell} random (kappa, n, M) rows; red: above 1e-5)",
        fontsize=11,
    )
    path = _save(fig, out, FIGURES["table_error"])
    log_axis = max(worst["neg"].max(), worst["pos"].max())
    cells = worst["neg"].size + worst["pos"].size + worst["bridge"].size
    above = sum(int((w > threshold).sum()) for w in worst.values())
    # Where the cells above the threshold are: downstream X and kappa ranges (cell edges).
    hot = np.argwhere(worst["pos"] > threshold)
    where = None
    if len(hot):
        where = {
            "x": (float(x_edges[hot[:, 1].min()]), float(x_edges[hot[:, 1].max() + 1])),
            "kappa": (float(k_edges[hot[:, 0].min()]), float(k_edges[hot[:, 0].max() + 1])),
            "elsewhere": int(above - len(hot)),
        }
    return {
        "path": path,
        "points": points,
        "rows": kappa_cells * rows_per_cell,
        "cells": f"{x_cells} x {kappa_cells} per sign, {bridge_cells} x {kappa_cells} bridge",
        "worst_log_axis": float(log_axis),
        "worst_bridge": float(worst["bridge"].max()),
        "worst_upstream": float(worst["neg"].max()),
        "worst_downstream": float(worst["pos"].max()),
        "median_cell": float(np.median(np.concatenate([w.ravel() for w in worst.values()]))),
        "cells_above": above,
        "cells_total": cells,
        "above_where": where,
        "worst_point": top[1],
        "scan": edge_scan,
        "lowest_row": {
            "kappa": float(k_edges[1]),
            "median": float(np.median(np.concatenate([w[0] for w in worst.values()]))),
            "others": float(np.median(np.concatenate([w[1:].ravel() for w in worst.values()]))),
        },
        "seconds": time.perf_counter() - start,
    }


def table_edge_scan(
    table: KernelTable,
    *,
    kappas: tuple[float, ...] = (0.0, 0.5, 1.0, 1.5, 2.0),
    machs: tuple[float, ...] = (0.0, 0.15, 0.3, 0.45, 0.6, 0.9),
    strips: tuple[int, ...] = tuple(range(9)),
    points: int = 1500,
    threshold: float = 1e-5,
) -> dict:
    """The table's error on a dense X grid (``points`` log-spaced |X| per sign, 50 bridge
    points for n >= 1) along rows of the near strips at the edges and middle of the
    (kappa, M) domain, where random samples are sparse. Returns the worst error, where it
    is, and the ranges of n, X, kappa and M of the points above ``threshold``."""
    from tablegen.kernel import kbar_row

    start = time.perf_counter()
    dom = table.domain
    side = np.geomspace(dom["x"][0], dom["x"][1], points)
    bridge = dom.get("x_bridge", (0.0, 0.0))[1]
    top, hot = (0.0, None), []
    rows = 0
    for kappa in kappas:
        for mach in machs:
            for n in strips:
                x = np.concatenate([-side, side])
                if n > 0 and bridge:
                    x = np.concatenate([x, np.linspace(-bridge, bridge, 52)[1:-1]])
                err = _metric(table.kbar(x, n, kappa, mach), kbar_row(x, n, kappa, mach))
                rows += 1
                if err.max() > top[0]:
                    top = (float(err.max()), (float(x[err.argmax()]), n, kappa, mach))
                hot += [(float(xi), n, kappa, mach) for xi in x[err > threshold]]
    summary = None
    if hot:
        h = np.array(hot)
        summary = {
            key: (float(h[:, i].min()), float(h[:, i].max())) for i, key in enumerate("xnkm")
        }
        summary["points"] = len(hot)
    return {
        "worst": top[0],
        "worst_point": top[1],
        "rows": rows,
        "points": rows * 2 * points,
        "per_sign": points,
        "kappas": kappas,
        "machs": machs,
        "strips": (min(strips), max(strips)),
        "above": summary,
        "seconds": time.perf_counter() - start,
    }


def small_kappa_check(
    table: KernelTable,
    *,
    kappas: tuple[float, ...] = (1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2),
    strips: tuple[int, ...] = (0, 1, 5, 30),
    machs: tuple[float, ...] = (0.0, 0.5, 0.9),
) -> dict:
    """The table at small kappa, against the frequency-dependent part of the kernel:
    per kappa, the worst over rows of (n, M) of max_X |F_table - F| / max_X |F - F_steady|
    (F_steady the closed form at kappa = 0), on 60 log-spaced |X| of each sign. The
    error metric of the map, with its floor of 0.01, cannot see errors of this size."""
    from houbolt_tables.kernels.steady import steady_kbar
    from tablegen.kernel import kbar_row

    side = np.geomspace(table.domain["x"][0], table.domain["x"][1], 60)
    x = np.concatenate([-side, side])
    out = []
    for kappa in kappas:
        worst, metric = 0.0, 0.0
        for n in strips:
            for mach in machs:
                direct = kbar_row(x, n, kappa, mach)
                err = np.abs(table.kbar(x, n, kappa, mach) - direct)
                worst = max(worst, err.max() / np.abs(direct - steady_kbar(x, n, mach)).max())
                metric = max(metric, _metric(table.kbar(x, n, kappa, mach), direct).max())
        out.append({"kappa": kappa, "of_unsteady_part": worst, "metric": metric})
    return {"rows": out, "strips": strips, "machs": machs}


# --------------------------------------------------------------------------------------
# 3. The 2-D airfoil
# --------------------------------------------------------------------------------------


def airfoil_loads(table: KernelTable, boxes: int, k: float, mach: float = 0.0) -> np.ndarray:
    """[[CL heave, CL pitch], [CM heave, CM pitch]] of a chord-1 airfoil on ``boxes`` equal
    boxes: heave Z = b = 1/2, pitch one radian nose up about mid-chord, CM about mid-chord
    (as tests/test_airfoil.py and tests/reference_possio.py)."""
    grid = Airfoil(1.0).grid(boxes)
    x = grid.downwash_points[:, 0]
    w = np.column_stack([2j * k * 0.5 * np.ones_like(x), -1 - 2j * k * (x - 0.5)])
    with warnings.catch_warnings():  # coarse grids on purpose: no Section VII warning
        warnings.filterwarnings("ignore", message=".*Section VII", category=UserWarning)
        dcp = solve(grid, table, w, mach=mach, k=k, ref_chord=1.0)
    return np.array(
        [lift_coefficient(grid, dcp, 1.0), moment_coefficient(grid, dcp, 1.0, 1.0, 0.5)]
    )


def _possio_rows() -> list[dict]:
    import csv

    with open(REPO / "tests" / "data" / "possio_lift.csv") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def _possio_reference(mach: float) -> dict[float, np.ndarray]:
    """k -> [[CL heave, CL pitch], [CM heave, CM pitch]] of the Galerkin reference."""
    out: dict[float, np.ndarray] = {}
    for r in _possio_rows():
        if float(r["mach"]) != mach:
            continue
        loads = out.setdefault(float(r["k"]), np.zeros((2, 2), dtype=complex))
        column = 0 if r["motion"] == "heave" else 1
        loads[0, column] = complex(float(r["cl_re"]), float(r["cl_im"]))
        loads[1, column] = complex(float(r["cm_re"]), float(r["cm_im"]))
    return out


def airfoil_figure(
    table: KernelTable,
    out: Path,
    *,
    boxes: tuple[int, ...] = (2, 4, 8, 16, 32, 64, 128),
    ks: tuple[float, ...] = (0.5, 1.0),
    machs: tuple[float, ...] = (0.5, 0.7),
    possio_boxes: tuple[int, int] = (32, 64),
    curve_points: int = 20,
) -> dict:
    """(a) pitch CL against Theodorsen as the box count grows; (b) |CL| against k at
    M > 0, Richardson over ``possio_boxes``, with the Possio reference; (c) the relative
    error against the reference, one grid and Richardson."""
    from references.possio import theodorsen_loads

    start = time.perf_counter()
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.8))
    results: dict = {"convergence": {}, "possio": {}, "possio_boxes": possio_boxes}
    ax = axes[0]
    boxes = np.asarray(boxes)
    for i, k in enumerate(ks):
        exact = theodorsen_loads(k)["pitch"][0]
        cl = np.array([airfoil_loads(table, int(b), k)[0, 1] for b in boxes])
        err = np.abs(cl / exact - 1)
        rich = np.abs(richardson(cl[:-1], cl[1:]) / exact - 1)
        slope = np.polyfit(np.log(boxes[boxes >= 8]), np.log(err[boxes >= 8]), 1)[0]
        results["convergence"][k] = {
            "boxes": boxes.tolist(),
            "error": err.tolist(),
            "richardson": rich.tolist(),
            "slope": float(slope),
        }
        ax.loglog(boxes, err, "o-", color=f"C{i}", label=f"k = {k:g}, N boxes")
        ax.loglog(boxes[1:], rich, "s--", mfc="none", color=f"C{i}", label=f"k = {k:g}, Richardson")
    # geometric mean of the curves at N = boxes[2], so that the line lies between them
    mid = np.prod([results["convergence"][k]["error"][2] for k in ks]) ** (1 / len(ks))
    ax.loglog(boxes, mid * boxes[2] / boxes, ":", color="0.3", label="1/N")
    tail = results["convergence"][ks[0]]["richardson"][-1]
    ax.loglog(
        boxes[1:], 0.5 * tail * (boxes[-1] / boxes[1:]) ** 2, "-.", color="0.6", label="1/N^2"
    )
    ax.set_xlabel("boxes N along the chord")
    ax.set_ylabel("|CL / CL_Theodorsen - 1|  (pitch about mid-chord)")
    ax.set_title("(a) M = 0: convergence to Theodorsen", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.text(
        0.03,
        0.03,
        "Richardson 2 f(2N) - f(N) plotted at 2N",
        transform=ax.transAxes,
        fontsize=8,
    )

    coarse, fine = possio_boxes
    k_curve = np.linspace(0.05, 1.0, curve_points)
    for i, mach in enumerate(machs):
        reference = _possio_reference(mach)
        curve = np.array(
            [
                richardson(
                    airfoil_loads(table, coarse, k, mach), airfoil_loads(table, fine, k, mach)
                )
                for k in k_curve
            ]
        )
        colour = f"C{i + 2}"
        axes[1].plot(
            k_curve, np.abs(curve[:, 0, 1]), "-", color=colour, label=f"pitch, M = {mach:g}"
        )
        axes[1].plot(
            k_curve, np.abs(curve[:, 0, 0]), "--", color=colour, label=f"heave, M = {mach:g}"
        )
        kr = sorted(reference)
        want = np.array([reference[k] for k in kr])
        axes[1].plot(kr, np.abs(want[:, 0, 1]), "o", color=colour, mfc="none", ms=7)
        axes[1].plot(kr, np.abs(want[:, 0, 0]), "s", color=colour, mfc="none", ms=7)
        one = np.array([airfoil_loads(table, fine, k, mach) for k in kr])
        rich = richardson(np.array([airfoil_loads(table, coarse, k, mach) for k in kr]), one)
        # Worst over CL and CM of heave and pitch at each k.
        err_one = (np.abs(one - want) / np.abs(want)).reshape(len(kr), -1).max(axis=1)
        err_rich = (np.abs(rich - want) / np.abs(want)).reshape(len(kr), -1).max(axis=1)
        axes[2].semilogy(
            kr, err_one, "o:", color=colour, mfc="none", label=f"N = {fine}, M = {mach:g}"
        )
        axes[2].semilogy(
            kr, err_rich, "s-", color=colour, label=f"Richardson {coarse}->{fine}, M = {mach:g}"
        )
        results["possio"][mach] = {
            "k": kr,
            "error_one_grid": err_one.tolist(),
            "error_richardson": err_rich.tolist(),
        }
    axes[1].plot([], [], "ko", mfc="none", label="Possio reference: pitch")
    axes[1].plot([], [], "ks", mfc="none", label="Possio reference: heave")
    axes[1].set_xlabel("k = omega c / (2U)")
    axes[1].set_ylabel("|CL|  (per radian of pitch; per h/b of heave)")
    axes[1].set_title(f"(b) M > 0: Richardson {coarse}->{fine} boxes (lines)", fontsize=10)
    axes[1].grid(True, alpha=0.3)
    axes[1].legend(fontsize=8)
    axes[2].set_xlabel("k = omega c / (2U)")
    axes[2].set_ylabel("relative error, worst of CL, CM of heave and pitch")
    axes[2].set_title("(c) M > 0: error against the Possio reference", fontsize=10)
    axes[2].grid(True, which="both", alpha=0.3)
    axes[2].legend(fontsize=8)
    fig.tight_layout()
    results["path"] = _save(fig, out, FIGURES["airfoil"])
    results["seconds"] = time.perf_counter() - start
    return results


# --------------------------------------------------------------------------------------
# 4. Steady lift slope against aspect ratio
# --------------------------------------------------------------------------------------


def _max_strips(table: KernelTable, aspect_ratio: float, chordwise: int) -> int:
    """Most strips per half (a power of two) of a chord-1 rectangular half grid within the
    table's limits: image offsets up to 2S - 1 <= n_max, |X| < 2S/A <= x_max, and within-strip
    offsets eps / (2 lambda) >= x_min."""
    dom = table.domain
    fits = [
        int(s)
        for s in 2 ** np.arange(1, 12)
        if 2 * s - 1 <= dom["n"][1]
        and 2 * s / aspect_ratio <= dom["x"][1]
        and 0.5 / chordwise * 2 * s / aspect_ratio >= dom["x"][0]
    ]
    if not fits:
        raise ValueError(f"no half grid of A = {aspect_ratio:g} fits the table")
    return max(fits)


def _strips_text(rows: list[dict]) -> str:
    """'S = 32 strips per half (16 at A = 0.5)' from the rows of :func:`steady_cla_figure`."""
    counts = [r["strips"] for r in rows]
    main = max(set(counts), key=counts.count)
    others = [f"{r['strips']} at A = {r['aspect_ratio']:g}" for r in rows if r["strips"] != main]
    return f"S = {main}" + (f" ({', '.join(others)})" if others else "")


def _lift_slope(table: KernelTable, aspect_ratio: float, chordwise: int, spanwise: int) -> float:
    wing = Planform.rectangle(1.0, aspect_ratio / 2)
    grid = wing.grid(chordwise, spanwise, symmetric=True)
    dcp = solve(grid, table, -np.ones(grid.size), mach=0.0, k=0.0, ref_chord=1.0)
    return float(lift_coefficient(grid, dcp, 2 * wing.area).real)


def steady_cla_figure(
    table: KernelTable,
    out: Path,
    *,
    aspect_ratios: tuple[float, ...] = (0.5, 1.0, 2.0, 4.0, 8.0, 16.0),
    chordwise: int = 16,
) -> dict:
    """CL_alpha (per radian, M = 0) of chord-1 rectangular wings: symmetric half grids of
    S/2 and S strips (S the most the table allows), Richardson ``2 f(S) - f(S/2)``;
    panelaero's VLM on the full-span S-strip grid; slender-wing and lifting-line limits.
    The chordwise sensitivity is measured by repeating the extrapolation with twice the
    chordwise boxes."""
    from houbolt_tables.interop import panelaero

    start = time.perf_counter()
    rows = []
    for a in aspect_ratios:
        s = _max_strips(table, a, chordwise)
        coarse, fine = (_lift_slope(table, a, chordwise, m) for m in (s // 2, s))
        extrapolated = float(richardson(coarse, fine))
        c2 = 2 * chordwise
        s2 = _max_strips(table, a, c2)
        finer = float(richardson(*(_lift_slope(table, a, c2, m) for m in (s2 // 2, s2))))
        wing = Planform.rectangle(1.0, a / 2)
        grid = wing.grid(chordwise, s)  # full span: panelaero has no symmetry plane
        vlm = panelaero.normalwash_matrix(grid, mach=0.0, k=0.0, ref_chord=1.0)
        dcp = np.linalg.solve(vlm, -np.ones(grid.size)).real  # steady: real, held as complex
        theirs = float(grid.areas @ dcp / (2 * wing.area))
        rows.append(
            {
                "aspect_ratio": a,
                "strips": s,
                "coarse": coarse,
                "fine": fine,
                "richardson": extrapolated,
                "richardson_2x_chordwise": finer,
                "vlm": theirs,
                "vlm_difference": abs(fine - theirs) / abs(theirs),
                "helmbold": 2 * np.pi * a / (2 + np.sqrt(a * a + 4)),
                "lifting_line": 2 * np.pi * a / (a + 2),
                "slender": np.pi * a / 2,
            }
        )
    ar = np.array(aspect_ratios)
    dense = np.geomspace(ar.min() / 1.3, ar.max() * 1.3, 200)
    helmbold = 2 * np.pi * dense / (2 + np.sqrt(dense**2 + 4))
    fig, (ax, bx) = plt.subplots(
        2, 1, figsize=(7.5, 8), sharex=True, gridspec_kw={"height_ratios": [2.2, 1]}
    )
    col = {key: np.array([r[key] for r in rows]) for key in rows[0]}
    lines = (
        ("slender wing  pi A / 2", np.pi * dense / 2, ":"),
        ("lifting line  2 pi A / (A + 2)", 2 * np.pi * dense / (dense + 2), "--"),
        ("Helmbold  2 pi A / (2 + sqrt(A^2 + 4))", helmbold, "-."),
    )
    for label, values, style in lines:
        ax.plot(dense, values, style, color="0.45", label=label)
        bx.plot(dense, values / helmbold, style, color="0.45")
    h_at = col["helmbold"]
    markers = (
        ("richardson", "this package, Richardson 2 f(S) - f(S/2)", "o-", {"color": "C0"}),
        ("fine", "this package, S strips per half", "s", {"color": "C1", "mfc": "none", "ms": 8}),
        ("vlm", "panelaero VLM, same S-strip grid", "x", {"color": "k", "ms": 8}),
    )
    for key, label, style, kw in markers:
        ax.plot(ar, col[key], style, label=label, **kw)
        bx.plot(ar, col[key] / h_at, style, **kw)
    ax.plot([2.0], [2.474], "*", color="C3", ms=12, label="converged lifting surface, A = 2: 2.474")
    bx.plot([2.0], [2.474 / (2 * np.pi * 2 / (2 + np.sqrt(8)))], "*", color="C3", ms=12)
    ax.set_xscale("log")
    ax.set_ylim(0, 6.5)
    ax.set_ylabel("CL_alpha  (per radian)")
    ax.set_title(
        f"Steady lift slope of rectangular wings, M = 0\n{chordwise} chordwise boxes, "
        f"{_strips_text(rows)} strips per half",
        fontsize=10,
    )
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    bx.set_ylim(0.8, 1.15)
    bx.set_xlabel("aspect ratio A = span^2 / area")
    bx.set_ylabel("CL_alpha / Helmbold")
    bx.grid(True, which="both", alpha=0.3)
    bx.set_xticks(ar)
    bx.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    fig.tight_layout()
    path = _save(fig, out, FIGURES["steady_cla"])
    return {
        "path": path,
        "rows": rows,
        "chordwise": chordwise,
        "strips_text": _strips_text(rows),
        "vlm_difference": float(max(r["vlm_difference"] for r in rows)),
        "chordwise_change": float(
            max(abs(r["richardson_2x_chordwise"] / r["richardson"] - 1) for r in rows)
        ),
        "seconds": time.perf_counter() - start,
    }


# --------------------------------------------------------------------------------------
# 5. Oscillatory loads of an AR = 2 wing against the doublet lattice
# --------------------------------------------------------------------------------------


def _coefficients(grid, dcp, area: float, axis: float) -> np.ndarray:
    return np.array(
        [
            lift_coefficient(grid, dcp, area),
            moment_coefficient(grid, dcp, area, 1.0, x_axis=axis),
        ]
    )


def oscillatory_figure(
    table: KernelTable,
    out: Path,
    *,
    mach: float = 0.5,
    boxes: int = 12,
    ks: tuple[float, ...] = tuple(np.round(np.linspace(0.0, 1.0, 11), 10)),
) -> dict:
    """Pitch (about mid-chord) and heave of a chord-1, AR = 2 rectangular wing: this
    package and panelaero's VLM + DLM (quartic) on the same full-span grid of ``boxes``
    chordwise x ``boxes`` spanwise boxes per half, and this package's Richardson estimate
    from half grids of ``boxes`` and ``2 boxes`` per side (the discretization error)."""
    from houbolt_tables.interop import panelaero

    start = time.perf_counter()
    axis = 0.5
    wing = Planform.rectangle(1.0, 1.0)
    area = 2 * wing.area
    ks = np.asarray(ks, dtype=float)
    grid = wing.grid(boxes, boxes)
    w = [rigid_modes(grid, x_axis=axis).downwash(k, 1.0) for k in ks]
    stack = normalwash_matrix(grid, table, mach=mach, k=ks, ref_chord=1.0)[0]
    ours = np.array(
        [
            _coefficients(grid, np.linalg.solve(a, wk), area, axis)
            for a, wk in zip(stack, w, strict=True)
        ]
    )
    theirs = []
    for k, wk in zip(ks, w, strict=True):
        a = panelaero.normalwash_matrix(grid, mach=mach, k=k, ref_chord=1.0)
        theirs.append(_coefficients(grid, np.linalg.solve(a, wk), area, axis))
    theirs = np.array(theirs)
    levels = []
    for b in (boxes, 2 * boxes):
        half = wing.grid(b, b, symmetric=True)
        wh = [rigid_modes(half, x_axis=axis).downwash(k, 1.0) for k in ks]
        sh = normalwash_matrix(half, table, mach=mach, k=ks, ref_chord=1.0)[0]
        levels.append(
            np.array(
                [
                    _coefficients(half, np.linalg.solve(a, wk), area, axis)
                    for a, wk in zip(sh, wh, strict=True)
                ]
            )
        )
    converged = richardson(*levels)
    rel = np.abs(ours - theirs) / np.abs(theirs)
    moving = ks > 0  # heave gives no load at k = 0
    fig, axes = plt.subplots(3, 2, figsize=(11, 9.5), sharex=True)
    for col, (row, name) in enumerate(((0, "CL"), (1, "CM (mid-chord, nose up)"))):
        axes[0, col].plot(ks, np.abs(ours[:, row, 1]), "-", color="C0", label="this package")
        axes[0, col].plot(
            ks,
            np.abs(theirs[:, row, 1]),
            "o",
            color="C1",
            mfc="none",
            ms=7,
            label="panelaero DLM (same boxes)",
        )
        axes[0, col].plot(
            ks,
            np.abs(converged[:, row, 1]),
            "--",
            color="0.4",
            label=f"this package, Richardson {boxes}->{2 * boxes}",
        )
        axes[1, col].plot(ks, np.degrees(np.angle(ours[:, row, 1])), "-", color="C0")
        axes[1, col].plot(
            ks, np.degrees(np.angle(theirs[:, row, 1])), "o", color="C1", mfc="none", ms=7
        )
        axes[1, col].plot(ks, np.degrees(np.angle(converged[:, row, 1])), "--", color="0.4")
        # k = 0 (both codes are the vortex lattice, round-off apart) is left out: stated
        # in the panel instead.
        axes[2, col].semilogy(ks[moving], rel[moving, row, 1], "o-", color="C0", label="pitch")
        axes[2, col].semilogy(
            ks[moving], rel[moving, row, 0], "s--", color="C2", mfc="none", label="heave"
        )
        axes[0, col].set_ylabel(f"|{name}|  (per radian)", fontsize=9)
        axes[1, col].set_ylabel(f"phase of {name.split()[0]}  (deg, + leads)", fontsize=9)
        axes[2, col].set_ylabel(f"|ours - DLM| / |DLM|, {name.split()[0]}", fontsize=9)
        axes[2, col].set_xlabel("k = omega c / (2U)")
        if not moving.all():
            axes[2, col].text(
                0.02,
                0.9,
                f"k = 0: {rel[~moving, row, 1].max():.1g} (both the vortex lattice)",
                transform=axes[2, col].transAxes,
                fontsize=8,
            )
        axes[0, col].set_title(f"pitch about mid-chord: {name}", fontsize=10)
    for ax in axes.ravel():
        ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    axes[2, 0].legend(fontsize=8)
    fig.suptitle(
        f"Rectangular wing, aspect ratio 2, M = {mach:g}: {boxes} x {boxes} boxes per half span "
        f"({grid.size} boxes)",
        fontsize=11,
    )
    fig.tight_layout()
    path = _save(fig, out, FIGURES["oscillatory"])
    spread = np.abs(converged - ours) / np.abs(converged)
    return {
        "path": path,
        "boxes": grid.size,
        "layout": f"{boxes} x {2 * boxes}",
        "pair": f"{boxes} x {boxes} and {2 * boxes} x {2 * boxes}",
        "max_difference_pitch": float(rel[:, :, 1].max()),
        "max_difference_heave": float(rel[moving, :, 0].max()),
        "difference_at_k1": float(rel[-1].max()),
        "difference_at_k0": float(rel[~moving, :, 1].max()) if not moving.all() else None,
        "k_max": float(ks.max()),
        "discretization": float(spread[moving].max()),
        "cla": float(ours[0, 0, 1].real),
        "cla_converged": float(converged[0, 0, 1].real),
        "seconds": time.perf_counter() - start,
    }


# --------------------------------------------------------------------------------------
# 6. Assembly time
# --------------------------------------------------------------------------------------


def _best_time(func, repeat: int = 2, single_above: float = 5.0) -> float:
    """Best of ``repeat`` calls (one call if the first takes longer than ``single_above``)."""
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        func()
        best = min(best, time.perf_counter() - t)
        if best > single_above:
            break
    return best


def assembly_time_figure(
    table: KernelTable,
    out: Path,
    *,
    sizes: dict[int, tuple[int, int]] | None = None,
    panelaero_up_to: int = 1600,
) -> dict:
    """``normalwash_matrix`` of full-span rectangular and tapered swept wings at M = 0.5,
    k = 0.5 (bench/run.py's ``SIZES`` and ``WINGS``) and panelaero's VLM + DLM (quartic)
    on the same boxes, up to ``panelaero_up_to`` boxes."""
    from bench.run import SIZES, WINGS
    from houbolt_tables.interop import panelaero

    start = time.perf_counter()
    sizes = SIZES if sizes is None else sizes
    results: dict = {}
    for name, (description, shape) in WINGS.items():
        rows = []
        for boxes, (chordwise, spanwise) in sizes.items():
            grid = Planform.trapezoid(*shape).grid(chordwise, spanwise)
            row = {
                "boxes": grid.size,
                "seconds": _best_time(
                    lambda grid=grid: normalwash_matrix(grid, table, mach=0.5, k=0.5, ref_chord=1.0)
                ),
            }
            if boxes <= panelaero_up_to:
                t = time.perf_counter()
                panelaero.normalwash_matrix(grid, mach=0.5, k=0.5, ref_chord=1.0)
                row["panelaero_seconds"] = time.perf_counter() - t
                row["ratio"] = row["panelaero_seconds"] / row["seconds"]
            rows.append(row)
        results[name] = {"wing": description, "sizes": rows}
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    styles = {"uniform": ("C0", "o"), "swept": ("C1", "s")}
    short = {"uniform": "rectangle", "swept": "taper 0.4, swept 30 deg"}
    for name, data in results.items():
        colour, marker = styles.get(name, ("C2", "^"))
        n = np.array([r["boxes"] for r in data["sizes"]])
        t = np.array([r["seconds"] for r in data["sizes"]])
        ax.loglog(n, t, marker + "-", color=colour, label=f"this package: {short.get(name, name)}")
        pa = [
            (r["boxes"], r["panelaero_seconds"]) for r in data["sizes"] if "panelaero_seconds" in r
        ]
        if pa:
            pn, pt = np.array(pa).T
            ax.loglog(
                pn,
                pt,
                marker + "--",
                color=colour,
                mfc="none",
                ms=8,
                label=f"panelaero VLM + DLM: {short.get(name, name)}",
            )
    all_n = np.array([r["boxes"] for r in results["uniform"]["sizes"]])
    anchor = [r for r in results["uniform"]["sizes"] if "panelaero_seconds" in r][-1]
    ax.loglog(
        all_n,
        anchor["panelaero_seconds"] * (all_n / anchor["boxes"]) ** 2,
        ":",
        color="0.4",
        label="N^2 (through panelaero)",
    )
    last = results["uniform"]["sizes"][-1]
    ax.loglog(
        all_n,
        last["seconds"] * (all_n / last["boxes"]) ** 2,
        "-.",
        color="0.6",
        label="N^2 (through ours, uniform)",
    )
    ax.set_xlabel("boxes N (full span)")
    ax.set_ylabel("assembly time of one matrix  (s)")
    ax.set_title(
        "Normalwash matrix assembly, M = 0.5, k = 0.5, measured in the same run", fontsize=10
    )
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    results["path"] = _save(fig, out, FIGURES["assembly_time"])
    results["seconds"] = time.perf_counter() - start
    return results


# --------------------------------------------------------------------------------------
# Other measurements: lookup speed, the doublet lattice's same-strip entries, the errata
# --------------------------------------------------------------------------------------


def lookup_timing(table: KernelTable, points: int = 1_000_000) -> dict:
    """Seconds for ``points`` random lookups, each with its own (x, n, kappa, M), and with
    one (kappa, M) shared by all (as bench/run.py)."""
    from tablegen import TableSpec
    from tablegen.strip.generate import random_points

    spec = TableSpec.from_json(table.attrs["spec"])
    x, n, kappa, mach = random_points(spec, points, seed=1)
    t = time.perf_counter()
    table.kbar(x, n, kappa, mach)
    random = time.perf_counter() - t
    t = time.perf_counter()
    table.kbar(x, n, 0.5 * spec.kappa_max, 0.5 * spec.mach_max)
    shared = time.perf_counter() - t
    return {"points": points, "random_seconds": random, "shared_seconds": shared}


def doublet_lattice_strips(table: KernelTable, mach: float = 0.5) -> dict:
    """Entry-by-entry difference from panelaero's VLM + DLM (quartic) on a 4 x 16 full-span
    grid (AR 4), on the load strip and off it, at strip reduced frequencies 0.25 and 0.5."""
    from houbolt_tables.interop import panelaero

    grid = Planform.rectangle(1.0, 2.0).grid(4, 8)
    lam = grid.strip_width
    same = grid.strip[:, None] == grid.strip[None, :]
    out = {}
    for kappa in (0.25, 0.5):
        a = normalwash_matrix(grid, table, mach=mach, k=kappa / (2 * lam), ref_chord=1.0)
        d = panelaero.normalwash_matrix(grid, mach=mach, k=kappa / (2 * lam), ref_chord=1.0)
        rel = np.abs(a - d) / np.abs(d)
        out[kappa] = {"same": float(rel[same].max()), "off": float(rel[~same].max())}
    return out


def errata_numbers(table: KernelTable) -> dict:
    """The numbers behind the errata table: what each printed form would change."""
    from scipy.special import sici
    from test_guidance import BOX, BOX_MISPRINTS, STRIP, STRIP_ROW_HIGH, K

    from houbolt_tables.aero.guidance import recommend_grid
    from houbolt_tables.kernels.airfoil import incompressible
    from houbolt_tables.kernels.steady import steady_kbar
    from tablegen.kernel import kbar, wake_constant

    out: dict = {}
    # 1. eq 62a: the printed phase e^{-i kappa x1} instead of e^{+i kappa x1} multiplies F
    #    by e^{-2 i kappa x1}.
    x1, n, kappa, mach = 1.5, 0, 0.5, 0.5
    f = complex(kbar(-x1, n, kappa, mach))
    printed = f * np.exp(-2j * kappa * x1)
    out["phase"] = {"point": (-x1, n, kappa, mach), "error": abs(printed - f) / abs(f)}
    # 2. eqs 60/61b: C_0 = -2/pi against the exact wake constant, and what that does to F
    #    downstream (F = e^{-i kappa X} (C_0 - Q), so dF = dC_0 e^{-i kappa X}).
    kappas = np.array([0.05, 0.1, 0.2, 0.5, 1.0, 2.0])
    exact = wake_constant(0, kappas)
    out["wake"] = {
        "kappa": kappas.tolist(),
        "error": (np.abs(-2 / np.pi - exact) / np.abs(exact)).tolist(),
        "of_approximation": (np.abs(-2 / np.pi - exact) / (2 / np.pi)).tolist(),
    }
    xw, kw, mw = 2.5, 1.0, 0.8
    fw = complex(kbar(xw, 0, kw, mw))
    out["wake_f"] = {
        "point": (xw, 0, kw, mw),
        "error": abs(-2 / np.pi - float(wake_constant(0, kw))) / abs(fw),
    }
    # 3. eq 68 with its radical as printed, sqrt((X^2 + 1/4)/X), and as corrected,
    #    sqrt(X^2 + 1/4)/X, against the package's closed form (M = 0, n = 0).
    xs = np.array([-3.0, -1.0, -0.2, 0.1, 0.5, 1.5, 4.0])
    corrected = -(1 + np.sqrt(xs**2 + 0.25) / xs) / np.pi
    ours = steady_kbar(xs, 0, 0.0)
    xp = 1.5
    printed68 = -(1 + np.sqrt((xp**2 + 0.25) / xp)) / np.pi
    out["eq68"] = {
        "corrected_vs_package": float(np.max(np.abs(corrected - ours) / np.abs(ours))),
        "printed_error": abs(printed68 - float(steady_kbar(xp, 0, 0.0)))
        / abs(float(steady_kbar(xp, 0, 0.0))),
        "x": xp,
    }
    # eq 67: Ci of a negative argument. With Ci on its principal branch (Ci(-t) = Ci(t) +
    # i pi) the printed form is the package's E1 form; with the real Ci of a table it is not.
    xn, kn = np.array([-2.0, -0.7, -0.2]), 1.0
    si, ci = sici(kn * np.abs(xn))
    si = -si  # Si is odd
    ours67 = incompressible(xn, kn)

    def eq67(ci_value):
        return (-1 + 1j * kn * xn * np.exp(-1j * kn * xn) * (ci_value + 0.5j * np.pi + 1j * si)) / (
            2 * np.pi * xn
        )

    # The E1 form itself against a direct quadrature of the M = 0 kernel upstream:
    # F2D(X) = (1/2pi) e^{-i kappa X} Int_{|X|}^inf e^{-i kappa t} / t^2 dt for X < 0.
    from scipy.integrate import quad

    def direct(x):
        re = quad(lambda t: t**-2.0, -x, np.inf, weight="cos", wvar=kn)[0]
        im = quad(lambda t: t**-2.0, -x, np.inf, weight="sin", wvar=kn)[0]
        return np.exp(-1j * kn * x) * (re - 1j * im) / (2 * np.pi)

    quadrature = np.array([direct(x) for x in xn])
    out["eq67"] = {
        "direct": float(np.max(np.abs(quadrature - ours67) / np.abs(ours67))),
        "principal": float(np.max(np.abs(eq67(ci + 1j * np.pi) - ours67) / np.abs(ours67))),
        "even": float(np.max(np.abs(eq67(ci) - ours67) / np.abs(ours67))),
        "x": xn.tolist(),
        "kappa": kn,
    }
    # Section VII's tables: printed against the report's own formulas.
    box = []
    for (m, k), _ in sorted(BOX_MISPRINTS.items()):
        printed_value = BOX[m][K.index(k)]
        value = recommend_grid(k, m, 1.0)["max_box_length"]
        box.append({"mach": m, "k": k, "printed": printed_value, "formula": value})
    strip_row = []
    for m, values in sorted(STRIP.items()):
        printed_value = values[K.index(STRIP_ROW_HIGH)]
        value = recommend_grid(STRIP_ROW_HIGH, m, 1.0)["max_strip_width"]
        strip_row.append({"mach": m, "printed": printed_value, "formula": value})
    out["box"] = box
    out["strip_row"] = strip_row
    out["strip_k"] = STRIP_ROW_HIGH
    return out


# --------------------------------------------------------------------------------------
# The report
# --------------------------------------------------------------------------------------

TEMPLATE = """\
# Validation report

Generated by `docs/validate.py` (`make validate`) on {date}: houbolt-tables {version},
kernel table {table_version} (2-D table {table2d_version}); Python {python}, numpy {numpy},
matplotlib {matplotlib}, panelaero {panelaero}; {cpus} cores. The run took **{total}**
(figures {figure_times}). Every number below was measured in that run and written here
by the script; rerun it to regenerate this file and the figures.

{summary_table}

## 1. The kernel

![The strip-averaged kernel, direct and tabulated](fig1_kernel.png)

The strip-averaged kernel F_n(X) = rho U lambda^2 Kbar, real part blue, imaginary part
red, for the load strip (n = 0, top row) and the strips 1 and 3 away, at
(kappa, M) = {kernel_cases} (columns), from X = -8 to 8 strip widths on a symlog axis
(linear within |X| < 0.1). Lines are the direct quadrature (`tablegen.kernel.kbar_row`),
circles the table lookup (`load_table().kbar`). What to look at: the circles sit on the
lines everywhere, including the three bridge points X = -0.025, 0, 0.025 for n >= 1
(grey band), where the table interpolates through X = 0: off the load strip the kernel
is smooth there. On the load strip F_0 grows like 1/X at the load (its finite part;
clipped here) and is tabulated only for |X| >= {x_min:g}. Upstream the kernel decays,
with acoustic ripples at M = 0.8; downstream it settles into the wake's oscillation
C_n e^(-i kappa X). Worst circle against the direct kernel at the same X: {kernel_worst}
(`{metric}`).

## 2. Interpolation error of the shipped table

![Interpolation error map](fig2_table_error.png)

The worst error `{metric}` of the shipped table {table_version} in each cell of a map
over ({table_grid}), from {table_rows} random (kappa, n, M) rows, {table_points} points in
all: kappa uniform in its cell, n log-uniform over 0..{n_max:g} (so the near strips, where
the kernel varies fastest, are well sampled), M uniform over 0..{m_max:g}, two random X
per cell and row. Left: upstream, X < 0, with -X on a log axis running towards the load;
middle: the bridge |X| < {x_min:g} (n >= 1 only), linear in X; right: downstream, X > 0.
The red line on the colour bar is 1e-5; red squares outline the cells above it, and the
dashed red box (if any) is where the dense scan below finds errors above 1e-5. What to
look at: almost all of the map is between 1e-9 and 1e-6 (median cell {table_median});
worst {table_worst_up} upstream, {table_worst_bridge} in the bridge (no seam where it
meets the log axis at |X| = {x_min:g}), {table_worst_down} downstream. {table_verdict}
The upstream error falls with distance, as the kernel does; downstream it is largest
where the wake's oscillation is fastest (large kappa).

{scan_sentence}

{small_kappa_sentence}

## 3. Two-dimensional airfoil

![Airfoil convergence and Possio comparison](fig3_airfoil.png)

(a) Pitch about mid-chord at M = 0: the relative error of CL against Theodorsen's closed
form as the chord is cut into N = {airfoil_boxes} equal boxes (`Airfoil(1).grid(N)`), at
k = 0.5 and 1, with a 1/N line and the Richardson points 2 f(2N) - f(N) (plotted at 2N,
with a 1/N^2 line). What to look at: the error lines run parallel to 1/N (fitted slopes
{slope_05} and {slope_1} over N >= 8): Scheme I is first order in the box size. At
k = 0.5 the error is {err_05_list} at N = 4, 16, 64; at k = 1 {err_1_list}. Richardson
removes the first-order term and falls like 1/N^2: {rich64_1} at k = 1 from N = 32 and
64. The coarsest grids are beyond Section VII's guidance at k = 1 (boxes longer than
pi c/(12 k)); they are shown on purpose.
(b) M = 0.5 and 0.7 (the 2-D Possio table): |CL| of pitch (solid, per radian) and heave
(dashed, per h/b = 1) against k, Richardson over {possio_pair} boxes, with the values of
an independent Galerkin solution of Possio's equation (tests/data/possio_lift.csv, open
markers). (c) The relative error against that reference, the worst of CL and CM of heave
and pitch at each k, for {possio_fine} boxes alone and for Richardson. What to look at:
the curves pass through the markers; the single-grid error ({possio_one} worst, growing
with k and M as the wavelengths shorten) falls to {possio_rich} with Richardson.

## 4. Steady lift slope against aspect ratio

![CL_alpha against aspect ratio](fig4_steady_cla.png)

CL_alpha per radian at M = 0 of chord-1 rectangular wings, A = {ar_list}, on symmetric
half grids of {cla_chordwise} chordwise boxes and S/2 and S strips per half, {cla_strips},
the most that stay inside the table's limits (image offsets up to 2S - 1 <= {n_max:g},
|X| <= {x_max:g} strip widths), extrapolated as 2 f(S) - f(S/2) (filled circles). The
open squares are the S-strip values themselves and the crosses panelaero's vortex lattice
on the same (full-span) grid: the two matrices are identical, and the lift slopes agree
to {vlm_difference} relative. Lines: the slender-wing limit pi A / 2 (valid as A -> 0),
the lifting-line value 2 pi A / (A + 2) and Helmbold's 2 pi A / (2 + sqrt(A^2 + 4));
the star is the converged lifting-surface value 2.474 at A = 2 (the reference of
tests/test_loads.py). The lower panel divides everything by Helmbold's formula. What to
look at: the extrapolated values ({cla_values}) follow the slender-wing line at small A
and approach lifting-line theory from below as A grows, {cla_helmbold} of Helmbold's
formula; at A = 2 the extrapolation gives {cla_ar2} against 2.474. The unextrapolated
S-strip values are {cla_strip_error} high (the first-order spanwise error, largest at
small A). Twice the chordwise boxes change the extrapolated values by at most
{cla_chordwise_change}. (Steady matrices use the exact closed form, not the table.)

## 5. Oscillatory loads of an AR = 2 wing

![Oscillatory lift and moment against k](fig5_oscillatory.png)

A chord-1 rectangular wing of aspect ratio 2 at M = 0.5 pitching about its mid-chord,
k = omega c / (2U) from 0 to {osc_kmax:g}: |CL| and |CM| (mid-chord, nose up, per radian)
in the top row, their phase in the middle (positive: leading the motion), and at the
bottom the relative difference from panelaero's VLM + DLM (quartic) on the same
{osc_layout} full-span grid ({osc_boxes} boxes), for pitch and for heave (Z = 1). Lines:
this package on that grid; circles: panelaero; dashed: this package's Richardson
estimate from {osc_pair} boxes per half (symmetric half grids). What to look at: the two
codes agree to {osc_pitch} in pitch and {osc_heave} in heave ({osc_k1} at k = {osc_kmax:g},
{osc_k0} at k = 0, where both are the vortex lattice); the difference grows with k. It
is small beside the discretization error of the grid itself, up to {osc_discretization}
between the grid and the Richardson estimate. The codes differ only on the load strip,
where the doublet lattice fits the kernel across the strip by a polynomial and this
package uses the exact strip average: entry by entry, on a 4 x 16 grid at M = 0.5,
same-strip entries differ by {dlm_same_025} at kappa = 0.25 and {dlm_same_05} at 0.5,
off-strip entries by at most {dlm_off}. Steady lift slope at M = 0.5: {osc_cla} on this
grid, {osc_cla_converged} extrapolated.

## 6. Assembly time

![Assembly time against box count](fig6_assembly_time.png)

Time to build one normalwash matrix at M = 0.5, k = 0.5 (best of two runs, or one where
the first took over 5 s) for the full-span wings of bench/run.py, a chord-1 rectangle of
semispan 1 and a taper-0.4 wing swept 30 deg at the leading edge, N = {asm_sizes} boxes,
against panelaero's `VLM.calc_Ajj + DLM.calc_Ajj(quartic)` on the same boxes up to
{asm_pa_max} (one run each), with N^2 lines. What to look at: panelaero follows N^2 (it
evaluates every entry); the rectangle looks up only its distinct offsets and grows more
slowly than N^2 until the N^2 filling of the matrix dominates ({asm_uniform_6400} at
6,400 boxes); the swept wing's offsets do not repeat, one lookup per entry, and it grows
like N^2 ({asm_swept_6400} at 6,400). At 1,600 boxes this package is {asm_ratio_uniform}
times (rectangle) and {asm_ratio_swept} times (swept) faster than panelaero.

{asm_table}

## The report's errata, as this package treats them

the project's design notes (where the report text is wrong or approximate), and the misprints of
Section VII's grid tables that tests/test_guidance.py names (printed values taken from
that file); the last column is measured in this run.

{errata_table}

{eq67_note}

## Known limits

- Planar surfaces only: no dihedral, no non-planar interference (coplanar surfaces can
  be combined with `BoxGrid.combine`).
- Subsonic: M <= {m_max:g}, the table's Mach range.
- Table domains (tables/README.md): the 3-D table covers {x_min:g} <= |X| <= {x_max:g}
  strip widths (both signs) for n = 0..{n_max:g}, the bridge |X| < {x_min:g} for n >= 1,
  0 <= kappa = omega lambda / U <= {k_max:g} and 0 <= M <= {m_max:g}; the 2-D table
  kappa |X| <= {q_max:g}. Outside them a `ValueError` says what to change (nothing is
  extrapolated): in practice at most {n_max:g} strip offsets (a symmetric half grid of S
  strips has image offsets up to 2S - 1), a chord of at most {x_max:g} strip widths,
  boxes no more slender than eps >= {eps_min:g} lambda, and strips no wider than
  lambda <= {half_k_max:g} c / k (kappa = 2 k lambda / c <= {k_max:g}).
- Table accuracy: {accuracy_sentence} At small kappa the frequency-dependent part of
  the kernel is off by up to {small_kappa_worst} (section 2).
- Scheme I converges at first order in the box size (section 3: fitted slopes
  {slope_05} and {slope_1}); use `richardson` over two refinements.
- Same-strip matrix entries differ from the doublet lattice by up to {dlm_same_05}
  (kappa = 0.5; {dlm_same_025} at 0.25): the doublet lattice's spanwise fit
  across the strip is the approximate one; loads differ by {osc_max} or less (section 5).
- Lookup speed: {lookup_points:,} random lookups with a different (kappa, M) per point
  take {lookup_random}, with one (kappa, M) shared by all points, as in a matrix,
  {lookup_shared}. The 0.5 s target of issue 2 for the random case is not met without
  a compiled kernel.
"""

SUMMARY = (
    ("check", "result"),
    (
        "3-D table against the direct kernel ({table_points} random points, `{metric}`)",
        "worst {table_worst_log} on the log\\|X\\| axis, {table_worst_bridge} in the bridge; "
        "{table_cells_above} of {table_cells} cells above 1e-5; dense edge scan: worst "
        "{scan_worst}",
    ),
    (
        "2-D airfoil, M = 0, pitch CL against Theodorsen, N = 2..128 boxes",
        "first order (fitted slopes {slope_05}, {slope_1} at k = 0.5, 1); N = 64: "
        "{err64_05}, {err64_1}; Richardson 64 -> 128: {rich128_05}, {rich128_1}",
    ),
    (
        "2-D airfoil, M = 0.5 and 0.7, against the Possio (Galerkin) reference",
        "Richardson {possio_pair}: worst {possio_rich} ({possio_fine} boxes alone: {possio_one})",
    ),
    (
        "steady CL_alpha, A = {ar_list}, against panelaero's VLM on the same grids",
        "equal to {vlm_difference} relative; A = 2 extrapolated {cla_ar2} (converged "
        "lifting surface: 2.474)",
    ),
    (
        "AR 2 wing, M = 0.5, 0 <= k <= {osc_kmax:g}, against panelaero's DLM, same "
        "{osc_boxes} boxes",
        "pitch CL and CM within {osc_pitch}, heave within {osc_heave}",
    ),
    (
        "matrix assembly at 1,600 boxes (M = 0.5, k = 0.5)",
        "rectangle {asm_uniform_1600} ({asm_ratio_uniform}x faster than panelaero), swept "
        "{asm_swept_1600} ({asm_ratio_swept}x)",
    ),
    (
        "1e6 random lookups (own kappa, M per point / shared)",
        "{lookup_random} / {lookup_shared}",
    ),
)

ERRATA = (
    ("where", "as printed", "as treated here", "what the printed form would change"),
    (
        "eq (62a), also (55)",
        "phase e^(-i omega x1/U) for X = -x1 < 0",
        "e^(+i omega x1/U) (`tablegen.kernel`, eq 62a corrected)",
        "F multiplied by e^(-2 i kappa x1): {phase_error} relative error at "
        "(X, n, kappa, M) = {phase_point}",
    ),
    (
        "eqs (60), (61b)",
        "wake constant of the load strip C_0 = -2/pi (its small-kappa value)",
        "exact C_0, the finite part of eq 59 (`tablegen.kernel.wake_constant`)",
        "\\|-2/pi - C_0\\| / \\|C_0\\| = {wake_list} at kappa = {wake_kappas} "
        "({wake_list_approx} of 2/pi, as errata lists often quote it); at (X, n, kappa, M) = "
        "{wake_point} that is {wake_f} of F",
    ),
    (
        "eq (68); the same misplaced radicals in (45), (69)",
        "-(1/(pi rho U lambda^2)) (1 + sqrt((x^2 + lambda^2/4)/x))",
        "-(1/(pi rho U lambda^2)) (1 + sqrt(x^2 + lambda^2/4)/x) (`houbolt_tables.kernels.steady`)",
        "printed: {eq68_printed} off at X = {eq68_x:g}, and not real for X < 0; corrected: "
        "equal to the package's closed form to {eq68_corrected}",
    ),
    (
        "eq (67)",
        "Ci(omega x/U) and Si(omega x/U), for both signs of x",
        "E1 form, valid for both signs (`houbolt_tables.kernels.airfoil.incompressible`)",
        "at X = {eq67_x}, kappa = {eq67_kappa:g}: with Ci(t) for t < 0 read as Ci(\\|t\\|) "
        "(Si odd), eq 67 equals the E1 form to {eq67_even}; with Ci on its principal branch, "
        "Ci(\\|t\\|) + i pi, it is {eq67_principal} off (one might ask for the "
        "principal branch: see the note below)",
    ),
)


def _markdown_table(rows, values: dict) -> str:
    """A markdown table from rows of cell templates (the first row the header)."""
    cells = [[cell.format(**values) for cell in row] for row in rows]
    lines = ["| " + " | ".join(cells[0]) + " |", "|" + "---|" * len(cells[0])]
    lines += ["| " + " | ".join(row) + " |" for row in cells[1:]]
    return "\n".join(lines)


def _pct(value: float) -> str:
    """A fraction as a percentage, two significant digits (no exponent above 1 %)."""
    percent = 100 * value
    if percent >= 10:
        return f"{percent:.0f} %"
    if percent >= 0.01:
        return f"{percent:.2g} %"
    return f"{value:.2g} relative"  # tiny: as a plain fraction


def _g(value: float, digits: int = 3) -> str:
    return f"{value:.{digits}g}"


def _seconds(value: float) -> str:
    return f"{value:.2g} s" if value < 10 else f"{value:.0f} s"


def _point(point) -> str:
    """(X, n, kappa, M) for the text."""
    x, n, kappa, mach = point
    return f"({x:.4g}, {int(n)}, {kappa:.3g}, {mach:.3g})"


def _version(module: str) -> str:
    from importlib import metadata

    try:
        return metadata.version(module)
    except metadata.PackageNotFoundError:
        return "unknown"


def _table_verdict(te: dict) -> str:
    if not te["cells_above"]:
        return "No cell exceeds 1e-5."
    text = f"{te['cells_above']} of {te['cells_total']} cells exceed 1e-5"
    where = te["above_where"]
    if where:
        text += (
            f", downstream at {where['x'][0]:.2g} <= X <= {where['x'][1]:.2g} and "
            f"{where['kappa'][0]:.2g} <= kappa <= {where['kappa'][1]:.2g}"
        )
        if where["elsewhere"]:
            text += f" ({where['elsewhere']} elsewhere)"
    return text + f"; the worst point is (X, n, kappa, M) = {_point(te['worst_point'])}."


def _span(name: str, lo: float, hi: float, fmt: str = "g") -> str:
    """'n = 2..3', 'M = 0' or '4.04 <= X <= 21.2'."""
    if lo == hi:
        return f"{name} = {lo:{fmt}}"
    if name == "n":
        return f"n = {lo:.0f}..{hi:.0f}"
    return f"{lo:{fmt}} <= {name} <= {hi:{fmt}}"


def _hot_region(above: dict) -> str:
    return ", ".join(
        [
            _span("n", *above["n"]),
            _span("X", *above["x"], ".3g"),
            _span("kappa", *above["k"]),
            _span("M", *above["m"]),
        ]
    )


def _scan_sentence(scan: dict) -> str:
    text = (
        f"Random rows rarely meet the edges of the (kappa, M) domain, so a dense scan "
        f"follows: {scan['rows']} rows, n = {scan['strips'][0]}..{scan['strips'][1]} at "
        f"kappa = {', '.join(f'{k:g}' for k in scan['kappas'])} and "
        f"M = {', '.join(f'{m:g}' for m in scan['machs'])}, each row on {scan['per_sign']:,} "
        f"log-spaced |X| of each sign (and 50 bridge points for n >= 1), "
        f"{scan['points']:,} points in all. Its worst error is {scan['worst']:.3g}, at "
        f"(X, n, kappa, M) = {_point(scan['worst_point'])}"
    )
    above = scan["above"]
    if not above:
        return text + "; no point exceeds 1e-5."
    return text + (
        f". {above['points']:,} of its points exceed 1e-5, all with {_hot_region(above)}: "
        "the shipped table misses 1e-5 there."
    )


def _small_kappa_sentence(check: dict, lowest: dict) -> str:
    rows = check["rows"]
    listing = ", ".join(f"{_g(r['of_unsteady_part'], 2)} at {r['kappa']:g}" for r in rows)
    return (
        f"The lowest kappa row of the map (kappa < {lowest['kappa']:.2g}) stands out: median "
        f"cell {_g(lowest['median'], 2)} against {_g(lowest['others'], 2)} in the other rows, "
        "upstream too. A check "
        f"at small kappa (n = {', '.join(str(n) for n in check['strips'])}, "
        f"M = {', '.join(f'{m:g}' for m in check['machs'])}, 60 log-spaced |X| per sign) "
        "measures the error against the frequency-dependent part of the kernel, "
        "max_X |F_table - F| / max_X |F - F(kappa = 0)|, per kappa: "
        f"{listing}. The map's metric, floored at 0.01, stays at or below "
        f"{_g(max(r['metric'] for r in rows), 2)} there and cannot show it; but this "
        "part carries the aerodynamic damping at low frequency, so at strip reduced "
        "frequencies kappa = 2 k lambda / c of order 1e-3 (low k on narrow strips) the "
        "imaginary parts of the loads can inherit errors of this order."
    )


def _accuracy_sentence(table: KernelTable, te: dict, scan: dict) -> str:
    import json

    stated = json.loads(table.attrs["interpolation_error"])
    worst = max(te["worst_log_axis"], te["worst_bridge"], scan["worst"])
    text = (
        f"the table's file states a worst error of {stated['max']:g} (bridge "
        f"{stated.get('bridge_max', float('nan')):g}) at {stated['points']} random points; "
        f"the worst found in this run is {worst:.3g}"
    )
    if worst > 1e-5 and scan["above"]:
        text += (
            f", at (X, n, kappa, M) = {_point(scan['worst_point'])}, and errors above 1e-5 "
            f"occur for {_hot_region(scan['above'])} (section 2), a corner that the file's "
            "random check samples too thinly to see"
        )
    return text + "."


def _eq67_note(eq67: dict) -> str:
    if eq67["even"] < 1e-10 and eq67["principal"] > 1e-3:
        return (
            "Note on eq (67): one might read eq 67 as needing Ci of a negative argument "
            "on the principal branch. For eq 67 as the report text prints it, "
            "(1/(2 pi x)) (-1 + i (omega x/U) e^(-i omega x/U) [Ci + i pi/2 + i Si]), the "
            "measurement above says the opposite: read Ci as even, Ci(|t|), and Si as odd; "
            "the principal branch's extra i pi puts the wake term -(kappa/2) e^(-i kappa X) "
            "upstream. The package uses the E1 form, which agrees with a direct quadrature of "
            f"the kernel's integral (1/2pi) e^(-i kappa X) Int e^(i kappa xi)/xi^2 dxi at those "
            f"X to {eq67['direct']:.2g}."
        )
    return (
        "Note on eq (67): with Ci on its principal branch eq 67 is "
        f"{_pct(eq67['principal'])} off, with Ci read as even {_pct(eq67['even'])}."
    )


def write_report(out: Path, table: KernelTable, r: dict, total: float) -> Path:
    """Fill ``TEMPLATE`` with the measured numbers ``r`` and write ``validation.md``."""
    dom = table.domain
    conv = r["airfoil"]["convergence"]
    boxes = conv[0.5]["boxes"]

    def at(k: float, n: int, key: str = "error") -> float:
        if key == "richardson":  # Richardson values are at 2N, from the pair (N, 2N)
            return conv[k]["richardson"][boxes.index(n) - 1]
        return conv[k][key][boxes.index(n)]

    possio = r["airfoil"]["possio"]
    cla = r["steady_cla"]["rows"]
    asm = r["assembly_time"]
    er = r["errata"]
    te = r["table_error"]
    osc = r["oscillatory"]

    def asm_at(name: str, n: int, key: str = "seconds") -> float:
        return next(row[key] for row in asm[name]["sizes"] if row["boxes"] == n)

    asm_rows = [
        ("boxes", "rectangle (s)", "swept (s)", "panelaero, rectangle (s)", "panelaero, swept (s)")
    ]
    for uni, swept in zip(asm["uniform"]["sizes"], asm["swept"]["sizes"], strict=True):
        cells = [f"{uni['boxes']:,}", _g(uni["seconds"]), _g(swept["seconds"])]
        cells += [
            _g(row["panelaero_seconds"]) if "panelaero_seconds" in row else "-"
            for row in (uni, swept)
        ]
        asm_rows.append(tuple(cells))
    box_rows = [
        (
            f"Section VII, eps/c table, M = {b['mach']:g}, k = {b['k']:g}",
            f"{b['printed']:g}",
            f"eps/c = {b['formula']:.4g} by the report's own formula (`recommend_grid`)",
            f"the printed value is {_pct(abs(b['printed'] / b['formula'] - 1))} off",
        )
        for b in er["box"]
    ]
    strip_ratio = [s["printed"] / s["formula"] - 1 for s in er["strip_row"]]
    ar2 = next(row for row in cla if row["aspect_ratio"] == 2.0)
    helmbold = [row["richardson"] / row["helmbold"] for row in cla]
    figure_times = ", ".join(
        f"{i + 1}: {_seconds(r[name]['seconds'])}" for i, name in enumerate(FIGURES)
    )
    pa_sizes = [row["boxes"] for row in asm["uniform"]["sizes"] if "panelaero_seconds" in row]
    values = {
        "date": datetime.date.today().isoformat(),
        "version": houbolt_tables.__version__,
        "table_version": table.version,
        "table2d_version": table.airfoil.version,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "matplotlib": matplotlib.__version__,
        "panelaero": _version("panelaero"),
        "cpus": os.cpu_count(),
        "total": f"{total:.0f} s",
        "figure_times": figure_times,
        "metric": METRIC,
        "table_points": f"{te['points']:,}",
        "table_rows": te["rows"],
        "table_grid": te["cells"] + " cells",
        "table_worst_log": _g(te["worst_log_axis"]),
        "table_worst_bridge": _g(te["worst_bridge"]),
        "table_worst_up": _g(te["worst_upstream"]),
        "table_worst_down": _g(te["worst_downstream"]),
        "table_median": _g(te["median_cell"], 2),
        "table_cells_above": te["cells_above"],
        "table_cells": te["cells_total"],
        "table_verdict": _table_verdict(te),
        "scan_sentence": _scan_sentence(r["scan"]),
        "scan_worst": _g(r["scan"]["worst"]),
        "accuracy_sentence": _accuracy_sentence(table, te, r["scan"]),
        "small_kappa_sentence": _small_kappa_sentence(r["small_kappa"], te["lowest_row"]),
        "small_kappa_worst": _pct(max(x["of_unsteady_part"] for x in r["small_kappa"]["rows"])),
        "kernel_cases": ", ".join(f"({k:g}, {m:g})" for k, m in r["kernel"]["cases"]),
        "kernel_worst": _g(r["kernel"]["worst"]),
        "x_min": dom["x"][0],
        "x_max": dom["x"][1],
        "n_max": dom["n"][1],
        "k_max": dom["kappa"][1],
        "half_k_max": dom["kappa"][1] / 2,
        "m_max": dom["mach"][1],
        "q_max": table.airfoil.domain["q"][1],
        "eps_min": 2 * dom["x"][0],
        "airfoil_boxes": ", ".join(str(b) for b in boxes),
        "slope_05": f"{conv[0.5]['slope']:.2f}",
        "slope_1": f"{conv[1.0]['slope']:.2f}",
        "err64_05": _pct(at(0.5, 64)),
        "err64_1": _pct(at(1.0, 64)),
        "rich128_05": _g(at(0.5, 128, "richardson"), 2),
        "rich128_1": _g(at(1.0, 128, "richardson"), 2),
        "rich64_1": _g(at(1.0, 64, "richardson"), 2),
        "err_05_list": ", ".join(_pct(at(0.5, n)) for n in (4, 16, 64)),
        "err_1_list": ", ".join(_pct(at(1.0, n)) for n in (4, 16, 64)),
        "possio_pair": "{} -> {}".format(*r["airfoil"]["possio_boxes"]),
        "possio_fine": r["airfoil"]["possio_boxes"][1],
        "possio_rich": _pct(max(max(p["error_richardson"]) for p in possio.values())),
        "possio_one": _pct(max(max(p["error_one_grid"]) for p in possio.values())),
        "ar_list": ", ".join(f"{row['aspect_ratio']:g}" for row in cla),
        "cla_chordwise": r["steady_cla"]["chordwise"],
        "cla_strips": r["steady_cla"]["strips_text"],
        "vlm_difference": _g(r["steady_cla"]["vlm_difference"], 2),
        "cla_ar2": f"{ar2['richardson']:.4g}",
        "cla_values": ", ".join(f"{row['richardson']:.3f}" for row in cla),
        "cla_helmbold": f"{100 * min(helmbold):.0f} to {100 * max(helmbold):.0f} %",
        "cla_strip_error": "{} to {}".format(
            *(_pct(f(row["fine"] / row["richardson"] - 1 for row in cla)) for f in (min, max))
        ),
        "cla_chordwise_change": _pct(r["steady_cla"]["chordwise_change"]),
        "osc_boxes": osc["boxes"],
        "osc_layout": osc["layout"],
        "osc_pair": osc["pair"],
        "osc_kmax": osc["k_max"],
        "osc_pitch": _pct(osc["max_difference_pitch"]),
        "osc_heave": _pct(osc["max_difference_heave"]),
        "osc_max": _pct(max(osc["max_difference_heave"], osc["max_difference_pitch"])),
        "osc_k1": _pct(osc["difference_at_k1"]),
        "osc_k0": _g(osc["difference_at_k0"], 1) if osc["difference_at_k0"] is not None else "-",
        "osc_discretization": _pct(osc["discretization"]),
        "osc_cla": f"{osc['cla']:.4g}",
        "osc_cla_converged": f"{osc['cla_converged']:.4g}",
        "dlm_same_025": _pct(r["dlm"][0.25]["same"]),
        "dlm_same_05": _pct(r["dlm"][0.5]["same"]),
        "dlm_off": _pct(max(v["off"] for v in r["dlm"].values())),
        "asm_sizes": ", ".join(f"{row['boxes']:,}" for row in asm["uniform"]["sizes"]),
        "asm_pa_max": f"{max(pa_sizes):,}",
        "asm_uniform_1600": _seconds(asm_at("uniform", 1600)),
        "asm_swept_1600": _seconds(asm_at("swept", 1600)),
        "asm_uniform_6400": _seconds(asm_at("uniform", 6400)),
        "asm_swept_6400": _seconds(asm_at("swept", 6400)),
        "asm_ratio_uniform": f"{asm_at('uniform', 1600, 'ratio'):.0f}",
        "asm_ratio_swept": f"{asm_at('swept', 1600, 'ratio'):.0f}",
        "phase_error": _pct(er["phase"]["error"]),
        "phase_point": _point(er["phase"]["point"]),
        "wake_list": ", ".join(_pct(e) for e in er["wake"]["error"]),
        "wake_list_approx": ", ".join(_pct(e) for e in er["wake"]["of_approximation"]),
        "wake_kappas": ", ".join(f"{k:g}" for k in er["wake"]["kappa"]),
        "wake_point": _point(er["wake_f"]["point"]),
        "wake_f": _pct(er["wake_f"]["error"]),
        "eq68_printed": _pct(er["eq68"]["printed_error"]),
        "eq68_x": er["eq68"]["x"],
        "eq68_corrected": _g(er["eq68"]["corrected_vs_package"], 2),
        "eq67_x": ", ".join(f"{x:g}" for x in er["eq67"]["x"]),
        "eq67_kappa": er["eq67"]["kappa"],
        "eq67_even": _g(er["eq67"]["even"], 2),
        "eq67_principal": _pct(er["eq67"]["principal"]),
        "eq67_note": _eq67_note(er["eq67"]),
        "strip_k": er["strip_k"],
        "strip_printed": ", ".join(f"{s['printed']:g}" for s in er["strip_row"]),
        "strip_machs": ", ".join(f"{s['mach']:g}" for s in er["strip_row"]),
        "strip_range": f"{_pct(min(strip_ratio))} to {_pct(max(strip_ratio))}",
        "lookup_points": r["lookup"]["points"],
        "lookup_random": _seconds(r["lookup"]["random_seconds"]),
        "lookup_shared": _seconds(r["lookup"]["shared_seconds"]),
    }
    values["summary_table"] = _markdown_table(SUMMARY, values)
    values["asm_table"] = _markdown_table(asm_rows, values)
    errata = [*ERRATA, *box_rows]
    errata.append(
        (
            "Section VII, lambda/c table, row k = {strip_k:g}",
            "{strip_printed} (M = {strip_machs})",
            "lambda/c = pi sqrt(1 - M^2)/(12 k M) (`recommend_grid`)",
            "the whole row is {strip_range} high",
        )
    )
    values["errata_table"] = _markdown_table(errata, values)
    path = out / "validation.md"
    path.write_text(TEMPLATE.format(**values))
    return path


def main(argv: list[str] | None = None) -> dict:
    """Make every figure into ``--out``, measure the rest, write ``validation.md``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--out", default=str(Path(__file__).resolve().parent), help="folder (default: docs)"
    )
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    table = load_table()
    results: dict = {}
    steps = (
        ("kernel", kernel_figure),
        ("table_error", table_error_figure),
        ("airfoil", airfoil_figure),
        ("steady_cla", steady_cla_figure),
        ("oscillatory", oscillatory_figure),
        ("assembly_time", assembly_time_figure),
    )
    for name, func in steps:
        results[name] = func(table, out)
        print(f"{FIGURES[name]}: {results[name]['seconds']:.1f} s", flush=True)
    results["scan"] = results["table_error"]["scan"] or table_edge_scan(table)
    results["small_kappa"] = small_kappa_check(table)
    results["lookup"] = lookup_timing(table)
    results["dlm"] = doublet_lattice_strips(table)
    results["errata"] = errata_numbers(table)
    total = time.perf_counter() - start
    path = write_report(out, table, results, total)
    print(f"{path}: written, {total:.0f} s in all")
    return results


if __name__ == "__main__":
    main()

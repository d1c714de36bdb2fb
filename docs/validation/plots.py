"""The figures of the validation report, drawn from the numbers of :mod:`.cases`.

Each function takes a case's result and the output folder, saves its PNG there and
returns the file's path. The only module of the package that imports matplotlib.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LogNorm
from matplotlib.patches import Rectangle
from matplotlib.ticker import FuncFormatter

from .cases import METRIC, THRESHOLD
from .report import span

DPI = 110
#: Case name -> file name, in the report's order.
FIGURES = {
    "kernel": "fig1_kernel.png",
    "table_error": "fig2_table_error.png",
    "airfoil": "fig3_airfoil.png",
    "steady_cla": "fig4_steady_cla.png",
    "oscillatory": "fig5_oscillatory.png",
    "assembly_time": "fig6_assembly_time.png",
    "t_tail": "fig7_t_tail.png",
    "sinking_tail": "fig8_sinking_tail.png",
    "scheme2": "fig9_scheme2.png",
}


def _save(fig, out: Path, name: str) -> Path:
    path = out / FIGURES[name]
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def kernel(result: dict, out: Path) -> Path:
    """Figure 1: Re and Im of F_n(X), direct quadrature (lines) and table lookup (markers),
    one panel per (n, case), X on a symlog axis (linear within |X| < 0.1).

    Parameters
    ----------
    result : dict
        The result of :func:`.cases.kernel`.
    out : Path
        The folder to write the figure to.

    Returns
    -------
    Path
        The figure's file.
    """
    strips, cases, x_min = result["strips"], result["cases"], result["x_min"]
    fig, axes = plt.subplots(
        len(strips), len(cases), figsize=(11, 3.1 * len(strips) + 0.8), sharex=True, squeeze=False
    )
    for i, panel in enumerate(result["panels"]):
        col, row = divmod(i, len(strips))
        n, x_line, f_line = panel["n"], panel["x_line"], panel["f_line"]
        ax = axes[row, col]
        for part, colour, name in ((np.real, "C0", "Re F"), (np.imag, "C3", "Im F")):
            ax.plot(x_line, part(f_line), color=colour, lw=1.4, label=f"{name}, direct")
            ax.plot(
                panel["x_mark"],
                part(panel["f_mark"]),
                "o",
                mfc="none",
                color=colour,
                ms=6,
                label=f"{name}, table",
            )
        if n == 0:  # clip the 1/X singularity to the range of the rest
            far = np.abs(x_line) > 0.3
            extent = np.abs(np.concatenate([f_line.real[far], f_line.imag[far]])).max()
            ax.set_ylim(-1.3 * extent, 1.3 * extent)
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
        ax.set_title(f"n = {n}: kappa = {panel['kappa']:g}, M = {panel['mach']:g}", fontsize=10)
    for col in range(len(cases)):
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
    return _save(fig, out, "kernel")


def table_error(result: dict, scan: dict, table_version: str, out: Path) -> Path:
    """Figure 2: the map of the worst table error per cell, X < 0, the bridge and X > 0,
    cells above the threshold outlined, and the region of the dense scan above it.

    Parameters
    ----------
    result : dict
        The result of :func:`.cases.table_error`.
    scan : dict
        The result of :func:`.cases.table_edge_scan`.
    table_version : str
        The table's version, for the title.
    out : Path
        The folder to write the figure to.

    Returns
    -------
    Path
        The figure's file.
    """
    worst, x_edges, k_edges = result["maps"], result["x_edges"], result["kappa_edges"]
    fig, axes = plt.subplots(
        1, 3, figsize=(12, 5), gridspec_kw={"width_ratios": [4, 1.4, 4]}, sharey=True
    )
    norm = LogNorm(vmin=1e-10, vmax=1e-4)
    panels = (
        (axes[0], x_edges, worst["neg"], "upstream, X < 0:  -X (strip widths, log)"),
        (
            axes[1],
            result["bridge_edges"],
            worst["bridge"],
            "bridge |X| < 0.05, n >= 1:\nX (strip widths)",
        ),
        (axes[2], x_edges, worst["pos"], "downstream, X > 0:  X (strip widths, log)"),
    )
    for ax, edges, err, label in panels:
        mesh = ax.pcolormesh(edges, k_edges, np.maximum(err, 1e-12), norm=norm, cmap="viridis")
        for j, i in np.argwhere(err > THRESHOLD):  # outline each cell above the threshold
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
    if scan["above"] and scan["above"]["x"][0] > 0:
        hot = scan["above"]
        axes[2].add_patch(
            Rectangle(
                (hot["x"][0], hot["k"][0]),
                hot["x"][1] - hot["x"][0],
                max(hot["k"][1] - hot["k"][0], 0.02),
                fill=False,
                edgecolor="r",
                ls="--",
                lw=1.2,
                label=f"dense scan above 1e-5:\n{span('n', *hot['n'])}, {span('M', *hot['m'])}",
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
    bar.ax.axhline(THRESHOLD, color="r", lw=2.5)
    fig.suptitle(
        f"Shipped table {table_version}: interpolation error ({result['points']:,} points, "
        f"{result['rows']} random (kappa, n, M) rows; red: above 1e-5)",
        fontsize=11,
    )
    return _save(fig, out, "table_error")


def airfoil(result: dict, out: Path) -> Path:
    """Figure 3: (a) pitch CL against Theodorsen as the box count grows; (b) |CL| against
    k at M > 0, Richardson, with the Possio reference; (c) the relative error against the
    reference, one grid and Richardson.

    Parameters
    ----------
    result : dict
        The result of :func:`.cases.airfoil`.
    out : Path
        The folder to write the figure to.

    Returns
    -------
    Path
        The figure's file.
    """
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.8))
    ax = axes[0]
    conv = result["convergence"]
    ks = list(conv)
    boxes = np.asarray(conv[ks[0]]["boxes"])
    for i, k in enumerate(ks):
        ax.loglog(boxes, conv[k]["error"], "o-", color=f"C{i}", label=f"k = {k:g}, N boxes")
        ax.loglog(
            boxes[1:],
            conv[k]["richardson"],
            "s--",
            mfc="none",
            color=f"C{i}",
            label=f"k = {k:g}, Richardson",
        )
    # geometric mean of the curves at N = boxes[2], so that the line lies between them
    mid = np.prod([conv[k]["error"][2] for k in ks]) ** (1 / len(ks))
    ax.loglog(boxes, mid * boxes[2] / boxes, ":", color="0.3", label="1/N")
    tail = conv[ks[0]]["richardson"][-1]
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

    coarse, fine = result["possio_boxes"]
    for i, (mach, possio) in enumerate(result["possio"].items()):
        colour = f"C{i + 2}"
        k_curve, curve = possio["k_curve"], possio["curve"]
        axes[1].plot(
            k_curve, np.abs(curve[:, 0, 1]), "-", color=colour, label=f"pitch, M = {mach:g}"
        )
        axes[1].plot(
            k_curve, np.abs(curve[:, 0, 0]), "--", color=colour, label=f"heave, M = {mach:g}"
        )
        kr, want = possio["k"], possio["reference"]
        axes[1].plot(kr, np.abs(want[:, 0, 1]), "o", color=colour, mfc="none", ms=7)
        axes[1].plot(kr, np.abs(want[:, 0, 0]), "s", color=colour, mfc="none", ms=7)
        axes[2].semilogy(
            kr,
            possio["error_one_grid"],
            "o:",
            color=colour,
            mfc="none",
            label=f"N = {fine}, M = {mach:g}",
        )
        axes[2].semilogy(
            kr,
            possio["error_richardson"],
            "s-",
            color=colour,
            label=f"Richardson {coarse}->{fine}, M = {mach:g}",
        )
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
    return _save(fig, out, "airfoil")


def steady_cla(result: dict, out: Path) -> Path:
    """Figure 4: CL_alpha against aspect ratio, this package and panelaero's VLM, with the
    slender-wing, lifting-line and Helmbold lines; below, everything over Helmbold.

    Parameters
    ----------
    result : dict
        The result of :func:`.cases.steady_cla`.
    out : Path
        The folder to write the figure to.

    Returns
    -------
    Path
        The figure's file.
    """
    rows = result["rows"]
    col = {key: np.array([r[key] for r in rows]) for key in rows[0]}
    ar = col["aspect_ratio"]
    dense = np.geomspace(ar.min() / 1.3, ar.max() * 1.3, 200)
    helmbold = 2 * np.pi * dense / (2 + np.sqrt(dense**2 + 4))
    fig, (ax, bx) = plt.subplots(
        2, 1, figsize=(7.5, 8), sharex=True, gridspec_kw={"height_ratios": [2.2, 1]}
    )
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
        f"Steady lift slope of rectangular wings, M = 0\n{result['chordwise']} chordwise boxes, "
        f"{result['strips_text']} strips per half",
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
    return _save(fig, out, "steady_cla")


def oscillatory(result: dict, out: Path) -> Path:
    """Figure 5: |CL|, |CM| and their phase against k for pitch, this package, panelaero
    and the Richardson estimate, and the relative difference from panelaero.

    Parameters
    ----------
    result : dict
        The result of :func:`.cases.oscillatory`.
    out : Path
        The folder to write the figure to.

    Returns
    -------
    Path
        The figure's file.
    """
    ks, ours, theirs = result["ks"], result["ours"], result["theirs"]
    converged, rel, boxes = result["converged"], result["rel"], result["grid_boxes"]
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
        f"Rectangular wing, aspect ratio 2, M = {result['mach']:g}: {boxes} x {boxes} boxes "
        f"per half span ({result['boxes']} boxes)",
        fontsize=11,
    )
    fig.tight_layout()
    return _save(fig, out, "oscillatory")


def assembly_time(result: dict, out: Path) -> Path:
    """Figure 6: assembly time against box count, this package and panelaero, with N^2
    lines through the largest panelaero and the largest rectangle of this package.

    Parameters
    ----------
    result : dict
        The result of :func:`.cases.assembly_time`.
    out : Path
        The folder to write the figure to.

    Returns
    -------
    Path
        The figure's file.
    """
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    styles = {"uniform": ("C0", "o"), "swept": ("C1", "s")}
    short = {"uniform": "rectangle", "swept": "taper 0.4, swept 30 deg"}
    for name, data in result.items():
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
    all_n = np.array([r["boxes"] for r in result["uniform"]["sizes"]])
    anchor = [r for r in result["uniform"]["sizes"] if "panelaero_seconds" in r][-1]
    ax.loglog(
        all_n,
        anchor["panelaero_seconds"] * (all_n / anchor["boxes"]) ** 2,
        ":",
        color="0.4",
        label="N^2 (through panelaero)",
    )
    last = result["uniform"]["sizes"][-1]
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
    return _save(fig, out, "assembly_time")


#: Line style of a block by where its receiver lies from its sender (:func:`.cases.t_tail`).
RELATION_STYLES = {"downstream": "-", "upstream": "--", "beside": "-.", "own plane": ":"}


def t_tail(result: dict, out: Path) -> Path:
    """Figure 7: the T-tail's block differences from panelaero against k, relative to each
    block's largest entry and to the matrix's, and each surface's load difference.

    Parameters
    ----------
    result : dict
        The result of :func:`.cases.t_tail`.
    out : Path
        The folder to write the figure to.

    Returns
    -------
    Path
        The figure's file.
    """
    ks = np.asarray(result["ks"])
    moving = ks > 0  # steady, both codes are the vortex lattice: stated, not drawn
    fig, axes = plt.subplots(1, 3, figsize=(15, 5.8))
    colours = {}
    for block in result["blocks"]:
        key = f"{block['receiver']} from {block['sender']}"
        colour = colours.setdefault(block["receiver"] + block["sender"], f"C{len(colours)}")
        style = RELATION_STYLES[block["relation"]]
        for ax, values in zip(axes[:2], (block["of_block"], block["of_matrix"]), strict=True):
            ax.loglog(
                ks[moving],
                np.asarray(values)[moving],
                style,
                marker="o",
                color=colour,
                label=f"{key} ({block['relation']})",
            )
    steady = max(max(np.asarray(b["of_matrix"])[~moving], default=0.0) for b in result["blocks"])
    if not moving.all():
        axes[1].text(
            0.03,
            0.95,
            f"k = 0: every block within {steady:.1g} of the matrix (both the vortex lattice)",
            transform=axes[1].transAxes,
            fontsize=8,
            va="top",
        )
    axes[0].set_ylabel("max |ours - panelaero| / max |panelaero| of the block")
    axes[0].set_title("(a) relative to each block's largest entry", fontsize=10)
    axes[1].set_ylabel("max |ours - panelaero| / max |panelaero| of the matrix")
    axes[1].set_title("(b) relative to the matrix's largest entry", fontsize=10)
    for load in result["loads"]:
        axes[2].loglog(
            ks[moving],
            100 * np.asarray(load["difference"])[moving],
            "o-",
            label=f"{load['surface']} ({load['downwash']}-like incidence)",
        )
    axes[2].set_ylabel("|load - panelaero's| / |panelaero's|  (%)")
    axes[2].set_title("(c) each surface's load, sum of dCp times area", fontsize=10)
    axes[2].legend(fontsize=8)
    for ax in axes:
        ax.set_xlabel("k = omega c / (2U)")
        ax.grid(True, which="both", alpha=0.3)
    lay = result["layout"]
    fig.suptitle(
        f"T-tail against panelaero's VLM + DLM (quartic), M = {result['mach']:g}: wing "
        f"{lay['chordwise']} x {lay['strips']} boxes a half, fin {lay['chordwise']} x "
        f"{lay['fin_strips']}, tail {lay['tail_chordwise']} x {lay['fin_strips']} a half "
        f"({result['boxes']} boxes)",
        fontsize=11,
    )
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=5, fontsize=8)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    return _save(fig, out, "t_tail")


def sinking_tail(result: dict, out: Path) -> Path:
    """Figure 8: the tail sinking into the wing plane, upstream and downstream blocks
    against the coplanar limit (this package and panelaero), and dihedral going to zero.

    Parameters
    ----------
    result : dict
        The result of :func:`.cases.sinking_tail`.
    out : Path
        The folder to write the figure to.

    Returns
    -------
    Path
        The figure's file.
    """
    h = np.asarray(result["heights"])
    fig, axes = plt.subplots(1, 3, figsize=(15, 5))
    panels = (
        (axes[0], "up", "(a) upstream block: the wing receiving from the tail"),
        (axes[1], "down", "(b) downstream block: the tail receiving from the wing"),
    )
    for ax, block, title in panels:
        for i, curve in enumerate(result["curves"]):
            case = f"M = {curve['mach']:g}, k = {curve['k']:g}"
            ax.loglog(h, curve[block], "o-", color=f"C{i}", label=f"this package, {case}")
            ax.loglog(
                h,
                curve["panelaero_" + block],
                "s--",
                mfc="none",
                color=f"C{i}",
                label=f"panelaero, {case}",
            )
            ax.axhline(
                curve["panelaero_at_zero"][block],
                ls=":",
                color=f"C{i}",
                lw=1,
                label=f"panelaero at h = 0, {case}",
            )
        ax.set_xlabel("h, the tail's height below the wing plane  (chords)")
        ax.set_ylabel("max |A(h) - A_coplanar| / max |A_coplanar| of the block")
        ax.set_title(title, fontsize=10)
        ax.legend(fontsize=7, loc="lower right" if block == "down" else "center left")
    g = np.asarray(result["dihedrals"])
    mach, k = result["dihedral_case"]
    axes[2].loglog(g, result["dihedral"], "o-", color="C2", label=f"M = {mach:g}, k = {k:g}")
    axes[2].set_xlabel("dihedral G  (radians)")
    axes[2].set_ylabel("max |A(G) - A_flat| / max |A_flat|, blocks between the halves")
    axes[2].set_title("(c) dihedral going to zero: full-span wing, two planes", fontsize=10)
    axes[2].legend(fontsize=8)
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(
        "Limits of the non-planar kernel: the coplanar result is the table's Scheme I",
        fontsize=11,
    )
    fig.tight_layout()
    return _save(fig, out, "sinking_tail")


def scheme2(result: dict, out: Path) -> Path:
    """Figure 9: Scheme II against Scheme I, oscillating against the box count and steady
    against the wake length, and the report's figure 9 (the downwash of a unit load).

    Parameters
    ----------
    result : dict
        The result of :func:`.cases.scheme2`.
    out : Path
        The folder to write the figure to.

    Returns
    -------
    Path
        The figure's file.
    """
    fig, axes = plt.subplots(1, 3, figsize=(15, 5))
    ax = axes[0]
    rows = result["oscillatory"]
    n = np.array([r["boxes"] for r in rows], dtype=float)
    cl = np.array([r["difference"] for r in rows])
    ax.loglog(n, cl, "o-", color="C0", label="|CL_II / CL_I - 1|")
    ax.loglog(
        n,
        [r["entries"] for r in rows],
        "s--",
        color="C1",
        mfc="none",
        label="max |A_II - A_I| / max |A_I|",
    )
    ax.loglog(n, cl[0] * n[0] / n, ":", color="0.4", label="1/N")
    rich = result["richardson"]
    ax.text(
        0.03,
        0.03,
        f"Richardson {rich['pair'][0]} -> {rich['pair'][1]}: the two limits "
        f"{rich['difference']:.2g} apart",
        transform=ax.transAxes,
        fontsize=8,
    )
    ax.set_xlabel("boxes N a half (N x N)")
    ax.set_title(
        f"(a) M = {result['mach']:g}, k = {result['k']:g}, wake {result['wake']:g} chords",
        fontsize=10,
    )
    ax.set_xticks(n)
    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.xaxis.set_minor_formatter(FuncFormatter(lambda v, _: ""))
    ax.legend(fontsize=8)
    ax = axes[1]
    steady = result["steady"]
    for i, boxes in enumerate(sorted({r["boxes"] for r in steady})):
        these = [r for r in steady if r["boxes"] == boxes]
        length = np.array([r["length"] for r in these])
        diff = np.array([r["difference"] for r in these])
        ax.loglog(length, diff, "o-", color=f"C{i}", label=f"{boxes} x {boxes} a half")
    ax.loglog(length, diff[-1] * (length[-1] / length) ** 2, ":", color="0.4", label="1/L^2")
    cut = max(r["cut"] for r in steady)
    ax.text(
        0.03,
        0.03,
        f"A_II = A_I with the wake cut at L: to {cut:.1g} of max |A_I|",
        transform=ax.transAxes,
        fontsize=8,
    )
    ax.set_xlabel("Scheme II's wake length L behind the trailing edge  (chords)")
    ax.set_title(f"(b) steady, M = {result['mach']:g}: the wake's truncation", fontsize=10)
    ax.legend(fontsize=8)
    for ax in axes[:2]:
        ax.set_ylabel("Scheme II against Scheme I (whole wake)")
    ax = axes[2]
    f9 = result["figure9"]
    x = np.asarray(f9["m"]) + 0.5
    for side in (x < 0, x > 0):
        dense = np.linspace(x[side].min(), x[side].max(), 200)
        ax.plot(dense, -0.25 / dense, "-", color="0.6", lw=1)
    ax.plot([], [], "-", color="0.6", label="exact, eq 63: -1/(2 pi rho U x)")
    ax.plot(
        x,
        f9["interval"],
        "o",
        color="C0",
        mfc="none",
        ms=8,
        label="(a) interval averages, eq 39 (Solution 2)",
    )
    ax.plot(x, f9["centre"], "x", color="C3", ms=8, label="(b) centre values, eq 40 (Solution 3)")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.axvline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("x / eps  (mid-stations; the load at x = 0)")
    ax.set_ylabel("downwash of a unit load  (units of 2 / (pi rho U eps))")
    ax.set_title(
        f"(c) the report's figure 9: (b) is {100 * f9['next_to_load']:.2f} % next to the load",
        fontsize=10,
    )
    ax.legend(fontsize=8, loc="center right", bbox_to_anchor=(1.0, 0.68))
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle("Scheme II (discrete potential dipoles) against Scheme I, AR 2 wing", fontsize=11)
    fig.tight_layout()
    return _save(fig, out, "scheme2")

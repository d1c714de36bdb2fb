"""The validation report: the markdown of ``report.md.in`` filled with the measured numbers.

The template holds the running text; the tables (summary, errata, assembly times) are
built here from rows of cell templates, and the sentences whose wording depends on the
results (the table's verdict, the scans, the eq 67 note) by small functions. Every
number is formatted here, none is computed: they come from :mod:`.cases`.
"""

from __future__ import annotations

import datetime
import json
import os
import platform
from importlib import metadata
from pathlib import Path

import numpy as np

import houbolt_tables
from houbolt_tables import KernelTable
from houbolt_tables.lookup.strip.table import EXACT_BELOW

from .cases import METRIC

#: The report's text, a ``str.format`` template.
TEMPLATE = Path(__file__).resolve().with_name("report.md.in")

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
        "matrix assembly at {asm_pa_max} boxes (M = 0.5, k = 0.5)",
        "rectangle {asm_uniform_pa} ({asm_ratio_uniform}x faster than panelaero), swept "
        "{asm_swept_pa} ({asm_ratio_swept}x)",
    ),
    (
        "1e6 random lookups (own kappa, M per point / shared)",
        "{lookup_random} / {lookup_shared}",
    ),
    (
        "T-tail ({tt_boxes} boxes), M = {tt_mach:g}, k <= {tt_kmax:g}, against panelaero's DLM",
        "blocks with the receiver behind or beside the sender within {tt_between} of the "
        "block; upstream blocks {tt_up_block} of the block, {tt_up_matrix} of the matrix; "
        "surface loads within {tt_loads}",
    ),
    (
        "tail sinking into the wing plane, h = {sink_h_max:g} .. {sink_h_min:g} chords; "
        "dihedral going to zero",
        "the coplanar (table) blocks reached to {sink_up_min} upstream, {sink_down_min} "
        "downstream; flat wing to {dih_min}",
    ),
    (
        "Scheme II (discrete dipoles) against Scheme I, AR 2, M = {s2_mach:g}, k = {s2_k:g}",
        "CL {s2_cl_list} on N = {s2_boxes} boxes a half (first order); Richardson limits "
        "{s2_rich_diff} apart; steady, equal to Scheme I with the wake cut to {s2_cut}",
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


def span(name: str, lo: float, hi: float, fmt: str = "g") -> str:
    """'n = 2..3', 'M = 0' or '4.04 <= X <= 21.2'."""
    if lo == hi:
        return f"{name} = {lo:{fmt}}"
    if name == "n":
        return f"n = {lo:.0f}..{hi:.0f}"
    return f"{lo:{fmt}} <= {name} <= {hi:{fmt}}"


def _hot_region(above: dict) -> str:
    return ", ".join(
        [
            span("n", *above["n"]),
            span("X", *above["x"], ".3g"),
            span("kappa", *above["k"]),
            span("M", *above["m"]),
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
        "part carries the aerodynamic damping at low frequency. Below kappa = "
        f"{EXACT_BELOW:g} lookups therefore take the exact kernel (docs/theory.md §13): "
        "the same measure of the lookups is "
        + ", ".join(f"{_g(r['lookup_of_unsteady_part'], 2)} at {r['kappa']:g}" for r in rows)
        + "."
    )


def _reach_table(check: dict) -> str:
    """The lookups beyond the table, by region (docs/theory.md §13)."""
    lines = [
        "| region | \\|X\\| | n | kappa | M | far-field metric | map's metric | relative |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for g in check["regions"]:
        ranges = [f"{lo:g} to {hi:g}" for lo, hi in (g["x"], g["n"], g["kappa"], g["mach"])]
        lines.append(
            f"| {g['region']} | "
            + " | ".join(ranges)
            + f" | {_g(g['far_metric'], 2)} | {_g(g['near_metric'], 2)} | {_g(g['relative'], 2)} |"
        )
    return "\n".join(lines)


def _accuracy_sentence(table: KernelTable, te: dict, scan: dict) -> str:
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


def _complex(value: complex) -> str:
    return f"{value.real:.4f}{value.imag:+.4f}i"


def _t_tail_tables(tt: dict) -> tuple[str, str]:
    """The T-tail's block table (difference over the block's / the matrix's largest entry
    per k > 0, the block's size at the largest k) and its load table (per cent per k)."""
    ks = tt["ks"]
    moving = [i for i, k in enumerate(ks) if k > 0]
    header = ["block (receiver from sender)", "receiver lies"]
    header += [f"k = {ks[i]:g}" for i in moving]
    header.append(f"block's max / matrix's max (k = {ks[-1]:g})")
    blocks = [tuple(header)]
    for b in tt["blocks"]:
        cells = [f"{b['receiver']} from {b['sender']}", b["relation"]]
        cells += [f"{_g(b['of_block'][i], 2)} / {_g(b['of_matrix'][i], 2)}" for i in moving]
        cells.append(_g(b["size"][-1], 2))
        blocks.append(tuple(cells))
    loads = [("surface", "incidence", *(f"k = {k:g}" for k in ks))]
    for load in tt["loads"]:
        loads.append(
            (load["surface"], f"{load['downwash']}-like", *(_pct(d) for d in load["difference"]))
        )
    return _markdown_table(blocks, {}), _markdown_table(loads, {})


def _t_tail_values(tt: dict) -> dict:
    """The T-tail's summary numbers: worst block differences by where the receiver lies
    (k > 0), the steady worst, the loads, the times."""
    moving = [i for i, k in enumerate(tt["ks"]) if k > 0]
    steady = [i for i, k in enumerate(tt["ks"]) if k == 0]

    def worst(relations: tuple[str, ...], key: str) -> float:
        return max(b[key][i] for b in tt["blocks"] if b["relation"] in relations for i in moving)

    lay = tt["layout"]
    return {
        "tt_boxes": tt["boxes"],
        "tt_mach": tt["mach"],
        "tt_kmax": max(tt["ks"]),
        "tt_nk": len(tt["ks"]),
        "tt_wing": f"{lay['chordwise']} x {lay['strips']}",
        "tt_fin": f"{lay['chordwise']} x {lay['fin_strips']}",
        "tt_tail": f"{lay['tail_chordwise']} x {lay['fin_strips']}",
        "tt_lam": 2.0 / lay["strips"],
        "tt_between": _g(worst(("downstream", "beside"), "of_block"), 2),
        "tt_up_block": _pct(worst(("upstream",), "of_block")),
        "tt_up_matrix": _g(worst(("upstream",), "of_matrix"), 2),
        "tt_own": _pct(worst(("own plane",), "of_block")),
        "tt_own_off": _g(tt["own_plane_off_strip"], 2),
        "tt_steady": _g(max(b["of_matrix"][i] for b in tt["blocks"] for i in steady), 2)
        if steady
        else "-",
        "tt_loads": _pct(max(d["difference"][i] for d in tt["loads"] for i in moving)),
        "tt_ours_s": _seconds(tt["seconds"]["ours"]),
        "tt_pa_s": _seconds(tt["seconds"]["panelaero"]),
    }


def _sinking_table(sink: dict) -> str:
    """Per h, per (M, k): upstream and downstream, this package / panelaero."""
    header = ["h (chords)"]
    for c in sink["curves"]:
        case = f"M = {c['mach']:g}, k = {c['k']:g}"
        header += [f"{case}: upstream, ours / panelaero", "downstream, ours / panelaero"]
    rows = [tuple(header)]
    for i, h in enumerate(sink["heights"]):
        cells = [f"{h:g}"]
        for c in sink["curves"]:
            cells.append(f"{_g(c['up'][i], 2)} / {_g(c['panelaero_up'][i], 2)}")
            cells.append(f"{_g(c['down'][i], 2)} / {_g(c['panelaero_down'][i], 2)}")
        rows.append(tuple(cells))
    cells = ["0 (panelaero's coplanar matrix)"]
    for c in sink["curves"]:
        cells += [f"- / {_g(c['panelaero_at_zero'][b], 2)}" for b in ("up", "down")]
    rows.append(tuple(cells))
    return _markdown_table(rows, {})


def _floor_sentence(sink: dict) -> str:
    """Whether the downstream block levels off before the smallest h, and where."""
    curves = sink["curves"]
    levels = all(
        len(c["down"]) > 1 and abs(c["down"][-1] / c["down"][-2] - 1) < 0.1 for c in curves
    )
    split = ", ".join(
        f"{_g(c['smallest']['ours']['down']['same_strip'], 2)} on the tail's own strips and "
        f"{_g(c['smallest']['ours']['down']['others'], 2)} elsewhere at M = {c['mach']:g}, "
        f"k = {c['k']:g}"
        for c in curves
    )
    if not levels:
        return f"At the smallest h the downstream block is {split}."
    return (
        "The downstream block levels off instead: its difference changes by less than 10 % "
        "between the two smallest h, so it is no longer the distance but the non-planar "
        "kernel's own error for a receiver in the wake sheet, on the sender's own strip "
        f"({split})."
    )


def _coplanar_verdict(sink: dict) -> str:
    """Which code the coplanar limit bears out in the upstream block, if the numbers say."""
    curves = sink["curves"]
    ours = max(c["up"][-1] for c in curves)
    theirs = min(min(c["panelaero_up"][-1], c["panelaero_at_zero"]["up"]) for c in curves)
    h = sink["heights"][-1]
    if ours >= 0.01 * theirs:
        return (
            f"At h = {h:g} this package's upstream block is {_g(ours, 2)} from the coplanar "
            f"one, panelaero's at least {_g(theirs, 2)}: the limit does not decide between "
            "the two codes' upstream entries."
        )
    theirs_up = [(c, c["smallest"]["panelaero"]["up"]) for c in curves]
    split = "; ".join(
        f"M = {c['mach']:g}, k = {c['k']:g}: {_g(e['same_strip'], 2)} on the tail's strips, "
        f"{_g(e['others'], 2)} on the others"
        for c, e in theirs_up
    )
    return (
        "Where the two codes' upstream entries differ and the exact answer is known, this "
        f"limit says which is right: at h = {h:g} this package's upstream block is within "
        f"{_g(ours, 2)} of the coplanar one; panelaero's is at least {_g(theirs, 2)} away "
        "from it, there and at h = 0, where it is its own planar doublet lattice "
        f"({split}). The limit does not measure the T-tail's own upstream blocks (7.1), "
        "whose geometry it does not share."
    )


def _scheme2_tables(s2: dict) -> tuple[str, str]:
    """Scheme II's oscillatory table (per N) and steady table (per L, a column per N)."""
    rows = [
        (
            "boxes a half",
            "CL Scheme I",
            "CL Scheme II",
            "\\|CL_II / CL_I - 1\\|",
            "max\\|A_II - A_I\\| / max\\|A_I\\|",
        )
    ]
    for r in s2["oscillatory"]:
        rows.append(
            (
                f"{r['boxes']} x {r['boxes']}",
                _complex(r["cl_1"]),
                _complex(r["cl_2"]),
                _pct(r["difference"]),
                _g(r["entries"], 2),
            )
        )
    rich = s2["richardson"]
    rows.append(
        (
            "Richardson {} -> {}".format(*rich["pair"]),
            _complex(rich["cl_1"]),
            _complex(rich["cl_2"]),
            _pct(rich["difference"]),
            "-",
        )
    )
    boxes = sorted({r["boxes"] for r in s2["steady"]})
    lengths = sorted({r["length"] for r in s2["steady"]})
    steady = [("L / c", *(f"{n} x {n}: CL, max\\|A_II - A_I cut\\|" for n in boxes))]
    for length in lengths:
        cells = [f"{length:g}"]
        for n in boxes:
            r = next(r for r in s2["steady"] if r["boxes"] == n and r["length"] == length)
            cells.append(f"{_pct(r['difference'])}, {_g(r['cut'], 2)}")
        steady.append(tuple(cells))
    return _markdown_table(rows, {}), _markdown_table(steady, {})


def _nonplanar_values(r: dict) -> dict:
    """The numbers of section 7 and its summary rows."""
    sink, s2 = r["sinking_tail"], r["scheme2"]
    f9 = s2["figure9"]
    tt_blocks, tt_loads = _t_tail_tables(r["t_tail"])
    sink_split = r["sinking_tail"]["curves"]
    s2_table, s2_steady = _scheme2_tables(s2)
    mach, k = sink["dihedral_case"]
    return {
        **_t_tail_values(r["t_tail"]),
        "tt_block_table": tt_blocks,
        "tt_load_table": tt_loads,
        "sink_table": _sinking_table(sink),
        "sink_cases": ", ".join(f"({c['mach']:g}, {c['k']:g})" for c in sink_split),
        "sink_h_max": max(sink["heights"]),
        "sink_h_min": min(sink["heights"]),
        "sink_up_min": _g(max(c["up"][-1] for c in sink_split), 2),
        "sink_down_min": _g(max(c["down"][-1] for c in sink_split), 2),
        "sink_slopes": ", ".join(f"{c['up_slope']:.2f}" for c in sink_split),
        "floor_sentence": _floor_sentence(sink),
        "coplanar_verdict": _coplanar_verdict(sink),
        "dih_mach": mach,
        "dih_k": k,
        "dih_min": _g(sink["dihedral"][-1], 2),
        "dih_list": ", ".join(
            f"{_g(d, 2)} at G = {g:g}"
            for g, d in zip(sink["dihedrals"], sink["dihedral"], strict=True)
        ),
        "s2_mach": s2["mach"],
        "s2_k": s2["k"],
        "s2_wake": s2["wake"],
        "s2_boxes": ", ".join(str(row["boxes"]) for row in s2["oscillatory"]),
        "s2_cl_list": ", ".join(_pct(row["difference"]) for row in s2["oscillatory"]),
        "s2_slope": f"{s2['slope']:.2f}",
        "s2_rich_pair": "{} -> {}".format(*s2["richardson"]["pair"]),
        "s2_rich_diff": _g(s2["richardson"]["difference"], 2),
        "s2_cut": _g(max(row["cut"] for row in s2["steady"]), 2),
        "s2_wake_slope": f"{s2['wake_slope']:.2f}",
        "s2_table": s2_table,
        "s2_steady_table": s2_steady,
        "s2_seconds": _seconds(s2["seconds"]),
        "s2_largest": s2["oscillatory"][-1]["boxes"],
        "f9_interval": _g(f9["interval_vs_eq63"], 2),
        "f9_centre": _g(f9["centre_vs_mpmath"], 2),
        "f9_next": f"{100 * f9['next_to_load']:.2f} %",
    }


def render(table: KernelTable, r: dict, seconds: dict[str, float], total: float) -> str:
    """The report, :data:`TEMPLATE` filled with the measured numbers.

    Parameters
    ----------
    table : KernelTable
        The kernel table the cases ran on (its versions, domains and stated accuracy).
    r : dict
        Case name -> result: ``kernel``, ``table_error``, ``scan``, ``small_kappa``,
        ``airfoil``, ``steady_cla``, ``oscillatory``, ``assembly_time``, ``t_tail``,
        ``sinking_tail``, ``scheme2``, ``lookup``, ``dlm`` and ``errata`` (the functions
        of :mod:`.cases`).
    seconds : dict
        Figure name -> seconds its case and plot took, in the figures' order.
    total : float
        Seconds of the whole run.

    Returns
    -------
    str
        The markdown of ``validation.md``.
    """
    dom, reach = table.tabulated, table.domain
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
    figure_times = ", ".join(f"{i + 1}: {_seconds(s)}" for i, s in enumerate(seconds.values()))
    # The largest grid, and the largest that panelaero was timed on, of the rectangle.
    largest = asm["uniform"]["sizes"][-1]["boxes"]
    pa_max = max(row["boxes"] for row in asm["uniform"]["sizes"] if "panelaero_seconds" in row)
    values = {
        "date": datetime.date.today().isoformat(),
        "version": houbolt_tables.__version__,
        "table_version": table.version,
        "table2d_version": table.airfoil.version,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "matplotlib": _version("matplotlib"),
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
        "small_kappa_lookup_worst": _g(
            max(x["lookup_of_unsteady_part"] for x in r["small_kappa"]["rows"]), 2
        ),
        "reach_table": _reach_table(r["reach"]),
        "reach_points": r["reach"]["points"],
        "reach_x": reach["x"][1],
        "reach_n": reach["n"][1],
        "reach_k": reach["kappa"][1],
        "reach_m": reach["mach"][1],
        "reach_half_k": reach["kappa"][1] / 2,
        "exact_below": EXACT_BELOW,
        "kernel_cases": ", ".join(f"({k:g}, {m:g})" for k, m in r["kernel"]["cases"]),
        "kernel_worst": _g(r["kernel"]["worst"]),
        "x_min": dom["x"][0],
        "x_max": dom["x"][1],
        "n_max": dom["n"][1],
        "k_max": dom["kappa"][1],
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
        "asm_pa_max": f"{pa_max:,}",
        "asm_max": f"{largest:,}",
        "asm_uniform_pa": _seconds(asm_at("uniform", pa_max)),
        "asm_swept_pa": _seconds(asm_at("swept", pa_max)),
        "asm_uniform_max": _seconds(asm_at("uniform", largest)),
        "asm_swept_max": _seconds(asm_at("swept", largest)),
        "asm_ratio_uniform": f"{asm_at('uniform', pa_max, 'ratio'):.0f}",
        "asm_ratio_swept": f"{asm_at('swept', pa_max, 'ratio'):.0f}",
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
        **_nonplanar_values(r),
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
    return TEMPLATE.read_text().format(**values)

"""A deck's SOL 144 trim subcases with this package's steady aerodynamics.

:func:`run_trim` reads, for one subcase, its TRIM card (Mach number, dynamic pressure, the
fixed trim variables, AEQR), the AESTAT and AESURF labels (the free variables are the
others, as in Nastran), SUPORT (the support point and components), AEROS (REFC, REFB,
REFS, RCSID, SYMXZ) and PARAM AUNITS, and the DMI W2GJ (a fixed incidence of each box),
WKK and FA2J where present, and solves the trim with :func:`houbolt_tables.trim`, with
the deck's MONPNT1 monitor points (:mod:`houbolt_tables.interop.nastran.monitor`; other
monitor kinds named in a warning and not computed).

Conventions, as Nastran states them and this reader applies them (``docs/nastran.md``):

* URDD1..URDD6 are in RCSID's axes, in the TRIM card's units (accelerations divided by
  AUNITS: g's for AUNITS = 1/g). HA144A's RCSID 100 points x forward and z down, so its
  ``URDD3 = -1`` is an acceleration of 1 g **up**: the load of 1 g level flight (Nastran
  folds gravity into the accelerations). The package's URDD3 is up in the aero frame
  (z up); the reader turns one into the other by RCSID's z axis and AUNITS.
* REFS of a half model (SYMXZ) is the half model's area (HA144A: 200 = one wing), as the
  package's AeroReference takes it: the coefficients are the aircraft's.
* The trim variables are printed on the support axes (the deformation is zero at the
  SUPORT components, Nastran's r-set) and the unrestrained derivatives on mean axes
  (:func:`houbolt_tables.trim`).
* W2GJ is an incidence (radians, nose up, in the sense of ANGLEA) added to each box's
  normalwash: the ``INTERCEPT`` column of the derivatives, as Nastran prints it.
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from houbolt_tables.aero.modes import Modes
from houbolt_tables.aeroelastic.static import COEFFICIENTS, RIGID_BODY_LABELS, AeroReference
from houbolt_tables.aeroelastic.structure import StructuralModel
from houbolt_tables.aeroelastic.trim import StabilityDerivatives, TrimResult, trim
from houbolt_tables.interop.nastran.monitor import monitor_points
from houbolt_tables.interop.nastran.source import NastranDeckError
from houbolt_tables.surfaces.symmetry import Symmetry

if TYPE_CHECKING:
    from houbolt_tables.interop.nastran.model import NastranModel
    from houbolt_tables.lookup.strip.table import KernelTable

__all__ = ["INTERCEPT", "run_trim", "subsonic_trim", "trim_command", "trim_subcases"]

#: The label of the fixed W2GJ incidence among the derivatives' columns (Nastran's).
INTERCEPT = "INTERCEPT"
#: Relative tolerance of an RCSID axis against the aero frame's.
AXIS_TOLERANCE = 1e-9
#: The SUPORT components each symmetry's rigid-body motions need (Nastran's numbering).
SUPPORT_COMPONENTS = {
    Symmetry.SYMMETRIC: (3, 5),
    Symmetry.ANTISYMMETRIC: (4,),
    Symmetry.NONE: (3, 4, 5),
}
#: The mode count asked of the deck's own structure for a trim: all of them (the solver
#: returns as many as the structure has), so that the modal static solution is the
#: structure's own, without modal truncation.
ALL_MODES = 1_000_000
#: The acceleration labels and their RCSID axis (0 x, 1 y, 2 z).
ACCELERATION_AXES = {"URDD3": 2, "URDD4": 0, "URDD5": 1}


def trim_subcases(model: NastranModel) -> dict[int, int]:
    """Case control's subcases and the TRIM each selects: ``{subcase: trim ID}``.

    A TRIM above the first SUBCASE applies to every subcase (and to the deck's one
    implicit subcase 1 when there is no SUBCASE).
    """
    lines = [] if model._text is None else model._text.control
    default, current, out = None, None, {}
    for line in lines:
        command = line.text.split("$")[0].strip().upper()
        sub = re.match(r"SUBCASE\s+(\d+)", command)
        if sub:
            current = int(sub.group(1))
            if default is not None:
                out[current] = default
            continue
        if re.match(r"SUPORT1\s*=", command):
            raise NastranDeckError(
                line.path,
                f"SUPORT1 = in case control: the trim reader takes the SUPORT bulk card; "
                f"replace '{command}' by a SUPORT card",
                line=line.number,
            )
        found = re.match(r"TRIM\s*=\s*(\d+)", command)
        if found:
            if current is None:
                default = int(found.group(1))
            else:
                out[current] = int(found.group(1))
    if default is not None and not out:
        out[1] = default
    return out


def subsonic_trim(model: NastranModel, subcase: int) -> int:
    """The TRIM ID of ``subcase``, refusing a missing card or a Mach number >= 1."""
    cases = trim_subcases(model)
    if subcase not in cases:
        raise NastranDeckError(
            model.source,
            f"subcase = {subcase!r}: the subcases with a TRIM are {sorted(cases) or 'none'}",
        )
    sid = cases[subcase]
    card = model._bdf.trims.get(sid)
    if card is None:
        raise NastranDeckError(
            model.source, f"SUBCASE {subcase} selects TRIM {sid}, which the deck lacks: add it"
        )
    if float(card.mach) >= 1.0:
        raise model.error(
            f"TRIM {sid} (SUBCASE {subcase}) has MACH = {float(card.mach):g}: Scheme I is "
            "subsonic (M < 1); the reader runs the deck's subsonic trims only, so give this "
            "subcase M < 1 or leave it out"
        )
    return sid


def run_trim(model: NastranModel, subcase: int, table: KernelTable | None = None) -> TrimResult:
    """Trim ``subcase`` of ``model``: the free variables (the AESTAT and AESURF labels its
    TRIM leaves out) that balance the fixed ones, on the model's structure.

    Returns
    -------
    TrimResult
        With the deck's labels; URDDi in the TRIM card's units and RCSID's axes;
        ``derivatives`` with an ``INTERCEPT`` column first where the deck has W2GJ.

    Raises
    ------
    NastranDeckError
        One line naming the card for what the reader does not apply (module docstring).
    """
    from houbolt_tables.interop.nastran.output import _table

    sid = subsonic_trim(model, subcase)
    bdf = model._bdf
    card = bdf.trims[sid]
    if model.structure is None:
        raise model.no_structure()
    what = f"TRIM {sid} (SUBCASE {subcase})"
    aeqr = 1.0 if card.aeqr is None else float(card.aeqr)
    if aeqr != 1.0:
        raise model.error(
            f"TRIM {sid} AEQR = {aeqr:g}: the reader trims the elastic structure (AEQR = 1) "
            "only; use AEQR = 1.0 (houbolt_tables.trim(elastic=False) for a rigid trim)"
        )
    # AELINK's ID is ALWAYS (every trim; pyNastran reads it as 0) or a TRIM's SID.
    links = [
        "ALWAYS" if str(lid) in ("0", "ALWAYS") else str(lid)
        for lid, cards in bdf.aelinks.items()
        if any(
            str(getattr(c, "aelink_id", lid)).upper() in ("0", "ALWAYS", str(sid)) for c in cards
        )
    ]
    if links:
        message = (
            f"AELINK {links[0]} links controls in {what}: the reader does not apply AELINK; "
            "remove it and fix or free the controls on the TRIM"
        )
        raise _card_error(model, "AELINK", links[0], message)
    reference, turn = _reference(model)
    aunits = _aunits(bdf)
    structure, support = _supported(model)
    controls = dict(model.controls)
    incidence = _incidence(model)
    if incidence is not None:
        controls[INTERCEPT] = incidence

    aestat = [str(c.label).upper() for _, c in sorted(bdf.aestats.items())]
    known = set(RIGID_BODY_LABELS) | set(ACCELERATION_AXES) | {"URDD1", "URDD2", "URDD6"}
    known |= {"SIDES", "YAW"}
    odd = [label for label in aestat if label not in known]
    if odd:
        raise model.error(
            f"AESTAT {_aestat_id(bdf, odd[0])} {odd[0]}: not a Nastran rigid-body trim "
            "variable label; use ANGLEA, PITCH, ROLL, URDD1..URDD6, SIDES, YAW"
        )
    fixed_deck = dict(zip((str(x).upper() for x in card.labels),
                          (float(v) for v in card.uxs), strict=True))  # fmt: skip
    # One system first, to know which labels the grid's symmetry holds.
    from houbolt_tables.aeroelastic.static import StaticAeroelasticModel

    kernel = _table(table)
    system = StaticAeroelasticModel(
        structure,
        kernel,
        mach=float(card.mach),
        reference=reference,
        controls=controls,
        support=support,
    )
    held = set(system.labels) - {INTERCEPT}
    monitors, skipped = monitor_points(model)
    for line in skipped:  # a trim runs whatever monitor points it cannot compute
        warnings.warn(f"{model.source.name}: {line}", RuntimeWarning, stacklevel=3)
    if "ROLL" in held and turn[0, 0] < 0:
        # Whether Nastran takes ROLL (as it takes URDD4) about RCSID's x, forward here, is
        # not settled for this reader: refused rather than guessed.
        raise model.error(
            f"AEROS {int(bdf.aeros.acsid or 0)} RCSID {int(bdf.aeros.rcsid or 0)} points x "
            f"forward, and {what} is a rolling trim: the reader takes ROLL and URDD4 with "
            "RCSID's x aft (along the aero frame's) only; give an RCSID with x aft"
        )
    for label, value in fixed_deck.items():
        if label not in aestat and label not in model.controls:
            raise model.error(
                f"TRIM {sid} fixes {label}, which no AESTAT or AESURF defines: add the AESTAT "
                "or remove it from the TRIM"
            )
        if label not in held and value != 0.0:
            raise model.error(
                f"TRIM {sid} fixes {label} = {value:g}, which a grid of symmetry "
                f"{model.symmetry.name} does not hold (it holds {sorted(held)}): give it 0 "
                "or a model of the other symmetry"
            )
    present = [label for label in system.labels if label in set(aestat) | set(model.controls)]
    free = [label for label in present if label not in fixed_deck]
    scale = {label: _acceleration_scale(label, turn, aunits) for label in ACCELERATION_AXES}
    fixed = {label: value * scale.get(label, 1.0) for label, value in fixed_deck.items()
             if label in held}  # fmt: skip
    if incidence is not None:
        fixed[INTERCEPT] = 1.0
    try:
        result = trim(system, dynamic_pressure=float(card.q), fixed=fixed, free=free,
                      axes="support", monitor_points=monitors)  # fmt: skip
    except NastranDeckError:
        raise
    except ValueError as err:
        raise model.error(f"TRIM {sid} (SUBCASE {subcase}): {err}") from None
    if support:
        derivatives = _restrained(model, system, kernel, float(card.q), result)
        result = replace(result, derivatives=derivatives)
    return _deck_result(result, scale)


def _restrained(
    model: NastranModel,
    system: Any,
    table: KernelTable,
    dynamic_pressure: float,
    result: TrimResult,
) -> StabilityDerivatives:
    """The derivatives with the restrained ones of the structure held at the SUPORT.

    Holding a SUPORT grid that carries no mass (HA144A's 90) puts a reaction on a degree
    of freedom the modes condense out: the free structure's modes cannot represent the
    held structure's deformation (they miss its static response to the reaction). So the
    deck's own structure is solved again with the SUPORT components added to its SPC set,
    and its elastic derivatives are the restrained ones. Modes from a file hold no such
    second structure: the restrained derivatives are then the modal ones (the rigid-body
    modes held), said in a warning. The trim itself and the unrestrained derivatives carry
    no reaction (inertia balances the air loads) and are exact on the modes.
    """
    from houbolt_tables.aeroelastic.static import StaticAeroelasticModel

    d = result.derivatives
    modes = model.eigenvectors
    own = (
        modes is not None
        and modes.source is not None
        and (Path(modes.source).resolve() == Path(model.source).resolve())
    )
    if not own:
        warnings.warn(
            f"{model.source.name}: the restrained derivatives hold the rigid-body modes of "
            f"{modes.origin if modes else 'the modes'} at the SUPORT, not the SUPORT grid "
            "itself (a file's modes do not represent the reaction there); the trim and the "
            "unrestrained derivatives are exact on the modes",
            RuntimeWarning,
            stacklevel=4,
        )
        return d
    held = _held_structure(model)
    other = StaticAeroelasticModel(
        held,
        table,
        mach=system.aero.mach,
        reference=system.reference,
        controls=system.controls,
    )
    restrained = other.derivatives(dynamic_pressure)["restrained"]
    return replace(d, restrained=_frozen(restrained))


def _held_structure(model: NastranModel) -> StructuralModel:
    """The deck's own structure with the SUPORT components added to its SPC set, on all
    its modes, splined to the boxes."""
    from houbolt_tables.interop.nastran.model import NastranModes
    from houbolt_tables.interop.nastran.source import parse_deck
    from houbolt_tables.interop.nastran.structure import solve_deck

    parsed = parse_deck(model.source)
    bdf = parsed.bdf
    chosen = set()
    for line in parsed.text.control:  # the set solve_deck takes (SPC = n), else the one
        found = re.match(r"\s*SPC\s*=\s*(\d+)", line.text.split("$")[0].upper())
        if found:
            chosen.add(int(found.group(1)))
    sets = sorted(bdf.spcs)
    sid = chosen.pop() if len(chosen) == 1 else (sets[0] if len(sets) == 1 else None)
    if sid is None:
        sid = 1 if not sets else None
    if sid is None:
        raise model.error(
            f"SPC1 {sets[0]}: the deck has SPC sets {sets} and case control selects none or "
            "several: the restrained derivatives need the one the structure is solved with"
        )
    for card in bdf.suport:
        for node, comps in zip(card.nodes, card.Cs, strict=True):
            bdf.add_spc1(sid, str(comps), [int(node)])
    solved = solve_deck(parsed, ALL_MODES, sid)
    modes = NastranModes(**solved, source=model.source)
    shapes = model.spline_modes(modes)
    mass = modes.generalized_mass
    eig = np.maximum(modes.eigenvalues, 0.0)
    return StructuralModel(np.diag(mass), np.diag(eig * mass), shapes)


def _deck_result(result: TrimResult, scale: Mapping[str, float]) -> TrimResult:
    """The result in the deck's labels and units: URDDi back to the TRIM card's, the
    INTERCEPT out of the variables and first among the derivatives' columns."""
    variables = {label: value / scale.get(label, 1.0) for label, value in
                 result.variables.items() if label != INTERCEPT}  # fmt: skip
    d = result.derivatives
    order = sorted(range(len(d.variables)), key=lambda j: d.variables[j] != INTERCEPT)
    derivatives = StabilityDerivatives(
        variables=tuple(d.variables[j] for j in order),
        coefficients=d.coefficients,
        rigid=_frozen(d.rigid[:, order]),
        restrained=_frozen(d.restrained[:, order]),
        unrestrained=_frozen(d.unrestrained[:, order]),
    )
    hinges = {k: v for k, v in result.hinge_moments.items() if k != INTERCEPT}
    return replace(result, variables=MappingProxyType(variables), derivatives=derivatives,
                   hinge_moments=MappingProxyType(hinges))  # fmt: skip


def _reference(model: NastranModel) -> tuple[AeroReference, NDArray[np.float64]]:
    """AEROS's reference and RCSID's axes (rows) in the aero frame; RCSID must share the
    aero frame's y axis and turn about it by 0 or 180 degrees only."""
    from houbolt_tables.interop.nastran.model import _frame

    bdf = model._bdf
    aeros = bdf.aeros
    if aeros is None:
        raise NastranDeckError(model.source, "has no AEROS: a trim needs REFC, REFB, REFS and "
                               "RCSID; add an AEROS card")  # fmt: skip
    if int(aeros.sym_xy or 0) != 0:
        raise model.error(f"AEROS {int(aeros.acsid or 0)} SYMXY = {aeros.sym_xy}: ground "
                          "effect is not modelled; use SYMXY = 0")  # fmt: skip
    acsid, rcsid = int(aeros.acsid or 0), int(aeros.rcsid or 0)
    aero = _frame(bdf, acsid, "AEROS ACSID")
    axes = _frame(bdf, rcsid, "AEROS RCSID") @ aero.T  # RCSID's unit vectors in aero axes
    diagonal = np.diag(axes)
    if (np.abs(np.abs(axes) - np.eye(3)).max() > AXIS_TOLERANCE or diagonal[1] < 0
            or diagonal[0] * diagonal[2] < 0):  # fmt: skip
        raise model.error(
            f"AEROS {acsid} RCSID {rcsid}: its axes {axes.round(6).tolist()} (in the aero "
            "frame) are not the aero axes or those turned 180 degrees about y (x forward, z "
            "down); the reader takes only these (no stability axes at an angle)"
        )
    origin = bdf.coords[acsid].transform_node_to_local(bdf.coords[rcsid].origin)
    chord, span, area = (float(v) for v in (aeros.cref, aeros.bref, aeros.sref))
    return AeroReference(chord, span, area, tuple(float(v) for v in origin)), axes


def _aunits(bdf: Any) -> float:
    card = bdf.params.get("AUNITS")
    value = 1.0 if card is None else float(card.values[0])
    if not value > 0 or not math.isfinite(value):
        raise ValueError(f"PARAM AUNITS {value}: give a positive factor (1/g for g's)")
    return value


def _acceleration_scale(label: str, axes: NDArray, aunits: float) -> float:
    """Package value per deck value: the RCSID axis's sign in the aero frame over AUNITS
    (Nastran divides the TRIM card's accelerations by AUNITS)."""
    i = ACCELERATION_AXES[label]
    return float(axes[i, i]) / aunits


def _aestat_id(bdf: Any, label: str) -> int:
    return next(i for i, c in bdf.aestats.items() if str(c.label).upper() == label)


def _supported(model: NastranModel) -> tuple[StructuralModel, list[str] | None]:
    """The structure in coordinates whose support ones are the SUPORT components.

    The modal structure's rigid-body modes are replaced by the SUPORT grid's components
    (``a_r = G_r^-1 (s - G_e a_e)``, ``G`` the modes' values there), so that holding them
    holds the grid, as Nastran's r-set does; the elastic modes are kept.
    """
    from houbolt_tables.interop.nastran.model import _frame_values

    bdf, structure = model._bdf, model.structure
    assert structure is not None
    pairs = []
    for card in bdf.suport:
        for node, comps in zip(card.nodes, card.Cs, strict=True):
            pairs += [(int(node), int(c)) for c in str(comps)]
    for sid in sorted(getattr(bdf, "suport1", {})):
        raise model.error(f"SUPORT1 {sid}: the reader takes SUPORT cards only; use SUPORT")
    stiffness = np.diag(structure.stiffness)
    floor = 1e-9 * max(float(np.abs(stiffness).max()), 1e-300)
    rigid = np.flatnonzero(np.abs(stiffness) <= floor)
    needed = SUPPORT_COMPONENTS[model.symmetry]
    if not pairs:
        if rigid.size:
            raise NastranDeckError(
                model.source,
                f"has no SUPORT, and its structure has {rigid.size} rigid-body modes: add "
                f"SUPORT components {needed} of a grid (the trim's support)",
            )
        return structure, None
    comps = sorted(c for _, c in pairs)
    if tuple(comps) != needed:
        raise model.error(
            f"SUPORT {pairs[0][0]} components {comps}: a grid of symmetry "
            f"{model.symmetry.name} trims with components {list(needed)} (one each)"
        )
    if rigid.size != len(needed):
        raise model.error(
            f"SUPORT {pairs[0][0]} holds {len(needed)} components, and the structure has "
            f"{rigid.size} rigid-body modes: they must match (constrain the others by SPC)"
        )
    if not np.allclose(structure.mass, np.diag(np.diag(structure.mass))):
        # The SUPORT coordinates replace the rigid-body modes of a modal (diagonal) model.
        raise model.error(
            f"SUPORT {pairs[0][0]}: the structure's generalized mass is not diagonal; give "
            "the modes of a normal modes solution"
        )
    modes = model.eigenvectors
    assert modes is not None
    names = structure.modes.names
    index = [modes.names.index(name) for name in names]
    kept = type(modes)(modes.ids, modes.shapes[index], modes.eigenvalues[index],
                       modes.generalized_mass[index], names, modes.source)  # fmt: skip
    values = _frame_values(bdf, kept, model._acsid)
    missing = [g for g, _ in pairs if g not in values]
    if missing:
        raise model.error(f"SUPORT {missing[0]}: the modes lack grid {missing[0]}")
    g = np.array([values[node][:, c - 1] for node, c in pairs])  # (r, m)
    elastic = np.setdiff1d(np.arange(structure.count), rigid)
    g_r = g[:, rigid]
    if abs(np.linalg.det(g_r)) <= 1e-12 * max(float(np.abs(g_r).max()) ** len(rigid), 1e-300):
        raise model.error(
            f"SUPORT {pairs[0][0]} components {comps} do not hold the rigid-body modes (they "
            "leave them still): support a grid the rigid motions move"
        )
    t = np.eye(structure.count)
    inverse = np.linalg.inv(g_r)
    t[np.ix_(rigid, rigid)] = inverse
    t[np.ix_(rigid, elastic)] = -inverse @ g[:, elastic]
    shapes = structure.modes
    labels = list(names)
    for j, (node, c) in zip(rigid, pairs, strict=True):
        labels[j] = f"GRID {node} {('T1', 'T2', 'T3', 'R1', 'R2', 'R3')[c - 1]}"
    modes_v = Modes.from_values(shapes.grid, shapes.load_z @ t, shapes.downwash_z @ t,
                                shapes.downwash_slope @ t, labels)  # fmt: skip
    mass = t.T @ structure.mass @ t
    stiff = t.T @ structure.stiffness @ t
    # The rigid rows of K' are zero to round-off; make them exactly so (the support test).
    stiff[rigid], stiff[:, rigid] = 0.0, 0.0
    return StructuralModel(0.5 * (mass + mass.T), stiff, modes_v), [labels[j] for j in rigid]


def _incidence(model: NastranModel) -> Modes | None:
    """DMI W2GJ as a one-column mode of slope ``-W2GJ`` (an incidence nose up, in the
    sense of ANGLEA); FA2J other than 0 refused."""
    bdf = model._bdf
    boxes = np.unique(model.box_ids)

    def matrix(name: str) -> NDArray | None:
        card = bdf.dmi.get(name)
        if card is None:
            return None
        value = np.asarray(card.get_matrix(is_sparse=False)[0], dtype=float)
        return value

    # WKK other than 1 is refused when the deck is read (cards.py), for every analysis.
    fa2j = matrix("FA2J")
    if fa2j is not None and np.any(fa2j != 0):
        raise _dmi_error(model, "FA2J", "nonzero forces are not applied; remove FA2J or give zeros")
    w2gj = matrix("W2GJ")
    if w2gj is None or not np.any(w2gj):
        return None
    if w2gj.shape != (boxes.size, 1):
        raise _dmi_error(
            model,
            "W2GJ",
            f"has shape {w2gj.shape}: the reader applies one column of one row per "
            f"box ({boxes.size}, 1), in box ID order",
        )
    theta = w2gj[np.searchsorted(boxes, model.box_ids), 0]
    zero = np.zeros(model.grid.size)
    return Modes.from_values(model.grid, zero, zero, -theta, (INTERCEPT,))


def _dmi_error(model: NastranModel, name: str, message: str) -> NastranDeckError:
    """A refusal at the line of DMI ``name`` (its ID is a name, not a number)."""
    return _card_error(model, "DMI", name, f"DMI {name}: {message}")


def _card_error(model: NastranModel, card: str, ident: str, message: str) -> NastranDeckError:
    """A refusal at the line of ``card`` ``ident`` where the ID is not a number (a name,
    ALWAYS), which :meth:`NastranModel.error` does not find from the message alone."""
    return model.error(message) if model._text is None else model._text.error(message, card, ident)


def _frozen(arr: NDArray) -> NDArray:
    arr = np.array(arr)
    arr.flags.writeable = False
    return arr


def trim_command(argv: Sequence[str] | None = None) -> int:
    """``houbolt-tables trim DECK [--op2 F | --modes F | --solve] [--subcase N] [--out
    DIR]``: prints each subcase's AEROSTATIC DATA RECAP, TRIM VARIABLE and derivative
    tables (:meth:`TrimResult.recap`) and, with ``--out``, writes them to
    ``trim_<SUBCASE>.txt``, the box forces to ``trim_<SUBCASE>_forces.csv`` and, where the
    deck has MONPNT1 cards, their loads to ``trim_<SUBCASE>_monitor.csv``.

    Without ``--op2`` or ``--modes`` the modes are those of the deck's own stick model,
    all of them (``NastranModes.from_deck``).
    """
    from houbolt_tables.interop.nastran.model import NastranModes, load_model
    from houbolt_tables.interop.nastran.output import _parser, _warnings_as_lines

    parser = _parser("houbolt-tables trim", "Trim a Nastran deck's SOL 144 subcases.")
    parser.add_argument("--subcase", type=int, help="the subcase ID (default: every TRIM)")
    parser.add_argument("--out", type=Path, help="directory for trim_<SUBCASE>.txt and .csv")
    args = parser.parse_args(argv)
    with _warnings_as_lines():
        modes = args.modes
        if args.op2 is None and modes is None:
            modes = NastranModes.from_deck(args.deck, count=ALL_MODES)
        model = load_model(args.deck, op2=args.op2, modes=modes, regrid=args.regrid)
        subcases = sorted(trim_subcases(model)) if args.subcase is None else [args.subcase]
        results = model.trim(args.subcase)
    results = results if isinstance(results, tuple) else (results,)
    if args.subcase is None:  # those refused (supersonic) were warned about and left out
        subcases = [s for s in subcases if _subsonic(model, s)]
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
    for subcase, result in zip(subcases, results, strict=True):
        text = f"SUBCASE {subcase} (TRIM {trim_subcases(model)[subcase]})\n{result.recap()}\n"
        print(text)
        if args.out is not None:
            (args.out / f"trim_{subcase}.txt").write_text(text)
            _write_forces(model, result, args.out / f"trim_{subcase}_forces.csv")
            if result.monitor_loads:
                _write_monitor(result, args.out / f"trim_{subcase}_monitor.csv")
    return 0


def _subsonic(model: NastranModel, subcase: int) -> bool:
    try:
        subsonic_trim(model, subcase)
    except NastranDeckError:
        return False
    return True


def _write_monitor(result: TrimResult, path: Path) -> None:
    """Each monitor point's loads, a row per point and kind (rigid, elastic), the
    components it reports (as its printed table), dimensional."""
    lines = ["name,kind,component,class,rigid_or_elastic,cx,cy,cz,cmx,cmy,cmz"]
    for name, loads in result.monitor_loads.items():
        for which, values in (("rigid", loads.rigid), ("elastic", loads.elastic)):
            cells = [f"{values[c]:.9e}" if c in values else "" for c in COEFFICIENTS]
            lines.append(f"{name},{loads.point.kind},{loads.point.component},GENERAL,{which},"
                         + ",".join(cells))  # fmt: skip
    path.write_text("\n".join(lines) + "\n")


def _write_forces(model: NastranModel, result: TrimResult, path: Path) -> None:
    """Each box's Nastran ID, load point (aero frame), dCp and force ``q dCp area n``."""
    points = model.grid.load_points_3d
    lines = ["box,x,y,z,dcp,fx,fy,fz"]
    for i, box in enumerate(model.box_ids.tolist()):
        values = (*points[i], result.pressures[i], *result.box_forces[i])
        lines.append(f"{box}," + ",".join(f"{v:.9e}" for v in values))
    path.write_text("\n".join(lines) + "\n")

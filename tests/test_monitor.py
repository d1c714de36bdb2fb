"""A deck's monitor points (MONPNT1 with AECOMP, AECOMPL) in a trim:
interop/nastran/monitor.py on aeroelastic/monitor.py.

References: sums and cross products written out here; HA144A's CONM2 weights (the trimmed
loads carry them, 1 g level flight); the splines' reproduction of rigid motions (tested in
test_nastran_splines.py), by which the loads they put on the grids keep the boxes' total
force and moment; Nastran's coordinate-system rules (the CD axes)."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pyNastran")

from houbolt_tables.aeroelastic.monitor import MonitorPoint
from houbolt_tables.interop.nastran import NastranDeckError, NastranModes, load_model
from houbolt_tables.interop.nastran.monitor import monitor_points
from houbolt_tables.interop.nastran.trim import ALL_MODES

DATA = Path(__file__).parent / "data" / "nastran"


# ------------------------------------------------------------------ HA144A with monitor points


#: HA144A's CONM2s: basic x -> weight (lb, 1 g), as tests/test_nastran_trim.py.
WEIGHTS = {0.0: 1500.0, 10.0: 1500.0, 20.0: 1500.0, 30.0: 1500.0, 24.61325: 600.0,
           29.61325: 400.0, 18.83975: 600.0, 23.83975: 400.0}  # fmt: skip
W = sum(WEIGHTS.values())  # 8000 lb
X_CG = sum(w * x for x, w in WEIGHTS.items()) / W  # 17.18..., basic
X_SUPPORT, X_ACSID, C = 15.0, 12.5, 10.0


def _cards():
    """MONPNT1, AECOMP, AECOMPL and MONDSP1 cards, by pyNastran's card writer."""
    from pyNastran.bdf.cards.aero.aero import AECOMP, AECOMPL, MONDSP1, MONPNT1

    return [
        MONPNT1("ALL", "ALL BOXES ABOUT THE SUPORT", "123456", "ALLBOX", [X_SUPPORT, 0, 0]),
        MONPNT1("ALLCG", "ALL BOXES ABOUT THE CG", "123456", "ALLBOX", [X_CG, 0, 0]),
        # CP 1 (ACSID 1: the basic axes from basic x = 12.5), CD 100 (RCSID: x forward,
        # z down).
        MONPNT1("MOVED", "ALL BOXES ELSEWHERE", "123456", "ALLBOX", [7.5, 5.0, 1.0], cp=1),
        MONPNT1("TURNED", "ALL BOXES ON RCSID", "123456", "ALLBOX", [X_SUPPORT, 0, 0], cd=100),
        MONPNT1("CANARD", "CANARD PANEL", "123456", "CANARD", [10.0, 2.0, 0.5]),
        MONPNT1("CZCMY", "TWO COMPONENTS", "35", "ALLBOX", [X_SUPPORT, 0, 0]),
        MONPNT1("UNION", "CANARD AND WING", "123456", "BOTH", [X_SUPPORT, 0, 0]),
        MONPNT1("GRIDS", "WING AND CANARD GRIDS", "123456", "GRIDS", [X_SUPPORT, 0, 0]),
        AECOMP("ALLBOX", "CAERO", [1000, 1100]),
        AECOMP("CANARD", "CAERO", [1000]),
        AECOMP("WING", "AELIST", [2]),
        AECOMPL("BOTH", ["CANARD", "WING"]),
        AECOMP("WGRIDS", "SET1", [1100]),
        AECOMP("CGRIDS", "SET1", [1000]),
        AECOMPL("GRIDS", ["WGRIDS", "CGRIDS"]),
        MONDSP1("DISP", "A DISPLACEMENT MONITOR", "3", "ALLBOX", [X_SUPPORT, 0, 0]),
    ]


def _deck(path: Path, cards) -> Path:
    text = (DATA / "ha144a.dat").read_text()
    path.write_text(text.replace("ENDDATA", "".join(c.write_card() for c in cards) + "ENDDATA"))
    return path


@pytest.fixture(scope="module")
def trimmed(tmp_path_factory):
    path = _deck(tmp_path_factory.mktemp("monitor") / "ha144a_monitor.dat", _cards())
    model = load_model(path, modes=NastranModes.from_deck(path, count=ALL_MODES))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        results = model.trim()
    return model, dict(zip((1, 2), results, strict=True)), caught


def test_all_boxes_carry_the_weight_about_the_support_and_nothing_about_the_cg(trimmed):
    model, results, _ = trimmed
    moment = sum(w * (x - X_SUPPORT) for x, w in WEIGHTS.items())  # the weights', nose up
    # The CG as the card's 8-character field holds it (17.18xxx to 1e-5).
    x_cg = next(float(m.xyz[0]) for m in model._bdf.monitor_points if m.name == "ALLCG")
    assert abs(x_cg - X_CG) < 1e-4
    off_cg = sum(w * (x - x_cg) for x, w in WEIGHTS.items())  # 8000 lb x (x_cg - X_CG)
    for result in results.values():
        loads = result.monitor_loads
        assert list(loads) == ["ALL", "ALLCG", "MOVED", "TURNED", "CANARD", "CZCMY", "UNION",
                               "GRIDS"]  # fmt: skip
        e = loads["ALL"].elastic
        assert abs(e["CZ"] - W) <= 1e-8 * W
        assert abs(e["CX"]) <= 1e-8 * W and abs(e["CY"]) <= 1e-8 * W
        # The air loads' moment about the support balances the weights' (URDD5 = 0)...
        assert abs(e["CMY"] + moment) <= 1e-8 * W * C
        # ... and about the centre of mass there is none (but the card's rounding).
        assert abs(loads["ALLCG"].elastic["CMY"] + off_cg) <= 1e-8 * W * C
        assert abs(off_cg) < 0.1
        assert abs(loads["ALLCG"].elastic["CZ"] - W) <= 1e-8 * W


def test_the_rigid_column_is_the_rigid_derivatives_at_the_trim(trimmed):
    """RIGID AIR = q S sum_v (rigid dCZ/dv) v over the trimmed variables (INTERCEPT 1)."""
    _, results, _ = trimmed
    for result in results.values():
        d, v = result.derivatives, dict(result.variables, INTERCEPT=1.0)
        q, s = result.dynamic_pressure, result.reference.area
        cz = q * s * sum(d["CZ", name][0] * v[name] for name in d.variables)
        cmy = q * s * C * sum(d["CMY", name][0] * v[name] for name in d.variables)
        rigid = result.monitor_loads["ALL"].rigid
        assert abs(rigid["CZ"] - cz) <= 1e-10 * W
        assert abs(rigid["CMY"] - cmy) <= 1e-10 * W * C  # about the support = REFERENCE
    # At q = 1200 the wash-in carries a third of the weight: rigid and elastic differ.
    assert results[2].monitor_loads["ALL"].rigid["CZ"] < 0.7 * W


def test_one_panel_against_its_box_forces_by_hand(trimmed):
    model, results, _ = trimmed
    canard = (model.box_ids >= 1000) & (model.box_ids <= 1007)
    assert canard.sum() == 8  # CAERO1 1000: 2 strips x 4 boxes
    r = model.grid.load_points_3d[canard]  # aero frame: basic x - 12.5
    o = np.array([10.0 - X_ACSID, 2.0, 0.5])  # MONPNT1 CANARD's point (basic)
    for result in results.values():
        f = result.box_forces[canard]
        dx, dy, dz = (r - o).T
        fx, fy, fz = f.T
        hand = {
            "CX": fx.sum(), "CY": fy.sum(), "CZ": fz.sum(),
            "CMX": np.sum(dy * fz - dz * fy),
            "CMY": np.sum(dz * fx - dx * fz),
            "CMZ": np.sum(dx * fy - dy * fx),
        }  # fmt: skip
        got = result.monitor_loads["CANARD"].elastic
        for name, value in hand.items():
            assert abs(got[name] - value) <= 1e-10 * W * C, name
        assert got["CZ"] > 0.1 * W  # the canard lifts (a real share, not a zero sum)


def test_a_moved_point_and_turned_axes(trimmed):
    _, results, _ = trimmed
    for result in results.values():
        loads = result.monitor_loads
        base = np.array([loads["ALL"].elastic[c] for c in ("CX", "CY", "CZ", "CMX", "CMY",
                                                          "CMZ")])  # fmt: skip
        # MOVED: CP 1's (7.5, 5, 1) is basic (20, 5, 1): M' = M - (r' - r) x F.
        moved = np.array(list(loads["MOVED"].elastic.values()))
        d = np.array([20.0 - X_SUPPORT, 5.0, 1.0])
        np.testing.assert_allclose(moved[:3], base[:3], rtol=0, atol=1e-9 * W)
        np.testing.assert_allclose(moved[3:], base[3:] - np.cross(d, base[:3]), rtol=0,
                                   atol=1e-9 * W * C)  # fmt: skip
        # TURNED: on CD 100's axes (x forward = -x, y = y, z down = -z).
        turned = np.array(list(loads["TURNED"].elastic.values()))
        flip = np.array([-1, 1, -1, -1, 1, -1])
        np.testing.assert_allclose(turned, flip * base, rtol=0, atol=1e-9 * W * C)
        assert list(loads["CZCMY"].elastic) == ["CZ", "CMY"]
        assert loads["CZCMY"].elastic["CZ"] == loads["ALL"].elastic["CZ"]


def test_unions_and_the_grid_kind_keep_the_totals(trimmed):
    """AECOMPL of the canard and the wing (AELIST 2) is every box; the loads the beam
    splines put on all their grids keep the boxes' total force (and moment: the splines
    reproduce heave and pitch, test_nastran_splines.py)."""
    _, results, _ = trimmed
    for result in results.values():
        loads = result.monitor_loads
        for column in ("rigid", "elastic"):
            every = getattr(loads["ALL"], column)
            union = getattr(loads["UNION"], column)
            grids = getattr(loads["GRIDS"], column)
            for name in every:
                scale = W if name in ("CX", "CY", "CZ") else W * C
                assert abs(union[name] - every[name]) <= 1e-10 * scale, name
                assert abs(grids[name] - every[name]) <= 1e-9 * scale, name
        assert loads["GRIDS"].point.kind == "structural"
        assert loads["ALL"].point.kind == "aerodynamic"


def test_other_monitor_kinds_are_skipped_in_one_line_and_printing(trimmed):
    _, results, caught = trimmed
    lines = {str(w.message) for w in caught if "MONDSP1" in str(w.message)}
    assert lines == {"ha144a_monitor.dat: MONDSP1 DISP (displacements) is not computed: a "
                     "trim computes the integrated aerodynamic loads of MONPNT1 only"}  # fmt: skip
    result = results[1]
    text = result.recap()
    assert "A E R O D Y N A M I C   M O N I T O R   P O I N T   I N T E G R A T E D" in text
    assert "MONITOR POINT NAME = CANARD    COMPONENT = CANARD" in text
    assert "LABEL = ALL BOXES ABOUT THE SUPORT" in text
    assert "S T R U C T U R A L   M O N I T O R   P O I N T" in text
    assert f"{result.monitor_loads['ALL'].elastic['CZ']:>17.6E}" in text
    with pytest.raises(TypeError):
        result.monitor_loads["ALL"] = None  # type: ignore[index]
    with pytest.raises(TypeError):
        result.monitor_loads["ALL"].elastic["CZ"] = 0.0  # type: ignore[index]
    assert not result.monitor_loads["ALL"].point.points.flags.writeable


def test_the_cli_writes_the_monitor_loads_with_out(trimmed, tmp_path, monkeypatch, capsys):
    from houbolt_tables.cli import main
    from houbolt_tables.interop.nastran import trim as deck_trim

    model, results, _ = trimmed
    real = deck_trim.subsonic_trim

    def stub(m, sub, table=None):  # the refusals are the real ones; the trims computed
        real(m, sub)
        return results[sub]

    monkeypatch.setattr(deck_trim, "run_trim", stub)
    assert main(["trim", str(model.source), "--subcase", "1", "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    rows = [r.split(",") for r in (tmp_path / "trim_1_monitor.csv").read_text().splitlines()]
    assert rows[0] == ["name", "kind", "component", "class", "rigid_or_elastic", "cx", "cy",
                       "cz", "cmx", "cmy", "cmz"]  # fmt: skip
    by = {(r[0], r[4]): r for r in rows[1:]}
    assert len(by) == 2 * len(results[1].monitor_loads)
    # All boxes carry the 8000 lb (the weights, as above); CZCMY reports CZ and CMY only.
    assert abs(float(by["ALL", "elastic"][7]) - W) <= 1e-8 * W
    assert by["ALL", "elastic"][1:4] == ["aerodynamic", "ALLBOX", "GENERAL"]
    assert by["GRIDS", "rigid"][1] == "structural"
    assert [c == "" for c in by["CZCMY", "rigid"][5:]] == [True, True, False, True, False, True]


@pytest.mark.parametrize(
    ("cards", "match"),
    [
        (lambda m: [m.MONPNT1("BAD", "NO SUCH COMPONENT", "3", "NOPE", [0, 0, 0])],
         r"MONPNT1 BAD: COMP = NOPE names no AECOMP or AECOMPL"),
        (lambda m: [m.MONPNT1("BAD", "X", "3", "C", [0, 0, 0]), m.AECOMP("C", "CAERO", [9])],
         # pyNastran's cross-reference finds this one as the deck is read (no line).
         r"eid=9 not found, which is required by AECOMP name='C'"),
        (lambda m: [m.MONPNT1("BAD", "X", "3", "U", [0, 0, 0]), m.AECOMP("A", "CAERO", [1000]),
                    m.AECOMP("S", "SET1", [1000]), m.AECOMPL("U", ["A", "S"])],
         r"AECOMPL U joins aerodynamic .* and structural"),
    ],
)  # fmt: skip
def test_a_missing_or_mixed_component_is_refused_in_one_line(tmp_path, cards, match):
    from pyNastran.bdf.cards.aero import aero

    path = _deck(tmp_path / "bad.dat", cards(aero))
    with pytest.raises(NastranDeckError, match=match) as err:
        monitor_points(load_model(path))  # no trim needed: the cards are read on their own
    assert "\n" not in str(err.value)
    assert str(err.value).startswith("bad.dat:")
    if "pyNastran" not in str(err.value):  # at the card's line
        assert re.match(r"bad\.dat:\d+: ", str(err.value))


def test_fmondsp_grid_loads_keep_the_boxes_force_and_moment():
    """MSC's monitor point deck: SPLINE5s on the wing, tail and fin (slopes or twists
    attached). Its MONPNT1s read (MONDSP1 skipped); a load on every box splined onto all
    the splines' grids keeps its total force and moment."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # pyNastran's notes on the structural cards
        model = load_model(DATA / "fmondsp.dat")
    points, skipped = monitor_points(model)
    assert [p.name for p in points] == ["R_ROOTS", "G38", "G42", "G46", "R_ROOTA"]
    assert len(skipped) == 2 and all(line.startswith("MONDSP1") for line in skipped)
    root = points[-1]  # AECOMP R_WINGAL: AELIST 1001, box 107001 alone
    assert root.kind == "aerodynamic" and root.points.shape == (1, 3)
    assert root.components == ("CZ", "CMX", "CMY")  # AXES 345
    grids = sorted({g for sp in model.splines for g in sp.grid_ids})
    from houbolt_tables.interop.nastran.monitor import _grid_transfer

    positions, transfer = _grid_transfer(model, grids, "every spline's grids")
    every = MonitorPoint.on_boxes("BOXES", model.grid, np.arange(model.grid.size), [1, 0, 0])
    onto = MonitorPoint.on_points("GRIDS", positions, transfer, [1, 0, 0])
    rng = np.random.default_rng(5)
    forces = rng.uniform(0.5, 1.5, model.grid.size)[:, None] * model.grid.normals
    a, b = every.loads(forces), onto.loads(forces)
    scale = float(np.abs(forces).sum())
    for name in ("CX", "CY", "CZ", "CMY"):  # heave and pitch are reproduced (the fin too)
        assert abs(a[name] - b[name]) <= 1e-9 * scale * 10, name
    assert abs(a["CZ"]) > 0.1 * scale


def test_the_ha144a_example_prints_the_trims_and_draws_only_when_asked(tmp_path, repo_env):
    """examples/ha144a_trim.py as a user runs it: the recaps of both subcases, and its
    figure at --plot's path alone (the docs' figure is made so)."""
    import subprocess
    import sys

    script = Path(__file__).resolve().parent.parent / "examples" / "ha144a_trim.py"
    env = dict(repo_env, NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    plain = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env,
                           capture_output=True, text=True, timeout=600)  # fmt: skip
    assert plain.returncode == 0, plain.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["numba"]  # nothing written
    assert plain.stdout.count("A E R O S T A T I C   D A T A   R E C A P") == 2
    assert "1.700816E-01" in plain.stdout and "1.580245E-03" in plain.stdout  # ANGLEA
    figure = tmp_path / "fig.png"
    drawn = subprocess.run([sys.executable, str(script), "--plot", str(figure)], cwd=tmp_path,
                           env=env, capture_output=True, text=True, timeout=600)  # fmt: skip
    assert drawn.returncode == 0, drawn.stderr
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

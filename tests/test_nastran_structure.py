"""A deck's own stick model solved for its modes (NastranModes.from_deck): pt145's beam
against the hand finite elements of tests/test_nastran.py (themselves held to closed
forms there), the same wing in NASTRAN-95's form through GRDSET, a CONM2 with an offset
against the two-degree-of-freedom closed form, and the refusal of cards the solver does
not read.
"""

import math
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pyNastran")

from test_nastran import _pt145_modes
from test_nastran_errors import _card, _write

from houbolt_tables.interop.nastran import NastranDeckError, NastranModes, load_model

pytestmark = pytest.mark.nastran

DATA = Path(__file__).parent / "data" / "nastran"


@pytest.fixture(scope="module")
def pt145_modes():
    return NastranModes.from_deck(DATA / "pt145.bdf"), _pt145_modes()[0]


def test_pt145_beam_from_the_deck_is_the_hand_beam(pt145_modes):
    """CBAR with PARAM COUPMASS (consistent bending mass), CMASS2 torsional inertias, PS
    126 and SPC1 345 at the root, in CORD2R 1 (every grid's CP and CD); PARAM LMODES 3 and
    EIGR NORM MAX: three modes, the largest component +1."""
    mine, hand = pt145_modes
    assert mine.count == 3 and mine.source == DATA / "pt145.bdf"
    np.testing.assert_array_equal(mine.ids, hand.ids)
    np.testing.assert_allclose(mine.eigenvalues, hand.eigenvalues, rtol=1e-9)
    np.testing.assert_allclose(mine.shapes, hand.shapes, rtol=0, atol=1e-10)
    np.testing.assert_allclose(mine.generalized_mass, hand.generalized_mass, rtol=1e-9)
    # In the grids' CD frame: T1, T2, R3 held by PS = 126, the root held by the SPC.
    assert np.abs(mine.shapes[:, :, [0, 1, 5]]).max() == 0.0
    assert np.abs(mine.shapes[:, 0, :]).max() == 0.0
    np.testing.assert_allclose(np.abs(mine.shapes).reshape(3, -1).max(axis=1), 1.0, rtol=1e-15)


def test_nastran95_deck_gives_the_same_modes(pt145_modes):
    mine, _ = pt145_modes
    nastran95 = NastranModes.from_deck(DATA / "d10021a.inp")  # GRDSET CP, CD, PS
    np.testing.assert_allclose(nastran95.shapes, mine.shapes, rtol=0, atol=1e-14)
    np.testing.assert_allclose(nastran95.eigenvalues, mine.eigenvalues, rtol=1e-14)


def test_pt145_flutter_on_the_decks_own_modes(pt145_modes):
    mine, hand = pt145_modes
    results = [load_model(DATA / "pt145.bdf", modes=m).flutter(30) for m in (mine, hand)]
    assert results[0].flutter_speed == pytest.approx(results[1].flutter_speed, rel=1e-7)
    assert results[0].flutter_frequency == pytest.approx(results[1].flutter_frequency, rel=1e-7)
    # docs/nastran.md: 6095 in/s, 136 Hz on the deck's 4 x 6 boxes (Nastran's beam spline).
    assert round(results[0].flutter_speed) == 6095
    assert round(results[0].flutter_frequency / (2 * math.pi)) == 136


def _point_mass_deck(path, conm2):
    """One grid (at (1, 2, 0)) free in T1 and R2 only, on springs 100 and 40, with the
    CONM2 ``conm2`` (its two lines)."""
    lines = [
        _card("GRID", 1, None, 1.0, 2.0, 0.0, None, 2346),
        *conm2,
        _card("CELAS2", 11, 100.0, 1, 1),
        _card("CELAS2", 12, 40.0, 1, 5),
        _card("EIGRL", 1, None, None, 2),
    ]
    return _write(path, lines)


@pytest.mark.parametrize(
    "conm2",
    [
        # mass 2 at 0.5 above the grid (offset in CID 0), I22 = 0.3 about its centre
        (_card("CONM2", 5, 1, 0, 2.0, 0.0, 0.0, 0.5), _card("", 0.0, 0.0, 0.3)),
        # the same with CID = -1: X is the centre of gravity in the basic frame
        (_card("CONM2", 5, 1, -1, 2.0, 1.0, 2.0, 0.5), _card("", 0.0, 0.0, 0.3)),
    ],
)
def test_conm2_offset_is_the_two_dof_closed_form(tmp_path, conm2):
    # The mass point moves u + h theta along x (rotation theta about y, offset h along z):
    # M = [[m, m h], [m h, m h^2 + I22]], K = diag(k1, k2); det(K - lambda M) = 0.
    m, h, inertia, k1, k2 = 2.0, 0.5, 0.3, 100.0, 40.0
    a = m * (m * h * h + inertia) - (m * h) ** 2
    b = -(k1 * (m * h * h + inertia) + k2 * m)
    roots = np.sort(np.roots([a, b, k1 * k2]).real)
    modes = NastranModes.from_deck(_point_mass_deck(tmp_path / "conm2.bdf", conm2))
    np.testing.assert_allclose(modes.eigenvalues, roots, rtol=1e-12)
    # EIGRL's mass normalization, and theta / u from the first row of (K - lambda M).
    np.testing.assert_allclose(modes.generalized_mass, 1.0, rtol=1e-12)
    for j, lam in enumerate(roots):
        u, theta = modes.shapes[j, 0, 0], modes.shapes[j, 0, 4]
        assert theta / u == pytest.approx((k1 - lam * m) / (lam * m * h), rel=1e-9)


def test_cards_the_solver_does_not_read_are_named(tmp_path):
    # NASTRAN-95's d11031a ties its grids by MPC (line 146).
    with pytest.raises(NastranDeckError) as info:
        NastranModes.from_deck(DATA / "d11031a.inp")
    assert str(info.value) == (
        "d11031a.inp:146: MPC 1: the structure solver reads stick models (CBAR, CBEAM, CROD, "
        "CONROD, CONM1, CONM2, CMASS1/2, CELAS1/2, RBE2, RBAR) only: give the modes from an "
        "op2, f06 or punch file"
    )
    conm2 = (_card("CONM2", 5, 1, 0, 2.0, 0.0, 0.0, 0.5), _card("", 0.0, 0.0, 0.3))
    path = _point_mass_deck(tmp_path / "count.bdf", conm2)
    path.write_text(path.read_text().replace("EIGRL", "$EIGRL"))
    with pytest.raises(NastranDeckError, match=r"^count\.bdf: the deck gives no one number of "
                                               r"modes"):  # fmt: skip
        NastranModes.from_deck(path)
    assert NastranModes.from_deck(path, count=1).count == 1
    # Without I22 the mass moves with u + h theta alone: a singular mass matrix, refused.
    path = _point_mass_deck(tmp_path / "singular.bdf", conm2[:1])
    with pytest.raises(NastranDeckError, match=r"^singular\.bdf: the mass matrix is singular"):
        NastranModes.from_deck(path)


def test_cli_solves_the_decks_structure(tmp_path, capsys):
    from houbolt_tables.cli import main

    out = tmp_path / "out"
    assert main(["flutter", str(DATA / "pt145.bdf"), "--solve", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "METHOD = KE" in printed and "Flutter: V = 6095.49, frequency = 135.918 Hz" in printed
    assert (out / "flutter_30.csv").is_file()


def test_cli_flutter_writes_nothing_without_out(tmp_path, capsys, monkeypatch):
    from houbolt_tables.cli import main

    monkeypatch.chdir(tmp_path)
    assert main(["flutter", str(DATA / "pt145.bdf")]) == 0
    assert "Flutter: V = 6095.49" in capsys.readouterr().out
    assert list(tmp_path.iterdir()) == []


def test_structural_cards_pyNastran_cannot_read_are_not_dropped(tmp_path):
    conm2 = (_card("CONM2", 5, 1, 0, 2.0, 0.0, 0.0, 0.5), _card("", 0.0, 0.0, 0.3))
    path = _point_mass_deck(tmp_path / "bad.bdf", conm2)
    lines = path.read_text().splitlines()
    # A CBAR whose GB does not read: the aerodynamic reader leaves it out, the solver not.
    _write(path, [*lines, _card("CBAR", 7, 1, 1, "TWO", 0.0, 0.0, 1.0)])
    with pytest.raises(NastranDeckError, match=rf"^bad\.bdf:{len(lines) + 1}: CBAR 7: "):
        NastranModes.from_deck(path)
    _write(path, [*lines, _card("CWHAT", 8, 1, 1)])
    with pytest.raises(NastranDeckError, match=rf"^bad\.bdf:{len(lines) + 1}: CWHAT 8: "
                                               "pyNastran does not know this card"):  # fmt: skip
        NastranModes.from_deck(path)


def _cantilever(path, tail):
    """A CBAR cantilever (GRID 1 clamped, GRID 2 at x = 1; E I = 2e4 both planes, G J 1e4)
    with ``tail``: what carries the mass of 3 with inertia 0.02 about each axis."""
    lines = [
        _card("GRID", 1, None, 0.0, 0.0, 0.0), _card("GRID", 2, None, 1.0, 0.0, 0.0),
        _card("GRID", 3, None, 1.3, 0.1, 0.2), _card("GRID", 4, None, 1.5, -0.2, 0.4),
        _card("CBAR", 10, 1, 1, 2, 0.0, 0.0, 1.0), _card("PBAR", 1, 1, 0.01, 2e-4, 2e-4, 1.25e-4),
        _card("MAT1", 1, "1.+8", "4.+7", None, 10.0), _card("SPC1", 1, 123456, 1),
        _card("EIGRL", 1, None, None, 6), *tail,
    ]  # fmt: skip
    return _write(path, lines)


@pytest.mark.parametrize(
    "tail",
    [
        # RBE2: GRID 3 (all six components) rigidly on GRID 2, the mass at 3.
        [
            _card("RBE2", 20, 2, 123456, 3),
            _card("CONM2", 30, 3, 0, 3.0),
            _card("", 0.02, 0.0, 0.02, 0.0, 0.0, 0.02),
        ],
        # An RBAR chain 2 -> 3 -> 4 (CNA 123456, CMB 123456), the mass at 4.
        [
            _card("RBAR", 21, 2, 3, 123456, None, None, 123456),
            _card("RBAR", 22, 3, 4, 123456, None, None, 123456),
            _card("CONM2", 30, 4, 0, 3.0),
            _card("", 0.02, 0.0, 0.02, 0.0, 0.0, 0.02),
        ],
    ],
)
def test_rigid_links_are_the_offset_mass(tmp_path, tail):
    # Independent: the same mass as a CONM2 on GRID 2 with its offset (X = x_m - x_2), the
    # CONM2 offset held to the two-degree-of-freedom closed form above.
    where = 3 if tail[0].startswith("RBE2") else 4
    x = {3: (0.3, 0.1, 0.2), 4: (0.5, -0.2, 0.4)}[where]
    offset = [_card("CONM2", 30, 2, 0, 3.0, *x), _card("", 0.02, 0.0, 0.02, 0.0, 0.0, 0.02)]
    mine = NastranModes.from_deck(_cantilever(tmp_path / "rigid.bdf", tail))
    hand = NastranModes.from_deck(_cantilever(tmp_path / "offset.bdf", offset))
    np.testing.assert_allclose(mine.eigenvalues, hand.eigenvalues, rtol=1e-10)
    # The bar's grids move alike (each mode's sign as the eigensolver gives it: aligned on
    # GRID 2 first).
    sign = np.sign(np.einsum("mj,mj->m", mine.shapes[:, 1], hand.shapes[:, 1]))
    np.testing.assert_allclose(mine.shapes[:, :2] * sign[:, None, None], hand.shapes[:, :2],
                               atol=1e-9)  # fmt: skip
    # The dependent grid moves rigidly with GRID 2: u + theta x r, theta.
    r = np.array(x)
    u2, th2 = mine.shapes[:, 1, :3], mine.shapes[:, 1, 3:]
    np.testing.assert_allclose(mine.shapes[:, where - 1, :3], u2 + np.cross(th2, r), atol=1e-12)
    np.testing.assert_allclose(mine.shapes[:, where - 1, 3:], th2, atol=1e-12)


def test_the_spc_set_case_control_selects(tmp_path):
    # Set 1 clamps GRID 1; set 2 also holds GRID 2's T3 (a propped cantilever).
    tail = [_card("CONM2", 30, 2, 0, 3.0), _card("", 0.02, 0.0, 0.02, 0.0, 0.0, 0.02)]
    one = _cantilever(tmp_path / "one.bdf", tail).read_text().splitlines()
    two = [*one, _card("SPC1", 2, 123456, 1), _card("SPC1", 2, 3, 2)]
    only = [x for x in one if not x.startswith("SPC1")]
    propped = NastranModes.from_deck(_write(tmp_path / "propped.bdf",
                                            [*only, *two[-2:]]))  # fmt: skip
    clamped = NastranModes.from_deck(tmp_path / "one.bdf")
    chosen = _write(tmp_path / "chosen.bdf", ["SOL 103", "CEND", "SUBCASE 1", "  SPC = 2",
                                              "BEGIN BULK", *two, "ENDDATA"])  # fmt: skip
    np.testing.assert_allclose(NastranModes.from_deck(chosen).eigenvalues,
                               propped.eigenvalues, rtol=1e-12)  # fmt: skip
    np.testing.assert_allclose(NastranModes.from_deck(chosen, spc=1).eigenvalues,
                               clamped.eigenvalues, rtol=1e-12)  # fmt: skip
    # The prop stiffens the bending in z (that in y is the clamped beam's).
    assert propped.count == 5 and clamped.count == 6  # one DOF fewer to move
    assert np.abs(propped.eigenvalues / clamped.eigenvalues[:5] - 1).max() > 1.0
    bare = _write(tmp_path / "bare.bdf", two)
    with pytest.raises(NastranDeckError, match=r"bare\.bdf:\d+: SPC1 1: the deck has SPC sets "
                       r"\[1, 2\] and case control selects none or several of them: pass "
                       r"spc="):  # fmt: skip
        NastranModes.from_deck(bare)

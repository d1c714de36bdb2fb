"""Modes for a Nastran deck (issue 22, C and D): from an op2, an f06's REAL EIGENVECTOR
tables or a punch file; refused when they are not the deck's (splined grids missing, grid
positions that differ from the deck's, an eigenvalue table of another run); an op2 without
real eigenvectors gives a model without structure that says what is missing.

Files: tests/data/nastran (see its README); punch files and decks written into tmp_path.
"""

import shutil
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pyNastran")

from test_nastran import GRIDS, RECTANGLE, _deck, _rigid

from houbolt_tables.interop.nastran import NastranDeckError, NastranModes, load_model

pytestmark = pytest.mark.nastran

DATA = Path(__file__).parent / "data" / "nastran"
F06 = DATA / "fmondsp_modes.f06"
OP2 = DATA / "fmondsp.op2"
#: The f06 prints 7 significant digits (half a unit of the 7th: 5e-7 of the value at
#: most), the op2 holds single precision (6e-8).
PRINTED = 6e-7


@pytest.fixture(scope="module")
def fmondsp():
    return NastranModes.from_op2(OP2), NastranModes.from_f06(F06)


def test_f06_eigenvectors_are_the_op2s(fmondsp):
    op2, f06 = fmondsp
    assert f06.count == op2.count == 20 and f06.names == op2.names
    np.testing.assert_array_equal(f06.ids, [101, 108, 109, 116, 117, 132])
    np.testing.assert_array_equal(f06.ids, op2.ids)
    np.testing.assert_allclose(f06.shapes, op2.shapes, rtol=PRINTED, atol=1e-30)
    # Six rigid-body modes (0.0 printed), then 1147.472 ... 1.020588e6 rad^2/s^2.
    np.testing.assert_allclose(f06.eigenvalues[:6], 0.0, atol=1e-3)
    np.testing.assert_allclose(f06.eigenvalues, op2.eigenvalues, rtol=PRINTED, atol=1e-3)
    assert f06.eigenvalues[6] == 1.147472e03 and f06.eigenvalues[19] == 1.020588e06
    # The table's generalized masses (1.0, EIGRL's mass normalization) came with the f06.
    np.testing.assert_array_equal(f06.generalized_mass, 1.0)
    assert f06.source == F06 and op2.positions is not None and 101 in op2.positions


def test_an_eigenvalue_table_of_another_run_is_refused(tmp_path):
    text = F06.read_text()
    row = "        9         9        6.157780E+03"  # the table's row of mode 9
    assert text.count(row) == 1
    changed = text.replace(row, row.replace("6.157780E+03", "6.257780E+03"))
    (tmp_path / "other.f06").write_text(changed)
    with pytest.raises(NastranDeckError) as info:
        NastranModes.from_f06(tmp_path / "other.f06")
    assert str(info.value) == (
        "other.f06: mode 9's eigenvalue 6157.78 with its eigenvector differs from 6257.78 in "
        "its REAL EIGENVALUES table: the vectors and the table come from different runs; "
        "give the modes of one run"
    )


def _punch(path, modes, subcase=10):
    """The modes as MSC Nastran punches them (DISP(PUNCH)): a block per mode, the grid ID
    (I10), its type in column 18, T1-T3 (3E18.6) to column 72 and R1-R3 on its -CONT- line,
    a sequence number in columns 73-80."""
    lines = []

    def put(text):
        lines.append(f"{text:<72}{len(lines) + 1:8d}")

    for j in range(modes.count):
        put("$TITLE   = DEMONSTRATION PROBLEM FOR MONITOR POINTS")
        put("$SUBTITLE= GUST RESPONSE OF A GLIDER")
        put("$LABEL   = NORMAL MODES")
        put("$EIGENVECTOR")
        put("$REAL OUTPUT")
        put(f"$SUBCASE ID = {subcase:11d}")
        put(f"$EIGENVALUE = {modes.eigenvalues[j]:14.7E}  MODE = {j + 1:5d}")
        for i, gid in enumerate(modes.ids):
            t, r = modes.shapes[j, i, :3], modes.shapes[j, i, 3:]
            put(f"{gid:10d}{'G':>8}" + "".join(f"{v:18.6E}" for v in t))
            put(f"{'-CONT-':<18}" + "".join(f"{v:18.6E}" for v in r))
    path.write_text("\n".join(lines) + "\n")
    return path


def test_punch_eigenvectors_are_the_f06s(fmondsp, tmp_path):
    _, f06 = fmondsp
    punch = NastranModes.from_punch(_punch(tmp_path / "fmondsp.pch", f06))
    np.testing.assert_array_equal(punch.ids, f06.ids)
    # The punch prints what the f06 printed, to the same 7 digits.
    np.testing.assert_allclose(punch.shapes, f06.shapes, rtol=1e-15, atol=0)
    np.testing.assert_allclose(punch.eigenvalues, f06.eigenvalues, rtol=1e-15)
    np.testing.assert_array_equal(punch.generalized_mass, 1.0)
    # read() tells the three apart.
    for path, kind in ((tmp_path / "fmondsp.pch", punch), (F06, f06)):
        np.testing.assert_array_equal(NastranModes.read(path).shapes, kind.shapes)
    # No masses in a punch file: vectors that are not mass-normalized are refused.
    refusal = r"^fmondsp\.pch: gives no generalized masses and the eigenvectors are normalized"
    with pytest.raises(NastranDeckError, match=refusal + " 'MAX'"):
        NastranModes.from_punch(tmp_path / "fmondsp.pch", norm="MAX")


def test_an_op2_without_eigenvectors_gives_no_structure(tmp_path):
    modes = NastranModes.from_op2(DATA / "bah_plane.op2")  # SOL 145: complex results only
    assert modes.count == 0 and not modes.has_vectors
    model = load_model(_deck(tmp_path / "rect.bdf", RECTANGLE), modes=DATA / "bah_plane.op2")
    assert model.structure is None and model.eigenvectors.source == DATA / "bah_plane.op2"
    message = (
        "bah_plane.op2: holds no real eigenvectors (nor real eigenvalues), so rect.bdf has "
        "no structure to run"
    )
    for run in (model.flutter, model.qhh):
        with pytest.raises(NastranDeckError) as info:
            run()
        assert str(info.value).startswith(message) and "\n" not in str(info.value)


def test_an_op2_without_eigenvectors_leaves_the_decks_own_structure_to_solve():
    # bah_plane.op2 (SOL 145) holds complex flutter results only: given with the deck, as a
    # user runs `houbolt-tables flutter bah_plane.bdf --op2 bah_plane.op2`, the deck's own
    # stick model gives the modes, the same as given no file at all.
    alone = load_model(DATA / "bah_plane.bdf")
    with_op2 = load_model(DATA / "bah_plane.bdf", op2=DATA / "bah_plane.op2")
    assert with_op2.structure is not None and with_op2.unsolved is None
    np.testing.assert_array_equal(with_op2.structure.stiffness, alone.structure.stiffness)
    np.testing.assert_array_equal(with_op2.eigenvectors.shapes, alone.eigenvectors.shapes)


def test_eigenvalues_alone_must_be_those_of_the_decks_structure():
    own = load_model(DATA / "bah_plane.bdf").eigenvectors
    lam = own.eigenvalues.copy()

    def values_only(eigenvalues):
        m = len(eigenvalues)
        return NastranModes(np.zeros(0, int), np.zeros((m, 0, 6)), eigenvalues, source="x.op2")

    # Nastran's eigenvalues of this model (its stick solved to 1e-9 of a hand beam) pass;
    # 1 % apart still does (the solver's own difference from Nastran's is up to 0.21 %).
    for scale in (1.0, 1.01):
        model = load_model(DATA / "bah_plane.bdf", modes=values_only(lam * scale))
        np.testing.assert_array_equal(model.eigenvectors.eigenvalues, own.eigenvalues)
    other = lam.copy()
    other[3] *= 1.05
    with pytest.raises(NastranDeckError) as info:
        load_model(DATA / "bah_plane.bdf", modes=values_only(other))
    assert str(info.value) == (
        f"x.op2: eigenvalue 4 is {other[3]:.6g} there and {lam[3]:.6g} in bah_plane.bdf's "
        "own structure (more than 2% apart): the file comes from another model; give the "
        "deck's own modes"
    )


def test_another_models_op2_is_refused_by_its_grid_positions():
    # pt145's GRID 1-11 share their IDs with the plate's op2 (issue 22): loaded as they
    # were, its flutter speed came out NaN. GRID 1 lies at the origin in both; GRID 2 at
    # 0.572 along CORD2R 1's y axis (15 deg aft of basic y) in pt145.
    with pytest.raises(NastranDeckError) as info:
        load_model(DATA / "pt145.bdf", op2=DATA / "0012_flutter.op2")
    assert str(info.value) == (
        "0012_flutter.op2: GRID 2 lies at (0, 0.357, 0) (basic frame) there and at "
        "(0.148044, 0.55251, 0) in pt145.bdf: the eigenvectors come from another model; "
        "give the modes of the deck's own structural model"
    )


def test_modes_lacking_the_splined_grids_are_refused(tmp_path, fmondsp):
    deck = _deck(tmp_path / "rect.bdf", RECTANGLE)
    four = _rigid(GRIDS[:4])
    with pytest.raises(NastranDeckError) as info:
        load_model(deck, modes=four)
    assert str(info.value).startswith(
        "rect.bdf: the eigenvectors lack grids [5] (1 of the 5 grids of SPLINE1 1001 of "
        "rect.bdf; they have 4 grids, IDs 1-4)"
    )
    # fmondsp's f06: grids 101-132, none of the deck's.
    refusal = r"^fmondsp_modes\.f06: the eigenvectors lack grids \[1, 2, 3, 4, 5\] \(5 of the 5"
    with pytest.raises(NastranDeckError, match=refusal):
        load_model(deck, modes=F06)


def test_cli_takes_modes_from_a_punch_file(tmp_path, capsys):
    from houbolt_tables.cli import main
    from houbolt_tables.interop.nastran import QHH

    def eigrl(bdf):  # mass-normalized vectors: the punch file's masses are 1
        bdf.add_eigrl(1, nd=2)

    deck = _deck(tmp_path / "rect.bdf", RECTANGLE, extra=eigrl)
    rigid = _rigid(GRIDS, masses=(1.0, 1.0))
    punch = _punch(tmp_path / "rigid.pch", rigid, subcase=1)
    assert main(["qhh", str(deck), "--modes", str(punch), "--out", str(tmp_path / "q.h5")]) == 0
    assert "QHH: 7 (M, k) pairs of 2 x 2" in capsys.readouterr().out
    expected = load_model(deck, modes=rigid).qhh()
    np.testing.assert_allclose(QHH.from_hdf5(tmp_path / "q.h5").matrices, expected.matrices,
                               rtol=1e-6, atol=1e-9)  # fmt: skip
    # --op2 and --modes exclude each other; an f06 without eigenvectors is named.
    empty = tmp_path / "empty.f06"
    shutil.copy(F06, empty)
    empty.write_text("\n".join(F06.read_text().splitlines()[:30]))
    assert main(["flutter", str(deck), "--modes", str(empty)]) == 2
    assert capsys.readouterr().err == (
        "houbolt-tables: error: empty.f06: holds no real eigenvectors: print them with "
        "DISP = ALL (or DISP(PUNCH) = ALL) in the normal modes subcase\n"
    )


def test_cli_flutter_runs_the_subsonic_case_and_warns_in_one_line(tmp_path, capsys):
    from test_nastran_errors import _card, _plate, _write

    from houbolt_tables.cli import main

    extra = [_card("FLFACT", 4, 1.3), _card("FLUTTER", 40, "PK", 1, 4, 3),
             _card("EIGRL", 1, None, None, 2)]  # fmt: skip
    lines = _plate(extra=extra)
    deck = _write(tmp_path / "mixed.bdf", lines)
    punch = _punch(tmp_path / "rigid.pch", _rigid(GRIDS, masses=(1.0, 1.0)), subcase=1)
    out = tmp_path / "out"
    assert main(["flutter", str(deck), "--modes", str(punch), "--out", str(out)]) == 0
    printed, errors = capsys.readouterr()
    i = next(i for i, line in enumerate(lines) if line.startswith("FLUTTER 40"))
    warned = [line for line in errors.splitlines() if "FLUTTER 40" in line]
    assert warned == [
        f"houbolt-tables: warning: mixed.bdf:{i + 1}: FLUTTER 40 lists M = 1.3: Scheme I is "
        "subsonic (M < 1); the reader runs the deck's subsonic cases only, so give this case "
        "subsonic Mach numbers (FLFACT) or leave it out"
    ]
    assert all(line.startswith("houbolt-tables: warning: ") for line in errors.splitlines())
    assert "FLUTTER SID = 30" in printed and "FLUTTER SID = 40" not in printed
    assert sorted(p.name for p in out.iterdir()) == ["flutter_30.csv", "flutter_30.png"]


def test_an_eigenvalue_table_over_a_page_break_is_read_whole(tmp_path):
    """Modes 11-20 of the table moved to a new page under the header printed again, their
    generalized masses made 2: all twenty masses are read, from both pages."""
    lines = F06.read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if "R E A L   E I G E N V A L U E S" in line)
    header = lines[start - 4 : start + 4]  # page header, table title and column heads
    row = next(i for i, line in enumerate(lines) if line.startswith("       11        11"))
    rest = []
    for line in lines[row : row + 10]:
        fields = line.split()
        rest.append(line.replace(f"  {fields[5]}  ", f"  {'2.000000E+00':>{len(fields[5])}}  "))
    (tmp_path / "paged.f06").write_text("\n".join([*lines[:row], *header, *rest,
                                                   *lines[row + 10 :]]))  # fmt: skip
    modes = NastranModes.from_f06(tmp_path / "paged.f06")
    np.testing.assert_array_equal(modes.generalized_mass, [1.0] * 10 + [2.0] * 10)

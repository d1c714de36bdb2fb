"""The Nastran reader (houbolt_tables.interop.nastran): decks written with pyNastran's BDF
writer, the real op2 of pyNastran's models/aero/2_mode_flutter, MSC's pt145 swept wing
with modes from its own beam solved here, and the BAH wing with its tail in another plane
(tests/data/nastran); surfaces in several planes (a fin, a T-tail, dihedral) against the
same surfaces built with Planform and BoxGrid.combine.

Runs where pyNastran is installed (numpy < 2: the `.venv-nastran` environment); skips
elsewhere.
"""

import itertools
import math
import warnings
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pyNastran")

import houbolt_tables as ht
from houbolt_tables.interop.nastran import (
    QHH,
    NastranDeckError,
    NastranModes,
    load_model,
)

pytestmark = pytest.mark.nastran

DATA = Path(__file__).parent / "data" / "nastran"
X_AXIS = 0.4


@pytest.fixture(scope="module")
def table():
    return ht.load_table()


def _deck(path, panels, *, spline="SPLINE1", sym_xz=0, extra=None, grids=None):
    """A bulk-data deck: CAERO1 panels (eid, p1, x12, p4, x43, nspan or LSPAN fractions,
    nchord), one spline on the grids, AERO, MKAERO1, a PK flutter case."""
    from pyNastran.bdf.bdf import BDF

    bdf = BDF(debug=None)
    bdf.add_paero1(1)
    aefact = 100
    for eid, p1, x12, p4, x43, span, nchord in panels:
        p1, p4 = np.asarray(p1, dtype=float), np.asarray(p4, dtype=float)
        if isinstance(span, int):
            bdf.add_caero1(eid, 1, 1, p1, x12, p4, x43, nspan=span, nchord=nchord)
        else:
            bdf.add_aefact(aefact, span)
            bdf.add_caero1(eid, 1, 1, p1, x12, p4, x43, lspan=aefact, nchord=nchord)
            aefact += 1
    grids = grids if grids is not None else [(0, 0), (1, 0), (0, 4), (1, 4), (0.5, 2)]
    for gid, (x, y) in enumerate(grids, start=1):
        bdf.add_grid(gid, [float(x), float(y), 0.0])
    bdf.add_set1(10, list(range(1, len(grids) + 1)))
    for eid, *_ in panels:
        if spline == "SPLINE1":
            bdf.add_spline1(1000 + eid, eid, eid, eid + 999, 10)
        else:
            bdf.add_spline2(1000 + eid, eid, eid, eid + 999, 10, dthx=-1.0)
    bdf.add_aero(1.0, 1.0, 1.2, sym_xz=sym_xz)
    bdf.add_mkaero1([0.5], [0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.8])
    bdf.add_flfact(1, [1.0])
    bdf.add_flfact(2, [0.5])
    bdf.add_flfact(3, list(np.linspace(5.0, 60.0, 12)))
    bdf.add_flutter(30, "PK", 1, 2, 3)
    if extra is not None:
        extra(bdf)
    bdf.write_bdf(str(path))
    return path


def _rigid(grids, masses=(2.0, 0.5), omegas=(8.0, 20.0)):
    """Heave (T3 = 1) and pitch nose up about x = X_AXIS (T3 = -(x - X_AXIS), R2 = 1)."""
    shapes = np.zeros((2, len(grids), 6))
    for i, (x, _) in enumerate(grids):
        shapes[0, i, 2] = 1.0
        shapes[1, i, 2], shapes[1, i, 4] = -(x - X_AXIS), 1.0
    return NastranModes(
        ids=np.arange(1, len(grids) + 1),
        shapes=shapes,
        eigenvalues=np.square(omegas),
        generalized_mass=np.array(masses),
        names=("heave", "pitch"),
    )


GRIDS = [(0, 0), (1, 0), (0, 4), (1, 4), (0.5, 2)]
RECTANGLE = [(1, [0, 0, 0], 1.0, [0, 4, 0], 1.0, 8, 4)]


@pytest.fixture(scope="module")
def rectangle(tmp_path_factory):
    path = _deck(tmp_path_factory.mktemp("rect") / "rect.bdf", RECTANGLE)
    return load_model(path, modes=_rigid(GRIDS))


def test_rectangle_grid_is_the_planform_grid(rectangle):
    hand = ht.Planform.rectangle(1.0, 4.0).grid(4, 8, symmetry=ht.Symmetry.NONE)
    grid = rectangle.grid
    assert grid.symmetry is ht.Symmetry.NONE and grid.strip_width == pytest.approx(0.5)
    for name in ("load_points", "downwash_points", "areas", "chords"):
        np.testing.assert_allclose(getattr(grid, name), getattr(hand, name), atol=1e-12)
    np.testing.assert_array_equal(grid.strip, hand.strip)
    np.testing.assert_array_equal(rectangle.box_ids, 1 + np.arange(32))
    assert rectangle.ref_chord == 1.0 and rectangle.density == 1.2
    assert rectangle.mkaero.shape == (7, 2) and rectangle.unsplined.size == 0


def test_surface_spline_reproduces_rigid_modes(rectangle):
    hand = ht.rigid_modes(rectangle.grid, X_AXIS, ("heave", "pitch"))
    modes = rectangle.structure.modes
    for name in ("load_z", "downwash_z", "downwash_slope"):
        np.testing.assert_allclose(getattr(modes, name), getattr(hand, name), atol=1e-10)


def test_beam_spline_reproduces_rigid_modes(tmp_path):
    grids = [(X_AXIS, 0.0), (X_AXIS, 1.5), (X_AXIS, 4.0)]
    from pyNastran.bdf.bdf import BDF  # noqa: F401  (the deck writer)

    def axis(bdf):  # the elastic axis: the y axis of CORD2R 5, through x = X_AXIS
        bdf.add_cord2r(5, [X_AXIS, 0.0, 0.0], [X_AXIS, 0.0, 1.0], [X_AXIS + 1, 0.0, 0.0])
        bdf.splines[1001].cid = 5

    path = _deck(tmp_path / "beam.bdf", RECTANGLE, spline="SPLINE2", grids=grids, extra=axis)
    model = load_model(path, modes=_rigid(grids))
    hand = ht.rigid_modes(model.grid, X_AXIS, ("heave", "pitch"))
    for name in ("load_z", "downwash_z", "downwash_slope"):
        np.testing.assert_allclose(getattr(model.structure.modes, name), getattr(hand, name),
                                   atol=1e-10)  # fmt: skip


def test_q_of_the_deck_is_q_of_the_hand_grid(rectangle, table):
    hand_grid = ht.Planform.rectangle(1.0, 4.0).grid(4, 8, symmetry=ht.Symmetry.NONE)
    hand = ht.rigid_modes(hand_grid, X_AXIS, ("heave", "pitch"))
    ks = rectangle.mkaero[:, 1]
    expected = ht.generalized_aero_forces(hand, table, mach=0.5, k=ks, ref_chord=1.0)
    q = rectangle.qhh(table=table)
    np.testing.assert_allclose(q.machs, 0.5)
    np.testing.assert_allclose(q.ks, ks)
    np.testing.assert_allclose(q.matrices, expected, rtol=1e-9, atol=1e-12)


def _tcub(bdf):
    bdf.flutters[30].imethod = "TCUB"  # Q cubic in k between the MKAERO k, as ht.flutter


def test_flutter_equals_the_model_built_by_hand(tmp_path, table):
    path = _deck(tmp_path / "tcub.bdf", RECTANGLE, extra=_tcub)
    rectangle = load_model(path, modes=_rigid(GRIDS))
    assert rectangle.flutter_cases[30].imeth == "TCUB"
    result = rectangle.flutter(30, table=table)
    hand_grid = ht.Planform.rectangle(1.0, 4.0).grid(4, 8, symmetry=ht.Symmetry.NONE)
    modes = ht.rigid_modes(hand_grid, X_AXIS, ("heave", "pitch"))
    structure = ht.StructuralModel(np.diag([2.0, 0.5]), np.diag([2.0 * 64, 0.5 * 400]), modes)
    ks = rectangle.mkaero[:, 1]
    hand = ht.flutter(structure, table, mach=0.5, density=1.2, ref_chord=1.0,
                      velocities=np.linspace(5.0, 60.0, 12), k=ks)  # fmt: skip
    # Pitch axis aft of the quarter chord: the wing diverges in the range, and does not flutter.
    got = result.results[0]
    assert 5.0 < hand.divergence_speed < 60.0
    assert got.divergence_speed == pytest.approx(hand.divergence_speed, rel=1e-9)
    assert math.isnan(result.flutter_speed) and not hand.has_flutter
    np.testing.assert_allclose(got.damping, hand.damping, atol=1e-10)
    np.testing.assert_allclose(got.frequencies, hand.frequencies, atol=1e-9)
    text = result.summary()
    assert "FLUTTER  SUMMARY" in text and "POINT =   2 (pitch)" in text
    rows = result.to_csv().splitlines()
    assert rows[0].startswith("sid,method,point,mode") and len(rows) == 1 + 12 * 2
    # Every row of the summary: KFREQ, 1./KFREQ, DENSITY, MACH NO., VELOCITY, DAMPING,
    # FREQUENCY (Hz), the eigenvalue's real and imaginary parts; consistent with each
    # other (KFREQ = omega c / 2V, 1./KFREQ its inverse, imaginary part omega = 2 pi f).
    lines = text.splitlines()
    start = lines.index(next(x for x in lines if "POINT =   2 (pitch)" in x))
    assert lines[start + 1].split() == ["KFREQ", "1./KFREQ", "DENSITY", "MACH", "NO.",
                                        "VELOCITY", "DAMPING", "FREQUENCY", "COMPLEX",
                                        "EIGENVALUE"]  # fmt: skip
    values = np.array([[float(v) for v in x.split()] for x in lines[start + 2 : start + 14]])
    kfreq, inverse, rho, mach, speed, g, hz, real, imag = values.T
    np.testing.assert_allclose(rho, 1.2) and np.testing.assert_allclose(mach, 0.5)
    np.testing.assert_allclose(speed, np.linspace(5.0, 60.0, 12), rtol=1e-4)
    np.testing.assert_allclose(g, hand.damping[:, 1], rtol=1e-4, atol=1e-8)
    np.testing.assert_allclose(hz, hand.frequencies[:, 1] / (2 * math.pi), rtol=1e-4)
    live = hz > 0
    np.testing.assert_allclose(kfreq[live], 2 * math.pi * hz[live] * 1.0 / (2 * speed[live]),
                               rtol=1e-3, atol=1e-4)  # fmt: skip
    np.testing.assert_allclose(inverse[live], 1 / kfreq[live], rtol=1e-3)
    np.testing.assert_allclose(imag, 2 * math.pi * hz, rtol=1e-4)
    np.testing.assert_allclose(real[live], g[live] * math.pi * hz[live], rtol=1e-3, atol=1e-8)


@pytest.mark.parametrize("ks", [[0.0, 0.4], [0.0, 0.1, 0.4]])
def test_pk_on_two_or_three_mkaero_k_is_linear_in_k(tmp_path, table, ks):
    """FLUTTER IMETH = L (Nastran's default): Q on straight lines between the MKAERO k,
    with a warning when fewer than four. Two k: the line is the package's own spline
    through two points. Three: Q sampled on the lines by np.interp (2000 per interval)."""

    def few(bdf):
        bdf.mkaeros.clear()
        bdf.add_mkaero1([0.5], ks)

    model = load_model(_deck(tmp_path / "few.bdf", RECTANGLE, extra=few), modes=_rigid(GRIDS))
    assert model.flutter_cases[30].imeth == "L"
    with pytest.warns(RuntimeWarning, match=rf"FLUTTER 30 at M = 0\.5: Q at {len(ks)} MKAERO "
                      r"reduced frequencies only \(k = \[0\.0, "):  # fmt: skip
        got = model.flutter(30, table=table).results[0]
    grid = ht.Planform.rectangle(1.0, 4.0).grid(4, 8, symmetry=ht.Symmetry.NONE)
    modes = ht.rigid_modes(grid, X_AXIS, ("heave", "pitch"))
    structure = ht.StructuralModel(np.diag([2.0, 0.5]), np.diag([2.0 * 64, 0.5 * 400]), modes)
    q = ht.generalized_aero_forces(modes, table, mach=0.5, k=ks, ref_chord=1.0)
    common = {"density": 1.2, "velocities": np.linspace(5.0, 60.0, 12), "ref_chord": 1.0,
              "mach": 0.5}  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # roots beyond the k list, held
        if len(ks) == 2:
            hand = ht.flutter_from_forces(structure, ks, q, **common)
            tolerance = 1e-9
        else:
            dense = np.unique(
                np.concatenate([np.linspace(a, b, 2001) for a, b in itertools.pairwise(ks)])
            )
            flat = q.reshape(len(ks), -1)
            lines = np.array([np.interp(dense, ks, f.real) + 1j * np.interp(dense, ks, f.imag)
                              for f in flat.T]).T.reshape(len(dense), 2, 2)  # fmt: skip
            hand = ht.flutter_from_forces(structure, dense, lines, **common)
            tolerance = 1e-8  # measured: 1e-14
            parabola = ht.flutter_from_forces(structure, ks, q, **common)  # TCUB's through 3
            assert np.abs(parabola.damping - hand.damping).max() > 100 * tolerance
    np.testing.assert_allclose(got.damping, hand.damping, atol=tolerance)
    np.testing.assert_allclose(got.frequencies, hand.frequencies, rtol=tolerance)


def test_flutter_imeth_s_is_refused_in_a_line(tmp_path):
    def surface(bdf):
        bdf.flutters[30].imethod = "S"

    with pytest.raises(NastranDeckError, match=r"s\.bdf:\d+: FLUTTER 30 IMETH = S: Q is "
                       r"interpolated in k by L \(linear, Nastran's default\) "
                       r"or TCUB"):  # fmt: skip
        load_model(_deck(tmp_path / "s.bdf", RECTANGLE, extra=surface))


def test_qhh_round_trips_through_hdf5_and_op4(rectangle, table, tmp_path):
    q = rectangle.qhh(table=table)
    q.to_hdf5(tmp_path / "q.h5")
    back = QHH.from_hdf5(tmp_path / "q.h5")
    np.testing.assert_array_equal(back.matrices, q.matrices)
    np.testing.assert_array_equal(back.ks, q.ks)
    assert back.names == ("heave", "pitch") and back.ref_chord == 1.0
    q.to_op4(tmp_path / "q.op4")
    op4 = QHH.from_op4(tmp_path / "q.op4", names=q.names)
    np.testing.assert_array_equal(op4.matrices, q.matrices)
    np.testing.assert_array_equal(op4.machs, q.machs)


TAPER = (2.0, 1.0, 4.0, 10.0)  # root chord, tip chord, semispan, sweep


def _trapezoid_panels(split):
    """A tapered swept wing cut at y = split into two CAERO1 panels."""
    root, tip, span, sweep = TAPER
    t = math.tan(math.radians(sweep))

    def chord(y):
        return root + (tip - root) * y / span

    return [
        (101, [0, 0, 0], root, [t * split, split, 0], chord(split), 4, 3),
        (201, [t * split, split, 0], chord(split), [t * span, span, 0], tip, 4, 3),
    ]


def test_multi_panel_wing_combines_into_the_planform_grid(tmp_path):
    model = load_model(_deck(tmp_path / "two.bdf", _trapezoid_panels(2.0), sym_xz=1))
    hand = ht.Planform.trapezoid(*TAPER).grid(3, 8, symmetry=ht.Symmetry.SYMMETRIC)
    assert model.grid.symmetry is ht.Symmetry.SYMMETRIC
    for name in ("load_points", "downwash_points", "areas", "chords"):
        np.testing.assert_allclose(getattr(model.grid, name), getattr(hand, name), atol=1e-12)
    np.testing.assert_array_equal(model.box_ids[12:14], [201, 202])


def test_unequal_strips_are_the_decks_own(tmp_path):
    """Two panels of 4 strips, 0.25 and 0.75 wide: the deck's own boxes, as Nastran cuts
    them, the two panels' planforms gridded by hand; regrid=True still re-cuts them."""
    path = _deck(tmp_path / "uneq.bdf", _trapezoid_panels(1.0), sym_xz=1)
    model = load_model(path)
    root, tip, span, sweep = TAPER
    t = math.tan(math.radians(sweep))
    middle = root + (tip - root) / span
    inner = ht.Planform.trapezoid(root, middle, 1.0, sweep)
    outer = ht.Planform.trapezoid(middle, tip, span - 1.0, sweep, origin=(t, 1.0, 0.0))
    hand = ht.BoxGrid.combine(
        [p.grid(3, 4, symmetry=ht.Symmetry.SYMMETRIC) for p in (inner, outer)]
    )
    assert not model.grid.uniform
    for name in ("load_points", "downwash_points", "areas", "chords", "box_widths"):
        np.testing.assert_allclose(getattr(model.grid, name), getattr(hand, name), atol=1e-12)
    np.testing.assert_array_equal(model.box_ids, np.r_[101:113, 201:213])
    regridded = load_model(path, regrid=True)
    assert regridded.grid.uniform and regridded.grid.strip_width == pytest.approx(0.25)
    assert regridded.grid.areas.sum() == pytest.approx(model.grid.areas.sum(), rel=1e-12)


def test_lspan_aefact_with_equal_strips_is_read(tmp_path):
    panels = [(1, [0, 0, 0], 1.0, [0, 4, 0], 1.0, list(np.linspace(0, 1, 9)), 4)]
    model = load_model(_deck(tmp_path / "lspan.bdf", panels))
    assert model.grid.strip_width == pytest.approx(0.5) and model.grid.size == 32


def test_control_surface_from_aesurf_is_the_flap_mode(tmp_path):
    def flap(bdf):  # hinge at 3/4 chord (x = 0.75), the last box of the outer 4 strips
        bdf.add_cord2r(7, [0.75, 0.0, 0.0], [0.75, 0.0, 1.0], [1.75, 0.0, 0.0])
        bdf.add_aelist(8, [1 + 4 * s + 3 for s in range(4, 8)])
        bdf.add_aesurf(1, "AIL", 7, 8)

    model = load_model(_deck(tmp_path / "flap.bdf", RECTANGLE, extra=flap))
    hand = ht.control_mode(model.grid, hinge=0.75, span=(2.0, 4.0), name="AIL")
    got = model.controls["AIL"]
    for name in ("load_z", "downwash_z", "downwash_slope"):
        np.testing.assert_allclose(getattr(got, name), getattr(hand, name), atol=1e-12)


@pytest.mark.parametrize("tilt", [3.4e-5, 1e-3])
def test_a_hinge_printed_off_the_plane_to_a_few_digits_turns_the_flap(tmp_path, tilt):
    """freedlm's aileron hinges (CORD2R in 8-column fields) lie 3.4e-5 out of the wing's
    plane: read as the flap of the hinge in the plane (its normal component turns no box;
    cos(tilt) - 1 = -6e-10 the in-plane error), while a hinge 1e-3 off is refused."""

    def flap(bdf):  # the system of the flap test above, turned by `tilt` about x
        s, c = math.sin(tilt), math.cos(tilt)
        bdf.add_cord2r(7, [0.75, 0.0, 0.0], [0.75, -s, c], [1.75, 0.0, 0.0])
        bdf.add_aelist(8, [1 + 4 * s_ + 3 for s_ in range(4, 8)])
        bdf.add_aesurf(1, "AIL", 7, 8)

    path = _deck(tmp_path / "tilted.bdf", RECTANGLE, extra=flap)
    if tilt > 1e-4:
        said = r"^tilted\.bdf:\d+: AESURF 1 \(AIL\): the hinge \(y axis of CID 7\) leaves the "
        with pytest.raises(NastranDeckError, match=said + "plane of its box 20"):
            load_model(path)
        return
    model = load_model(path)
    hand = ht.control_mode(model.grid, hinge=0.75, span=(2.0, 4.0), name="AIL")
    for name in ("load_z", "downwash_z", "downwash_slope"):
        np.testing.assert_allclose(getattr(model.controls["AIL"], name), getattr(hand, name),
                                   atol=1e-9)  # fmt: skip


def test_unsupported_cards_are_named(tmp_path):
    def body(bdf):
        bdf.add_paero2(2, "ZY", 0.2, 1.0, [1, 2], [1, 2])
        bdf.add_caero2(500, 2, 1, [-1.0, 0.0, 0.0], 3.0, nsb=4, nint=4)

    with pytest.raises(NastranDeckError, match=r"^body\.bdf:\d+: CAERO2 500: slender bodies"):
        load_model(_deck(tmp_path / "body.bdf", RECTANGLE, extra=body))


@pytest.fixture(scope="module")
def plate():
    return load_model(DATA / "0012_flutter.bdf", op2=DATA / "0012_flutter.op2")


def test_real_op2_modes_of_the_rigid_plate(plate):
    from pyNastran.op2.op2 import read_op2

    op2 = read_op2(str(DATA / "0012_flutter.op2"), debug=None)
    vectors = next(v for v in op2.eigenvectors.values() if v.analysis_code == 2)
    # Independent of the reader: omega from the op2's eigenvalues, and the rigid plate's
    # motion z = T3(0) - R2 x (rotation R2 about +y carries the trailing edge down).
    np.testing.assert_allclose(plate.structure.natural_frequencies**2, vectors.eigns, rtol=1e-6)
    node = {int(g): i for i, g in enumerate(vectors.node_gridtype[:, 0])}
    modes = plate.structure.modes
    for j in range(2):
        t3, r2 = vectors.data[j, node[1], 2], vectors.data[j, node[1], 4]
        x = plate.grid.load_points[:, 0]
        np.testing.assert_allclose(modes.load_z[:, j], t3 - r2 * x, atol=2e-5)
        np.testing.assert_allclose(modes.downwash_slope[:, j], -r2, atol=2e-5)
    assert plate.grid.size == 100 and plate.grid.strip_width == pytest.approx(0.5)


def test_real_deck_flutter_and_qhh(plate, table):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = plate.flutter(50, table=table)
        q = plate.qhh(table=table)
    # Every MKAERO1 pair, k = 3, 5, 7, 9 too (kappa to 9: the exact kernel's).
    pairs = {(m, k) for m, k in plate.mkaero}
    assert q.matrices.shape == (len(pairs), 2, 2) and set(zip(q.machs, q.ks, strict=True)) == pairs
    assert len(result.results) == len(plate.flutter_cases[50].densities) == 93
    # PKNL along the deck's (density, velocity) path at M = 0.5: the frequencies coalesce
    # between the plunge (16.8 rad/s) and pitch (66.8 rad/s) modes.
    assert 147.5 < result.flutter_speed < 175.0
    assert 16.8 < result.flutter_frequency < 66.8
    assert "PKNL" in result.summary()


def _reopened_op4(path):
    from pyNastran.op4.op4 import read_op4

    return read_op4(str(path))


def test_normalwash_matrices_round_trip_through_hdf5_and_op4(rectangle, table, tmp_path):
    import h5py

    nw = rectangle.normalwash(table=table)
    ks = rectangle.mkaero[:, 1]
    np.testing.assert_array_equal(nw.ks, ks)
    np.testing.assert_array_equal(nw.box_ids, rectangle.box_ids)
    hand_grid = ht.Planform.rectangle(1.0, 4.0).grid(4, 8, symmetry=ht.Symmetry.NONE)
    nw.to_hdf5(tmp_path / "ajj.h5")
    nw.to_op4(tmp_path / "ajj.op4")
    h5 = type(nw).from_hdf5(tmp_path / "ajj.h5")
    op4 = type(nw).from_op4(tmp_path / "ajj.op4")
    raw = _reopened_op4(tmp_path / "ajj.op4")
    with h5py.File(tmp_path / "ajj.h5") as f:
        assert f["AJJ"].shape == (len(ks), 32, 32)
        np.testing.assert_array_equal(f["AJJ"].attrs["box_ids"], 1 + np.arange(32))
        np.testing.assert_array_equal(f["AJJ"].attrs["k"], ks)
    for i, a in enumerate(nw.matrices):
        expected = ht.normalwash_matrix(hand_grid, table, mach=0.5, k=ks[i], ref_chord=1.0)
        np.testing.assert_allclose(a, expected, rtol=1e-12, atol=1e-14)
        np.testing.assert_array_equal(h5.matrices[i], a)
        np.testing.assert_array_equal(op4.matrices[i], a)
        np.testing.assert_array_equal(raw[f"AJJ{i + 1:04d}"].data, a)
    for back in (h5, op4):
        np.testing.assert_array_equal(back.machs, nw.machs)
        np.testing.assert_array_equal(back.ks, nw.ks)
        np.testing.assert_array_equal(back.box_ids, nw.box_ids)
        assert back.ref_chord == 1.0 and back.symmetry is ht.Symmetry.NONE


# A swept, tapered wing (SYMXZ = 1) with a beam spline on its 40 % chord line.
# Root chord, tip chord, semispan, leading-edge sweep (26.57 deg: the tip's leading edge at
# x = 2, which the CAERO1's 8-character fields hold exactly).
SWEPT = (2.0, 1.0, 4.0, math.degrees(math.atan(0.5)))
AXIS_CHORD = 0.4
AXIS_STATIONS = 6
TORSION = 0.2  # rad at the tip


def _axis_geometry():
    """Root point, unit vector along the axis (outboard) and aft of it, axis length."""
    root, tip, span, sweep = SWEPT
    start = np.array([AXIS_CHORD * root, 0.0])
    end = np.array([span * math.tan(math.radians(sweep)) + AXIS_CHORD * tip, span])
    length = float(np.hypot(*(end - start)))
    along = (end - start) / length
    return start, along, np.array([along[1], -along[0]]), length


def _shapes(s, length):
    """Bending w = (s/L)^2 (3 - s/L) / 2 (a tip-loaded cantilever) and torsion
    theta = TORSION (s/L) (2 - s/L), with their derivatives in s."""
    t = s / length
    w, dw = t**2 * (3 - t) / 2, 3 * t * (2 - t) / (2 * length)
    theta, dtheta = TORSION * t * (2 - t), TORSION * 2 * (1 - t) / length
    return w, dw, theta, dtheta


def _hand_beam(grid, start, along, stations, w, dw, theta, names=None):
    """Nastran's beam spline with every value rigidly attached (DZ = DTHX = DTHY = 0), by
    hand with scipy: on a free beam the bending of least energy through the stations'
    deflections and slopes is the cubic Hermite interpolant between them and straight
    beyond (no moment past the end loads); the twist of least energy is piecewise linear
    and constant beyond. Sections perpendicular to the axis stay rigid:
    Z = w(s) - theta(s) d, dZ/dx = (w' - theta' d) ds/dx - theta dd/dx."""
    from scipy.interpolate import CubicHermiteSpline

    aft = np.array([along[1], -along[0]])
    w, dw, theta = (np.asarray(v, dtype=float).reshape(len(stations), -1) for v in (w, dw, theta))
    cubic = CubicHermiteSpline(stations, w, dw, axis=0)
    lo, hi = stations[0], stations[-1]

    def bending(s, nu):
        inside = cubic(np.clip(s, lo, hi), nu)
        if nu == 0:
            edge = np.where(s < lo, lo, hi)[:, None]
            return np.where(((s < lo) | (s > hi))[:, None],
                            cubic(edge[:, 0]) + cubic(edge[:, 0], 1) * (s[:, None] - edge),
                            inside)  # fmt: skip
        return np.where(((s < lo) | (s > hi))[:, None], cubic(np.clip(s, lo, hi), 1), inside)

    def twist(s):
        value = np.column_stack([np.interp(s, stations, c) for c in theta.T])
        steps = np.diff(theta, axis=0) / np.diff(stations)[:, None]
        piece = np.clip(np.searchsorted(stations, s) - 1, 0, len(stations) - 2)
        slope = np.where(((s < lo) | (s > hi))[:, None], 0.0, steps[piece])
        return value, slope

    out = []
    for points in (grid.load_points, grid.downwash_points):
        s, d = (points - start) @ along, ((points - start) @ aft)[:, None]
        th, dth = twist(s)
        out.append(bending(s, 0) - d * th)
    s, d = (grid.downwash_points - start) @ along, ((grid.downwash_points - start) @ aft)[:, None]
    th, dth = twist(s)
    slope = (bending(s, 1) - d * dth) * along[0] - th * aft[0]
    return ht.Modes.from_values(grid, out[0], out[1], slope, names)


def _swept_deck(path):
    """CAERO1 8 x 4 boxes; the axis is the y axis of CORD2R 5, whose grids (CP = CD = 5)
    carry T3 = w, R1 = dw/ds, R2 = theta; SPLINE2 on them."""
    from pyNastran.bdf.bdf import BDF

    root, tip, span, sweep = SWEPT
    start, _, aft, length = _axis_geometry()
    bdf = BDF(debug=None)
    bdf.add_paero1(1)
    p4 = [span * math.tan(math.radians(sweep)), span, 0.0]
    bdf.add_caero1(1001, 1, 1, [0.0, 0.0, 0.0], root, p4, tip, nspan=8, nchord=4)
    o = [start[0], start[1], 0.0]
    bdf.add_cord2r(5, o, [o[0], o[1], 1.0], [o[0] + aft[0], o[1] + aft[1], 0.0])
    stations = np.linspace(0.0, length, AXIS_STATIONS)
    for gid, s in enumerate(stations, start=1):
        bdf.add_grid(gid, [0.0, float(s), 0.0], cp=5, cd=5)
    bdf.add_set1(10, list(range(1, AXIS_STATIONS + 1)))
    bdf.add_spline2(2001, 1001, 1001, 1032, 10, cid=5)
    bdf.add_aero(1.0, 1.5, 1.2, sym_xz=1)
    bdf.add_mkaero1([0.5], [0.0, 0.1, 0.3, 0.6])
    bdf.write_bdf(str(path), size=16)  # 16-character fields: the geometry to 1e-14
    return stations


def _swept_modes(stations, length):
    w, dw, theta, _ = _shapes(stations, length)
    shapes = np.zeros((2, len(stations), 6))
    shapes[0, :, 2], shapes[0, :, 3] = w, dw  # T3, R1 (about the aft axis: the slope)
    shapes[1, :, 4] = theta  # R2: about the elastic axis, nose up
    return NastranModes(
        ids=np.arange(1, len(stations) + 1),
        shapes=shapes,
        eigenvalues=np.array([10.0, 30.0]) ** 2,
        names=("bending", "torsion"),
    )


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    path = tmp_path_factory.mktemp("swept") / "swept.bdf"
    stations = _swept_deck(path)
    return load_model(path, modes=_swept_modes(stations, _axis_geometry()[3]))


def test_beam_spline_on_a_swept_axis_reproduces_the_shapes(swept):
    # Independent: the grids' deflections, slopes (R1) and twists (R2) all attached
    # rigidly (DTHX = DTHY = 0): Hermite bending, linear twist (_hand_beam). The cubic
    # bending is reproduced exactly between the end stations, and straight beyond them.
    start, along, _, length = _axis_geometry()
    modes = swept.structure.modes
    assert swept.grid.symmetry is ht.Symmetry.SYMMETRIC and swept.unsplined.size == 0
    assert swept.splines[0].rotations == ("slope", "twist")
    stations = np.linspace(0.0, length, AXIS_STATIONS)
    w, dw, theta, _ = _shapes(stations, length)
    zero = np.zeros_like(w)
    hand = _hand_beam(swept.grid, start, along, stations, np.column_stack([w, zero]),
                      np.column_stack([dw, zero]), np.column_stack([zero, theta]))  # fmt: skip
    for name in ("load_z", "downwash_z", "downwash_slope"):
        np.testing.assert_allclose(getattr(modes, name), getattr(hand, name), atol=1e-12)
    s = (swept.grid.load_points - start) @ along
    inside = (s > 0) & (s < length)
    np.testing.assert_allclose(modes.load_z[inside, 0], _shapes(s[inside], length)[0],
                               atol=1e-12)  # fmt: skip


def test_swept_q_equals_q_of_the_hand_beam_spline(swept, table):
    start, along, _, length = _axis_geometry()
    grid = ht.Planform.trapezoid(*SWEPT).grid(4, 8, symmetry=ht.Symmetry.SYMMETRIC)
    for name in ("load_points", "downwash_points", "areas", "chords"):
        np.testing.assert_allclose(getattr(swept.grid, name), getattr(grid, name), atol=1e-12)
    stations = np.linspace(0.0, length, AXIS_STATIONS)
    w, dw, theta, _ = _shapes(stations, length)
    zero = np.zeros_like(w)
    hand = _hand_beam(grid, start, along, stations, np.column_stack([w, zero]),
                      np.column_stack([dw, zero]), np.column_stack([zero, theta]),
                      ("bending", "torsion"))  # fmt: skip
    ks = swept.mkaero[:, 1]
    expected = ht.generalized_aero_forces(hand, table, mach=0.5, k=ks, ref_chord=1.5)
    q = swept.qhh(table=table)
    assert q.names == ("bending", "torsion")
    np.testing.assert_allclose(q.matrices, expected, rtol=1e-9, atol=1e-12)


# pt145: MSC's 15-degree swept wing (NASA TN D-1824 model D), in, lbf, s.
PT145 = DATA / "pt145.bdf"


def _pt145_card_geometry():
    """CAERO1 101's points 1 and 4 in the basic frame, by hand from the card's numbers:
    CORD2R 1 has its origin at 0, z up and x along (.96593, -.25882) (so y points 15 deg
    aft of the basic y axis); chords X12 = X43 = 2.0706 lie along the basic x axis."""
    x = np.array([0.96593, -0.25882])
    x /= np.hypot(*x)
    y = np.array([-x[1], x[0]])
    p1 = -1.0 * x - 0.26795 * y
    p4 = -1.0 * x + 5.45205 * y
    return p1, p4, 2.0706


def test_pt145_grid_is_the_swept_trapezoid():
    model = load_model(PT145)
    p1, p4, chord = _pt145_card_geometry()
    grid = model.grid
    assert model.ref_chord == 2.0706 and model.density == pytest.approx(1.145e-7)
    assert model.symmetry is ht.Symmetry.NONE and grid.size == 24
    assert grid.strip_width == pytest.approx((p4[1] - p1[1]) / 6, rel=1e-4)
    assert grid.areas.sum() == pytest.approx(chord * (p4[1] - p1[1]), rel=1e-4)
    np.testing.assert_allclose(grid.chords, chord / 4, rtol=1e-12)
    # Leading-edge sweep from the boxes: the first box of each strip starts on the edge.
    le = grid.load_points[::4, 0] - grid.chords[::4] / 4
    sweep = np.degrees(np.arctan(np.polyfit(grid.load_points[::4, 1], le, 1)[0]))
    assert sweep == pytest.approx(15.0, abs=1e-3)
    np.testing.assert_allclose(model.mkaero, [[0.45, 0.001], [0.45, 0.1], [0.45, 0.2]])
    case = model.flutter_cases[30]
    assert case.method == "KE" and case.machs == (0.45,) and len(case.ks) == 9
    assert case.densities[0] == pytest.approx(0.967 * 1.145e-7)
    (spline,) = model.splines
    np.testing.assert_allclose(spline.axis, [math.sin(math.radians(15)),
                                             math.cos(math.radians(15))], atol=1e-5)  # fmt: skip


def _pt145_modes(count=3):
    """The deck's own beam solved by hand (numpy/scipy), independent of the reader.

    Ten CBARs along the y axis of CORD2R 1 (every grid's CP and CD) with PBAR (A, I1, J)
    and MAT1 (E, G, rho); PS = 126 on every grid and SPC1 345 at the root leave T3, R1
    (= dw/dy, plane 1: the orientation vector is z) and R2 (the twist) per grid. Bending:
    cubic beam elements with the coupled (consistent) mass rho A (PARAM COUPMASS); torsion:
    linear elements, its inertia the CMASS2 on component 5 (a CBAR has no polar mass).
    Vectors normalized as EIGR NORM = MAX."""
    from pyNastran.bdf.bdf import read_bdf
    from scipy.linalg import eigh

    bdf = read_bdf(str(PT145), debug=None)
    ids = sorted(bdf.nodes)
    for g in ids:
        node = bdf.nodes[g]
        assert node.cp == node.cd == 1 and node.ps == "126" and node.xyz[0] == node.xyz[2] == 0
    index = {g: i for i, g in enumerate(ids)}
    n = 3 * len(ids)  # w, dw/dy, theta per grid
    stiffness, mass = np.zeros((n, n)), np.zeros((n, n))
    for bar in bdf.elements.values():
        assert bar.type == "CBAR" and list(bar.x) == [0.0, 0.0, 1.0]
        a, b = (index[g] for g in bar.nodes)
        h = bdf.nodes[bar.nodes[1]].xyz[1] - bdf.nodes[bar.nodes[0]].xyz[1]
        prop, mat = bar.pid_ref, bar.pid_ref.mid_ref
        ei, gj, rho_a = mat.e * prop.i1, mat.g * prop.j, mat.rho * prop.A
        bend = [3 * a, 3 * a + 1, 3 * b, 3 * b + 1]
        hh = h * h
        k = np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * hh, -6 * h, 2 * hh],
                      [-12, -6 * h, 12, -6 * h], [6 * h, 2 * hh, -6 * h, 4 * hh]])  # fmt: skip
        m = np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * hh, 13 * h, -3 * hh],
                      [54, 13 * h, 156, -22 * h], [-13 * h, -3 * hh, -22 * h, 4 * hh]])  # fmt: skip
        stiffness[np.ix_(bend, bend)] += ei / h**3 * k
        mass[np.ix_(bend, bend)] += rho_a * h / 420 * m
        twist = [3 * a + 2, 3 * b + 2]
        stiffness[np.ix_(twist, twist)] += gj / h * np.array([[1, -1], [-1, 1]])
    for lump in bdf.masses.values():
        assert lump.type == "CMASS2" and lump.c1 == 5 and lump.nodes[1] is None
        i = 3 * index[lump.nodes[0]] + 2
        mass[i, i] += lump.mass
    (spc,) = bdf.spcs[1]
    assert spc.components == "345" and spc.nodes == [1]
    free = np.arange(3, n)  # the root's w, dw/dy, theta held
    values, vectors = eigh(stiffness[np.ix_(free, free)], mass[np.ix_(free, free)],
                           subset_by_index=[0, count - 1])  # fmt: skip
    shapes = np.zeros((count, len(ids), 6))
    for j in range(count):
        full = np.zeros(n)
        full[free] = vectors[:, j]
        full /= full[np.argmax(np.abs(full))]
        shapes[j, :, 2:5] = full.reshape(-1, 3)  # T3, R1, R2
        vectors[:, j] = full[free]
    generalized = np.einsum("ij,ik,kj->j", vectors, mass[np.ix_(free, free)], vectors)
    return NastranModes(np.array(ids), shapes, values, generalized), bdf


def test_pt145_beam_modes_match_the_closed_forms():
    # The hand FE against closed forms: cantilever bending (beta L = 1.8751, 4.6941) and
    # the torsion chain's exact lowest root 2 sqrt(k/m) sin(pi / 4n) (n = 10 springs
    # GJ/h, inertias m at the inner grids and m/2 at the tip).
    modes, bdf = _pt145_modes()
    omega = np.sqrt(modes.eigenvalues)
    mat, prop = bdf.materials[1], bdf.properties[1]
    span, h = 5.72, 0.572
    scale = math.sqrt(mat.e * prop.i1 / (mat.rho * prop.A * span**4))
    torsion = 2 * math.sqrt(mat.g * prop.j / (h * 2.8e-6)) * math.sin(math.pi / 40)
    assert omega[0] == pytest.approx(1.87510407**2 * scale, rel=1e-5)
    assert omega[1] == pytest.approx(torsion, rel=1e-9)
    assert omega[2] == pytest.approx(4.69409113**2 * scale, rel=1e-4)
    # The torsion mode twists only, the bending modes only bend.
    assert np.abs(modes.shapes[1, :, 2:4]).max() < 1e-9
    assert np.abs(modes.shapes[[0, 2], :, 4]).max() < 1e-9


# NASA TN D-1824 (via COSMIC NASTRAN's demonstration problem 10-2-1 on this wing): flutter
# at M = 0.45 at k = 0.1314 and 0.51 of the torsion frequency 1488 rad/s: 5980 in/s, 121 Hz.
PT145_FLUTTER = (5980.0, 121.0)


@pytest.fixture(scope="module")
def pt145_flutter(table):
    modes, _ = _pt145_modes()
    model = load_model(PT145, modes=modes)
    return model, modes, model.flutter(30, table=table)


def test_pt145_ke_flutter_equals_the_hand_model(pt145_flutter, table):
    model, modes, result = pt145_flutter
    p1, p4, chord = _pt145_card_geometry()
    along = (p4 - p1) / np.hypot(*(p4 - p1))  # CORD2R 1's y axis: the leading edge, the axis
    sweep = math.degrees(math.atan2(along[0], along[1]))  # 15.00002 deg from the card's digits
    grid = ht.Planform.trapezoid(chord, chord, p4[1] - p1[1], sweep).grid(4, 6, symmetry=0)
    # The planform's leading edge passes x = 0 at y = 0, the deck's at p1 - p1_y tan(sweep):
    # the axis (GRID 1-11 on CORD2R 1's y axis, through 0) moves with it.
    shift = np.array([p1[0] - p1[1] * along[0] / along[1], 0.0])
    stations = np.linspace(0.0, 5.72, 11)
    hand_modes = _hand_beam(grid, -shift, along, stations, modes.shapes[:, :, 2].T,
                            modes.shapes[:, :, 3].T, modes.shapes[:, :, 4].T)  # fmt: skip
    structure = ht.StructuralModel(np.diag(modes.generalized_mass),
                                   np.diag(modes.eigenvalues * modes.generalized_mass),
                                   hand_modes)  # fmt: skip
    case = model.flutter_cases[30]
    hand = ht.flutter(structure, table, mach=0.45, density=case.densities[0], method="k",
                      velocities=[3000.0, 9000.0], ref_chord=chord, k=case.ks)  # fmt: skip
    assert result.case.method == "KE" and len(result.results) == 1
    assert result.flutter_speed == pytest.approx(hand.flutter_speed, rel=1e-8)
    assert result.flutter_frequency == pytest.approx(hand.flutter_frequency, rel=1e-8)
    np.testing.assert_allclose(result.results[0].damping, hand.damping, atol=1e-10)
    # Against the experiment: the deck has no wall image (SYMXZ blank), and still its
    # torsion branch (mode 2) crosses within 2 % of the measured speed; the frequency sits
    # 12 % high (see the next test for the wall's image).
    assert result.flutter_speed == pytest.approx(PT145_FLUTTER[0], rel=0.03)
    assert result.flutter_frequency / (2 * math.pi) == pytest.approx(PT145_FLUTTER[1], rel=0.15)
    assert "METHOD = KE" in result.summary()


def test_pt145_with_the_wind_tunnel_wall_as_symmetry_plane(pt145_flutter, table, tmp_path):
    from pyNastran.bdf.bdf import read_bdf

    _, modes, _ = pt145_flutter
    bdf = read_bdf(str(PT145), debug=None)
    bdf.aero.sym_xz = 1
    bdf.write_bdf(str(tmp_path / "pt145_wall.bdf"))
    result = load_model(tmp_path / "pt145_wall.bdf", modes=modes).flutter(30, table=table)
    # The semispan model stood on the tunnel wall: with its image, on the deck's 4 x 6
    # boxes, 0.9 % and 0.4 % from the measured point (finer boxes raise the speed: docs).
    assert result.flutter_speed == pytest.approx(PT145_FLUTTER[0], rel=0.02)
    assert result.flutter_frequency / (2 * math.pi) == pytest.approx(PT145_FLUTTER[1], rel=0.02)


def test_qhh_command_writes_q_and_the_normalwash_matrices(plate, table, tmp_path, capsys):
    from houbolt_tables.interop.nastran import Normalwash, qhh_command

    deck, op2 = DATA / "0012_flutter.bdf", DATA / "0012_flutter.op2"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the MKAERO k beyond the table, coarse boxes
        assert qhh_command([str(deck), "--op2", str(op2), "--out", str(tmp_path / "q.h5"),
                            "--ajj", str(tmp_path / "ajj.h5")]) == 0  # fmt: skip
        q = plate.qhh(table=table)
        last = ht.normalwash_matrix(plate.grid, table, mach=q.machs[-1], k=q.ks[-1],
                                    ref_chord=1.0)  # fmt: skip
    assert "AJJ: 144 (M, k) pairs of 100 x 100" in capsys.readouterr().out  # every MKAERO1 pair
    np.testing.assert_array_equal(QHH.from_hdf5(tmp_path / "q.h5").matrices, q.matrices)
    ajj = Normalwash.from_hdf5(tmp_path / "ajj.h5")
    np.testing.assert_array_equal(ajj.ks, q.ks)
    np.testing.assert_array_equal(ajj.matrices[-1], last)


# -- Surfaces in several planes (issue 13) ---------------------------------------------------


def _planes_deck(path, panels, *, sym_xz, splines=(), extra=None):
    """A deck of CAERO1 panels in 3-D (eid, p1, x12, p4, x43, nspan, nchord), AERO (REFC 1,
    SYMXZ) and MKAERO1; ``splines``: (kind, CAERO1 eid, grid points (x, y, z), CID) each
    on a SET1 of its own grids, over the whole panel."""
    from pyNastran.bdf.bdf import BDF

    bdf = BDF(debug=None)
    bdf.add_paero1(1)
    boxes = {}
    for eid, p1, x12, p4, x43, nspan, nchord in panels:
        p1, p4 = np.asarray(p1, dtype=float), np.asarray(p4, dtype=float)
        bdf.add_caero1(eid, 1, 1, p1, x12, p4, x43, nspan=nspan, nchord=nchord)
        boxes[eid] = nspan * nchord
    gid = 1
    for number, (kind, caero, points, cid) in enumerate(splines):
        ids = []
        for point in points:
            bdf.add_grid(gid, [float(v) for v in point])
            ids.append(gid)
            gid += 1
        bdf.add_set1(100 + number, ids)
        last = caero + boxes[caero] - 1
        if kind == "SPLINE1":
            bdf.add_spline1(5000 + number, caero, caero, last, 100 + number)
        else:
            bdf.add_spline2(5000 + number, caero, caero, last, 100 + number, cid=cid, dthx=-1.0)
    bdf.add_aero(1.0, 1.0, 1.2, sym_xz=sym_xz)
    bdf.add_mkaero1([0.5], [0.0, 0.1, 0.3])
    if extra is not None:
        extra(bdf)
    bdf.write_bdf(str(path), size=16)
    return path


def _corners(p1, x12, p4, x43):
    """The four corners of a CAERO1, in its plane: structural points for its SPLINE1."""
    p1, p4 = np.asarray(p1, dtype=float), np.asarray(p4, dtype=float)
    chord = np.array([1.0, 0.0, 0.0])
    return [p1, p1 + x12 * chord, p4, p4 + x43 * chord]


def _rigid_motions(motions, points):
    """NastranModes (CD = 0, ACSID = 0) of rigid motions (omega, centre, translation):
    T = omega x (p - centre) + translation, R = omega at each point."""
    points = np.asarray(points, dtype=float)
    shapes = np.zeros((len(motions), len(points), 6))
    for j, (omega, centre, move) in enumerate(motions):
        shapes[j, :, :3] = np.cross(omega, points - np.asarray(centre)) + move
        shapes[j, :, 3:] = omega
    return NastranModes(
        ids=np.arange(1, len(points) + 1),
        shapes=shapes,
        eigenvalues=np.arange(1.0, len(motions) + 1),
        names=tuple(f"rigid {j}" for j in range(len(motions))),
    )


def _rigid_by_hand(grid, motions):
    """The same motions as Modes.from_displacement: d . n at the points, (d d/dx) . n."""

    def displacement(x, y, z):
        p = np.column_stack([x, y, z])
        return np.stack([np.cross(w, p - np.asarray(c)) + t for w, c, t in motions], axis=-1)

    def slope(x, y, z):
        rate = np.stack([np.cross(w, [1.0, 0.0, 0.0]) for w, _, _ in motions], axis=-1)
        return np.broadcast_to(rate, (len(x), 3, len(motions)))

    return ht.Modes.from_displacement(grid, displacement, slope)


# A T-tail: a swept, tapered wing; a fin on the centre line (y = 0) from z = 0 to 1; a
# horizontal tail on top of it at z = 1. Strips of 0.25 everywhere.
WING_TIP = ([0.5, 2.0, 0.0], 0.6)
FIN = (2001, [3.0, 0.0, 0.0], 1.0, [3.5, 0.0, 1.0], 0.5, 4, 2)
TAIL_TIP = ([3.75, 1.0, 1.0], 0.25)


def _t_tail_panels(full):
    """Starboard wing 1101 and tail 3101 from root to tip; with ``full`` the port halves
    1001 and 3001 from tip to root (their strips then run from y = -2 and -1 inwards)."""
    wing = (1101, [0.0, 0.0, 0.0], 1.0, WING_TIP[0], WING_TIP[1], 8, 4)
    tail = (3101, [3.5, 0.0, 1.0], 0.5, TAIL_TIP[0], TAIL_TIP[1], 4, 2)
    if not full:
        return [wing, FIN, tail]

    def port(point):
        return [point[0], -point[1], point[2]]

    port_wing = (1001, port(WING_TIP[0]), WING_TIP[1], [0.0, 0.0, 0.0], 1.0, 8, 4)
    port_tail = (3001, port(TAIL_TIP[0]), TAIL_TIP[1], [3.5, 0.0, 1.0], 0.5, 4, 2)
    return [port_wing, wing, FIN, port_tail, tail]


def _t_tail_by_hand(symmetry):
    """The same surfaces by Planform and BoxGrid.combine."""
    wing = ht.Planform.trapezoid(1.0, 0.6, 2.0, math.degrees(math.atan(0.25)))
    fin = ht.Planform.trapezoid(1.0, 0.5, 1.0, math.degrees(math.atan(0.5)), 90.0, (3, 0, 0))
    tail = ht.Planform.trapezoid(0.5, 0.25, 1.0, math.degrees(math.atan(0.25)), 0.0, (3.5, 0, 1))
    if symmetry is ht.Symmetry.NONE:  # full spans; the fin has no image
        parts = [wing.grid(4, 8), fin.grid(2, 4, symmetry=symmetry), tail.grid(2, 4)]
    else:
        parts = [wing.grid(4, 8, symmetry=symmetry), fin.grid(2, 4, symmetry=symmetry),
                 tail.grid(2, 4, symmetry=symmetry)]  # fmt: skip
    return ht.BoxGrid.combine(parts)


# The rudder's hinge: through (3.5, 0, 0) along the fin's mid-chord line (0.25, 0, 1).
RUDDER_HINGE = (np.array([0.25, 0.0, 1.0]) / math.hypot(0.25, 1.0), np.array([3.5, 0.0, 0.0]))


def _rudder(bdf):
    """AESURF RUD: the fin's aft boxes turn about RUDDER_HINGE, the y axis of CORD2R 60
    (its z axis -y, its x axis y cross z = (h_z, 0, -h_x))."""
    h, o = RUDDER_HINGE
    bdf.add_cord2r(60, o, o - np.array([0.0, 1.0, 0.0]), o + np.array([h[2], 0.0, -h[0]]))
    bdf.add_aelist(61, [2001 + 2 * s + 1 for s in range(4)])
    bdf.add_aesurf(1, "RUD", 60, 61)


@pytest.mark.parametrize("sym_xz", [0, -1])
def test_t_tail_deck_is_the_combined_planform_grid(tmp_path, sym_xz):
    symmetry = ht.Symmetry(sym_xz)
    panels = _t_tail_panels(full=sym_xz == 0)
    # Each surface splined on its own corners; the fin by a beam on its mid-chord line
    # x = 3.5, the y axis of CORD2R 50: up (z axis -y) or, with SYMXZ = -1, down (z axis
    # +y; the torsion is the rotation about the axis pointing up the fin all the same).
    splines = [("SPLINE1", eid, _corners(p1, x12, p4, x43), 0)
               for eid, p1, x12, p4, x43, _, _ in panels if eid != 2001]  # fmt: skip
    splines.append(("SPLINE2", 2001, [[3.5, 0.0, z] for z in (0.0, 0.4, 1.0)], 50))

    def extra(bdf):
        bdf.add_cord2r(50, [3.5, 0.0, 0.0], [3.5, -1.0 if sym_xz == 0 else 1.0, 0.0],
                       [4.5, 0.0, 0.0])  # fmt: skip
        _rudder(bdf)

    path = _planes_deck(tmp_path / "t_tail.bdf", panels, sym_xz=sym_xz, splines=splines,
                        extra=extra)  # fmt: skip
    # Antisymmetric motions about the x axis (roll, yaw about x = 2, sideslip); a full
    # span also heaves and pitches (about x = 0.4, z = 0.5).
    motions = [([1.0, 0, 0], [0, 0, 0], [0, 0, 0]), ([0, 0, 1.0], [2.0, 0, 0], [0, 0, 0]),
               ([0, 0, 0], [0, 0, 0], [0, 1.0, 0])]  # fmt: skip
    if symmetry is ht.Symmetry.NONE:
        motions += [([0, 0, 0], [0, 0, 0], [0, 0, 1.0]), ([0, 1.0, 0], [0.4, 0, 0.5], [0, 0, 0])]
    points = [q for _, _, pts, _ in splines for q in pts]
    model = load_model(path, modes=_rigid_motions(motions, points))
    grid = model.grid

    # Frames and normals by hand: the wing's plane z = 0, the fin on y = 0 going up (its
    # normal to port), the tail's plane z = 1.
    assert grid.frames == (ht.SurfaceFrame(0, 0, 0), ht.SurfaceFrame(0, 0, 90),
                           ht.SurfaceFrame(0, 1, 0))  # fmt: skip
    assert grid.frames[1].on_symmetry_plane and grid.symmetry is symmetry
    fin = model.box_ids // 1000 == 2
    tail = model.box_ids // 1000 == 3
    np.testing.assert_array_equal(grid.normals[fin], np.tile([0.0, -1.0, 0.0], (8, 1)))
    np.testing.assert_array_equal(grid.normals[~fin], np.tile([0.0, 0.0, 1.0], (np.sum(~fin), 1)))
    # 3-D load points by hand from the cards: on the fin, strip s at z = (s + 1/2) / 4, its
    # leading edge at x = 3 + z / 2 and chord 1 - z / 2, boxes of half the chord.
    z = (np.repeat(np.arange(4), 2) + 0.5) / 4
    x = 3 + z / 2 + (1 - z / 2) * (np.tile([0, 1], 4) + 0.25) / 2
    np.testing.assert_allclose(grid.load_points_3d[fin],
                               np.column_stack([x, np.zeros(8), z]), atol=1e-12)  # fmt: skip
    np.testing.assert_array_equal(model.box_ids[fin], 2001 + np.arange(8))
    # The tail: y = (s + 1/2) / 4 across both halves, x from its leading edge 3.5 + |y| / 4
    # and chord 0.5 - |y| / 4, at z = 1.
    y = grid.load_points_3d[tail, 1]
    strips = np.arange(-4, 4) if sym_xz == 0 else np.arange(4)
    np.testing.assert_allclose(y, np.repeat((strips + 0.5) / 4, 2), atol=1e-12)
    chord = 0.5 - np.abs(y) / 4
    x = 3.5 + np.abs(y) / 4 + chord * (np.tile([0, 1], len(strips)) + 0.25) / 2
    np.testing.assert_allclose(grid.load_points_3d[tail, 0], x, atol=1e-12)
    np.testing.assert_array_equal(grid.load_points_3d[tail, 2], 1.0)
    # The port tail runs from its tip: its first box (3001) is on strip -4.
    if sym_xz == 0:
        assert model.box_ids[tail][0] == 3001 and grid.strip[tail][0] == -4

    # The whole grid: the combined Planform grids, box for box.
    hand = _t_tail_by_hand(symmetry)
    assert grid.frames == hand.frames and grid.strip_width == hand.strip_width
    for name in ("strip", "surface"):
        np.testing.assert_array_equal(getattr(grid, name), getattr(hand, name))
    for name in ("load_points", "downwash_points", "areas", "chords"):
        np.testing.assert_allclose(getattr(grid, name), getattr(hand, name), atol=1e-12)

    # Splines: rigid motions of the grids (fin by the beam) are the rigid motions of the
    # boxes along their normals.
    want = _rigid_by_hand(grid, motions)
    assert model.unsplined.size == 0 and model.structure.modes.symmetry is symmetry
    for name in ("load_z", "downwash_z", "downwash_slope"):
        np.testing.assert_allclose(getattr(model.structure.modes, name), getattr(want, name),
                                   atol=1e-10)  # fmt: skip
    # The rudder: its boxes turn by 1 rad about the hinge, d = h x (p - o), the rest stay.
    h, o = RUDDER_HINGE
    aft = np.isin(model.box_ids, [2001 + 2 * s + 1 for s in range(4)])
    rudder = model.controls["RUD"]
    for name, points in (("load_z", grid.load_points_3d), ("downwash_z", grid.downwash_points_3d)):
        turned = np.einsum("ij,ij->i", np.cross(h, points - o), grid.normals)
        np.testing.assert_allclose(getattr(rudder, name)[:, 0], np.where(aft, turned, 0.0),
                                   atol=1e-12)  # fmt: skip
    slope = np.cross(h, [1.0, 0.0, 0.0]) @ np.array([0.0, -1.0, 0.0])
    np.testing.assert_allclose(rudder.downwash_slope[:, 0], np.where(aft, slope, 0.0), atol=1e-12)


# Dihedral 36.87 deg (tan G = 3/4): the starboard half from (0, 0, 0) to (0.5, 2, 1.5),
# chords 1 and 0.6, 5 strips of 0.5 along the span; the port half its mirror image.
DIHEDRAL_TIP = np.array([0.5, 2.0, 1.5])


def test_dihedral_cards_from_tip_to_root_keep_their_box_numbers(tmp_path):
    """Starboard 1001 from tip to root, port 1101 from root to tip: both run against their
    plane's span direction (G outside [-90, 90] as given), and keep Nastran's box
    numbering; the port half lies in the mirrored frame on strips < 0, as Planform's."""
    tip = DIHEDRAL_TIP
    port_tip = tip * [1, -1, 1]
    panels = [(1001, tip, 0.6, [0.0, 0.0, 0.0], 1.0, 5, 3),
              (1101, [0.0, 0.0, 0.0], 1.0, port_tip, 0.6, 5, 3)]  # fmt: skip
    splines = [("SPLINE1", eid, _corners(p1, x12, p4, x43), 0)
               for eid, p1, x12, p4, x43, _, _ in panels]  # fmt: skip
    motions = [([0, 0, 0], [0, 0, 0], [0, 0, 1.0]), ([0, 1.0, 0], [0.3, 0, 0], [0, 0, 0]),
               ([1.0, 0, 0], [0, 0, 0.2], [0, 0, 0])]  # fmt: skip
    path = _planes_deck(tmp_path / "dihedral.bdf", panels, sym_xz=0, splines=splines)
    points = [q for _, _, pts, _ in splines for q in pts]
    model = load_model(path, modes=_rigid_motions(motions, points))
    grid = model.grid
    dihedral = math.degrees(math.atan2(1.5, 2.0))
    assert grid.frames == (ht.SurfaceFrame(0, 0, dihedral), ht.SurfaceFrame(0, 0, -dihedral))
    np.testing.assert_allclose(grid.normals[:15], np.tile([0, -0.6, 0.8], (15, 1)), atol=1e-15)
    np.testing.assert_allclose(grid.normals[15:], np.tile([0, 0.6, 0.8], (15, 1)), atol=1e-15)
    # Card order: 1001's strips from its point 1 (the tip) in, 1101's from the root out.
    np.testing.assert_array_equal(model.box_ids, np.r_[1001:1016, 1101:1116])
    np.testing.assert_array_equal(grid.strip, np.repeat([4, 3, 2, 1, 0, -1, -2, -3, -4, -5], 3))
    # 3-D points by hand: strip centre at the fraction f = (|s| + 1/2) / 5 of the way to the
    # tip, leading edge at 0.5 f, chord 1 - 0.4 f, boxes of a third of it.
    f = (np.abs(grid.strip + 0.5)) / 5
    along = np.tile([0, 1, 2], 10) + 0.25
    x = 0.5 * f + (1 - 0.4 * f) * along / 3
    y = np.sign(grid.strip + 0.5) * 2.0 * f
    np.testing.assert_allclose(grid.load_points_3d, np.column_stack([x, y, 1.5 * f]), atol=1e-12)
    hand = ht.Planform.trapezoid(1.0, 0.6, 2.5, math.degrees(math.atan(0.2)), dihedral).grid(3, 5)
    assert grid.frames == hand.frames
    mine, theirs = (np.lexsort((g.load_points[:, 0], g.strip, g.surface)) for g in (grid, hand))
    for name in ("strip", "surface"):
        np.testing.assert_array_equal(getattr(grid, name)[mine], getattr(hand, name)[theirs])
    for name in ("load_points", "downwash_points", "areas", "chords"):
        np.testing.assert_allclose(getattr(grid, name)[mine], getattr(hand, name)[theirs],
                                   atol=1e-12)  # fmt: skip
    # SPLINE1 in each half's own plane: heave, pitch and roll of the grids.
    want = _rigid_by_hand(grid, motions)
    for name in ("load_z", "downwash_z", "downwash_slope"):
        np.testing.assert_allclose(getattr(model.structure.modes, name), getattr(want, name),
                                   atol=1e-10)  # fmt: skip


def test_panels_in_one_plane_keep_their_strips(tmp_path):
    """A second fin panel above the first, its edges at z = 1.1 and 2.1 (off the lower
    panel's lattice of 0.25): one frame, each panel's own strips, labels of their own."""
    low = FIN
    high = (2101, [3.7, 0.0, 1.1], 0.5, [4.0, 0.0, 2.1], 0.4, 4, 2)  # edges at z = 1.1, 2.1
    model = load_model(_planes_deck(tmp_path / "fins.bdf", [low, high], sym_xz=1))
    grid = model.grid
    assert grid.frames == (ht.SurfaceFrame(0, 0, 90),) and not grid.uniform
    upper = model.box_ids >= 2101
    np.testing.assert_allclose(
        grid.load_points[upper, 1], np.repeat(1.225 + 0.25 * np.arange(4), 2)
    )
    assert len(np.unique(grid.strip)) == 8
    regridded = load_model(_planes_deck(tmp_path / "fins.bdf", [low, high], sym_xz=1), regrid=True)
    assert regridded.grid.strip_width == pytest.approx(0.1)
    # On the lattice (the upper panel from z = 1.25), the lattice's strip indices.
    high = (2101, [3.7, 0.0, 1.25], 0.5, [4.0, 0.0, 2.25], 0.4, 4, 2)
    model = load_model(_planes_deck(tmp_path / "fins2.bdf", [low, high], sym_xz=1))
    assert len(model.grid.frames) == 1 and model.grid.uniform
    np.testing.assert_array_equal(
        model.grid.strip[model.box_ids >= 2101], np.repeat(np.arange(5, 9), 2)
    )


def test_panels_out_of_reach_are_refused_by_name(tmp_path):
    # Points 1 and 4 differ in x only: no span.
    along_x = [(7, [0.0, 1.0, 0.5], 1.0, [2.0, 1.0, 0.5], 1.0, 4, 2)]
    with pytest.raises(ValueError, match=r"CAERO1 7 points 1 and 4 .* differ in x only"):
        load_model(_planes_deck(tmp_path / "x.bdf", along_x, sym_xz=0))
    # A port half with a symmetry plane.
    port = [(1001, [0.0, 0.0, 0.0], 1.0, DIHEDRAL_TIP * [1, -1, 1], 0.6, 5, 3)]
    with pytest.raises(ValueError, match=r"CAERO1 1001 reaches y < 0 with SYMXZ = 1"):
        load_model(_planes_deck(tmp_path / "port.bdf", port, sym_xz=1))
    # A beam spline whose axis (the y axis of the basic frame) leaves the fin's plane.
    spline = [("SPLINE2", 2001, [[3.5, 0.0, z] for z in (0.0, 1.0)], 0)]
    with pytest.raises(ValueError, match=r"SPLINE2 5000: the y axis of CID 0, .* leaves the "
                                         r"plane of CAERO1 2001"):  # fmt: skip
        load_model(_planes_deck(tmp_path / "axis.bdf", [FIN], sym_xz=1, splines=spline))


# The BAH wing (the jet transport wing of Bisplinghoff, Ashley and Halfman) with a horizontal
# tail: ACSID 2 turns x downstream and z down from the basic frame, so the tail, 0.5 m below
# the wing in the basic frame, lies at z = +0.5 in the aerodynamic frame.
BAH = DATA / "bah_plane.bdf"
BAH_AXIS = 0.0  # the wing's elastic axis, GRID 1-6 at basic x = 0


def _bah(path, *, tail_z=-0.5, lattice=False):
    """The deck with the tail spline's DZ = 0 (interpolating; the tail grids hang rigidly
    on GRID 1 by RBARs, so they move rigidly, which DZ = 1 reproduces too); the tail
    at basic z = ``tail_z`` (CORD2R 3 moved); ``lattice``: its span 5.08 (8 strips of the
    wing's 0.635 instead of 7 of 0.714, SPLINE2 802 over all 32 boxes), on the wing's
    lattice without a re-grid."""
    from pyNastran.bdf.bdf import read_bdf

    bdf = read_bdf(str(BAH), debug=None)
    bdf.splines[802].dz = 0.0
    if tail_z != -0.5:
        del bdf.coords[3]
        bdf.add_cord2r(3, [-13.0, 0.0, tail_z], [-13.0, 0.0, tail_z - 0.5],
                       [-14.0, 0.0, tail_z + 0.5])  # fmt: skip
    if lattice:
        tail = bdf.caeros[901]
        tail.p4 = np.array([tail.p4[0], 5.08, tail.p4[2]])
        tail.nspan = 8
        bdf.splines[802].box2 = 932
    bdf.write_bdf(str(path))
    return path


def _bah_rigid_modes(bdf_path):
    """Heave (up in the aerodynamic frame) and pitch (nose up about x = BAH_AXIS, z = 0)
    of every grid, given in the basic frame (CD = 0): basic = (-x, y, -z) of the aero."""
    from pyNastran.bdf.bdf import read_bdf

    bdf = read_bdf(str(bdf_path), debug=None)
    ids = sorted(bdf.nodes)
    flip = np.array([-1.0, 1.0, -1.0])
    aero = np.array([bdf.nodes[g].get_position() for g in ids]) * flip
    shapes = np.zeros((2, len(ids), 6))
    shapes[0, :, :3] = [0.0, 0.0, 1.0]
    shapes[1, :, :3] = np.cross([0.0, 1.0, 0.0], aero - [BAH_AXIS, 0.0, 0.0])
    shapes[1, :, 3:] = [0.0, 1.0, 0.0]
    shapes[:, :, :3] *= flip
    shapes[:, :, 3:] *= flip
    return NastranModes(np.array(ids), shapes, np.array([1.0, 4.0]), names=("heave", "pitch"))


def test_bah_tail_below_the_wing_is_read(tmp_path):
    # The deck as published (wing strips 12.7 / 20 = 0.635, tail 5 / 7 = 0.714 wide; the
    # tail's SPLINE2 802 smooths, DZ = 1): rigid heave and pitch of the grids are the
    # boxes', whatever DZ (a smoothing beam reproduces rigid motions exactly).
    published = load_model(BAH, modes=_bah_rigid_modes(BAH))
    assert published.splines[1].kind == "SPLINE2" and published.splines[1].eid == 802
    assert published.splines[1].rotations == ("slope", "twist")
    want = ht.rigid_modes(published.grid, BAH_AXIS, ("heave", "pitch"))
    for name in ("load_z", "downwash_z", "downwash_slope"):
        np.testing.assert_allclose(getattr(published.structure.modes, name),
                                   getattr(want, name), atol=1e-9)  # fmt: skip
    # Re-gridded to one lattice, with DZ = 0.
    path = _bah(tmp_path / "bah.bdf")
    model = load_model(path, regrid=True, modes=_bah_rigid_modes(path))
    grid = model.grid
    assert model.symmetry is ht.Symmetry.SYMMETRIC and model.ref_chord == 4.0
    # One lattice for 12.7 and 5: 127 and 50 strips of 0.1.
    assert grid.strip_width == pytest.approx(0.1) and grid.size == 127 * 10 + 50 * 4
    assert grid.frames == (ht.SurfaceFrame(0, 0, 0), ht.SurfaceFrame(0, 0.5, 0))
    tail = grid.surface == 1
    np.testing.assert_array_equal(tail, model.box_ids >= 901)
    # The tail's boxes: z = 0.5 in the aerodynamic frame (basic z = -0.5), x from the
    # card by hand: CP 3 puts P1 = (-2, 0, 0) at basic (-11, 0, -0.5), aero (11, 0, 0.5),
    # and P4 = (-1.5, 5, 0) at aero (11.5, 5, 0.5); chords 3.5 and 2.
    points = grid.load_points_3d[tail]
    np.testing.assert_array_equal(points[:, 2], 0.5)
    y = points[:, 1]
    np.testing.assert_allclose(y, np.repeat(np.arange(50) + 0.5, 4) / 10, atol=1e-12)
    le, chord = 11 + 0.5 * y / 5, 3.5 - 1.5 * y / 5
    np.testing.assert_allclose(points[:, 0], le + chord * (np.tile(np.arange(4), 50) + 0.25) / 4,
                               atol=1e-12)  # fmt: skip
    # Each new box carries the Nastran box holding its centre: strips of 5/7, 4 boxes each.
    centre = 0.5 * (grid.load_points[tail] + grid.downwash_points[tail])
    strip = np.floor(centre[:, 1] / (5 / 7))
    box = np.floor((centre[:, 0] - le) / chord * 4)
    np.testing.assert_array_equal(model.box_ids[tail], 901 + 4 * strip + box)
    np.testing.assert_array_equal(np.unique(model.box_ids[~tail]), np.arange(601, 801))
    # SPLINE2 on both planes: the grids' rigid heave and pitch are the boxes'.
    want = ht.rigid_modes(grid, BAH_AXIS, ("heave", "pitch"))
    assert model.unsplined.size == 0
    for name in ("load_z", "downwash_z", "downwash_slope"):
        np.testing.assert_allclose(getattr(model.structure.modes, name), getattr(want, name),
                                   atol=1e-10)  # fmt: skip


def test_bah_tail_out_of_the_wing_plane_changes_q(tmp_path, table):
    """The tail 0.5 m off the wing plane against the same tail in it: Q of rigid heave and
    pitch changes by 2 to 8 % of max |Q| (issue 13). Measured at M = 0: 5.6 %, 2.1 % and
    5.0 % at k = 0.001, 0.2 and 1 (the wing's downwash at the tail, less in the tail's own
    plane; the pitch moment's entry changes most)."""
    ks = [0.001, 0.2, 1.0]
    q = {}
    for tail_z in (-0.5, 0.0):
        path = _bah(tmp_path / f"bah_{tail_z}.bdf", tail_z=tail_z, lattice=True)
        model = load_model(path, modes=_bah_rigid_modes(path))
        assert len(model.grid.frames) == (2 if tail_z else 1) and model.grid.size == 232
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # Section VII's coarse-grid advice
            q[tail_z] = ht.generalized_aero_forces(model.structure.modes, table, mach=0.0, k=ks,
                                                   ref_chord=model.ref_chord)  # fmt: skip
        if tail_z:
            # The deck's grid is the two trapezoids built by hand from the cards.
            wing = ht.Planform.trapezoid(5.7, 2.5, 12.7, math.degrees(math.atan(0.89 / 12.7)),
                                         origin=(-2.0, 0.0, 0.0))  # fmt: skip
            tail = ht.Planform.trapezoid(3.5, 2.0, 5.08, math.degrees(math.atan(0.5 / 5.08)),
                                         origin=(11.0, 0.0, 0.5))  # fmt: skip
            half = ht.Symmetry.SYMMETRIC
            hand = ht.BoxGrid.combine([wing.grid(10, 20, symmetry=half),
                                       tail.grid(4, 8, symmetry=half)])  # fmt: skip
            assert model.grid.frames == hand.frames
            np.testing.assert_array_equal(model.grid.strip, hand.strip)
            for name in ("load_points", "downwash_points", "areas", "chords"):
                np.testing.assert_allclose(getattr(model.grid, name), getattr(hand, name),
                                           rtol=1e-12, atol=1e-12)  # fmt: skip
    for i, k in enumerate(ks):
        change = np.abs(q[-0.5][i] - q[0.0][i]).max() / np.abs(q[-0.5][i]).max()
        assert 0.02 < change < 0.08, (k, change)


def _with_control(path, control, bulk=()):
    """The deck at ``path`` behind an executive and case control deck (``control`` lines),
    with ``bulk`` lines added to its bulk data."""
    lines = [x for x in path.read_text().splitlines() if x.strip().upper() != "ENDDATA"]
    body = [x for x in lines if not x.upper().startswith(("SOL", "CEND", "BEGIN"))]
    path.write_text("\n".join(["SOL 145", "CEND", *control, "BEGIN BULK", *body, *bulk,
                               "ENDDATA"]) + "\n")  # fmt: skip
    return path


@pytest.mark.parametrize(
    ("params", "kept"),
    [
        ([], [0, 1]),
        (["PARAM,LMODES,1"], [0]),  # the lowest: heave at 8 rad/s
        (["PARAM,LFREQ,2.0", "PARAM,HFREQ,5.0"], [1]),  # 1.27 and 3.18 Hz: pitch
    ],
)
def test_param_lmodes_lfreq_hfreq_choose_the_modes(tmp_path, params, kept):
    path = _with_control(_deck(tmp_path / "modes.bdf", RECTANGLE), [], params)
    model = load_model(path, modes=_rigid(GRIDS))
    structure = model.structure
    np.testing.assert_allclose(structure.natural_frequencies, np.array([8.0, 20.0])[kept])
    assert structure.modes.names == tuple(("heave", "pitch")[i] for i in kept)
    assert model.eigenvectors.count == 2  # the modes given, all of them


def test_lfreq_hfreq_keeping_no_mode_is_refused(tmp_path):
    path = _with_control(_deck(tmp_path / "none.bdf", RECTANGLE), [],
                         ["PARAM,LFREQ,5.0", "PARAM,HFREQ,6.0"])  # fmt: skip
    with pytest.raises(NastranDeckError, match=r"none\.bdf: PARAM LFREQ 5 and HFREQ 6 \(Hz\) "
                       r"keep none of the 2 modes of the modes given \(from 1\.273 to "
                       r"3\.183 Hz\)"):  # fmt: skip
        load_model(path, modes=_rigid(GRIDS))


@pytest.mark.parametrize("kdamp", [None, 1, -1])
def test_sdamp_tabdmp1_damps_the_modes_as_kdamp_says(tmp_path, kdamp):
    # TABDMP1 5 CRIT: zeta 0.01 at 0 Hz to 0.03 at 10 Hz, linear in f; g = 2 zeta. Heave
    # at 8 rad/s (m 2), pitch at 20 rad/s (m 0.5). KDAMP 1 (default): b = g omega m;
    # -1: complex stiffness g.
    bulk = ["TABDMP1,5,CRIT", ",0.0,0.01,10.0,0.03,ENDT"]
    bulk += [] if kdamp is None else [f"PARAM,KDAMP,{kdamp}"]
    path = _with_control(_deck(tmp_path / "damped.bdf", RECTANGLE),
                         ["SUBCASE 1", "  SDAMP = 5  $ modal damping", "  METHOD = 1"],
                         bulk)  # fmt: skip
    structure = load_model(path, modes=_rigid(GRIDS)).structure
    omega, mass = np.array([8.0, 20.0]), np.array([2.0, 0.5])
    g = 2 * (0.01 + 0.02 * omega / (2 * math.pi) / 10.0)
    if kdamp == -1:
        np.testing.assert_allclose(structure.structural_damping, g, rtol=1e-12)
        assert not structure.viscous_damping.any()
    else:
        np.testing.assert_allclose(structure.viscous_damping, np.diag(g * omega * mass),
                                   rtol=1e-12)  # fmt: skip
        assert not structure.structural_damping.any()


def test_sdamp_without_its_table_and_two_sdamps_are_refused(tmp_path):
    path = _with_control(_deck(tmp_path / "lost.bdf", RECTANGLE), ["SDAMP = 7"])
    with pytest.raises(NastranDeckError, match=r"lost\.bdf: SDAMP = 7 selects TABDMP1 7, "
                       r"which the deck lacks"):  # fmt: skip
        load_model(path)
    path = _with_control(_deck(tmp_path / "two.bdf", RECTANGLE),
                         ["SUBCASE 1", "SDAMP = 5", "SUBCASE 2", "SDAMP = 6"])  # fmt: skip
    with pytest.raises(NastranDeckError, match=r"two\.bdf: case control selects SDAMP \[5, "
                       r"6\]: the reader applies one TABDMP1"):  # fmt: skip
        load_model(path)


def test_a_supersonic_mkaero_is_left_out_with_a_warning_at_the_callers_line(tmp_path):
    path = _deck(tmp_path / "mixed.bdf", RECTANGLE,
                 extra=lambda bdf: bdf.add_mkaero1([1.2], [0.1, 0.3]))  # fmt: skip
    model = load_model(path, modes=_rigid(GRIDS))
    for run in (model.normalwash, model.qhh):
        with pytest.warns(RuntimeWarning, match=r"^mixed\.bdf: MKAERO M = \[1\.2\] left out"):
            out = run()
        assert list(np.unique(out.machs)) == [0.5]
    with pytest.warns(RuntimeWarning) as record:
        model.normalwash()
    assert record[0].filename == __file__  # the user's line, not the package's

"""Checks of the non-planar normalwash reference and of the script that computes it.

The reference (``tests/data/nonplanar_reference.json``, written by
``tests/_precompute/nonplanar_mpmath.py``) is held against things it shares no code with:

* Houbolt's strip-averaged kernel (eq 44, ``tablegen.kernel.kbar``) for receivers in the
  load's plane, including rotated (dihedral) planes;
* a Biot-Savart horseshoe with Prandtl-Glauert for the steady cases, itself checked
  against the steady closed form (eqs 45, 68);
* the planar kernel as the limit of the near-coplanar cases (the finite part on the load's
  own strip);
* for its ingredients, numerical derivatives: its Green's function solves the convected
  Helmholtz equation, its integrand is the transverse gradient of the point force's
  pressure, and its quadrature of that integrand is the gradient of the quadrature of the
  potential-like integral.

Mirror images give the same coefficient. Reciprocity (swapping load and receiver) does
not hold in general and is not tested.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from mpmath import mp
from references import nonplanar
from references.compare import relerr

from tablegen.kernel import kbar, kbar_steady

NP = nonplanar.precompute_module()
#: A light rule for live evaluations (1e-16 or better against the stored values, ~1 s a case).
LIGHT = NP.Rule(dps=20, order=12, ratio=3.0, phase=6.0, offset=0.8)

STEADY = [c for c in nonplanar.cases() if c.omega_over_u == 0]
NONPLANAR_GROUPS = ("t_tail", "tail_below", "dihedral", "biplane", "near_coplanar", "far")


def _in_plane(case: nonplanar.NonplanarCase) -> tuple[float, float, float]:
    """``(X, Y, h)``: offset of the receiver in strip widths along x, e_s and n_s."""
    d = (np.asarray(case.r) - np.asarray(case.q)) / case.lam
    return float(d[0]), float(d @ np.asarray(case.e_s)), float(d @ np.asarray(case.n_s))


def _planar_f(case: nonplanar.NonplanarCase) -> complex:
    """``2 A lam / eps``: the value of ``F`` the case stands for."""
    return 2 * case.a * case.lam / case.eps


def test_data_file_covers_the_brief():
    """The file's size, groups, parameter ranges and accuracy estimates."""
    assert nonplanar.PATH.stat().st_size < 200_000
    all_cases = nonplanar.cases()
    assert len(all_cases) >= 140
    assert len({c.label for c in all_cases}) == len(all_cases)
    assert {c.group for c in all_cases} == set(nonplanar.GROUPS)
    assert max(c.relerr_est for c in all_cases) < 1e-12
    others = nonplanar.cases(*NONPLANAR_GROUPS)
    assert {round(c.kappa, 12) for c in others} >= {0.0, 0.05, 0.3, 1.0, 2.0}
    assert {c.mach for c in others} >= {0.0, 0.5, 0.85}
    assert {round(c.eps / c.lam, 12) for c in others} == {0.5, 1.0, 2.0}
    assert {0.1, 1.0, 2.5} <= {c.lam for c in others}
    reach = max(c.kappa * math.dist(c.r, c.q) / c.lam for c in others)
    assert 35 < reach < 60
    for c in all_cases:
        for vector in (c.n_r, c.e_s):
            assert vector[0] == 0 and abs(math.hypot(*vector) - 1) < 1e-15
    # the T-tail's junction pairs: fin top strip and tail root strip, centres lam / sqrt(2) apart
    tee = nonplanar.cases("t_tail")
    assert min(math.dist(c.r[1:], c.q[1:]) / c.lam for c in tee) == pytest.approx(math.sqrt(0.5))


def test_planar_group_spans_the_kbar_checks():
    """n = 1, 2, 5 at X = -3, -0.5, 0.7, 4 with kappa 0.3, 1.5 and M 0, 0.5, 0.8."""
    planar = nonplanar.cases("planar")
    offsets = {tuple(round(v, 9) for v in _in_plane(c)[:2]) for c in planar}
    wanted = {(x, n) for x in (-3.0, -0.5, 0.7, 4.0) for n in (1.0, 2.0, 5.0)}
    assert wanted <= offsets
    assert {round(c.kappa, 12) for c in planar} == {0.3, 1.5}
    assert {c.mach for c in planar} == {0.0, 0.5, 0.8}
    assert {0.1, 1.0, 2.5} <= {c.lam for c in planar}


IN_PLANE = nonplanar.cases("planar") + [
    c for c in nonplanar.cases("dihedral") if "inplane" in c.label
]


@pytest.mark.parametrize("case", IN_PLANE, ids=nonplanar.label)
def test_in_plane_against_the_planar_kernel(case):
    """In the load's plane, ``A = (eps / 2 lam) F(X, n, kappa, M)`` (eq 44)."""
    x, y, h = _in_plane(case)
    n = round(y)
    assert abs(y - n) < 1e-12 and abs(h) < 1e-12
    assert case.n_r == pytest.approx(case.n_s, abs=1e-15)
    expected = complex(kbar(x, n, case.kappa, case.mach))
    assert relerr(_planar_f(case), expected) < 1e-8


@pytest.mark.parametrize("case", STEADY, ids=nonplanar.label)
def test_steady_against_biot_savart(case):
    """omega = 0: the stored quadrature equals the horseshoe vortex (Prandtl-Glauert)."""
    inputs = case.inputs()
    del inputs["omega_over_u"]
    steady = complex(NP.horseshoe(**inputs))
    assert relerr(case.a, steady) < 1e-12


def test_steady_cases_cover_the_non_planar_groups():
    """The Biot-Savart check covers every non-planar group."""
    assert {c.group for c in STEADY} >= set(NONPLANAR_GROUPS) - {"far"}


@pytest.mark.parametrize("mach", [0.0, 0.5, 0.85])
def test_horseshoe_against_the_steady_closed_form(mach):
    """The Biot-Savart reference in the plane is the steady strip kernel (eqs 45, 68, any M),
    on the load's own strip too (the horseshoe gives the wake sheet's limit there)."""
    eps, lam = 0.5, 2.5
    for x in (-3.0, -0.5, 0.3, 4.0):
        for n in (0, 1, 2, 5):
            q = (0.2, -0.4, 0.1)
            r = (q[0] + x * lam, q[1] + n * lam, q[2])
            a = complex(NP.horseshoe(r, (0, 0, 1), q, (0, 1, 0), lam, eps, mach))
            expected = eps / (2 * lam) * float(kbar_steady(x, n, mach))
            assert relerr(a, expected) < 1e-13, (x, n)


def test_near_coplanar_tends_to_the_planar_kernel():
    """Surfaces 1e-3 and 1e-2 lam apart: the coefficient tends to the planar one (the
    Hadamard finite part on the load's strip), the error falling at least 7-fold per decade
    (first order in h when oscillating, second order when steady)."""
    by_height: dict[str, dict[float, float]] = {}
    for case in nonplanar.cases("near_coplanar"):
        x, y, h = _in_plane(case)
        assert abs(y - round(y)) < 1e-12
        expected = complex(kbar(x, round(y), case.kappa, case.mach))
        key = case.label.replace("h0.001", "h*").replace("h0.01", "h*")
        by_height.setdefault(key, {})[round(abs(h), 12)] = relerr(_planar_f(case), expected)
    assert len(by_height) == 6
    for key, err in by_height.items():
        assert err[1e-3] < 3e-3 and err[1e-3] < err[1e-2] / 7, (key, err)


def test_mirror_pairs_in_the_data():
    """Each dihedral pair and its mirror image (``y -> -y``), computed separately, agree."""
    cases = {c.label: c for c in nonplanar.cases("dihedral")}
    mirrors = [label for label in cases if label.endswith("-mirror")]
    assert len(mirrors) == 12
    for label in mirrors:
        image, case = cases[label], cases[label.removesuffix("-mirror")]
        assert image.r == (case.r[0], -case.r[1], case.r[2])
        assert image.n_s == pytest.approx((0.0, -case.n_s[1], case.n_s[2]), abs=1e-15)
        assert relerr(image.a, case.a) < 1e-13


OBLIQUE = {
    "r": (0.9, 0.37, -0.52),
    "n_r": (0.0, 0.6, 0.8),
    "q": (0.1, -0.2, 0.15),
    "e_s": (0.0, math.cos(0.35), math.sin(0.35)),
    "lam": 0.8,
    "eps": 0.6,
    "omega_over_u": 1.1,
    "mach": 0.6,
}


def test_live_mirror_image():
    """An oblique case and its mirror give the same A; mirroring e_s itself (not the lift
    direction) reverses the load and so A."""
    a = NP.normalwash(**OBLIQUE, rule=LIGHT)
    image = NP.mirror({**OBLIQUE, "label": "oblique"})
    del image["label"]
    assert relerr(complex(NP.normalwash(**image, rule=LIGHT)), complex(a)) < 1e-14
    image["e_s"] = [-c for c in image["e_s"]]
    assert relerr(complex(NP.normalwash(**image, rule=LIGHT)), -complex(a)) < 1e-14


def test_live_evaluation_reproduces_the_data():
    """The script with a lighter rule gives the stored values (T-tail junction, oscillating)."""
    for label in ("ttail-fin0-to-tailL0-X-1.5-k2.0-M0.85", "ttail-tailR0-to-fin0-X0.25-k2.0-M0.5"):
        case = nonplanar.by_label(label)
        assert relerr(complex(NP.normalwash(**case.inputs(), rule=LIGHT)), case.a) < 1e-11


def _second_derivative(f, point, u, v):
    """``(u . grad)(v . grad) f`` at a point of (y, z), by mpmath's numerical derivatives."""
    (uy, uz), (vy, vz) = u, v
    yy = mp.diff(f, point, (2, 0))
    yz = mp.diff(f, point, (1, 1))
    zz = mp.diff(f, point, (0, 2))
    return uy * vy * yy + (uy * vz + uz * vy) * yz + uz * vz * zz


@pytest.mark.parametrize(
    ("x", "y", "z", "kappa", "mach"),
    [(0.7, -0.4, 0.3, 1.3, 0.6), (-1.2, 0.5, 0.9, 0.4, 0.0), (2.5, 0.1, -0.2, 2.0, 0.85)],
)
def test_green_function_solves_the_convected_helmholtz_equation(x, y, z, kappa, mach):
    """``M^2 (i kappa + d/dx)^2 G = lap G`` away from the source (U = 1, a = 1/M)."""
    with mp.workdps(30):
        point = (mp.mpf(x), mp.mpf(y), mp.mpf(z))
        kappa, mach = mp.mpf(kappa), mp.mpf(mach)

        def g(*p):
            return NP.green(*p, kappa, mach)

        gx = mp.diff(g, point, (1, 0, 0))
        gxx = mp.diff(g, point, (2, 0, 0))
        laplacian = gxx + mp.diff(g, point, (0, 2, 0)) + mp.diff(g, point, (0, 0, 2))
        convected = mach**2 * (-(kappa**2) * g(*point) + 2j * kappa * gx + gxx)
        assert abs(convected - laplacian) < 1e-20 * abs(gxx)


@pytest.mark.parametrize("xi", [mp.mpf(0.8), mp.mpf(-2.1), mp.mpc(-1.3, 0.7)])
def test_integrand_is_the_pressure_gradient(xi):
    """``k(xi) = -e^{i kappa xi} (n_r . grad)(n_s . grad) G``: the momentum equation's
    integrand is the normal derivative of the pressure ``P n_s . grad G`` (also off the real
    axis, where the quadrature's upstream ray runs)."""
    kappa, mach = 1.4, 0.7
    with mp.workdps(30):
        n_s, n_r = (mp.mpf(3) / 5, mp.mpf(4) / 5), (-mp.mpf(7) / 25, mp.mpf(24) / 25)
        d = (mp.mpf(0.35), mp.mpf(-0.5))
        expected = -mp.expj(kappa * xi) * _second_derivative(
            lambda y, z: NP.green(xi, y, z, kappa, mach), d, n_r, n_s
        )
        value = NP.kernel_integrand(xi, d, n_s, n_r, kappa, mach)
        assert abs(value - expected) < 1e-20 * abs(expected)


@pytest.mark.parametrize("x", [0.8, -1.1])
def test_point_kernel_is_the_gradient_of_its_potential(x):
    """The quadrature of the full integrand (with its ``(d . n_s)(d . n_r) / R^5`` term)
    equals the numerical gradient of ``(d . n_s) K1(|d|)``, the quadrature of the
    ``1 / R^3`` term alone (Richardson-extrapolated central differences)."""
    kappa, mach = 1.2, 0.6
    n_s, n_r = (0.6, 0.8), (-0.28, 0.96)
    d = np.array([0.3, 0.45])

    def potential(p):
        rho = float(np.hypot(*p))
        k1 = NP.point_normalwash(x, (rho, 0.0), (0.0, 1.0), (0.0, 1.0), kappa, mach, LIGHT)
        return complex(k1) * float(p @ np.asarray(n_s))

    def central(h):
        step = h * np.asarray(n_r)
        return (potential(d + step) - potential(d - step)) / (2 * h)

    h = 2e-3
    gradient = (4 * central(h / 2) - central(h)) / 3
    value = complex(NP.point_normalwash(x, tuple(d), n_s, n_r, kappa, mach, LIGHT))
    assert relerr(value, gradient) < 1e-9


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"n_r": (0.0, 0.0, 1.1)}, "n_r must be a unit vector"),
        ({"e_s": (0.1, 0.0, math.sqrt(0.99))}, "e_s must be perpendicular"),
        ({"r": (1.0, 2.0)}, "r must be 3 finite numbers"),
        ({"q": (0.0, float("nan"), 0.0)}, "q must be 3 finite numbers"),
        ({"lam": 0.0}, "lam must be finite and > 0"),
        ({"eps": -1.0}, "eps must be finite and > 0"),
        ({"omega_over_u": -0.5}, "omega_over_u must be finite and >= 0"),
        ({"mach": 1.0}, "mach must be in"),
        ({"r": (0.9, -0.2 + 0.1 * 0.8, 0.15)}, "wake sheet"),
    ],
)
def test_bad_input_raises(change, match):
    """Bad arguments raise ValueError naming them; so does a receiver on the wake sheet."""
    inputs = {**OBLIQUE, "n_r": (0.0, 0.0, 1.0), "e_s": (0.0, 1.0, 0.0), **change}
    with pytest.raises(ValueError, match=match):
        NP.normalwash(**inputs, rule=LIGHT)


def test_cases_rejects_unknown_groups():
    """Asking the loader for a group the file does not have is an error, not an empty list."""
    with pytest.raises(ValueError, match="wing"):
        nonplanar.cases("wing")

"""The non-planar normalwash reference, for the tests of non-planar influence coefficients.

``tests/data/nonplanar_reference.json`` holds about 150 cases, each one box's load and one
receiving point at any orientation, with the coefficient ``A = (v . n_r) / U`` per unit
``dCp`` computed by ``tests/_precompute/nonplanar_mpmath.py`` (mpmath, 30 digits; the
pressure of an oscillating point force integrated along the streamline and then along the
load segment: not Landahl's I1/I2 kernel). The script's docstring has the formulation.

Conventions (as the brief of the non-planar kernel): free stream along +x, time factor
``exp(+i omega t)``; the box's lift ``dCp q eps lam`` acts along ``n_s = x_hat x e_s``,
spread uniformly along ``q + t e_s``, ``|t| <= lam / 2``; ``r`` and ``n_r`` are the
receiving point and its normal (upwash along ``n_r`` positive); ``e_s`` and ``n_r`` are
unit vectors perpendicular to x. In the plane ``A = (eps / 2 lam) F(X, n, kappa, M)``
(``docs/theory.md`` section 7), ``kappa = omega_over_u * lam``.

Groups: ``planar`` (in-plane receivers off the load's strip, checked against eq 44),
``t_tail`` (fin in y = 0 under a tail at z = 2 lam, both directions, junction pairs),
``tail_below`` (wing z = 0, tail z = -1 lam), ``dihedral`` (10 and 30 deg halves across
the root; every pair with its mirror image, label suffix ``-mirror``; in-plane pairs; port
boxes have ``e_s = (0, cos G, -sin G)``, so that ``n_s`` points up on both halves),
``biplane`` (gaps 0.1, 0.4, 2, 10 lam), ``near_coplanar`` (1e-3 and 1e-2 lam above the
plane) and ``far`` (kappa times the distance up to ~40).

Usage::

    from references import nonplanar

    @pytest.mark.parametrize("case", nonplanar.cases("t_tail"), ids=nonplanar.label)
    def test_something(case):
        a = my_coefficient(**case.inputs())
        assert abs(a - case.a) <= 1e-9 * abs(case.a)
"""

from __future__ import annotations

import importlib.util
import json
import sys
from dataclasses import dataclass
from functools import cache
from types import ModuleType

import numpy as np
from numpy.typing import NDArray

from references.compare import DATA

__all__ = [
    "GROUPS",
    "PATH",
    "NonplanarCase",
    "as_arrays",
    "by_label",
    "cases",
    "label",
    "load",
    "precompute_module",
]

#: The data file.
PATH = DATA / "nonplanar_reference.json"
#: The case groups, in file order.
GROUPS = ("planar", "t_tail", "tail_below", "dihedral", "biplane", "near_coplanar", "far")
_SCRIPT = DATA.parent / "_precompute" / "nonplanar_mpmath.py"

Vector = tuple[float, float, float]


@dataclass(frozen=True)
class NonplanarCase:
    """One stored case: inputs, the reference ``a`` and its error estimate.

    Attributes
    ----------
    group, label : str
        Case group (one of :data:`GROUPS`) and a unique descriptive name.
    r, n_r : tuple of 3 float
        Receiving point and its unit normal.
    q, e_s : tuple of 3 float
        Centre and unit direction of the loaded segment (its length is ``lam``).
    lam, eps : float
        Strip width and box chord.
    omega_over_u : float
        ``omega / U`` (inverse length).
    mach : float
        Mach number.
    a : complex
        ``A = (v . n_r) / U`` per unit ``dCp``.
    relerr_est : float
        ``|A_check - A| / |A|`` between two independent quadrature rules (an upper bound
        of the stored value's error).
    """

    group: str
    label: str
    r: Vector
    n_r: Vector
    q: Vector
    e_s: Vector
    lam: float
    eps: float
    omega_over_u: float
    mach: float
    a: complex
    relerr_est: float

    @property
    def kappa(self) -> float:
        """``omega lam / U``."""
        return self.omega_over_u * self.lam

    @property
    def n_s(self) -> Vector:
        """The load's direction ``x_hat x e_s``."""
        return (0.0, -self.e_s[2], self.e_s[1])

    def inputs(self) -> dict[str, object]:
        """The inputs by name (``r, n_r, q, e_s, lam, eps, omega_over_u, mach``)."""
        return {
            "r": self.r,
            "n_r": self.n_r,
            "q": self.q,
            "e_s": self.e_s,
            "lam": self.lam,
            "eps": self.eps,
            "omega_over_u": self.omega_over_u,
            "mach": self.mach,
        }


def label(case: NonplanarCase) -> str:
    """A case's label (for pytest ids)."""
    return case.label


@cache
def load() -> tuple[NonplanarCase, ...]:
    """All stored cases, in file order."""
    payload = json.loads(PATH.read_text())
    return tuple(
        NonplanarCase(
            group=c["group"],
            label=c["label"],
            r=tuple(c["r"]),
            n_r=tuple(c["n_r"]),
            q=tuple(c["q"]),
            e_s=tuple(c["e_s"]),
            lam=c["lam"],
            eps=c["eps"],
            omega_over_u=c["omega_over_u"],
            mach=c["mach"],
            a=complex(*c["A"]),
            relerr_est=c["relerr_est"],
        )
        for c in payload["cases"]
    )


def cases(*groups: str) -> list[NonplanarCase]:
    """The stored cases of the named groups (all cases when none is named).

    Raises
    ------
    ValueError
        For a name not in :data:`GROUPS`.
    """
    unknown = [g for g in groups if g not in GROUPS]
    if unknown:
        raise ValueError(f"groups {unknown} are not in the data file; choose from {GROUPS}")
    return [c for c in load() if not groups or c.group in groups]


def by_label(name: str) -> NonplanarCase:
    """The stored case of that label.

    Raises
    ------
    KeyError
        If no case has it.
    """
    for case in load():
        if case.label == name:
            return case
    raise KeyError(f"no case labelled {name!r} in {PATH.name}")


def as_arrays(selection: list[NonplanarCase]) -> dict[str, NDArray]:
    """The cases' inputs and references as arrays, one row per case.

    Returns
    -------
    dict
        ``r, n_r, q, e_s`` of shape (N, 3), ``lam, eps, omega_over_u, mach, relerr_est``
        of shape (N,), and ``a`` (complex, shape (N,)).
    """
    out: dict[str, NDArray] = {}
    for name in ("r", "n_r", "q", "e_s"):
        out[name] = np.array([getattr(c, name) for c in selection], dtype=float).reshape(-1, 3)
    for name in ("lam", "eps", "omega_over_u", "mach", "relerr_est"):
        out[name] = np.array([getattr(c, name) for c in selection], dtype=float)
    out["a"] = np.array([c.a for c in selection], dtype=complex)
    return out


@cache
def precompute_module() -> ModuleType:
    """The generating script as a module, for live evaluations (``normalwash``,
    ``horseshoe``, ``mirror``, ...): ``tests/_precompute`` is not a package."""
    spec = importlib.util.spec_from_file_location("nonplanar_mpmath", _SCRIPT)
    module = importlib.util.module_from_spec(spec)
    # registered before it runs: its dataclasses look their module up by name
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module

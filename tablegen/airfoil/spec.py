"""AirfoilTableSpec: the axes of a two-dimensional (Possio) kernel table."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tablegen import nodes
from tablegen.jsonspec import JsonSpec


@dataclass(frozen=True)
class AirfoilTableSpec(JsonSpec):
    """Axes and sampling of one 2-D kernel table.

    The tabulated quantity is :mod:`houbolt_tables.lookup.airfoil.transform`'s ``T2`` on
    uniform nodes of ``u = log|q|`` (``q = kappa X``, both signs) and of
    ``s = sqrt(atanh M)`` from M = 0 (:mod:`houbolt_tables.lookup.airfoil.layout`).

    Attributes
    ----------
    name, version : str
        The file is ``{name}-{version}.h5``.
    q_min, q_max : float
        Range of |q| on the log axis; below ``q_min`` lookups use the value at
        ``q_min`` (T2 is constant there to within the stored error).
    u_step : float
        Spacing of the log|q| nodes (rounded so that they meet both ends).
    mach_max : float
        Largest Mach number.
    mach_nodes : int
        Nodes in s over [0, s(mach_max)] (plus ``pad`` beyond the top).
    order : int
        Nodes per axis of the interpolation stencil (8: degree 7).
    check_points : int
        Random points at which the generator measures the interpolation error.
    """

    name: str = "houbolt-kbar2d"
    version: str = "1.0.0"
    q_min: float = 1e-9
    q_max: float = 32.0
    u_step: float = 0.1
    mach_max: float = 0.9
    mach_nodes: int = 150
    order: int = 8
    check_points: int = 4000

    def __post_init__(self) -> None:
        self._check_types()
        if self.order < 2 or self.order % 2:
            raise ValueError(f"order must be even and >= 2, got {self.order}")
        if not 0 < self.q_min < self.q_max:
            raise ValueError(f"need 0 < q_min < q_max, got {self.q_min}, {self.q_max}")
        if not 0 < self.mach_max < 1:
            raise ValueError(f"mach_max must be in (0, 1), got {self.mach_max}")
        if self.u_step <= 0 or self.mach_nodes < self.order or self.check_points < 1:
            raise ValueError("need u_step > 0, mach_nodes >= order and check_points >= 1")

    @classmethod
    def default(cls) -> AirfoilTableSpec:
        """The shipped 2-D table: kappa |X| <= 32, M <= 0.9.

        Builds in a few seconds on 2 cores into about 1 MiB; worst interpolation
        error 1.8e-9 relative at 4000 random points (stored in the file).
        """
        return cls()

    @classmethod
    def ci(cls) -> AirfoilTableSpec:
        """A small 2-D table for tests (about a second)."""
        return cls(name="houbolt-kbar2d-ci", q_max=8.0, u_step=0.2, mach_nodes=40, order=6)

    # Nodes and their physical values come from correctly rounded operations only
    # (:mod:`tablegen.nodes`): the same bits on every machine.

    @property
    def u(self) -> np.ndarray:
        """log|q| nodes: [log q_min, log q_max] plus ``pad`` beyond each end."""
        lo, hi = nodes.log([self.q_min, self.q_max])
        count = int(np.ceil((hi - lo) / self.u_step)) + 1
        return nodes.uniform(lo, hi, count, self.pad)

    @property
    def q_abs(self) -> np.ndarray:
        """|q| at the u nodes."""
        return nodes.exp(self.u)

    @property
    def s(self) -> np.ndarray:
        """Mach-coordinate nodes from s = 0 (M = 0; stencils there are one-sided)."""
        step = float(np.sqrt(nodes.atanh(self.mach_max))) / (self.mach_nodes - 1)
        return step * np.arange(self.mach_nodes + self.pad)

    @property
    def mach(self) -> np.ndarray:
        """M = tanh(s^2) at the s nodes."""
        s = self.s
        return nodes.tanh(s * s)

    @property
    def domain(self) -> dict[str, list[float]]:
        return {"q": [0.0, self.q_max], "mach": [0.0, self.mach_max]}

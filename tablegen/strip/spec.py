"""TableSpec: the axes of a table, how they are sampled, and how it is chunked."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tablegen import nodes
from tablegen.jsonspec import JsonSpec


@dataclass(frozen=True)
class TableSpec(JsonSpec):
    """Axes and sampling of one kernel table.

    The tabulated quantity is :mod:`houbolt_tables.lookup.strip.transform`'s ``T`` on
    uniform nodes of ``u = log|X|`` (both signs of X), the integer strip
    offsets ``0 .. n_max``, ``tau`` (kappa coordinate, see
    :func:`houbolt_tables.lookup.strip.layout.kappa_coordinate`) and ``sigma = atanh(M)``.

    Attributes
    ----------
    name, version : str
        The table's name and version; the file is ``{name}-{version}.h5``.
    x_min, x_max : float
        Range of |X| (strip widths).
    x_nodes : int
        Nodes in log|X| over [x_min, x_max] on each side of the load (plus
        ``pad`` beyond each end).
    n_max : int
        Largest strip offset.
    kappa_max : float
        Largest strip reduced frequency; the smallest is 0.
    kappa_nodes : int
        Nodes in tau.
    kappa0, kappa1 : float
        Parameters of the kappa coordinate.
    mach_max : float
        Largest Mach number; the smallest is 0.
    mach_nodes : int
        Nodes in sigma.
    order : int
        Nodes per axis of the interpolation stencil (6: quintic).
    wake_oversampling : int
        The wake constant is stored on this many times more tau nodes.
    check_points : int
        Random points at which the generator measures the interpolation
        error against the direct kernel and stores it in the file.
    kappa_block : int
        kappa nodes per chunk of work (a chunk is one n and a kappa block).
    bridge_nodes : int
        For n != 0 the kernel is smooth through X = 0, where log|X| cannot go:
        a second array (the bridge) holds those strips on uniform nodes
        ``(i + 1/2) x_min / bridge_nodes`` of X, ``bridge_nodes`` on each
        side of X = 0 within ``|X| <= x_min`` (plus ``pad`` beyond). 0: none.
    """

    name: str = "houbolt-kbar"
    version: str = "1.3.0"
    x_min: float = 0.05
    x_max: float = 64.0
    x_nodes: int = 62
    n_max: int = 64
    kappa_max: float = 2.0
    kappa_nodes: int = 54
    kappa0: float = 0.01
    kappa1: float = 0.5
    mach_max: float = 0.9
    mach_nodes: int = 21
    order: int = 6
    wake_oversampling: int = 8
    check_points: int = 4000
    kappa_block: int = 8
    bridge_nodes: int = 4

    def __post_init__(self) -> None:
        self._check_types()
        if self.order < 2 or self.order % 2:
            raise ValueError(f"order must be even and >= 2 (a centred stencil), got {self.order}")
        if self.check_points < 1 or self.wake_oversampling < 1:
            raise ValueError("check_points and wake_oversampling must be >= 1")
        if not 0 < self.x_min < self.x_max:
            raise ValueError(f"need 0 < x_min < x_max, got {self.x_min}, {self.x_max}")
        if not 0 <= self.mach_max < 1:
            raise ValueError(f"mach_max must be in [0, 1), got {self.mach_max}")
        if self.kappa_max <= 0 or self.kappa0 <= 0 or self.kappa1 <= 0:
            raise ValueError("kappa_max, kappa0 and kappa1 must be positive")
        for name in ("x_nodes", "kappa_nodes", "mach_nodes"):
            if getattr(self, name) < self.order:
                raise ValueError(f"{name} must be at least order = {self.order}")
        if self.n_max < 0 or self.kappa_block < 1:
            raise ValueError("n_max must be >= 0 and kappa_block >= 1")
        if self.bridge_nodes < 0 or (self.bridge_nodes and 2 * self.bridge_nodes < self.order):
            raise ValueError(
                f"bridge_nodes must be 0 (no bridge) or at least order/2 = {self.order // 2}, "
                f"got {self.bridge_nodes}"
            )

    @classmethod
    def default(cls) -> TableSpec:
        """The shipped table: 0.05 <= |X| <= 64, n = 0..64, kappa <= 2, M <= 0.9.

        Builds in about 2 minutes on 2 cores (4.7 minutes with other work
        running) into 62.3 MiB; worst interpolation error 2.67e-6 of
        ``|F| + 0.01`` at 4000 random points, 2.3e-6 in the bridge (stored in the
        file as ``interpolation_error``).
        """
        return cls()

    @classmethod
    def ci(cls) -> TableSpec:
        """A small table for tests: builds in 3-10 s on 2 cores (0.37 MiB)."""
        return cls(
            name="houbolt-kbar-ci",
            x_min=0.1,
            x_max=8.0,
            x_nodes=40,
            n_max=3,
            kappa_max=1.0,
            kappa_nodes=12,
            mach_max=0.6,
            mach_nodes=8,
            kappa_block=4,
            check_points=1000,
        )

    # Nodes --------------------------------------------------------------
    # Each axis has ``x_nodes`` (etc.) nodes over its domain plus ``pad``
    # nodes beyond each end, so that every point inside has a centred stencil.
    # Every node, and every physical value at a node, comes from the spec through
    # correctly rounded operations only (:mod:`tablegen.nodes`): the same bits on
    # every machine, so that rebuilds evaluate the kernel at the same points.

    @property
    def n(self) -> np.ndarray:
        return np.arange(self.n_max + 1)

    @property
    def u(self) -> np.ndarray:
        lo, hi = nodes.log([self.x_min, self.x_max])
        return nodes.uniform(lo, hi, self.x_nodes, self.pad)

    @property
    def x_abs(self) -> np.ndarray:
        """|X| at the u nodes."""
        return nodes.exp(self.u)

    @property
    def x_bridge(self) -> np.ndarray:
        """Bridge nodes in X (both signs, X = 0 between two nodes); empty without a bridge."""
        step = self.x_min / max(self.bridge_nodes, 1)
        count = self.bridge_nodes + self.pad if self.bridge_nodes else 0
        half = (np.arange(count) + 0.5) * step
        return np.concatenate([-half[::-1], half])

    @property
    def has_bridge(self) -> bool:
        return self.bridge_nodes > 0 and self.n_max > 0

    @property
    def _tau_top(self) -> float:
        return nodes.kappa_coordinate(self.kappa_max, self.kappa0, self.kappa1)

    @property
    def tau(self) -> np.ndarray:
        return nodes.uniform(0.0, self._tau_top, self.kappa_nodes, self.pad)

    @property
    def tau_wake(self) -> np.ndarray:
        count = (self.kappa_nodes - 1) * self.wake_oversampling + 1
        return nodes.uniform(0.0, self._tau_top, count, self.pad)

    @property
    def sigma(self) -> np.ndarray:
        return nodes.uniform(0.0, float(nodes.atanh(self.mach_max)), self.mach_nodes, self.pad)

    @property
    def kappa(self) -> np.ndarray:
        """kappa at the tau nodes (negative on the mirrored pad below 0)."""
        return nodes.kappa_from_coordinate(self.tau, self.kappa0, self.kappa1)

    @property
    def kappa_wake(self) -> np.ndarray:
        """kappa at the tau_wake nodes (negative on the pad below 0)."""
        return nodes.kappa_from_coordinate(self.tau_wake, self.kappa0, self.kappa1)

    @property
    def mach(self) -> np.ndarray:
        """M at the sigma nodes (negative on the pad below 0)."""
        return nodes.tanh(self.sigma)

    @property
    def domain(self) -> dict[str, list[float]]:
        """Bounds that lookups may use (the nodes extend beyond them)."""
        domain = {
            "x": [self.x_min, self.x_max],
            "n": [0, self.n_max],
            "kappa": [0.0, self.kappa_max],
            "mach": [0.0, self.mach_max],
        }
        if self.has_bridge:
            domain["x_bridge"] = [0.0, self.x_min]  # |X| there, for n != 0 only
        return domain

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the tabulated array (side, n, tau, sigma, u)."""
        return (2, self.n_max + 1, len(self.tau), len(self.sigma), len(self.u))

    @property
    def bridge_shape(self) -> tuple[int, ...]:
        """Shape of the bridge array (n = 1..n_max, tau, sigma, x_bridge)."""
        if not self.has_bridge:
            return (0, len(self.tau), len(self.sigma), 0)
        return (self.n_max, len(self.tau), len(self.sigma), len(self.x_bridge))

    def chunks(self) -> list[tuple[int, int]]:
        """Units of work: (n, first tau index) of ``kappa_block`` nodes with kappa >= 0.

        The pad below kappa = 0 is not computed: ``T(-kappa) = conj(T(kappa))``.
        """
        first = self.pad
        return [(int(n), k) for n in self.n for k in range(first, len(self.tau), self.kappa_block)]

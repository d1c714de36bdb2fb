"""What every kernel table has: its source, attributes and versions, its domain, the
interpolation scheme its file names, and one rule for points outside the domain.

Each kind (:mod:`houbolt_tables.lookup.strip.table`,
:mod:`houbolt_tables.lookup.airfoil.table`) sets its layout and adds its lookup.
The out-of-domain policy is the same for all: a lookup never extrapolates; a
value outside ``domain`` (beyond a slack of a few ulps that the pad nodes cover)
raises a ValueError that names the axis, its bounds and the range asked for.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, ClassVar

from numpy.typing import NDArray

from houbolt_tables.lookup.container import INTERPOLATION_SCHEME, TableFormatError
from houbolt_tables.lookup.interp import UniformAxis

__all__ = ["Table", "domain_slack"]


def domain_slack(lo: float, hi: float) -> float:
    """How far beyond a bound of the domain ``[lo, hi]`` a lookup may go: values
    computed through the axis maps (exp(u), tanh(sigma), ...) miss the bounds by a
    few ulps, which the pad nodes beyond the edges cover."""
    return 1e-12 * max(abs(lo), abs(hi), 1.0)


class Table:
    """Base of the kernel tables.

    Parameters
    ----------
    contents
        The table's arrays and attributes, as its layout reads them.
    source : Path, optional
        The file it came from, for messages.
    """

    #: Interpolation rules the kind's reader implements beyond the scheme and orders.
    rules: ClassVar[dict[str, str]] = {}
    #: What the messages call it.
    noun: ClassVar[str] = "table"

    def __init__(self, contents: Any, source: Path | None = None) -> None:
        self._c = contents
        self.source = source
        scheme = json.loads(contents.attrs["interpolation"])
        extra = {k: v for k, v in scheme.items() if k not in ("scheme", "order")}
        if scheme.get("scheme") != INTERPOLATION_SCHEME or extra != self.rules:
            raise TableFormatError(f"{source}: unknown interpolation scheme {scheme!r}")
        self._order = scheme["order"]
        domain = json.loads(contents.attrs["domain"])
        self._domain = {k: (float(lo), float(hi)) for k, (lo, hi) in domain.items()}

    def _axis(self, name: str, nodes: NDArray, order: str | None = None) -> UniformAxis:
        """The table's axis ``name`` from its stored nodes, with the stencil order the
        file gives that axis (or axis ``order``)."""
        return UniformAxis.of(nodes, self._order[order or name])

    @property
    def version(self) -> str:
        """Version of the table's data (not of the file format)."""
        return str(self._c.attrs["table_version"])

    @property
    def attrs(self) -> dict:
        """The file's attributes."""
        return dict(self._c.attrs)

    @property
    def domain(self) -> dict[str, tuple[float, float]]:
        """Bounds of each argument of the lookup (each kind says which)."""
        return dict(self._domain)

    @property
    def tabulated(self) -> dict[str, tuple[float, float]]:
        """The domain the file tabulates: :attr:`domain`, unless lookups reach beyond it."""
        return dict(self._domain)

    @property
    def stated_error(self) -> dict:
        """The interpolation error the generator measured and stored in the file."""
        return json.loads(self._c.attrs["interpolation_error"])

    def _refuse_outside(self, name: str, values: NDArray, bounds: tuple[float, float]) -> None:
        """Raise the domain error if ``values`` leave ``bounds`` (by more than the slack)."""
        lo, hi = bounds
        slack = domain_slack(lo, hi)
        if values.size and (values.min() < lo - slack or values.max() > hi + slack):
            raise ValueError(
                f"{name} outside the {self.noun}'s domain [{lo:g}, {hi:g}] "
                f"(got range [{values.min():g}, {values.max():g}]); "
                "the table never extrapolates: use a larger table or the direct kernel"
            )

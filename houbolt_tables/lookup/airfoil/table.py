"""The two-dimensional (Possio) kernel table: looking the kernel up."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from houbolt_tables import _validate
from houbolt_tables.kernels.airfoil import singular_part
from houbolt_tables.lookup import interp
from houbolt_tables.lookup.airfoil import layout, transform
from houbolt_tables.lookup.container import TableFormatError

__all__ = ["AirfoilKernelTable"]


class AirfoilKernelTable:
    """The tabulated 2-D kernel ``F2D(X; kappa, M)`` per unit span.

    Parameters
    ----------
    contents : layout.AirfoilTableContents
        The table's arrays and attributes (from :func:`load_airfoil_table`).
    source : Path, optional
        The file it came from, for messages.
    """

    def __init__(self, contents: layout.AirfoilTableContents, source: Path | None = None) -> None:
        self._c = contents
        self.source = source
        scheme = json.loads(contents.attrs["interpolation"])
        if scheme.get("scheme") != "lagrange-uniform" or scheme.get("below_q_min") != "constant":
            raise TableFormatError(f"{source}: unknown interpolation scheme {scheme!r}")
        self._order = scheme["order"]
        self._axes = {
            name: (float(v[0]), float(v[1] - v[0]), len(v))
            for name, v in (("s", contents.s), ("u", contents.u))
        }
        self._q_min = float(contents.attrs["q_min"])
        self._domain = json.loads(contents.attrs["domain"])

    def __repr__(self) -> str:
        d = self._domain
        return (
            f"AirfoilKernelTable(version {self.version} from {self.source}: "
            f"kappa |x| <= {d['q'][1]:g}, M in [{d['mach'][0]:g}, {d['mach'][1]:g}])"
        )

    @property
    def version(self) -> str:
        """Version of the table's data."""
        return str(self._c.attrs["table_version"])

    @property
    def attrs(self) -> dict:
        """The file's attributes."""
        return dict(self._c.attrs)

    @property
    def domain(self) -> dict[str, tuple[float, float]]:
        """Bounds of ``|q| = kappa |X|`` and of the Mach number."""
        return {k: (float(lo), float(hi)) for k, (lo, hi) in self._domain.items()}

    def kbar2d(self, x: ArrayLike, kappa: ArrayLike, mach: ArrayLike) -> NDArray[np.complex128]:
        """The 2-D kernel ``F2D`` per unit span by table lookup.

        Parameters
        ----------
        x : array_like
            Offset of the downwash point behind the load, nonzero (any length unit).
        kappa : array_like
            ``omega / U`` in the inverse unit, >= 0.
        mach : array_like
            0 <= M < 1, within :attr:`domain`.

        Returns
        -------
        ndarray of complex
            Broadcast shape of the arguments; exact (closed form) at M = 0 and
            kappa = 0.

        Raises
        ------
        ValueError
            For invalid arguments, or ``kappa |x|`` or M beyond :attr:`domain`
            (never extrapolated).
        """
        x = _validate.offsets(x)
        kappa, mach = _validate.frequencies(kappa), _validate.machs(mach)
        x, kappa, mach = np.broadcast_arrays(x, kappa, mach)
        shape = x.shape
        x, kappa, mach = (a.ravel() for a in (x, kappa, mach))
        q = kappa * x
        for name, values in (("kappa |x|", np.abs(q)), ("mach", mach)):
            lo, hi = self.domain["q" if name != "mach" else "mach"]
            if values.size and values.max() > hi * (1 + 1e-12):
                raise ValueError(
                    f"{name} outside the 2-D table's domain [{lo:g}, {hi:g}] (got up to "
                    f"{values.max():g}); the table never extrapolates"
                )
        out = singular_part(x, kappa, mach)
        table = (q != 0) & (mach > 0)
        if np.any(table):
            qt, mt = q[table], mach[table]
            # Below q_min, T2 is constant to within the stored below_q_min error.
            u = np.log(np.maximum(np.abs(qt), self._q_min))
            stencils = [
                interp.stencil(layout.mach_coordinate(mt), *self._axes["s"], self._order["s"]),
                interp.stencil(u, *self._axes["u"], self._order["u"]),
            ]
            t = interp.tensor(self._c.values, (qt > 0).astype(np.intp), stencils)
            out[table] = transform.decode(t, qt, mt) / x[table]
        return out.reshape(shape)

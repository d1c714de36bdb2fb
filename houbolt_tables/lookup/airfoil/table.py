"""The two-dimensional (Possio) kernel table: looking the kernel up."""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from houbolt_tables import _validate
from houbolt_tables.kernels.airfoil import singular_part
from houbolt_tables.lookup import interp
from houbolt_tables.lookup.airfoil import layout, transform
from houbolt_tables.lookup.base import Table

__all__ = ["AirfoilKernelTable"]


class AirfoilKernelTable(Table):
    """The tabulated 2-D kernel ``F2D(X; omega/U, M)`` per unit span.

    Parameters
    ----------
    contents : layout.AirfoilTableContents
        The table's arrays and attributes (from :func:`load_airfoil_table`).
    source : Path, optional
        The file it came from, for messages.
    """

    #: Below ``q_min`` the node value at ``q_min`` is used (the layout's ``q_min``).
    rules: ClassVar[dict[str, str]] = {"below_q_min": "constant"}
    noun: ClassVar[str] = "2-D table"

    def __init__(self, contents: layout.AirfoilTableContents, source: Path | None = None) -> None:
        super().__init__(contents, source)
        self._axes = {"s": self._axis("s", contents.s), "u": self._axis("u", contents.u)}
        self._q_min = float(contents.attrs["q_min"])

    def __repr__(self) -> str:
        d = self._domain
        return (
            f"AirfoilKernelTable(version {self.version} from {self.source}: "
            f"omega/U |x| <= {d['q'][1]:g}, M in [{d['mach'][0]:g}, {d['mach'][1]:g}])"
        )

    @property
    def domain(self) -> dict[str, tuple[float, float]]:
        """Bounds of ``|q| = (omega/U) |X|`` and of the Mach number."""
        return dict(self._domain)

    def kbar2d(
        self, x: ArrayLike, omega_over_u: ArrayLike, mach: ArrayLike
    ) -> NDArray[np.complex128]:
        """The 2-D kernel ``F2D`` per unit span by table lookup.

        Parameters
        ----------
        x : array_like
            Offset of the downwash point behind the load, nonzero (any length unit).
        omega_over_u : array_like
            ``omega / U`` in the inverse unit, >= 0 (in 3-D, ``kappa`` is
            ``omega lambda / U``, dimensionless; here there is no strip width).
        mach : array_like
            0 <= M < 1, within :attr:`domain`.

        Returns
        -------
        ndarray of complex
            Broadcast shape of the arguments; exact (closed form) at M = 0 and
            omega_over_u = 0.

        Raises
        ------
        ValueError
            For invalid arguments, or ``q = omega_over_u |x|`` or M beyond
            :attr:`domain` (never extrapolated).
        """
        x = _validate.offsets(x)
        nu = _validate.frequencies(omega_over_u, name="omega_over_u")
        x, nu, mach = np.broadcast_arrays(x, nu, _validate.machs(mach))
        shape = x.shape
        x, nu, mach = (a.ravel() for a in (x, nu, mach))
        q = nu * x
        self._refuse_outside("omega_over_u |x|", np.abs(q), self._domain["q"])
        self._refuse_outside("mach", mach, self._domain["mach"])
        out = singular_part(x, nu, mach)
        table = (q != 0) & (mach > 0)
        if np.any(table):
            qt, mt = q[table], mach[table]
            # Below q_min, T2 is constant to within the stored below_q_min error.
            u = np.log(np.maximum(np.abs(qt), self._q_min))
            stencils = [
                self._axes["s"].stencil(layout.mach_coordinate(mt)),
                self._axes["u"].stencil(u),
            ]
            t = interp.tensor(self._c.values, (qt > 0).astype(np.intp), stencils)
            out[table] = transform.decode(t, qt, mt) / x[table]
        return out.reshape(shape)

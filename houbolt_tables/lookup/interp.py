"""Local Lagrange interpolation on uniform grids, one axis at a time or tensor-product.

On a uniform axis a point's stencil and weights follow from arithmetic alone
(no search). A stencil of ``order`` nodes is centred on the point and shifted
inwards at the ends of the axis, so no value outside the nodes is used.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray


@dataclass(frozen=True)
class UniformAxis:
    """A uniform axis of a table, nodes ``start + i step`` for ``i < size``, and the
    number of nodes ``order`` of its interpolation stencil.

    Attributes
    ----------
    start, step : float
        The first node and the spacing.
    size : int
        Number of nodes.
    order : int
        Nodes per stencil (6: quintic).
    """

    start: float
    step: float
    size: int
    order: int

    @classmethod
    def of(cls, nodes: ArrayLike, order: int) -> UniformAxis:
        """The axis of stored ``nodes`` (uniform by construction)."""
        nodes = np.asarray(nodes, dtype=float)
        return cls(float(nodes[0]), float(nodes[1] - nodes[0]), len(nodes), int(order))

    def stencil(self, coord: NDArray[np.float64]) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        """First node and Lagrange weights of each point's stencil (:func:`stencil`)."""
        return stencil(coord, self.start, self.step, self.size, self.order)

    @property
    def compiled(self) -> tuple[float, float, int]:
        """(start, step, size), as the compiled lookup takes an axis."""
        return (self.start, self.step, self.size)


def stencil(
    coord: NDArray[np.float64], start: float, step: float, size: int, order: int
) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
    """First stencil index and Lagrange weights of points on a uniform axis.

    Parameters
    ----------
    coord : ndarray
        Coordinates of the points, within ``[start, start + (size - 1) step]``.
    start, step, size : float, float, int
        The axis: nodes ``start + i step`` for ``i < size``.
    order : int
        Number of nodes in the stencil (4: cubic).

    Returns
    -------
    first : ndarray of int, shape (N,)
        Index of each stencil's first node.
    weights : ndarray, shape (N, order)
        Lagrange weights of the stencil nodes.
    """
    q = (np.ravel(coord) - start) / step
    first = np.clip(np.floor(q).astype(np.intp) - (order // 2 - 1), 0, size - order)
    t = q - first
    # w_j = prod_{m != j} (t - m) / (j - m), from running products on each side.
    factors = [t - m for m in range(order)]
    left = [np.ones_like(t)]
    right = [np.ones_like(t)]
    for m in range(order - 1):
        left.append(left[-1] * factors[m])
        right.append(right[-1] * factors[order - 1 - m])
    right.reverse()
    weights = [
        left[j] * right[j] / np.prod([j - m for m in range(order) if m != j]) for j in range(order)
    ]
    return first, np.stack(weights, axis=1)


def tensor(
    table: NDArray, index: NDArray[np.intp], stencils: list[tuple[NDArray, NDArray]]
) -> NDArray[np.complex128]:
    """Tensor-product interpolation over the trailing axes of ``table``.

    Parameters
    ----------
    table : ndarray, shape (..., n_1, ..., n_d)
        Values at the nodes; the leading axes are indexed exactly.
    index : ndarray of int, shape (N,)
        Flat index of each point into the leading axes.
    stencils : list of (first, weights)
        One per trailing axis, from :func:`stencil`.

    Returns
    -------
    ndarray of complex, shape (N,)
    """
    lead = table.shape[: table.ndim - len(stencils)]
    trail = table.shape[len(lead) :]
    flat = table.reshape(-1)
    strides = np.cumprod((1, *trail[::-1]))[::-1]  # element strides of lead, trail axes
    base = index * strides[0]
    offsets = np.zeros(1, dtype=np.intp)
    for (first, weights), stride in zip(stencils, strides[1:], strict=True):
        base = base + first * stride
        offsets = (offsets[:, None] + stride * np.arange(weights.shape[1])).ravel()
    if len(stencils) == 1:
        # One axis: a single gather and a weighted sum, no blocking needed.
        weights = stencils[0][1]
        return np.einsum("ij,ij->i", flat[base[:, None] + offsets], weights)
    orders = [w.shape[1] for _, w in stencils]
    out = np.empty(len(base), dtype=complex)
    # With a stencil over several axes, points in table order make the
    # gathers sweep memory instead of jumping.
    order = np.argsort(base) if len(offsets) > 8 else np.arange(len(base))
    for start in range(0, len(base), _BLOCK):
        part = order[start : start + _BLOCK]
        values = flat[base[part, None] + offsets].reshape(-1, *orders)
        # Contract the last axis (contiguous in the table) first.
        for _, weights in stencils[::-1]:
            values = np.einsum("...j,...j->...", values, _broadcastable(weights[part], values))
        out[part] = values
    return out


_BLOCK = 8192


def _broadcastable(weights: NDArray, values: NDArray) -> NDArray:
    """(B, p) weights shaped to multiply (B, ..., p) values."""
    return weights.reshape(weights.shape[0], *([1] * (values.ndim - 2)), weights.shape[1])

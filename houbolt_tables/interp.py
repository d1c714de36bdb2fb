"""Local Lagrange interpolation on uniform grids, one axis at a time or tensor-product.

On a uniform axis a point's stencil and weights follow from arithmetic alone
(no search). A stencil of ``order`` nodes is centred on the point and shifted
inwards at the ends of the axis, so no value outside the nodes is used.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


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
    nodes = np.arange(order)
    diff = t[:, None] - nodes
    weights = np.empty((len(q), order))
    for j in range(order):
        others = np.delete(nodes, j)
        weights[:, j] = np.prod(diff[:, others], axis=1) / np.prod(j - others)
    return first, weights


def tensor(
    table: NDArray, index: NDArray[np.intp], stencils: list[tuple[NDArray, NDArray]]
) -> NDArray:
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
    ndarray, shape (N,)
    """
    lead = table.shape[: table.ndim - len(stencils)]
    trail = table.shape[len(lead) :]
    flat = table.reshape(-1)
    strides = np.cumprod((1, *trail[::-1]))[::-1]  # element strides of lead, trail axes
    base = index * strides[0]
    for (first, _), stride in zip(stencils, strides[1:], strict=True):
        base = base + first * stride
    out = np.zeros(len(base), dtype=np.result_type(table.dtype, np.float64))
    # Sum over every stencil node of the product of its weights.
    orders = [w.shape[1] for _, w in stencils]
    for offsets in np.ndindex(*orders):
        weight = np.ones(len(base))
        shift = 0
        for (_, w), j, stride in zip(stencils, offsets, strides[1:], strict=True):
            weight = weight * w[:, j]
            shift += j * stride
        out += weight * flat[base + shift]
    return out

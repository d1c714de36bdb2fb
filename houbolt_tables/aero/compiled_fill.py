"""The matrix fills of Scheme I, compiled (numba): every (receiving box, loaded box) pair
of a grid at one (kappa, M), by blocks of one receiving and one loaded strip, from the
table's plane at that (kappa, M) (:func:`houbolt_tables.lookup.compiled.plane_value`),
from G = F exp(-i a X) decoded on nodes of X, from the exact kernel's increment on nodes
beyond the table, or from the steady closed form
(:mod:`houbolt_tables.kernels.compiled_steady`); and the lattice and mirror fills of
:class:`houbolt_tables.aero.normalwash.MatrixAssembly`.

Compiled on first use and cached on disk by numba, with numpy's error model, as
:mod:`houbolt_tables.lookup.compiled`, whose stencils and sums the fills share. The
public fills are Python functions that hand ranges of their tasks (rows, blocks) to
plain compiled functions on the package's threads (:mod:`houbolt_tables._parallel`: no
``parallel=True``, whose compile a fresh install would wait for). numba's
cache checks only this file's own time stamp, not those of the functions it inlines from
:mod:`houbolt_tables.lookup.compiled` and :mod:`houbolt_tables.kernels.compiled_steady`:
after editing those in a checkout, touch this file too (or clear ``__pycache__``).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from houbolt_tables._compiled_cache import configure
from houbolt_tables._parallel import run
from houbolt_tables.kernels.compiled_steady import strip_average as _strip_average
from houbolt_tables.lookup.compiled import MAX_ORDER, nodes_sum, plane_value, stencil6

# Before the first cache=True decorator: an installed package caches in the user's folder.
configure()


@numba.njit(cache=True, error_model="numpy", inline="always")
def _side_stencil(x, count, step):
    """The six-point stencil at X = ``x`` on nodes that run from X = 0 with ``step``,
    ``count`` on each side, stored upstream side first (X = (k - count + 1) step, k <
    2 count - 1), each side on its own nodes: (index of the first node, six weights)."""
    downstream = x > 0
    # By the inverse step, which a loop over X computes once.
    q = x * (1.0 / step) + (0.0 if downstream else count - 1.0)
    first, w0, w1, w2, w3, w4, w5 = stencil6(q, count)
    return first + (count - 1 if downstream else 0), w0, w1, w2, w3, w4, w5


@numba.njit(cache=True, error_model="numpy")
def _row_stencils(xi, xl, c0, c1, lam, count, step, xs, firsts, weights):
    """:func:`_side_stencil` at X = (``xi`` - xl[j]) / ``lam`` for the columns j = ``c0`` ..
    ``c1`` - 1 of one block row: X into ``xs``, the first nodes into ``firsts`` and the
    weights into ``weights`` (6, c1 - c0). A loop apart from the sums, without branches,
    so that the compiler runs it four columns at a time (AVX): this halves a swept
    matrix's fill."""
    for j in range(c1 - c0):
        x = (xi - xl[c0 + j]) / lam
        xs[j] = x
        (
            firsts[j], weights[0, j], weights[1, j], weights[2, j], weights[3, j],
            weights[4, j], weights[5, j],
        ) = _side_stencil(x, count, step)  # fmt: skip


# Matrices: every (receiving box, loaded box) pair at one (kappa, M) ---------------------
# The table is first interpolated to that (kappa, M): the "plane" (side, n, u), the bridge
# (n_bridge, x_bridge) and C_n (:meth:`houbolt_tables.lookup.strip.table.KernelTable.plane`).
# An entry is then one stencil along log|X| and its decoding
# (two complex exponentials, a logarithm, square roots), added to the matrix where it is
# made: no array of offsets, lookups or indices.
#
# For large matrices even that is too much, and off the load strip (n != 0) there is a
# cheaper exact route. Far from the load the acoustic phase is linear in X, a_+ X
# downstream and a_- X upstream (a_+ = -kappa M / (1 + M), a_- = kappa M / (1 - M)), and
# with it divided out, G = F exp(-i a X), the kernel varies slowly in X on each side (the
# wake's exp(-i kappa X) becomes exp(-i kappa X / (1 + M))). G is decoded once on uniform
# nodes of X, each side on its own nodes from X = 0 (where the two meet, G = F); an entry
# is then a stencil on those nodes times exp(i a X) = exp(i a xd_i / lambda)
# exp(-i a xl_j / lambda), a factor of its row times one of its column: no logarithm, no
# square root, no exponential per entry.

#: Node spacing of G, in strip widths, on the strips next to the load (n <= 3). G is
#: smoother the farther the strip (its scale there is about n): the spacing doubles for
#: n <= 9 and beyond is n G_STEP / 2, but at most 0.2 (1 + M) / kappa (the wake's phase
#: left after the dephasing, exp(-i kappa X / (1 + M)); not below 5 G_STEP) and
#: ``0.19 beta^2 / (kappa M)`` (the residual acoustic phase kappa M (|X| - R) / beta^2
#: turns near |X| ~ n; not below G_STEP) (:func:`g_step`). Six-point interpolation on
#: these nodes moves an entry by at most 6.3e-7 of (|F| + 0.01) from the table's own
#: lookup, and by 2e-6 of |F| on the strips beyond n = 9 (measured on n = 1 .. 63, kappa
#: <= 2, M <= 0.9, near X = 0 too; tests/test_matrix.py), a quarter of the table's error
#: against the exact kernel.
G_STEP = 0.01


@numba.njit(cache=True, error_model="numpy", inline="always")
def g_step(n, kappa, mach):
    """Node spacing of G on strip offset n at (kappa, M) (:data:`G_STEP`)."""
    step = G_STEP if n <= 3 else 2.0 * G_STEP if n <= 9 else 0.5 * G_STEP * n
    if kappa > 0:
        step = min(step, max(5.0 * G_STEP, 0.2 * (1.0 + mach) / kappa))
    if kappa * mach > 0:
        step = min(step, max(G_STEP, 0.19 * (1.0 - mach * mach) / (kappa * mach)))
    return step


@numba.njit(cache=True, error_model="numpy")
def g_counts(x_hi, n_max, kappa, mach):
    """Nodes of G on each side of X = 0 (0 included) for each n = 0 .. ``n_max``, to reach
    ``x_hi``."""
    counts = np.zeros(n_max + 1, np.int64)
    for n in range(1, n_max + 1):
        counts[n] = math.ceil(x_hi / g_step(n, kappa, mach)) + 1
    return counts


@numba.njit(cache=True, error_model="numpy", inline="always")
def _offset(i, j, xd, sd, xl, sl, lam, image):
    """(X, n) of receiving box i and loaded box j (or j's mirror image)."""
    x = (xd[i] - xl[j]) / lam
    n = abs(sd[i] + sl[j] + 1) if image else abs(sd[i] - sl[j])
    return x, n


# Serial: one pass over the pairs per assembly, not per (M, k), and a parallel loop's
# compilation cost seconds of a fresh install's first matrix. Scalars, not arrays reduced
# by .max() and .min(), whose implementations (with np.zeros, np.full and np.take) took
# 1.3 s of the README example's compile.
@numba.njit(cache=True, error_model="numpy")
def offset_extremes(rows, xd, sd, xl, sl, lam, image):
    """Over receiving boxes ``rows`` and all loaded boxes: the largest n, the smallest
    |X| with n = 0, the smallest |X| with n != 0 and the largest |X| (inf: no such pair).
    Arguments as :func:`fill`."""
    n_hi, on_lo, off_lo, x_hi = 0, math.inf, math.inf, 0.0
    for r in range(len(rows)):
        for j in range(len(xl)):
            x, n = _offset(rows[r], j, xd, sd, xl, sl, lam, image)
            ax = abs(x)
            if n > n_hi:
                n_hi = n
            if ax > x_hi:
                x_hi = ax
            if n == 0:
                if ax < on_lo:
                    on_lo = ax
            elif ax < off_lo:
                off_lo = ax
    return n_hi, on_lo, off_lo, x_hi


def lattice_fill(f, which, place, coeff, add, out):
    """``out[r m + a, s m + b] (+)= coeff[s m + b] f[which[r, s] U + place[a, b]]`` (added
    with ``add``, else set): the matrix of a grid whose S strips all have the same m boxes,
    from the lookups of each distinct strip pair ``which[r, s]``, U of them each (the
    distinct X; ``place[a, b]``: that of chordwise pair (a, b))."""
    # U here, not in the compiled loop: numba's array .max() costs its compile seconds.
    distinct = len(f) // (int(which.max()) + 1)
    run(_lattice_rows, out.shape[0], f, which, place, coeff, bool(add), distinct, out,
        work=out.size)  # fmt: skip


@numba.njit(cache=True, error_model="numpy", nogil=True)
def _lattice_rows(first, last, f, which, place, coeff, add, distinct, out):
    """Rows ``first .. last - 1`` of :func:`lattice_fill` (``distinct``: its U)."""
    strips = which.shape[0]
    m = out.shape[0] // strips
    for i in range(first, last):
        r, a = i // m, i % m
        for s in range(strips):
            base = which[r, s] * distinct
            for b in range(m):
                j = s * m + b
                value = coeff[j] * f[base + place[a, b]]
                out[i, j] = out[i, j] + value if add else value


def dephased(counts, kappa, mach, plane, bridge, wake_n, axes, orders, params):
    """G = F exp(-i a X) (module comment) for n = 1 .. len(counts) - 1 (row 0 unused) on
    the nodes X = (k - counts[n] + 1) g_step(n), k < 2 counts[n] - 1: ``counts[n]`` nodes
    on each side of X = 0, which both share (shape (len(counts), 2 max(counts) - 1))."""
    out = np.zeros((len(counts), 2 * counts.max() - 1), np.complex128)
    # A node costs a few entries' work (a lookup of the plane and its phase).
    run(_dephased_rows, len(counts) - 1, counts, float(kappa), float(mach), plane, bridge,
        wake_n, axes, orders, params, out, work=10 * int(counts.sum()))  # fmt: skip
    return out


@numba.njit(cache=True, error_model="numpy", nogil=True)
def _dephased_rows(first, last, counts, kappa, mach, plane, bridge, wake_n, axes, orders,
                   params, out):  # fmt: skip
    """Rows n = first + 1 .. last of :func:`dephased` into ``out``."""
    beta2 = 1.0 - mach * mach
    slopes = (kappa * mach / (1.0 - mach), -kappa * mach / (1.0 + mach))
    w = np.empty(MAX_ORDER)
    for n in range(first + 1, last + 1):
        step, count = g_step(n, kappa, mach), counts[n]
        for k in range(2 * count - 1):
            x = (k - count + 1) * step
            f = plane_value(x, n, kappa, mach, beta2, plane, bridge, wake_n, axes, orders,
                            params, w)  # fmt: skip
            a = slopes[1] if x > 0 else slopes[0]
            out[n, k] = f * complex(math.cos(a * x), -math.sin(a * x))


def fill(rows, row_runs, column_runs, xd, sd, xl, sl, lam, image_sign, coeff, steady, kappa,
         mach, plane, bridge, wake_n, axes, orders, params, g, counts, row_phase,
         column_phase, cover, out):  # fmt: skip
    """``out[i, j] = coeff[j] (F(X_ij, n_ij) + image_sign F(X_ij, n'_ij))`` at (kappa, M) for
    receiving boxes i in ``rows``: n = |s_i - s_j|, and n' = s_i + s_j + 1 the offset of
    box j's mirror image (a half grid's image term, which shares X and the block).

    Parameters
    ----------
    rows : 1-D int64
        Receiving boxes (rows of ``out``).
    row_runs, column_runs : 1-D int64
        Bounds of runs of ``rows`` and of columns on one strip each: the matrix is filled
        by blocks of one receiving and one loaded strip, whose entries share one n and
        so one row of ``plane`` or ``g``, which stays in cache while the block is filled.
    xd, sd : 1-D float64, int64
        Downwash x and strip of every box; ``xl``, ``sl`` load x and strip.
    lam : float
        Strip width (X = (x_downwash - x_load) / lam).
    image_sign : float
        0: no image term; +1 (symmetric motion) or -1 (antisymmetric) on a half grid.
    coeff : 1-D complex128
        Factor of each loaded box's column.
    steady : bool
        F is the steady closed form (kappa = 0; the table arguments are not read).
    kappa, mach : float
        The strip reduced frequency and Mach number.
    plane : complex128 (side, n, u)
        ``T`` interpolated to (kappa, M); ``bridge`` (n_bridge, x_bridge) likewise.
    wake_n : 1-D float64
        C_n(kappa) of each n.
    axes, orders, params
        As for :func:`houbolt_tables.lookup.compiled.lookup` (axes rows 0 and 4: u and
        x_bridge; orders 0 and 3): :attr:`KernelTable.compiled_layout`.
    g : complex128 (n, 2 max(counts) - 1)
        :func:`dephased` of ``counts`` (:func:`g_counts`), used for n != 0; shape (0, 0):
        not used.
    row_phase, column_phase : complex128 (2, N)
        ``exp(i a xd / lam)`` and ``exp(-i a xl / lam)`` with a = a_- (row 0) and a_+
        (row 1) (module comment); read only with ``g``.
    cover : float64 (2,)
        The largest n and |X| the table covers: a term beyond them is left 0, for the
        exact kernel to add (:func:`houbolt_tables.kernels.nonplanar.add_block`).
    out : complex128 (N, N)
        The matrix: its rows ``rows`` are set.

    Every pair within ``cover`` must lie within the table's domain (checked by the caller from
    :func:`offset_extremes`), and within the nodes of ``g`` if given.
    """
    beta2 = 1.0 - mach * mach
    blocks = len(column_runs) - 1
    column_factor, widest = _fill_setup(coeff, column_phase, column_runs)
    # Runs of blocks to the threads: _fill_blocks allocates its scratch once for its run.
    run(_fill_blocks, (len(row_runs) - 1) * blocks, blocks, widest, rows, row_runs,
        column_runs, xd, sd, xl, sl, lam, image_sign, coeff, bool(steady), kappa, mach,
        beta2, plane, bridge, wake_n, axes, orders, params, g, counts, row_phase,
        column_phase, column_factor, cover, out, work=len(rows) * out.shape[1],
        ranges=_CHUNKS)  # fmt: skip


#: Runs of blocks :func:`fill` hands out: enough to balance two to a few dozen threads,
#: few enough that each allocates its scratch once.
_CHUNKS = 64


@numba.njit(cache=True, error_model="numpy")
def _fill_setup(coeff, column_phase, column_runs):
    """:func:`fill`'s column factors (coefficient times column phase) and its widest run of
    columns, outside the parallel function (whose array expressions numba would turn into
    parallel loops of their own, each to compile)."""
    column_factor = np.empty_like(column_phase)
    for side in range(2):
        for j in range(len(coeff)):
            column_factor[side, j] = coeff[j] * column_phase[side, j]
    widest = 0
    for b in range(len(column_runs) - 1):
        widest = max(widest, column_runs[b + 1] - column_runs[b])
    return column_factor, widest


@numba.njit(cache=True, error_model="numpy", nogil=True)
def _fill_blocks(first, last, blocks, widest, rows, row_runs, column_runs, xd, sd, xl, sl,
                 lam, image_sign, coeff, steady, kappa, mach, beta2, plane, bridge, wake_n,
                 axes, orders, params, g, counts, row_phase, column_phase, column_factor,
                 cover, out):  # fmt: skip
    """:func:`fill`'s blocks ``first`` .. ``last`` - 1 (block t: receiving run t // blocks,
    loaded run t % blocks)."""
    w = np.empty(MAX_ORDER)
    xs, firsts = np.empty(widest), np.empty((2, widest), np.int64)
    weights = np.empty((2, 6, widest))
    for task in range(first, last):
        a, b = task // blocks, task % blocks
        n1 = abs(sd[rows[row_runs[a]]] - sl[column_runs[b]])
        n2 = sd[rows[row_runs[a]]] + sl[column_runs[b]] + 1
        if steady:
            _block_steady(row_runs[a], row_runs[a + 1], column_runs[b], column_runs[b + 1], n1,
                          n2, rows, xd, xl, lam, image_sign, beta2, coeff, out, xs,
                          weights[0])  # fmt: skip
            continue
        if g.shape[1] > 0 and n1 > 0 and _block_by_g(
            row_runs[a], row_runs[a + 1], column_runs[b], column_runs[b + 1], n1, n2, rows, xd,
            xl, lam, image_sign, column_factor, kappa, mach, g, counts, row_phase, cover, out,
            xs, firsts, weights,
        ):  # fmt: skip
            continue
        terms = 2 if image_sign != 0.0 else 1
        for r, j in np.ndindex(row_runs[a + 1] - row_runs[a], column_runs[b + 1] - column_runs[b]):
            i = rows[row_runs[a] + r]
            j = column_runs[b] + j
            x = (xd[i] - xl[j]) / lam
            # The direct term, then the image's: one call site, so one inlined copy.
            value = 0j
            for t in range(terms):
                n = abs(sd[i] - sl[j]) if t == 0 else sd[i] + sl[j] + 1
                f = _entry(x, n, i, j, steady, kappa, mach, beta2, plane, bridge, wake_n,
                           axes, orders, params, g, counts, row_phase, column_phase, cover,
                           w)  # fmt: skip
                value = f if t == 0 else value + image_sign * f
            out[i, j] = coeff[j] * value


@numba.njit(cache=True, error_model="numpy")
def _row_steady(xs, count, n, beta2, out):
    """The steady closed form at ``xs[:count]`` on offset n into ``out`` (a loop that runs
    four values at a time)."""
    for j in range(count):
        out[j] = _strip_average(xs[j], n, beta2)


@numba.njit(cache=True, error_model="numpy")
def _block_steady(r0, r1, c0, c1, n1, n2, rows, xd, xl, lam, image_sign, beta2, coeff, out, xs,
                  parts):  # fmt: skip
    """One block of :func:`fill` at kappa = 0: the steady closed form of both terms
    (``xs`` (c1 - c0) and ``parts`` (2, c1 - c0) or larger: scratch)."""
    for r in range(r0, r1):
        i = rows[r]
        for j in range(c1 - c0):
            xs[j] = (xd[i] - xl[c0 + j]) / lam
        _row_steady(xs, c1 - c0, n1, beta2, parts[0])
        if image_sign != 0.0:
            _row_steady(xs, c1 - c0, n2, beta2, parts[1])
        for j in range(c1 - c0):
            value = complex(parts[0, j])
            if image_sign != 0.0:
                value += image_sign * complex(parts[1, j])
            out[i, c0 + j] = coeff[c0 + j] * value


@numba.njit(cache=True, error_model="numpy")
def _block_by_g(r0, r1, c0, c1, n1, n2, rows, xd, xl, lam, image_sign, column_factor, kappa,
                mach, g, counts, row_phase, cover, out, xs, firsts, weights):  # fmt: skip
    """One block of :func:`fill` off the load strip (offsets ``n1`` and, for the image,
    ``n2``) from G, when both terms are covered; False (nothing done) otherwise.
    ``column_factor``: each column's coefficient times its phase; ``xs``, ``firsts`` (2,
    c1 - c0) and ``weights`` (2, 6, c1 - c0): scratch for :func:`_row_stencils`."""
    image = image_sign != 0.0
    if n1 > cover[0] or (image and n2 > cover[0]):
        return False
    step1 = g_step(n1, kappa, mach)
    step2 = g_step(n2, kappa, mach) if image else step1
    # Each term its own stencil where their steps differ; one for both where they agree.
    second = 1 if image and step2 != step1 else 0
    g1, g2 = g[n1], g[n2 if image else n1]
    for r in range(r1 - r0):
        i = rows[r0 + r]
        _row_stencils(xd[i], xl, c0, c1, lam, counts[n1], step1, xs, firsts[0], weights[0])
        if second:
            _row_stencils(xd[i], xl, c0, c1, lam, counts[n2], step2, xs, firsts[1],
                          weights[1])  # fmt: skip
        for j in range(c1 - c0):
            x = xs[j]
            if abs(x) > cover[1]:
                out[i, c0 + j] = 0.0
                continue
            w = weights[0, :, j]
            t = nodes_sum(g1, firsts[0, j], w[0], w[1], w[2], w[3], w[4], w[5])
            if image:
                w = weights[second, :, j]
                t += image_sign * nodes_sum(g2, firsts[second, j], w[0], w[1], w[2], w[3],
                                             w[4], w[5])  # fmt: skip
            side = 1 if x > 0 else 0
            out[i, c0 + j] = t * row_phase[side, i] * column_factor[side, c0 + j]
    return True


@numba.njit(cache=True, error_model="numpy", inline="always")
def _entry(x, n, i, j, steady, kappa, mach, beta2, plane, bridge, wake_n, axes, orders,
           params, g, counts, row_phase, column_phase, cover, w):  # fmt: skip
    """F(x, n) of :func:`fill`'s entry (i, j): the steady closed form, G's stencil or the
    plane's, and 0 beyond ``cover``."""
    if n > cover[0] or abs(x) > cover[1]:
        return 0j
    if steady:
        return complex(_strip_average(x, n, beta2))
    if g.shape[1] > 0 and n > 0:
        # Each side's own nodes: a stencil never reaches across X = 0.
        side = 1 if x > 0 else 0
        k, w0, w1, w2, w3, w4, w5 = _side_stencil(x, counts[n], g_step(n, kappa, mach))
        t = nodes_sum(g[n], k, w0, w1, w2, w3, w4, w5)
        return t * row_phase[side, i] * column_phase[side, j]
    return plane_value(x, n, kappa, mach, beta2, plane, bridge, wake_n, axes, orders, params, w)


def mirror_rows(rows, mirror, out):
    """``out[i, j] = out[mirror[i], mirror[j]]`` for i in ``rows`` (a grid that is its own
    mirror image: the port rows repeat the starboard rows)."""
    run(_mirror_range, len(rows), rows, mirror, out, work=len(rows) * out.shape[1])


@numba.njit(cache=True, error_model="numpy", nogil=True)
def _mirror_range(first, last, rows, mirror, out):
    """Rows ``rows[first:last]`` of :func:`mirror_rows`."""
    for r in range(first, last):
        i = rows[r]
        source = mirror[i]
        for j in range(out.shape[1]):
            out[i, j] = out[source, mirror[j]]


# Beyond the table: the exact kernel on nodes of X --------------------------------------
# Entries the table does not cover (strip offsets or |X| beyond it, or every entry at a
# kappa or M beyond it or below EXACT_BELOW) come from the exact kernel. Off the load strip
# they are smooth in X as the table's are, so the same device applies: the exact
# increment D = (F - F_steady) exp(-i a X) is computed once on uniform nodes of X for
# each n (each side from X = 0), and an entry is a six-point stencil there times its row
# and column phases, plus the steady closed form. Interpolating the increment, not F,
# keeps the error relative to F - F(kappa = 0): the damping stays exact at low kappa.

#: Node spacing of D, in strip widths: beta times D_STEP for n <= 3, 2 D_STEP for n <= 9,
#: then 0.4 D_STEP n (D varies on the scale of beta n), at most 0.19 beta^2 / (kappa M)
#: (the residual acoustic phase) and 0.2 (1 + M) / kappa (the wake's phase left after the
#: dephasing) (:func:`d_step`). Six-point interpolation on these nodes keeps a matrix
#: within 2e-6 of its largest entry and of its largest frequency-dependent part
#: (tests/test_reach.py).
D_STEP = 0.05


@numba.njit(cache=True, error_model="numpy", inline="always")
def d_step(n, kappa, mach):
    """Node spacing of D on strip offset n at (kappa, M) (:data:`D_STEP`)."""
    # The kernel's scale in X is beta n (R = sqrt(X^2 + beta^2 n^2)).
    step = (D_STEP if n <= 3 else 2.0 * D_STEP if n <= 9 else 0.4 * D_STEP * n) * math.sqrt(
        1.0 - mach * mach
    )
    if kappa * mach > 0:
        step = min(step, 0.19 * (1.0 - mach * mach) / (kappa * mach))
    if kappa > 0:
        step = min(step, 0.2 * (1.0 + mach) / kappa)
    return step


@numba.njit(cache=True, error_model="numpy")
def d_layout(x_hi, n_lo, n_hi, kappa, mach):
    """Nodes of D for n = ``n_lo`` .. ``n_hi`` (>= 1; none for the others) to reach
    ``x_hi``: per n its ``count`` of nodes a side (X = 0 included), its ``step`` and the
    ``start`` of its 2 count - 1 nodes X = (k - count + 1) step in one flat array of
    ``start[-1]``."""
    counts = np.zeros(n_hi + 1, np.int64)
    steps = np.ones(n_hi + 1)
    starts = np.zeros(n_hi + 2, np.int64)
    for n in range(1, n_hi + 1):
        if n >= n_lo:
            steps[n] = d_step(n, kappa, mach)
            counts[n] = math.ceil(x_hi / steps[n]) + 4  # centred stencils up to x_hi
        starts[n + 1] = starts[n] + max(2 * counts[n] - 1, 0)
    return counts, steps, starts


def fill_beyond(rows, row_runs, column_runs, xd, sd, xl, sl, lam, image_sign, coeff, mach,
                d, counts, steps, starts, row_phase, column_phase, cover, out):  # fmt: skip
    """Add to ``out[i, j]`` (i in ``rows``) ``coeff[j]`` times the terms of :func:`fill`'s
    entry beyond ``cover`` (n > cover[0] or |X| > cover[1]) off the load strip (n >= 1),
    from D (:func:`d_layout`'s flat nodes ``d``; no nodes for an n: none of its terms is
    beyond ``cover``); arguments as :func:`fill`. Terms on the load strip (n = 0) beyond
    ``cover`` are the caller's. A term is D's six-point stencil, times its row and column
    phases, plus the steady closed form; the stencils and the steady parts of a block row
    in loops of their own, as in :func:`fill`."""
    blocks = len(column_runs) - 1
    widest = int(np.max(column_runs[1:] - column_runs[:-1]))
    run(_beyond_blocks, (len(row_runs) - 1) * blocks, blocks, widest, rows, row_runs,
        column_runs, xd, sd, xl, sl, lam, image_sign, coeff, mach, d, counts, steps, starts,
        row_phase, column_phase, cover, out, work=len(rows) * out.shape[1])  # fmt: skip


@numba.njit(cache=True, error_model="numpy", nogil=True)
def _beyond_blocks(first, last, blocks, widest, rows, row_runs, column_runs, xd, sd, xl, sl,
                   lam, image_sign, coeff, mach, d, counts, steps, starts, row_phase,
                   column_phase, cover, out):  # fmt: skip
    """Blocks (row run, column run) ``first .. last - 1`` of :func:`fill_beyond`."""
    beta2 = 1.0 - mach * mach
    for task in range(first, last):
        a, b = task // blocks, task % blocks
        c0, c1 = column_runs[b], column_runs[b + 1]
        xs, firsts = np.empty(widest), np.empty((2, widest), np.int64)
        weights, steady = np.empty((2, 6, widest)), np.empty((2, widest))
        s_row, s_column = sd[rows[row_runs[a]]], sl[c0]
        offsets = (abs(s_row - s_column), s_row + s_column + 1)
        signs = (1.0, image_sign)
        # (No nodes for n: none of its terms is beyond the cover; n' only with an image.)
        active = (
            offsets[0] > 0 and counts[offsets[0]] > 0,
            image_sign != 0.0 and counts[offsets[1]] > 0,
        )
        if not (active[0] or active[1]):
            continue
        for r in range(row_runs[a], row_runs[a + 1]):
            i = rows[r]
            for term in range(2):
                n = offsets[term]
                if active[term]:
                    _row_stencils(xd[i], xl, c0, c1, lam, counts[n], steps[n], xs, firsts[term],
                                  weights[term])  # fmt: skip
                    _row_steady(xs, c1 - c0, n, beta2, steady[term])
            for j in range(c1 - c0):
                x = xs[j]
                side = 1 if x > 0 else 0
                value = 0j
                for term in range(2):
                    n = offsets[term]
                    if active[term] and (n > cover[0] or abs(x) > cover[1]):
                        w = weights[term, :, j]
                        t = nodes_sum(d, starts[n] + firsts[term, j], w[0], w[1], w[2], w[3],
                                       w[4], w[5])  # fmt: skip
                        value += signs[term] * (
                            t * row_phase[side, i] * column_phase[side, c0 + j] + steady[term, j]
                        )  # fmt: skip
                out[i, c0 + j] += coeff[c0 + j] * value


#: On the load strip (n = 0) the increment D is smooth in u = log |X| (the kernel's load
#: singularity is in the steady part): nodes of this step in u, each side, while the wake's
#: phase turns by at most 0.2 radians from one to the next (otherwise entry by entry).
D_LOG_STEP = 0.03


def fill_load_strip(rows, row_runs, column_runs, xd, sd, xl, sl, lam, coeff, mach, d0, u_lo,
                    row_phase, column_phase, cover, out):  # fmt: skip
    """Add to ``out[i, j]`` the load-strip terms (n = 0) beyond ``cover`` from D on nodes
    u = u_lo + k D_LOG_STEP of log |X| (``d0`` (2, count): upstream, downstream); the
    other arguments as :func:`fill_beyond`."""
    blocks = len(column_runs) - 1
    run(_load_strip_blocks, (len(row_runs) - 1) * blocks, blocks, rows, row_runs, column_runs,
        xd, sd, xl, sl, lam, coeff, mach, d0, u_lo, row_phase, column_phase, cover, out,
        work=len(rows) * out.shape[1])  # fmt: skip


@numba.njit(cache=True, error_model="numpy", nogil=True)
def _load_strip_blocks(first, last, blocks, rows, row_runs, column_runs, xd, sd, xl, sl, lam,
                       coeff, mach, d0, u_lo, row_phase, column_phase, cover, out):  # fmt: skip
    """Blocks (row run, column run) ``first .. last - 1`` of :func:`fill_load_strip`."""
    beta2 = 1.0 - mach * mach
    count = d0.shape[1]
    for task in range(first, last):
        a, b = task // blocks, task % blocks
        if sd[rows[row_runs[a]]] != sl[column_runs[b]]:
            continue
        for r, j in np.ndindex(row_runs[a + 1] - row_runs[a], column_runs[b + 1] - column_runs[b]):
            i = rows[row_runs[a] + r]
            j = column_runs[b] + j
            x = (xd[i] - xl[j]) / lam
            if cover[0] >= 0 and abs(x) <= cover[1]:
                continue
            side = 1 if x > 0 else 0
            lower, w0, w1, w2, w3, w4, w5 = stencil6((math.log(abs(x)) - u_lo) / D_LOG_STEP, count)
            t = nodes_sum(d0[side], lower, w0, w1, w2, w3, w4, w5)
            value = t * row_phase[side, i] * column_phase[side, j] + _strip_average(x, 0, beta2)
            out[i, j] += coeff[j] * value

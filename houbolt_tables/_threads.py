"""BLAS threads where the package's own compiled loops share the cores.

The package's compiled loops on their threads (the matrix fills,
:mod:`houbolt_tables._parallel`) and the BLAS's threads (the LU factorizations and solves)
take turns on the same cores, and each pool's threads spin a while after their work: a
small factorization on two BLAS threads then waits for cores the other pool still holds.
Measured on this project's 2-core machine while it was busy (scipy's ``lu_factor``,
complex, best of three): at N = 100 one thread 0.18 ms against two 0.86 ms, at 200 1.0
against 3.0 ms, at 800 58 against 97 ms, and only at 1,600 are two threads faster (402
against 440 ms). Below :data:`BLAS_THREADS_FROM` unknowns the package's factorizations
and solves therefore run on one BLAS thread; above it the BLAS keeps its own setting.

threadpoolctl's limits are the process's, not a thread's. Where several threads run the
package at once (a Dask worker's threads), a block that restored on leaving what it had
found could restore another thread's one-thread limit, for good (the test suite's
in-process cluster left the BLAS on one thread for the tests after it). So each thread keeps
the counts its own blocks asked for, and a block restores on leaving what its thread's
enclosing block asked, or the BLAS's own count outside any: the process ends up where it
began, whatever the order the threads leave in.
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Iterator
from functools import lru_cache
from typing import Any

__all__ = ["BLAS_THREADS_FROM", "blas_threads", "one_blas_thread"]

#: Unknowns from which a dense factorization is given the BLAS's own thread count.
BLAS_THREADS_FROM = 1024


@lru_cache(maxsize=1)
def _controller() -> Any:
    """One threadpoolctl controller (finding the loaded libraries costs a millisecond):
    made once scipy's LAPACK is loaded, so that its BLAS is among them."""
    import scipy.linalg  # noqa: F401  (loads scipy's BLAS before the controller looks)
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


@lru_cache(maxsize=1)
def _own_threads() -> int:
    """The BLAS's own thread count, as the process started with it (read before any
    limit of this module is applied: :func:`one_blas_thread` asks first)."""
    counts = [lib["num_threads"] for lib in _controller().select(user_api="blas").info()]
    return max(counts, default=1)


@contextlib.contextmanager
def blas_threads(unknowns: int) -> Iterator[None]:
    """One BLAS thread within the block for systems of fewer than
    :data:`BLAS_THREADS_FROM` ``unknowns``; the BLAS's own setting otherwise, also
    within :func:`one_blas_thread` (a Krylov iteration's passes over a large matrix are
    memory-bound and go faster on every core: 6,400 unknowns, 10 columns, 93 ms on two
    threads against 126-132 ms on one, the idle machine)."""
    own = _own_threads()  # before the first limit
    with _limited(1 if unknowns < BLAS_THREADS_FROM else own):
        yield


@contextlib.contextmanager
def one_blas_thread() -> Iterator[None]:
    """One BLAS thread within the block, whatever the size: for runs of many small or
    memory-bound calls (a Krylov iteration's thin QR, Gram-Schmidt products and passes over
    a matrix), each of which a second thread would make wait for its core."""
    with _limited(1):
        yield


#: Per thread: the counts its open blocks asked for, innermost last.
_ASKED = threading.local()


@contextlib.contextmanager
def _limited(count: int) -> Iterator[None]:
    """The BLAS on ``count`` threads within the block; on leaving, what this thread's
    enclosing block asked, or the BLAS's own count (module docstring)."""
    own = _own_threads()  # before the first limit
    asked = _ASKED.__dict__.setdefault("counts", [])
    asked.append(count)
    _controller().limit(limits=count, user_api="blas")  # applied as made; kept, not restored
    try:
        yield
    finally:
        asked.pop()
        _controller().limit(limits=asked[-1] if asked else own, user_api="blas")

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
enclosing block asked, or, outside any, the count the BLAS had before the process's first
open block (a caller's own threadpoolctl limit around the call included): the process ends
up where it began, whatever the order the threads leave in. While several threads' blocks
are open, the last to set a count has it, which costs speed, never a result.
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


@contextlib.contextmanager
def blas_threads(unknowns: int) -> Iterator[None]:
    """One BLAS thread within the block for systems of fewer than
    :data:`BLAS_THREADS_FROM` ``unknowns``; the BLAS's own setting otherwise, also
    within :func:`one_blas_thread` (a Krylov iteration's passes over a large matrix are
    memory-bound and go faster on every core: 6,400 unknowns, 10 columns, 93 ms on two
    threads against 126-132 ms on one, the idle machine)."""
    with _limited(1 if unknowns < BLAS_THREADS_FROM else None):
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
#: The blocks open in the process, and the BLAS's count before the first of them opened.
_OPEN = {"blocks": 0, "before": 1}
_LOCK = threading.Lock()


@contextlib.contextmanager
def _limited(count: int | None) -> Iterator[None]:
    """The BLAS on ``count`` threads within the block (None: the count it had before the
    process's first open block); on leaving, what this thread's enclosing block asked, or
    that count before the first (module docstring)."""
    asked = _ASKED.__dict__.setdefault("counts", [])
    with _LOCK:
        if _OPEN["blocks"] == 0:
            _OPEN["before"] = max(
                (lib["num_threads"] for lib in _controller().select(user_api="blas").info()),
                default=1,
            )
        _OPEN["blocks"] += 1
        asked.append(count)
        _apply(count)
    try:
        yield
    finally:
        with _LOCK:
            asked.pop()
            _OPEN["blocks"] -= 1
            _apply(asked[-1] if asked else None)


def _apply(count: int | None) -> None:
    """Set the BLAS's threads (under :data:`_LOCK`); threadpoolctl applies a limit as it
    makes it, and this one is never restored: :func:`_limited` sets the next."""
    _controller().limit(limits=_OPEN["before"] if count is None else count, user_api="blas")

"""BLAS threads where the package's loops share the cores (houbolt_tables._threads)."""

from threadpoolctl import threadpool_info

from houbolt_tables._threads import BLAS_THREADS_FROM, blas_threads


def _blas_threads() -> set[int]:
    return {pool["num_threads"] for pool in threadpool_info() if pool["user_api"] == "blas"}


def test_small_systems_take_one_blas_thread():
    import scipy.linalg  # noqa: F401  (its BLAS loaded, as in the package's solves)

    own = _blas_threads()
    with blas_threads(BLAS_THREADS_FROM - 1):
        assert _blas_threads() == {1}
    assert _blas_threads() == own
    with blas_threads(BLAS_THREADS_FROM):
        assert _blas_threads() == own


def test_large_passes_take_the_blas_threads_back_within_one_thread():
    import scipy.linalg  # noqa: F401

    from houbolt_tables._threads import one_blas_thread
    from houbolt_tables.aero import sweep

    before = _blas_threads()
    with one_blas_thread():
        assert _blas_threads() == {1}
        with blas_threads(BLAS_THREADS_FROM):  # a factorization or a large pass
            assert _blas_threads() == before
        assert _blas_threads() == {1}
    # A Krylov sweep runs on one thread (its factorizations and large passes apart), a
    # direct one as blas_threads says.
    with sweep.threads(sweep.KRYLOV_FROM, "auto"):
        assert _blas_threads() == {1}
    with sweep.threads(BLAS_THREADS_FROM, "direct"):
        assert _blas_threads() == before
    assert _blas_threads() == before


def test_threads_leaving_in_any_order_leave_the_blas_as_it_was():
    # threadpoolctl's limits are the process's: two threads' blocks, the first to enter
    # leaving first, restored the second's one-thread limit for good (issue 25's Dask
    # workers on threads; the suite's in-process cluster did it to the tests after it).
    import threading

    import scipy.linalg  # noqa: F401

    from houbolt_tables._threads import one_blas_thread

    own = _blas_threads()
    entered, second_in, first_out = (threading.Event() for _ in range(3))

    def first():
        with one_blas_thread():
            entered.set()
            second_in.wait(5)
        first_out.set()

    def second():
        entered.wait(5)
        with one_blas_thread():
            second_in.set()
            first_out.wait(5)

    threads = [threading.Thread(target=first), threading.Thread(target=second)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(10)
    assert _blas_threads() == own


def test_a_callers_own_limit_is_kept_around_the_packages_blocks():
    import scipy.linalg  # noqa: F401
    from threadpoolctl import threadpool_limits

    before = _blas_threads()
    with threadpool_limits(limits=1, user_api="blas"):
        with blas_threads(BLAS_THREADS_FROM):  # "the BLAS's own setting": the caller's 1
            assert _blas_threads() == {1}
        assert _blas_threads() == {1}
    assert _blas_threads() == before

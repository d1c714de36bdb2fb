"""BLAS threads where the package's loops share the cores (houbolt_tables._threads)."""

from threadpoolctl import threadpool_info

from houbolt_tables._threads import BLAS_THREADS_FROM, blas_threads


def _blas_threads() -> set[int]:
    return {pool["num_threads"] for pool in threadpool_info() if pool["user_api"] == "blas"}


def test_small_systems_take_one_blas_thread():
    import scipy.linalg  # noqa: F401  (its BLAS loaded, as in the package's solves)

    before = _blas_threads()
    with blas_threads(BLAS_THREADS_FROM - 1):
        assert _blas_threads() == {1}
    assert _blas_threads() == before
    with blas_threads(BLAS_THREADS_FROM):
        assert _blas_threads() == before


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

"""Richardson extrapolation removes the leading error term exactly."""

import numpy as np
import pytest

from houbolt_tables.aero.richardson import richardson


@pytest.mark.parametrize("order", [1, 2, 3])
def test_removes_the_leading_term(order):
    exact, c, d = 2.0 + 1.0j, 0.7 - 0.2j, 0.05

    def f(n):  # leading error of the given order plus a higher one
        return exact + c / n**order + d / n ** (order + 1)

    n = 16
    extrapolated = richardson(f(n), f(2 * n), order=order)
    assert abs(extrapolated - exact) < abs(f(2 * n) - exact) / 10
    # What is left is the next term: d n^-(p+1) (2^p/2^(p+1) - 1)/(2^p - 1).
    rest = d / n ** (order + 1) * (0.5 - 1) / (2**order - 1)
    assert extrapolated - exact == pytest.approx(rest, rel=1e-9)


def test_arrays_and_bad_order():
    np.testing.assert_allclose(richardson([1.0, 2.0], [0.5, 1.5]), [0.0, 1.0])
    with pytest.raises(ValueError, match="order"):
        richardson(1.0, 1.0, order=0)

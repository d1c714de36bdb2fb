"""Section VII's grid guidance: the report's two tables, its misprints, and the warning."""

from __future__ import annotations

import math
import warnings

import pytest

from houbolt_tables import Planform, load_table, normalwash_matrix
from houbolt_tables.aero.guidance import recommend_grid

K = (0.05, 0.1, 0.2, 0.3, 0.4, 0.5)
# The report's tables as printed (Section VII), by Mach number: eps/c and lambda/c.
BOX = {
    0.5: (5.83, 2.62, 1.31, 0.882, 0.654, 0.523),  # column "M = 0 - .5"
    0.6: (3.48, 1.74, 0.882, 0.582, 0.436, 0.348),
    0.8: (1.31, 0.654, 0.327, 0.196, 0.164, 0.131),
}
STRIP = {
    0.1: (52.1, 26.1, 13.0, 8.8, 6.52, 5.22),
    0.2: (25.6, 12.8, 6.4, 4.32, 3.2, 2.56),
    0.4: (12.0, 6.0, 3.0, 2.02, 1.50, 1.20),
    0.6: (7.0, 3.5, 1.74, 1.18, 0.87, 0.70),
    0.8: (3.93, 1.96, 0.98, 0.66, 0.49, 0.39),
}
# Entries the report misprints: more than 2 units of their last printed digit off
# the report's own formula (eps/c: 11 %, 1.1 %, 1.1 % and 10 % off).
BOX_MISPRINTS = {(0.5, 0.05): 5.236, (0.5, 0.3): 0.8727, (0.6, 0.2): 0.8727, (0.8, 0.3): 0.2182}
# lambda/c, k = 0.3: the whole row is about 1 % high (4.32 is 4.5 units off).
STRIP_ROW_HIGH = 0.3


def last_digit(value: float) -> float:
    text = f"{value}"
    return 10.0 ** -len(text.split(".")[1]) if "." in text else 1.0


@pytest.mark.parametrize("mach", list(BOX))
def test_box_length_table(mach):
    for k, printed in zip(K, BOX[mach], strict=True):
        value = recommend_grid(k, mach, chord=1.0)["max_box_length"]
        if (mach, k) in BOX_MISPRINTS:
            assert value == pytest.approx(BOX_MISPRINTS[mach, k], abs=1e-4)
            assert abs(value - printed) > 2 * last_digit(printed)
        else:  # printed to its digits (rounded or truncated)
            assert abs(value - printed) <= 1.2 * last_digit(printed)


@pytest.mark.parametrize("mach", list(STRIP))
def test_strip_width_table(mach):
    for k, printed in zip(K, STRIP[mach], strict=True):
        value = recommend_grid(k, mach, chord=1.0)["max_strip_width"]
        if k == STRIP_ROW_HIGH:
            assert 0.003 < printed / value - 1 < 0.015
        else:
            assert abs(value - printed) <= 1.2 * last_digit(printed)


def test_limits_and_minimum_intervals():
    low = recommend_grid(0.5, 0.3, chord=2.0)
    assert low["max_box_length"] == pytest.approx(math.pi * 2.0 / 6.0)  # the M <= 1/2 branch
    assert low["min_chordwise"] == low["min_spanwise"] == 4
    steady = recommend_grid(0.0, 0.8, chord=1.0)
    assert math.isinf(steady["max_box_length"]) and math.isinf(steady["max_strip_width"])
    assert math.isinf(recommend_grid(1.0, 0.0, chord=1.0)["max_strip_width"])
    for bad in ((-0.1, 0.5, 1.0), (0.1, 1.0, 1.0), (0.1, 0.5, 0.0), (math.nan, 0.5, 1.0)):
        with pytest.raises(ValueError):
            recommend_grid(*bad)


def test_matrix_warns_on_coarse_grids():
    table = load_table()
    coarse = Planform.rectangle(1.0, 1.0).grid(2, 2)  # boxes 0.5 long, strips 0.5 wide
    with pytest.warns(UserWarning) as record:
        normalwash_matrix(coarse, table, mach=0.8, k=0.6, ref_chord=1.0)
    messages = " ".join(str(w.message) for w in record)
    assert "max_box_length" in messages and "max_strip_width" in messages
    fine = Planform.rectangle(1.0, 1.0).grid(8, 8)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        normalwash_matrix(fine, table, mach=0.5, k=0.3, ref_chord=1.0)

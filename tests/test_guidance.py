"""Section VII's grid guidance: the report's two tables, its misprints, and the warning."""

from __future__ import annotations

import math
import warnings

import pytest
from references.section7 import BOX, BOX_MISPRINTS, STRIP, STRIP_ROW_HIGH, K

from houbolt_tables import Planform, load_table, normalwash_matrix
from houbolt_tables.aero.guidance import recommend_grid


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

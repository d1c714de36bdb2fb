"""Smoke test of docs/validate.py (the validation report's generator): its two cheapest
figures, on reduced sizes, into a temporary folder."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from houbolt_tables import load_table

pytest.importorskip("matplotlib")

SCRIPT = Path(__file__).resolve().parent.parent / "docs" / "validate.py"


@pytest.fixture(scope="module")
def validate():
    spec = importlib.util.spec_from_file_location("validate", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def table():
    return load_table()


def _is_png(path: Path) -> bool:
    return path.is_file() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_airfoil_figure_converges_at_first_order(validate, table, tmp_path):
    result = validate.airfoil_figure(
        table, tmp_path, boxes=(4, 8, 16, 32), possio_boxes=(16, 32), curve_points=4
    )
    assert _is_png(tmp_path / "fig3_airfoil.png")
    for k, conv in result["convergence"].items():
        error = np.array(conv["error"])
        ratio = error[:-1] / error[1:]  # halving the boxes halves the error
        assert np.all((ratio > 1.6) & (ratio < 2.6)), (k, ratio)
        assert conv["slope"] == pytest.approx(-1.0, abs=0.15)
        # Richardson beats the finer of its two grids
        assert np.all(np.array(conv["richardson"]) < error[1:])
    for mach, possio in result["possio"].items():
        # against the Galerkin reference: a few per cent at 32 boxes, less with Richardson
        assert max(possio["error_one_grid"]) < 0.1, mach
        assert max(possio["error_richardson"]) < max(possio["error_one_grid"]), mach


def test_kernel_figure_table_matches_direct_kernel(validate, table, tmp_path):
    result = validate.kernel_figure(table, tmp_path, cases=((0.5, 0.5),), line_points=60)
    assert _is_png(tmp_path / "fig1_kernel.png")
    assert 0 < result["worst"] < 1e-5

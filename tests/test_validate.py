"""Smoke test of the validation report's generator (``docs/validate.py``, the package
``docs/validation/``): the whole run on reduced sizes (``--quick``) into a temporary
folder, once for all the tests here."""

from __future__ import annotations

import importlib
import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("matplotlib")

DOCS = Path(__file__).resolve().parent.parent / "docs"
FIGURES = (
    "fig1_kernel.png",
    "fig2_table_error.png",
    "fig3_airfoil.png",
    "fig4_steady_cla.png",
    "fig5_oscillatory.png",
    "fig6_assembly_time.png",
    "fig7_t_tail.png",
    "fig8_sinking_tail.png",
    "fig9_scheme2.png",
)


def _validation_main():
    """``main`` of the package as ``docs/validate.py`` imports it, ``validation``, from its
    folder (docs/ is not on the tests' path)."""
    if "validation" not in sys.modules:
        folder = DOCS / "validation"
        spec = importlib.util.spec_from_file_location(
            "validation", folder / "__init__.py", submodule_search_locations=[str(folder)]
        )
        package = importlib.util.module_from_spec(spec)
        sys.modules["validation"] = package  # first: its submodules' relative imports find it
        spec.loader.exec_module(package)
    return importlib.import_module("validation.run").main


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("validation")
    return _validation_main()(["--out", str(out), "--quick"])


def _is_png(path: Path) -> bool:
    return path.is_file() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_every_figure_is_written(run):
    assert [path.name for name, path in run["paths"].items() if name != "report"] == list(FIGURES)
    assert all(_is_png(path) for name, path in run["paths"].items() if name != "report")


def test_airfoil_converges_at_first_order(run):
    assert _is_png(run["paths"]["airfoil"])
    result = run["airfoil"]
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


def test_kernel_table_matches_direct_kernel(run):
    assert _is_png(run["paths"]["kernel"])
    assert 0 < run["kernel"]["worst"] < 1e-5


def test_report_has_every_section_of_the_committed_one(run):
    committed = (DOCS / "validation.md").read_text().splitlines()
    written = run["paths"]["report"].read_text().splitlines()
    headings = [line for line in committed if line.startswith("#")]
    assert len(headings) >= 9
    missing = [heading for heading in headings if heading not in written]
    assert not missing, missing
    assert "{" not in "".join(written)  # every field filled in

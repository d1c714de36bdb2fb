"""Where the package's files are: in a source checkout, or in an installed wheel.

A checkout (a clone, or an editable install of one) has ``pyproject.toml`` beside the
package: its tables are in ``tables/``, its documentation in ``docs/``, and numba keeps
its compiled code beside the sources. An installed wheel carries copies of the shipped
tables and of the documentation inside the package (``_tables``, ``_docs``: hatch_build.py)
and keeps numba's cache in the user's cache folder (:mod:`houbolt_tables._compiled_cache`).
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["PACKAGE", "checkout", "folder"]

#: The package's own folder.
PACKAGE = Path(__file__).resolve().parent


def checkout() -> Path | None:
    """The source checkout's root, or None for an installed package."""
    root = PACKAGE.parent
    return root if (root / "pyproject.toml").is_file() else None


def folder(name: str) -> Path:
    """The data folder ``name`` (``tables``, ``docs``): the checkout's own, or the copy an
    installed wheel carries (``houbolt_tables/_<name>``)."""
    root = checkout()
    return root / name if root is not None else PACKAGE / f"_{name}"

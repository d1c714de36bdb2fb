"""Opening tables: the shipped ones by default, any table file by its path.

The shipped tables live inside an installed wheel (``houbolt_tables/_tables``) or in
the ``tables/`` folder of a source checkout (editable installs included). Every
file is checked before it is used (:mod:`houbolt_tables.lookup.integrity`). The
strip table and the two-dimensional table that airfoil grids need are paired
explicitly: ``load_table()`` opens both shipped tables, ``load_table(path,
airfoil=...)`` a table of one's own with the 2-D table one names (or none).
"""

from __future__ import annotations

from pathlib import Path

from houbolt_tables import _data
from houbolt_tables.lookup import container, integrity
from houbolt_tables.lookup.airfoil import layout as airfoil_layout
from houbolt_tables.lookup.airfoil.table import AirfoilKernelTable
from houbolt_tables.lookup.strip import layout as strip_layout
from houbolt_tables.lookup.strip.table import KernelTable

__all__ = [
    "DEFAULT_TABLE",
    "DEFAULT_TABLE_2D",
    "TableNotFoundError",
    "load_airfoil_table",
    "load_table",
    "open_table",
    "shipped_path",
]

DEFAULT_TABLE = "houbolt-kbar-1.3.0.h5"
DEFAULT_TABLE_2D = "houbolt-kbar2d-1.0.0.h5"


class TableNotFoundError(FileNotFoundError):
    """No table file where one was asked for or expected."""


def shipped_path(name: str) -> Path:
    """Path of the shipped table file ``name``: in the wheel's ``houbolt_tables/_tables``,
    or the ``tables/`` folder of a source checkout (:func:`houbolt_tables._data.folder`).

    Raises
    ------
    TableNotFoundError
        If it is not there.
    """
    path = _data.folder("tables") / name
    if not path.is_file():
        raise TableNotFoundError(
            f"the shipped table {name} is not in {path.parent}; build it with `make tables` "
            "or pass a path"
        )
    return path


def load_table(
    path: str | Path | None = None,
    *,
    airfoil: str | Path | AirfoilKernelTable | None = None,
    verify: bool = True,
) -> KernelTable:
    """Open a strip-averaged kernel table, with the 2-D table that goes with it.

    The tabulated values are read from the file as lookups need them (the strip
    offsets 0 .. the largest one asked for), so opening is quick and a table costs
    the memory of the strips it is used for.

    Parameters
    ----------
    path : str or Path, optional
        A table file; by default the shipped one.
    airfoil : str, Path or AirfoilKernelTable, optional
        The 2-D (Possio) table for :class:`houbolt_tables.Airfoil` grids at M > 0:
        a file, or a table already open. By default the shipped one when ``path``
        is None, and none for a table file of one's own (airfoil grids at M > 0
        are then refused, saying to pass one).
    verify : bool
        Compare each file with its entry in the manifest beside it (size and
        SHA-256), if it has one. Independently of ``verify``, every array is
        checked against the checksum the file stores for it: the small ones at
        every load, the large ones on the first load of each file version
        (:mod:`houbolt_tables.lookup.integrity` keeps the verdict), and HDF5 checks
        every chunk as it is read.

    Returns
    -------
    KernelTable

    Raises
    ------
    TableNotFoundError
        If a file does not exist.
    TableFormatError
        If a file is damaged, foreign, or of another format major version.
    """
    if path is None and airfoil is None:
        airfoil = shipped_path(DEFAULT_TABLE_2D)
    if airfoil is not None and not isinstance(airfoil, AirfoilKernelTable):
        airfoil = load_airfoil_table(airfoil, verify=verify)
    path = _existing(shipped_path(DEFAULT_TABLE) if path is None else Path(path))
    contents = strip_layout.read(path, data=False)
    integrity.check(path, strip_layout.check_data, verify=verify)
    return KernelTable(contents, source=path, airfoil=airfoil)


def load_airfoil_table(
    path: str | Path | None = None, *, verify: bool = True
) -> AirfoilKernelTable:
    """Open a 2-D (infinite-span, Possio) kernel table.

    Parameters
    ----------
    path : str or Path, optional
        A table file; by default the shipped one.
    verify : bool
        Compare the file with its entry in the manifest beside it (size and
        SHA-256), if it has one; every array is checked against its stored
        checksum in any case.

    Raises
    ------
    TableNotFoundError
        If the file does not exist.
    TableFormatError
        If it is damaged, foreign, or of another format major version.
    """
    path = _existing(shipped_path(DEFAULT_TABLE_2D) if path is None else Path(path))
    contents = airfoil_layout.read(path)  # every array, each checked against its checksum
    integrity.check(path, None, verify=verify)
    return AirfoilKernelTable(contents, source=path)


def open_table(path: str | Path, *, verify: bool = True) -> KernelTable | AirfoilKernelTable:
    """Open a table file of any kind, chosen by the ``format`` tag it carries.

    A file whose tag cannot be read (or names no known kind) is opened as a strip
    table, whose reader then says what is wrong with it.

    Raises
    ------
    TableNotFoundError
        If the file does not exist.
    TableFormatError
        If it is damaged, foreign, or of another format major version.
    """
    openers = {
        strip_layout.FORMAT_NAME: load_table,
        airfoil_layout.FORMAT_NAME: load_airfoil_table,
    }
    path = _existing(Path(path))
    return openers.get(container.format_tag(path), load_table)(path, verify=verify)


def _existing(path: Path) -> Path:
    if not path.is_file():
        raise TableNotFoundError(f"{path}: no such table file")
    return path

"""houbolt-tables: oscillatory subsonic lifting-surface aerodynamics from universal
tables of Houbolt's strip-averaged modified kernel (AFFDL-TR-69-2).

The runtime reads tables; it needs numpy and h5py only. The tables are made
by the separate ``tablegen`` package.
"""

__version__ = "0.1.0"  # the one place the version is set (pyproject reads it)

from houbolt_tables.geometry import BoxGrid, Planform
from houbolt_tables.guidance import recommend_grid
from houbolt_tables.loads import AeroMatrix, solve
from houbolt_tables.matrix import normalwash_matrix
from houbolt_tables.richardson import richardson
from houbolt_tables.schema import TableFormatError
from houbolt_tables.table import KernelTable, TableNotFoundError, load_table

__all__ = [
    "AeroMatrix",
    "BoxGrid",
    "KernelTable",
    "Planform",
    "TableFormatError",
    "TableNotFoundError",
    "__version__",
    "load_table",
    "normalwash_matrix",
    "recommend_grid",
    "richardson",
    "solve",
]

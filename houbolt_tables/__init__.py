"""houbolt-tables: oscillatory subsonic lifting-surface aerodynamics from universal
tables of Houbolt's strip-averaged modified kernel (AFFDL-TR-69-2).

The runtime reads tables; it needs numpy and h5py only. The tables are made
by the separate ``tablegen`` package.
"""

__version__ = "0.1.0"  # the one place the version is set (pyproject reads it)

from houbolt_tables.geometry import Airfoil, BoxGrid, Planform
from houbolt_tables.guidance import recommend_grid
from houbolt_tables.loads import (
    AeroMatrix,
    lift_coefficient,
    moment_coefficient,
    solve,
    span_loading,
)
from houbolt_tables.matrix import normalwash_matrix
from houbolt_tables.modes import Modes, generalized_forces, rigid_modes
from houbolt_tables.richardson import richardson
from houbolt_tables.schema import TableFormatError
from houbolt_tables.symmetry import Symmetry
from houbolt_tables.table import KernelTable, TableNotFoundError, load_table

__all__ = [
    "AeroMatrix",
    "Airfoil",
    "BoxGrid",
    "KernelTable",
    "Modes",
    "Planform",
    "Symmetry",
    "TableFormatError",
    "TableNotFoundError",
    "__version__",
    "generalized_forces",
    "lift_coefficient",
    "load_table",
    "moment_coefficient",
    "normalwash_matrix",
    "recommend_grid",
    "richardson",
    "rigid_modes",
    "solve",
    "span_loading",
]

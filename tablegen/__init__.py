"""tablegen: the generator of houbolt-tables' kernel tables.

It evaluates the strip-averaged kernel by quadrature (``tablegen.kernel``),
samples it over the axes of a :class:`TableSpec` in parallel and writes the
table through the runtime's file schema (``houbolt_tables.lookup.strip.layout``).
"""

from tablegen.strip.generate import generate
from tablegen.strip.spec import TableSpec

__all__ = ["TableSpec", "generate"]

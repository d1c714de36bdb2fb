"""Other tools' data models, at the package's edge (Nastran next).

- :mod:`houbolt_tables.interop.panelaero`: DLR's panelaero, its ``aerogrid`` of a box grid
  and its vortex- and doublet-lattice matrices in this package's convention.
"""

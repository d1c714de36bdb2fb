"""Other tools' data models, at the package's edge: DLR's panelaero (Nastran next)."""

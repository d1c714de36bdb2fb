"""The two-dimensional (Possio) kernel table: layout, tabulated quantity, lookup."""

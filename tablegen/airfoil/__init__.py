"""The two-dimensional (Possio) kernel table: direct kernel, spec, build."""

"""Kernel tables: the shared file container and integrity checks, interpolation, and one
subpackage per table kind (its file layout, tabulated quantity and table class):
``strip`` (the strip-averaged kernel, 3-D) and ``airfoil`` (the 2-D Possio kernel)."""

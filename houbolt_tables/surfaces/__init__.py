"""Lifting surfaces: planforms, their box grids (Scheme I), and symmetry."""

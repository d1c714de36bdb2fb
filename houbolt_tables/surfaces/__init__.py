"""Lifting surfaces: planforms, their box grids (Scheme I), the planes they lie in
(frames, for non-planar configurations), and symmetry."""

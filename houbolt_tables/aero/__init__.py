"""The aerodynamics on a grid: the normalwash matrix, loads, modes and generalized
forces, and Section VII's grid guidance."""

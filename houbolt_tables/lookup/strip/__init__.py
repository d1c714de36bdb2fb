"""The strip-averaged kernel table (3-D): layout, tabulated quantity, lookup."""

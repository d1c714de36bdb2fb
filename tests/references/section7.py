"""Section VII's grid tables as the report prints them, and the entries it misprints.

Reference data: ``tests/test_guidance.py`` checks ``recommend_grid`` against them, and
the validation report lists the misprints.
"""

from __future__ import annotations

#: The reduced frequencies k = omega c / (2U) of the tables' columns.
K = (0.05, 0.1, 0.2, 0.3, 0.4, 0.5)
#: eps/c as printed, by Mach number (0.5 is the column "M = 0 - .5").
BOX = {
    0.5: (5.83, 2.62, 1.31, 0.882, 0.654, 0.523),
    0.6: (3.48, 1.74, 0.882, 0.582, 0.436, 0.348),
    0.8: (1.31, 0.654, 0.327, 0.196, 0.164, 0.131),
}
#: lambda/c as printed, by Mach number.
STRIP = {
    0.1: (52.1, 26.1, 13.0, 8.8, 6.52, 5.22),
    0.2: (25.6, 12.8, 6.4, 4.32, 3.2, 2.56),
    0.4: (12.0, 6.0, 3.0, 2.02, 1.50, 1.20),
    0.6: (7.0, 3.5, 1.74, 1.18, 0.87, 0.70),
    0.8: (3.93, 1.96, 0.98, 0.66, 0.49, 0.39),
}
#: (M, k) -> eps/c by the report's own formula, for the entries of :data:`BOX` more than
#: 2 units of their last printed digit off it (11 %, 1.1 %, 1.1 % and 10 % off).
BOX_MISPRINTS = {(0.5, 0.05): 5.236, (0.5, 0.3): 0.8727, (0.6, 0.2): 0.8727, (0.8, 0.3): 0.2182}
#: The k of the lambda/c row that is high as a whole (about 1 %; 4.32 is 4.5 units off).
STRIP_ROW_HIGH = 0.3

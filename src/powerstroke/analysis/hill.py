"""Hill's equations, the reference curves the thesis fitted and validated against (Sec. 4.5.2).

All quantities relative: tension P/P0, speed of shortening u = v/V_m (positive = shortening),
energy rate per (P0 V_m).
"""

from __future__ import annotations

import numpy as np

HILL_A = 0.18  #: a/P0 = b/V_m (Hill 1938, as used by the thesis, Sec. 4.5.2)
HILL_1964_ALPHA = (0.16, 0.18)  #: alpha = 0.16 P0 + 0.18 P (Hill 1964)
HILL_1964_E0 = 0.0625  #: isometric energy rate / (P0 V_m) (thesis Sec. 4.5.2 from Hill 1964)


def hill_tension(u):
    """Hill (1938): (P + a)(v + b) = (P0 + a) b, solved for P/P0 at shortening speed u = v/V_m."""
    u = np.asarray(u, dtype=float)
    return HILL_A * (1 + HILL_A) / (u + HILL_A) - HILL_A


def hill_energy_rate(u):
    """Hill (1964): E = E0 + (alpha + P) v with alpha = 0.16 P0 + 0.18 P, per (P0 V_m)."""
    u = np.asarray(u, dtype=float)
    P = hill_tension(u)
    alpha = HILL_1964_ALPHA[0] + HILL_1964_ALPHA[1] * P
    return HILL_1964_E0 + (alpha + P) * u

"""Explicit transition rates F(v_a) and G(v_a): Eqs. 4.43-4.46 (Sec. 4.5.4).

The thesis fitted these to the F and G its actomyosin cycle implies (Fig. 4.7-4.8); they are
the rates at the reference conditions (saturating calcium, [ATP] = atp_ref, optimal length).
Printed micro-units are read as SI (A10 = -17.77 per um, ...). Velocity nm/ms, rates 1/ms.
"""

from __future__ import annotations

import numpy as np

from ..parameters import ParameterSet


def rates_below_critical(v, p: ParameterSet):
    """Eqs. 4.43-4.44 (v_a <= A66): F = ((A11 v + A10) v + A17)/(A13 v + A12), G = (A14 v + A17)/(A16 v + A15)."""
    F = ((p.A11 * v + p.A10) * v + p.A17) / (p.A13 * v + p.A12)
    G = (p.A14 * v + p.A17) / (p.A16 * v + p.A15)
    return F, G


def rates_above_critical(v, p: ParameterSet):
    """Eqs. 4.45-4.46 (v_a > A66): F = v (A71 + v (A72 + v (A73 + v A74))), G = A75 v."""
    F = v * (p.A71 + v * (p.A72 + v * (p.A73 + v * p.A74)))
    G = p.A75 * v
    return F, G


def reference_rates(v, p: ParameterSet):
    """F and G [1/ms] at steady velocity ``v`` [nm/ms], reference conditions (Eqs. 4.43-4.46)."""
    v = np.asarray(v, dtype=float)
    below = v <= p.A66
    F_lo, G_lo = rates_below_critical(np.where(below, v, 0.0), p)
    F_hi, G_hi = rates_above_critical(np.where(below, p.A66 + 1.0, v), p)
    return np.where(below, F_lo, F_hi), np.where(below, G_lo, G_hi)

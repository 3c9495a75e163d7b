"""Head rotation and the power balance: Eqs. 3.3, 4.18-4.25, 4.41-4.42.

Internal units: velocity nm/ms (positive for stretch, per half-sarcomere), angular velocity
rad/ms, torque pN nm, extension nm, force pN.
"""

from __future__ import annotations

import numpy as np

from ..parameters import ParameterSet
from .isometric import head_power, isometric_constants

__all__ = ["angular_velocity", "peak_torque", "mean_extension", "head_power", "tension"]


def angular_velocity(v, p: ParameterSet):
    """Mean angular velocity of attached heads in steady sliding [rad/ms].

    Eq. 4.25, theta_dot = A43 + A44 v_a, below the critical stretch rate A66; Eq. 4.42,
    theta_dot = A65 (v_a - A66), at and above it (A44 and A65 are negative).
    """
    iso = isometric_constants(p)
    v = np.asarray(v, dtype=float)
    return np.where(v < p.A66, iso.A43 + iso.A44 * v, p.A65 * (v - p.A66))


def peak_torque(v, p: ParameterSet):
    """Eq. 4.41: maximum torque A42 of an attached head [pN nm]; it grows with stretch rate."""
    iso = isometric_constants(p)
    v = np.asarray(v, dtype=float)
    stretch = np.maximum(v, 0.0)
    return np.where(v <= 0, iso.A42_0, iso.A42_0 * (p.A63 * stretch + 1) / (p.A64 * stretch + 1))


def mean_extension(theta_dot, A42, p: ParameterSet):
    """Eq. 4.23 solved for x_bar: A42 sqrt(A41^2 - theta_dot^2) / (A41 l mean(cos) k) [nm]."""
    iso = isometric_constants(p)
    root = np.sqrt(np.maximum(iso.A41**2 - np.asarray(theta_dot) ** 2, 0.0))
    return A42 * root / (iso.A41 * iso.l_cos * p.k)


def tension(N_s, x_bar, p: ParameterSet):
    """Eq. 3.3: cross-bridge tension k N_s x_bar per thick filament [pN]."""
    return p.k * N_s * x_bar

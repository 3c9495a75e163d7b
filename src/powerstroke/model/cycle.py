"""The actomyosin cycle in steady sliding: Eqs. 3.9-3.10, 4.21, 4.27-4.34.

Two regimes (Sec. 4.5.3): while theta_dot > 0 the strong state lasts one working stroke
(Eqs. 4.28-4.30); once stretch is fast enough that theta_dot <= 0 (v_a >= A66), heads are
forcibly detached and re-attach N_r times per ATP (Eq. 4.32). Times in ms, v in nm/ms.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..parameters import ParameterSet
from .isometric import head_power, isometric_constants


@dataclass(frozen=True)
class Cycle:
    T_am1: np.ndarray  #: attachment time, Eq. 4.27 [ms]
    T_am_s: np.ndarray  #: time in the force-generating state per ATP, Eqs. 4.28 / 4.32 [ms]
    T_am: np.ndarray  #: actomyosin cycle period, Eqs. 4.29 / 4.32 [ms]
    N_am: np.ndarray  #: bridges in the actomyosin cycle, Eq. 4.33 [-]
    refractory: np.ndarray  #: T_b + T_m1 + T_am2 [ms] (Sec. 4.5.2)
    reattachments: np.ndarray  #: N_r of Eq. 4.32 (1 while theta_dot > 0)

    @property
    def N_s(self) -> np.ndarray:
        """Eq. 4.34: N_s = N_am T_am_s / T_am, at the reference conditions."""
        return self.N_am * self.T_am_s / self.T_am

    @property
    def atp_rate(self) -> np.ndarray:
        """ATP split per ms by the whole half thick filament, N_am / T_am (Eq. 4.26)."""
        return self.N_am / self.T_am


def attachment_time(v, p: ParameterSet):
    """Eq. 4.27: T_am1 = A51 exp(-A52 |v_a|) + A53 [ms] (the minus sign is lost in the print)."""
    return p.A51 * np.exp(-p.A52 * np.abs(v)) + p.A53


def bridges_in_cycle(v, T_am1, p: ParameterSet):
    """Eq. 4.33: N_am = [l cos(theta_e) + |v_a| (T_am1 - A61 |v_a|)] A62."""
    iso = isometric_constants(p)
    speed = np.abs(v)
    return (p.l * np.cos(p.theta_e) + speed * (T_am1 - p.A61 * speed)) * iso.A62


def working_stroke_cycle(v, theta_dot, A42, T_am1, p: ParameterSet):
    """Eqs. 4.28-4.30 and 4.39 (theta_dot > 0): (T_am_s, T_am, T_am2).

    T_am_s = (theta_s0 + A45 v_a) / theta_dot; T_am2 = (e - R P T_am_s)/P_ha (Eq. 3.9).
    """
    iso = isometric_constants(p)
    stroke = p.theta_s0 + p.A45 * v  # Eq. 4.39: effective working stroke [rad]
    T_am_s = stroke / theta_dot
    power = head_power(theta_dot, A42, iso.A41)
    T_am2 = (p.e - power * T_am_s) / p.P_ha
    T_am = T_am1 + T_am_s + T_am2 + iso.c2  # Eq. 4.29 = Eq. 3.10 with Eq. 4.30
    return T_am_s, T_am, T_am2


def forcible_detachment_cycle(v, theta_dot, T_am1, p: ParameterSet):
    """Eq. 4.32 (theta_dot <= 0): (T_am_s, T_am, N_r).

    t_a = h_m / x_s_dot, with x_s_dot = l mean(cos) theta_dot + v_a (Eq. 4.21), is the time an
    attached head takes to reach the affinity f_am; t_d = delta_d / (l theta_d + v_a) the time
    to re-attach; N_r = (theta_e - theta_r) / (theta_dot t_a + theta_d t_d) the attachments
    per ATP (the dots lost in print restored); T_am2 = e / P_ha.
    """
    iso = isometric_constants(p)
    t_a = iso.h_m / (iso.l_cos * theta_dot + v)
    t_d = p.delta_d / (p.l * p.theta_d + v)
    N_r = (p.theta_e - p.theta_r) / (theta_dot * t_a + p.theta_d * t_d)
    T_am_s = t_a * N_r
    T_am = T_am1 + (t_a + t_d) * N_r + p.e / p.P_ha + iso.c3
    return T_am_s, T_am, N_r


def steady_cycle(v, theta_dot, A42, p: ParameterSet) -> Cycle:
    """The actomyosin cycle at steady velocity ``v`` in either regime (vectorised)."""
    iso = isometric_constants(p)
    v = np.asarray(v, dtype=float)
    T_am1 = attachment_time(v, p)
    attached = theta_dot > 0
    # Evaluate each regime only where it applies, so no spurious division warnings arise.
    td_pos = np.where(attached, theta_dot, 1.0)
    T_am_s_w, T_am_w, T_am2_w = working_stroke_cycle(v, td_pos, A42, T_am1, p)
    v_neg = np.where(attached, p.A66 + 1.0, v)
    td_neg = np.where(attached, 0.0, theta_dot)
    T_am_s_d, T_am_d, N_r = forcible_detachment_cycle(v_neg, td_neg, T_am1, p)
    return Cycle(
        T_am1=T_am1,
        T_am_s=np.where(attached, T_am_s_w, T_am_s_d),
        T_am=np.where(attached, T_am_w, T_am_d),
        N_am=bridges_in_cycle(v, T_am1, p),
        refractory=np.where(attached, iso.c3 + T_am2_w, iso.c3 + p.e / p.P_ha),
        reattachments=np.where(attached, 1.0, N_r),
    )

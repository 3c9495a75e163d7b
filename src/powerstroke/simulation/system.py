"""The ODE system of one segment in named state: N_s, x_bar, slack, v_a, length.

Length control: v_a is the commanded velocity while the fibre is taut. If the external tension
falls to the floor (1% T0, Sec. 5.2) during a commanded shortening, the fibre goes slack: the
tension is held at the floor, v_a = (floor - k N_s x_bar)/A46, and the slack (motor length
minus commanded length) grows until the command catches up.
Load control: v_a is a state; the apparatus mass and viscosity set its acceleration.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..errors import NumericalError
from ..model.transient import Constants, derivatives, tension
from .segments import Segment

N_S, X_BAR, SLACK, V_A, LENGTH = range(5)
MAX_EVALUATIONS = 2_000_000  #: per run; a run that needs more is stuck, not slow


class Mode(NamedTuple):
    segment: Segment
    slack: bool
    floor: float  #: [pN]
    pinned: bool = False  #: x_bar held at 0 (elastic elements do not go into compression)


MASSLESS = 1e-9  #: [T0 ms^2/nm] lighter than this the apparatus is treated as massless


def sliding_velocity(t: float, y, mode: Mode, c: Constants) -> float:
    seg = mode.segment
    if seg.load_controlled:
        if seg.mass > MASSLESS:
            return y[V_A]
        # Massless load: tension balances the load, (k N x + A46 v)/T0 + c v = L.
        load = seg.external_load(t)
        return (load - c.k * y[N_S] * y[X_BAR] / c.T0) / (c.A46 / c.T0 + seg.viscosity)
    if mode.slack:
        return (mode.floor - c.k * y[N_S] * y[X_BAR]) / c.A46
    return seg.commanded_velocity(t)


def rhs(t: float, y, mode: Mode, c: Constants, counter: list | None = None):
    v_a = sliding_velocity(t, y, mode, c)
    r = derivatives(max(y[X_BAR], 0.0), y[N_S], v_a, c)
    if counter is not None:
        counter[0] += r.clipped
        counter[1] += 1
        if counter[1] > MAX_EVALUATIONS:
            raise NumericalError(f"{mode.segment.label}: the solver is not advancing near t = {t:.6g} ms "
                                 f"({MAX_EVALUATIONS} evaluations); please report the protocol")
    dy = np.zeros(5)
    dy[N_S] = r.N_dot
    # Elastic elements do not go into compression: the thesis ignores negative extension (Sec. 5.1.2).
    dy[X_BAR] = 0.0 if mode.pinned else r.x_dot
    dy[LENGTH] = v_a
    seg = mode.segment
    if seg.load_controlled and seg.mass > MASSLESS:
        net = (seg.external_load(t) - tension(y[X_BAR], y[N_S], v_a, c) / c.T0) - seg.viscosity * v_a
        dy[V_A] = net / seg.mass
    elif mode.slack:
        dy[SLACK] = v_a - seg.commanded_velocity(t)
    return dy

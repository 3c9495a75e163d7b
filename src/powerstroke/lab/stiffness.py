"""stiffness: small fast length steps during isometric contraction and during steady shortening; the stiffness
(T(+a) - T(-a)) / 2a at the end of a step of +a and of -a [T0/nm] (a central difference: the even part of the
T1 curve's curvature cancels), the force just before the steps, and stiffness/force against velocity (the
thesis discusses stiffness during shortening at seed line 587).

Protocol, per velocity (um/s per half-sarcomere, + = stretch; 0: isometric): the model's isometric start for
``activate_ms``, ``ramp_ms`` at the velocity (a hold at 0), then a length step of +a or -a (``amplitude_nm``, 0.2 nm)
in ``step_ms`` (0.05 ms), 1 ms of recovery. Two ``simulate`` runs per velocity.
"""

from __future__ import annotations

import numpy as np

from ..models import get_model
from ..models.base import ModelCannot
from ..protocols.limits import length_step_problem
from ..protocols.schema import Hold, LengthStep, Protocol, Ramp
from .common import Outcome, new_figure, refuse, start_step

NAME = "stiffness"
FRACTIONS = (0.0, 0.1, 0.2, 0.35, 0.5, 0.75)  #: default shortening speeds, in the model's V_m
DEFAULTS = {"velocities": None, "amplitude_nm": 0.2, "step_ms": 0.05, "ramp_ms": 100.0, "activate_ms": 400.0}


def check_options(velocities, amplitude_nm, step_ms, ramp_ms, activate_ms) -> None:
    problem = length_step_problem(amplitude_nm, step_ms)
    if problem:
        refuse("--amplitude", f"{amplitude_nm:g} nm", f"with --step-ms {step_ms:g}: {problem}")
    if not 0 < amplitude_nm <= 2:
        refuse("--amplitude", f"{amplitude_nm:g} nm", "give a small step, 0 to 2 nm per half-sarcomere")
    for option, value in (("--ramp-ms", ramp_ms), ("--activate-ms", activate_ms)):
        if not value > 0:
            refuse(option, f"{value:g} ms", "must be positive")
    for v in velocities:
        if v > 0:
            refuse("--velocities", f"{v:g} um/s", "give 0 (isometric) or shortening velocities (negative)")
        if abs(v) > 1000:
            refuse("--velocities", f"{v:g} um/s", "faster than the 1000 um/s of every length command")


def run(model="thesis", params=None, **options) -> Outcome:
    from ..simulation.run import simulate

    m = get_model(model)
    p = m.parameters if params is None else params
    o = {**DEFAULTS, **options}
    if o["velocities"] is None:
        o["velocities"] = tuple(-f * m.velocity_scale(p) + 0.0 for f in FRACTIONS)  # + 0.0: no "-0" isometric
    o["velocities"] = tuple(sorted((float(v) for v in o["velocities"]), reverse=True))
    check_options(**o)
    if "length" not in m.controls:
        raise ModelCannot(f"stiffness: the {m.name} model cannot follow length control")
    rows = []
    for v in o["velocities"]:
        move = Hold(duration=o["ramp_ms"]) if v == 0 else Ramp(velocity=v, duration=o["ramp_ms"])
        t_step = o["activate_ms"] + o["ramp_ms"]
        ends = []
        for sign in (1.0, -1.0):
            r = simulate(Protocol(steps=(start_step(m, o["activate_ms"]), move,
                                         LengthStep(amplitude=sign * o["amplitude_nm"], duration=o["step_ms"], recovery=1.0)),
                                  name="stiffness"), p, model=m)
            T = r.tension / r.T0
            before = float(np.interp(t_step, r.t, T))
            ends.append(float(np.interp(t_step + o["step_ms"], r.t, T)))
        stiffness = (ends[0] - ends[1]) / (2 * o["amplitude_nm"])
        rows.append([v, v / m.velocity_scale(p), before, stiffness, stiffness / before if before > 0 else np.nan])
    rows = np.array(rows)
    columns = ["velocity [um/s]", "velocity [V_m]", "force [T0]", "stiffness [T0/nm]", "stiffness_per_force [1/nm]"]
    iso = rows[rows[:, 0] == 0]
    result = {"model": m.name, "protocol": o,
              "points": [dict(zip(columns, row)) for row in rows.tolist()],
              "isometric_stiffness [T0/nm]": float(iso[0, 3]) if iso.size else None}

    def figure(path):
        fig, ax = new_figure(1, 2, size=(5.2, 4.2))
        ax[0, 0].plot(-rows[:, 1], rows[:, 2], "o-", label="force [T0]")
        ax[0, 0].plot(-rows[:, 1], rows[:, 3] / rows[0, 3], "s-", label="stiffness / its first")
        ax[0, 0].set_xlabel("shortening velocity [V_m]")
        ax[0, 0].legend(fontsize=8)
        ax[0, 1].plot(-rows[:, 1], rows[:, 4], "o-")
        ax[0, 1].set_xlabel("shortening velocity [V_m]")
        ax[0, 1].set_ylabel("stiffness / force [1/nm]")
        fig.suptitle(f"stiffness during shortening, {m.name}")
        fig.savefig(path, dpi=110)

    return Outcome(NAME, m.name, columns, rows, result, figure, [])

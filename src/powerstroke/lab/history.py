"""history dependence: the force after a stretch (force enhancement) and after shortening (force depression),
each against the isometric force at the final length, over amplitude and speed (Abbott & Aubert 1952).

Protocol, per (amplitude, speed): activation from rest for ``activate_ms``; a ramp of the amplitude (nm per
half-sarcomere, + = stretch) at the speed; ``hold_ms`` isometric; the force is the mean over the hold's last
``read_ms``. The control: the same ramp after a 1 ms activation, then a new activation from rest at the final
length (Activate after the start resets the bridges where the fibre is, protocols/schema.py) for
``activate_ms + hold_ms``: the isometric force at the final length, read the same way. Enhancement (or, after
shortening, depression) = force / control - 1.
"""

from __future__ import annotations

import numpy as np

from ..errors import OutsideModelError
from ..models import get_model
from ..models.base import Model, ModelCannot
from ..protocols.limits import MAX_SPEED_NM_MS, MAX_TRACE_LENGTH_NM
from ..protocols.schema import Activate, Hold, Protocol, Ramp
from .common import Outcome, new_figure, refuse

NAME = "history"
DEFAULTS = {"amplitudes": (-20.0, -10.0, 10.0, 20.0), "speeds": (0.5, 2.0), "activate_ms": 400.0, "hold_ms": 500.0,
            "read_ms": 50.0}


def check_options(amplitudes, speeds, activate_ms, hold_ms, read_ms) -> None:
    for a in amplitudes:
        if a == 0 or abs(a) > MAX_TRACE_LENGTH_NM:
            refuse("--amplitudes", f"{a:g} nm", f"give non-zero changes up to {MAX_TRACE_LENGTH_NM:g} nm per half-sarcomere")
    for s in speeds:
        if not 0 < s <= MAX_SPEED_NM_MS:
            refuse("--speeds", f"{s:g} um/s", f"give speeds in (0, {MAX_SPEED_NM_MS:g}] um/s per half-sarcomere")
    for option, value in (("--activate-ms", activate_ms), ("--hold-ms", hold_ms)):
        if not value > 0:
            refuse(option, f"{value:g} ms", "must be positive")
    if not 0 < read_ms <= hold_ms:
        refuse("--read-ms", f"{read_ms:g} ms", f"give a reading window in (0, --hold-ms {hold_ms:g} ms]")


def _read(r, end, read_ms) -> float:
    window = r.t >= end - read_ms
    return float(np.mean(r.tension[window]) / r.T0)


def run(model="thesis", params=None, **options) -> Outcome:
    from ..simulation.run import simulate

    o = {**DEFAULTS, **options}
    o["amplitudes"] = tuple(sorted(float(a) for a in o["amplitudes"]))
    o["speeds"] = tuple(sorted(float(s) for s in o["speeds"]))
    check_options(**o)
    m = get_model(model)
    if m.stimulated or type(m).rest_state is Model.rest_state:
        raise ModelCannot(f"history: the {m.name} model has no activation from rest at a new length, which the "
                          f"isometric control at the final length needs")
    if "length" not in m.controls:
        raise ModelCannot(f"history: the {m.name} model cannot follow length control")
    rows, outside = [], []
    for s in o["speeds"]:
        for a in o["amplitudes"]:
            ramp = Ramp(velocity=np.sign(a) * s, duration=abs(a) / s)
            test = Protocol(steps=(Activate(duration=o["activate_ms"]), ramp, Hold(duration=o["hold_ms"])), name="history")
            control = Protocol(steps=(Activate(duration=1.0), ramp, Activate(duration=o["activate_ms"] + o["hold_ms"])),
                               name="isometric at the final length")
            try:
                rt, rc = simulate(test, params, model=m), simulate(control, params, model=m)
            except OutsideModelError as err:  # this point leaves the model's domain: NaN, and the reason
                rows.append([a, s, np.nan, np.nan, np.nan])
                outside.append(f"{a:g} nm at {s:g} um/s: {err}")
                continue
            force, iso = _read(rt, test.duration, o["read_ms"]), _read(rc, control.duration, o["read_ms"])
            rows.append([a, s, force, iso, force / iso - 1])
    rows = np.array(rows)
    columns = ["amplitude [nm]", "speed [um/s]", "force [T0]", "isometric_at_final_length [T0]", "enhancement [1]"]
    result = {"model": m.name, "protocol": o, "points": [dict(zip(columns, row)) for row in rows.tolist()],
              "outside_the_model": outside,
              "enhancement_note": "force / isometric force at the final length - 1: > 0 after stretch is force "
                                  "enhancement, < 0 after shortening is force depression"}

    def figure(path):
        fig, ax = new_figure(1, 1, size=(6, 4.4))
        for s in o["speeds"]:
            here = rows[:, 1] == s
            ax[0, 0].plot(rows[here, 0], rows[here, 4], "o-", label=f"{s:g} um/s")
        ax[0, 0].axhline(0, lw=0.8, color="k")
        ax[0, 0].set_xlabel("length change [nm per half-sarcomere], + = stretch")
        ax[0, 0].set_ylabel("force / isometric at final length - 1")
        ax[0, 0].legend(fontsize=8)
        fig.suptitle(f"history dependence, {m.name}")
        fig.savefig(path, dpi=110)

    return Outcome(NAME, m.name, columns, rows, result, figure, [])

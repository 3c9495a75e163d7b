"""power-load: isotonic shortening velocity over loads (load clamps after an isometric tetanus), the power
P v at each, the measured optimum load and maximum power, and Hill's hyperbola fitted to the points with its
optimum from dP/dv = 0 (analysis.power_load, analysis.hill_optimum).

Protocol, per load: the model's isometric start for ``activate_ms``, then a load step (no ramp, no moving mass by
default: the velocity settles without the mass's swing) held ``clamp_ms``; the velocity is the slope of the
length over the clamp's last ``read_fraction`` (least squares), shortening positive, in um/s per half-sarcomere.
One ``simulate`` per load: the batch engine runs length control only (simulation/batch.py).
"""

from __future__ import annotations

import numpy as np

from ..models import get_model
from ..models.base import ModelCannot
from ..protocols.schema import LoadClamp, Protocol
from . import analysis
from .common import Outcome, new_figure, refuse, start_step

NAME = "power-load"
DEFAULTS = {"loads": tuple(np.round(np.linspace(0.05, 0.95, 10), 4)), "activate_ms": 400.0, "clamp_ms": 100.0,
            "read_fraction": 0.5, "mass": 0.0}


def check_options(loads, activate_ms, clamp_ms, read_fraction, mass) -> None:
    if len(loads) < 4:
        refuse("--loads", " ".join(f"{x:g}" for x in loads), "give at least 4 loads (Hill's hyperbola has 3 parameters)")
    for x in loads:
        if not 0 < x < 1:
            refuse("--loads", f"{x:g}", "loads lie between 0 and 1 T0 (exclusive): the fibre shortens under them")
    if len(set(loads)) != len(loads):
        refuse("--loads", " ".join(f"{x:g}" for x in loads), "name each load once")
    for option, value in (("--activate-ms", activate_ms), ("--clamp-ms", clamp_ms)):
        if not value > 0:
            refuse(option, f"{value:g} ms", "must be positive")
    if not 0 < read_fraction <= 1:
        refuse("--read-fraction", f"{read_fraction:g}", "give a fraction of the clamp in (0, 1]")
    if not 0 <= mass <= 10:
        refuse("--mass", f"{mass:g}", "give a moving mass's weight in [0, 10] T0")


def run(model="thesis", params=None, **options) -> Outcome:
    from ..simulation.run import simulate

    o = {**DEFAULTS, **options}
    o["loads"] = tuple(sorted(float(x) for x in o["loads"]))
    check_options(**o)
    m = get_model(model)
    if "load" not in m.controls:
        raise ModelCannot(f"power-load: the {m.name} model cannot follow load control")
    velocity, runs = [], []
    for load in o["loads"]:
        prot = Protocol(steps=(start_step(m, o["activate_ms"]),
                               LoadClamp(load=load, ramp=0.0, duration=o["clamp_ms"], mass=o["mass"])), name="isotonic")
        r = simulate(prot, params, model=m)
        window = r.t >= o["activate_ms"] + (1 - o["read_fraction"]) * o["clamp_ms"]
        velocity.append(-np.polyfit(r.t[window], r.length[window], 1)[0])  # [nm/ms = um/s], shortening > 0
        runs.append(r)
    loads, velocity = np.array(o["loads"]), np.array(velocity)
    if np.any(velocity <= 0):
        i = int(np.argmax(velocity <= 0))
        raise ModelCannot(f"power-load: under load {loads[i]:g} T0 the {m.name} fibre does not shorten steadily "
                          f"({velocity[i]:.3g} um/s over the clamp's last {o['read_fraction'] * o['clamp_ms']:g} ms)")
    fit = analysis.power_load(loads, velocity)
    result = {"model": m.name, "protocol": o, "velocity_unit": "um/s per half-sarcomere, shortening positive",
              "V_m [um/s]": m.velocity_scale(m.parameters if params is None else params), **fit}
    columns = ["load [T0]", "velocity [um/s]", "power [T0*um/s]", "hill_velocity [um/s]"]
    hill_v = analysis.hill_velocity(loads, fit["hill_a [T0]"], fit["hill_b [um/s]"], fit["hill_P0 [T0]"])
    rows = np.column_stack([loads, velocity, loads * velocity, hill_v])

    def figure(path):
        fig, ax = new_figure(1, 2, size=(5.2, 4.2))
        fine = np.linspace(0, fit["hill_P0 [T0]"], 200)
        vf = analysis.hill_velocity(fine, fit["hill_a [T0]"], fit["hill_b [um/s]"], fit["hill_P0 [T0]"])
        ax[0, 0].plot(loads, velocity, "o", label=m.name)
        ax[0, 0].plot(fine, vf, "-", lw=1, label=f"Hill fit, a/P0 = {fit['a_over_P0']:.3f}")
        ax[0, 0].set_xlabel("load [T0]")
        ax[0, 0].set_ylabel("shortening velocity [um/s]")
        ax[0, 0].legend(fontsize=8)
        ax[0, 1].plot(loads, loads * velocity, "o")
        ax[0, 1].plot(fine, fine * vf, "-", lw=1)
        ax[0, 1].axvline(fit["hill_optimum_load [T0]"], ls=":", lw=1,
                         label=f"optimum {fit['hill_optimum_load [T0]']:.3f} T0")
        ax[0, 1].set_xlabel("load [T0]")
        ax[0, 1].set_ylabel("power [T0 um/s]")
        ax[0, 1].legend(fontsize=8)
        fig.suptitle(f"power-load, {m.name}")
        fig.savefig(path, dpi=110)

    return Outcome(NAME, m.name, columns, rows, result, figure, [])

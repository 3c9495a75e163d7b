# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       format_name: percent
# ---

# %% [markdown]
# # A tour of powerstroke
#
# The thesis's two-state cross-bridge model of a half-sarcomere: its steady state (chapter 4), a fast
# length step (chapter 5), a ladder of steps run in one batch, and the same step through the peer models.
# Open this file as a notebook with jupytext (`jupytext --to notebook 01_tour.py`), or run it as a script
# from any folder: `python notebooks/01_tour.py` writes its figures into `$POWERSTROKE_NOTEBOOK_OUT` (default: a new
# temporary folder, which it prints).
# Internal units: nm, ms, pN; a velocity in nm/ms is um/s per half-sarcomere, + = stretch.

# %%
import os
import sys
import tempfile
from pathlib import Path

import matplotlib

if "IPython" not in sys.modules and "MPLBACKEND" not in os.environ:
    matplotlib.use("Agg")  # a script writes files; in Jupyter the figures show inline
import matplotlib.pyplot as plt
import numpy as np

import powerstroke as ps
from powerstroke.analysis import hill_tension
from powerstroke.protocols.schema import Hold, LengthStep, Protocol

# Files go to $POWERSTROKE_NOTEBOOK_OUT, else to a new temporary folder: never into the checkout.
OUT = Path(os.environ.get("POWERSTROKE_NOTEBOOK_OUT") or tempfile.mkdtemp(prefix="powerstroke-notebook-"))
OUT.mkdir(parents=True, exist_ok=True)
print("files go to", OUT)

p = ps.THESIS
print(p.T0, "pN isometric tension per half thick filament;", p.V_m, "um/s maximal shortening speed")

# %% [markdown]
# ## The steady state: force-velocity and energy (Figs. 4.4-4.5)

# %%
v = np.linspace(-p.V_m, p.V_m, 81)
s = ps.steady_state(v)
fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.5))
a.plot(v / p.V_m, s.tension / p.T0, label="model")
a.plot(v[v <= 0] / p.V_m, hill_tension(-v[v <= 0] / p.V_m), "--", label="Hill 1938")  # of u = shortening / V_m
a.set(xlabel="v / V_m (+ = stretch)", ylabel="T / T0")
a.legend()
b.plot(v / p.V_m, s.energy_rate / s.energy_rate[v.size // 2])
b.set(xlabel="v / V_m", ylabel="energy rate / isometric")
fig.tight_layout()
fig.savefig(OUT / "tour_steady.png", dpi=100)
print("tension at -0.5 V_m:", float(ps.steady_state(-0.5 * p.V_m).tension[0] / p.T0), "T0")

# %% [markdown]
# ## One length step: T1 and T2 (Sec. 5.2, Ford, Huxley & Simmons 1977)

# %%
r = ps.simulate(Protocol(steps=(Hold(1.0), LengthStep(-4.0, 0.2, 20.0))))
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(r.t, r.tension / r.T0)
ax.set(xlabel="t [ms]", ylabel="T / T0", xlim=(0.5, 8), title="a 4 nm release in 0.2 ms")
fig.tight_layout()  # the axis labels inside the canvas
fig.savefig(OUT / "tour_step.png", dpi=100)
print("solver:", dict(r.stats)["steps"], "steps")

# %% [markdown]
# ## A ladder of steps in one batch (`simulate_many`)
#
# `simulate_many` runs one protocol many times, with amplitudes (or parameters, or conditions) varied run by
# run, in compiled calls; its numbers are `simulate`'s.

# %%
amplitudes = np.r_[np.linspace(-10, -0.5, 20), np.linspace(0.5, 4, 8)]
ladder = ps.simulate_many(Protocol(steps=(Hold(1.0), LengthStep(-4.0, 0.2, 20.0))),
                          vary={"steps[2].amplitude": amplitudes})
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(amplitudes, ladder.T1[:, 0], "o-", label="T1")
ax.plot(amplitudes, ladder.T2[:, 0], "s-", label="T2")
ax.set(xlabel="step [nm per half-sarcomere]", ylabel="T / T0")
ax.legend()
fig.tight_layout()  # the axis labels inside the canvas
fig.savefig(OUT / "tour_ladder.png", dpi=100)
print("failed runs:", int(np.sum(ladder.error != "")))

# %% [markdown]
# ## The same step through the peer models

# %%
from powerstroke.models import registry

for name in registry():
    try:
        rm = ps.simulate(r.protocol, model=name)
    except ps.PowerstrokeError as err:  # a model says in one line what it cannot do
        print(f"{name}: {err}")
        continue
    print(f"{name:12s} lowest tension {rm.tension.min() / rm.T0:.3f} T0")

# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       format_name: percent
# ---

# %% [markdown]
# # Beyond the thesis
#
# What powerstroke adds to the thesis's model: the energetics of every dynamic run (the Fenn effect), twitches
# and stimulus trains, half-sarcomeres in series, the protocol files of MATMyoSim and FiberSim, and the thesis's
# steady curves as an OpenSim muscle.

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
from powerstroke.protocols.schema import Activate, Activation, Hold, Protocol, Ramp, Series

# Files go to $POWERSTROKE_NOTEBOOK_OUT, else to a new temporary folder: never into the checkout.
OUT = Path(os.environ.get("POWERSTROKE_NOTEBOOK_OUT") or tempfile.mkdtemp(prefix="powerstroke-notebook-"))
OUT.mkdir(parents=True, exist_ok=True)
print("files go to", OUT)

p = ps.THESIS

# %% [markdown]
# ## Energetics of a run: the Fenn effect
#
# A muscle that shortens and does work liberates more energy than one held isometric (Fenn 1923-24). The
# energy rate of a dynamic run is derived from chapter 4's cycle (docs/energetics.md); in a steady
# isovelocity run it is Eq. 4.26's.

# %%
held = ps.simulate(Protocol(steps=(Hold(100.0),)))
shortening = ps.simulate(Protocol(steps=(Hold(1.0), Ramp(-0.3 * p.V_m, 99.0))))
for label, r in (("isometric", held), ("shortening at 0.3 V_m", shortening)):
    e = r.energetics
    t = e.totals  # + 0.0: an isometric run's work is -0.0
    print(f"{label:22s} energy {t['energy_pN_nm']:9.0f} pN nm, work {t['work_pN_nm'] + 0.0:8.0f} pN nm, "
          f"efficiency {t['efficiency'] + 0.0:.2f}")
fig, ax = plt.subplots(figsize=(6, 3.5))
for label, r in (("isometric", held), ("shortening 0.3 V_m", shortening)):
    ax.plot(r.t, r.energetics.energy_rate / r.energetics.E0, label=label)
ax.set(xlabel="t [ms]", ylabel="energy rate / E0")
ax.legend()
fig.tight_layout()  # the axis labels inside the canvas
fig.savefig(OUT / "beyond_fenn.png", dpi=100)

# %% [markdown]
# ## A twitch and a stimulus train
#
# `thesis_twitch` is the thesis's half-sarcomere whose calcium follows stimuli (a calcium transient and
# troponin binding, docs/models/thesis_twitch.md): a protocol's `activation` gives the stimuli, and its pCa is
# the calcium at rest.

# %%
twitch = ps.simulate(Protocol(steps=(Hold(400.0),), pca=7.0, activation=Activation(times=(0.0,))),
                     model="thesis_twitch")
train = ps.simulate(Protocol(steps=(Hold(400.0),), pca=7.0, activation=Activation(frequency=20.0, count=8)),
                    model="thesis_twitch")
print(f"twitch peak {twitch.tension.max() / twitch.T0:.3f} T0 at {twitch.t[twitch.tension.argmax()]:.0f} ms; "
      f"20 Hz train peak {train.tension.max() / train.T0:.3f} T0")
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(twitch.t, twitch.tension / twitch.T0, label="one stimulus")
ax.plot(train.t, train.tension / train.T0, label="8 at 20 Hz")
ax.set(xlabel="t [ms]", ylabel="T / T0")
ax.legend()
fig.tight_layout()  # the axis labels inside the canvas
fig.savefig(OUT / "beyond_twitch.png", dpi=100)

# %% [markdown]
# ## Half-sarcomeres in series
#
# `thesis_series` puts N half-sarcomeres of the thesis's model in series, bearing one tension, each with its
# own overlap; a protocol's `series` gives N and the spread of their initial lengths. On the descending limb
# of the force-length relation the longer, weaker ones lengthen during a fixed-end tetanus (Gordon et al. 1966).

# %%
fibre = ps.simulate(Protocol(steps=(Activate(100.0),), sarcomere_length_um=2.6,
                             series=Series(half_sarcomeres=10, length_spread=0.05)), model="thesis_series")
print(f"spread of sarcomere lengths: {fibre.spread[0]:.0f} nm at the start, {fibre.spread[-1]:.0f} nm after 100 ms")
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(fibre.t, fibre.spread)
ax.set(xlabel="t [ms]", ylabel="longest - shortest sarcomere [nm]", title="fixed-end tetanus at 2.6 um")
fig.tight_layout()  # the axis labels inside the canvas
fig.savefig(OUT / "beyond_series.png", dpi=100)

# %% [markdown]
# ## A MATMyoSim protocol file
#
# `powerstroke run FILE.txt` recognises a MATMyoSim or FiberSim table (columns dt, pCa, dhsl, Mode) by its
# header and runs it as a powerstroke protocol (docs/formats.md says what maps exactly).

# %%
# the table of examples/myosim/matmyosim_shortening.txt, written here: 1 ms rows (dt in s), 50 at rest (pCa 9),
# 400 activated, 100 shortening by 1.05 nm each (dhsl, nm per half-sarcomere; Mode -1: length control), 50 held
rows = [(0, -2, 9)] * 50 + [(0, -2, 4.5)] * 400 + [(-1.05, -1, 4.5)] * 100 + [(0, -2, 4.5)] * 50
table = OUT / "matmyosim_shortening.txt"
table.write_text("dt\tdhsl\tMode\tpCa\n" + "".join(f"0.001\t{d:g}\t{m}\t{c:g}\n" for d, m, c in rows))
protocol = ps.load_protocol(table)
print(protocol.name)
print([step.kind for step in protocol.steps])
r = ps.simulate(protocol)
print(f"final length change {r.length[-1]:.3f} nm, tension {r.tension[-1] / r.T0:.3f} T0")

# %% [markdown]
# ## The thesis's steady curves as an OpenSim muscle
#
# `powerstroke export-opensim --out muscle.osim` fits Millard2012's force-length and force-velocity curves to
# the model's by least squares and writes them as an `.osim` fragment.

# %%
from powerstroke.export.opensim import fit_muscle, osim_fragment

fit = fit_muscle()
print(fit.summary())
(OUT / "thesis_muscle.osim").write_text(osim_fragment(fit))
c = fit.curves
fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.5))
a.plot(c.sarcomere_length, c.force_length, "o", ms=3, label="powerstroke")
a.plot(c.sarcomere_length, fit.fl(c.sarcomere_length / fit.optimal_sarcomere_length_um), label="Millard2012 fit")
a.set(xlabel="sarcomere length [um]", ylabel="F / F_max")
a.legend()
b.plot(c.velocity, c.force_velocity, "o", ms=3)
b.plot(c.velocity, fit.fv(c.velocity / (fit.max_contraction_velocity * fit.optimal_sarcomere_length_um / 2)))
b.set(xlabel="velocity [um/s per half-sarcomere]", ylabel="F / F_iso")
fig.tight_layout()
fig.savefig(OUT / "beyond_opensim.png", dpi=100)

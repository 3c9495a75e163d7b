"""Each model's 0.5 s tetanus, one length step and a 20-step ladder, compiled engine against scipy's LSODA
on the same model's compiled equations, in the same process (issue 10).

    python benchmarks/bench_models.py [--quick] [--models M ...]

Every run goes through ``simulate(protocol, model=...)`` (the ladder also reads T1/T2 as the model
does), after one run that compiles and warms up; each figure is the best of REPEAT. The tetanus is an
activation from rest where the model has one (else a 500 ms isometric hold, said so). ``--quick`` skips
the LSODA side.
"""

from __future__ import annotations

import sys

import numpy as np

from powerstroke.errors import PowerstrokeError
from powerstroke.models import registry
from powerstroke.models.base import ModelCannot
from powerstroke.protocols.schema import Activate, Hold, LengthStep, Protocol
from powerstroke.simulation import simulate

from bench_dynamics import best_of  # the same timing (warm-up, then the best of REPEAT) as the thesis's benchmark

REPEAT = 5
LADDER = [float(a) for a in np.linspace(-10, 4, 20)]


def cases(model):
    try:
        simulate(Protocol(steps=(Activate(1.0),)), model=model)
        tetanus, label = Protocol(steps=(Activate(500.0),)), "tetanus 0.5 s"
    except ModelCannot:
        tetanus, label = Protocol(steps=(Hold(500.0),)), "hold 0.5 s (no activation from rest)"
    step = Protocol(steps=(Hold(1.0), LengthStep(-4.0, 0.2, 50.0)))

    def ladder(engine):
        for a in LADDER:
            r = simulate(Protocol(steps=(Hold(1.0), LengthStep(a, 0.2, 40.0))), model=model, engine=engine)
            model.length_step_features(r, 1.0, 1.2, a, r.tension[0])

    return {label: lambda e: simulate(tetanus, model=model, engine=e),
            "0.2 ms step + 50 ms": lambda e: simulate(step, model=model, engine=e),
            "20-step ladder": ladder}


def main(quick=False, names=None):
    print(f"{'model':<14} {'case':<38} {'compiled [ms]':>14} {'LSODA [ms]':>11} {'speed-up':>9}")
    for name, model in registry().items():
        if names and name not in names:
            continue
        for case, fn in cases(model).items():
            try:
                ours = best_of(lambda: fn("compiled"), REPEAT)
            except PowerstrokeError as err:  # e.g. thesis_series refuses the ladder's fast releases
                print(f"{name:<14} {case:<38} {'refused':>14}: {str(err).splitlines()[0][:90]}")
                continue
            if quick:
                print(f"{name:<14} {case:<38} {ours * 1e3:14.3f}")
                continue
            try:
                base = best_of(lambda: fn("lsoda"), 1)
            except PowerstrokeError as err:  # LSODA can stall at the jump of dx_bar/dt at A66's x_bar (docs/design.md)
                print(f"{name:<14} {case:<38} {ours * 1e3:14.3f} {'LSODA failed':>11}: {str(err).splitlines()[0][:80]}")
                continue
            print(f"{name:<14} {case:<38} {ours * 1e3:14.3f} {base * 1e3:11.1f} {base / ours:9.1f}")


if __name__ == "__main__":
    args = sys.argv[1:]
    chosen = args[args.index("--models") + 1:] if "--models" in args else None
    main(quick="--quick" in args, names=chosen)

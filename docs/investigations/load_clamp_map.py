"""Which load clamps the model follows (docs/thesis-decoding.md, "Which load clamps the model can follow").

Run from the repository root: ``python docs/investigations/load_clamp_map.py`` (about ten seconds
on two cores). At the reference conditions (pCa 4.5, 5 mM MgATP, 2.1 um, the reference
temperature), after 1 ms isometric, each clamp runs for 100 ms: a grid over the load (0.1-1.6 T0,
and 1.8 and 2 T0 about the capacity), the moving mass (0, 0.01, 0.05, 0.2 T0 and "proportional"
to the load), the muscle length (2, 10, 50 mm), a step or a 4.5 ms ramp, without viscosity and
with 0.016 T0/V_m (Fig. 5.7's). Each ends in one of: followed (the 100 ms complete), overshoots
(the clamp's swing, or a massless load taken at once, stretches the fibre past yield though the
load is within what it can hold), exceeds (the load is more than any steady state holds), pole (a stretch to Eq. 5.10's pole, OutsideModelError). It prints
one table per viscosity and ramp: a row per mass and muscle length, a letter per load.
"""

from __future__ import annotations

import itertools
from concurrent.futures import ProcessPoolExecutor

from powerstroke import NumericalError
from powerstroke.errors import OutsideModelError
from powerstroke.protocols.schema import HALF_SARCOMERE_NM, Hold, LoadClamp, Protocol
from powerstroke.simulation import simulate

LOADS = (0.1, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0)  #: [T0]; 2 is the protocols' maximum
MASSES = (0.0, 0.01, 0.05, 0.2, None)  #: [T0]; None: proportional to the load
MUSCLES_MM = (2.0, 10.0, 50.0)
RAMPS_MS = (0.0, 4.5)
VISCOSITIES = (0.0, 0.016)  #: [T0 / V_m]
DURATION_MS = 100.0
LETTER = {"followed": ".", "overshoots": "o", "exceeds": "X", "pole": "p"}


def outcome(case) -> str:
    """How one clamp ends, from the refusal's own words (simulation.run._runaway)."""
    load, mass, mm, ramp, viscosity = case
    clamp = LoadClamp(load, ramp, DURATION_MS, mass, viscosity, mm * 1e6 / HALF_SARCOMERE_NM)
    try:
        simulate(Protocol(steps=(Hold(1.0), clamp)))
    except OutsideModelError:
        return "pole"
    except NumericalError as err:
        message = str(err)
        if "exceeds what it can hold" in message:
            return "exceeds"
        if "overshoots into a stretch past yield" in message:
            return "overshoots"
        return "other: " + message
    return "followed"


def main() -> None:
    cases = list(itertools.product(LOADS, MASSES, MUSCLES_MM, RAMPS_MS, VISCOSITIES))
    with ProcessPoolExecutor(2) as pool:
        results = dict(zip(cases, pool.map(outcome, cases, chunksize=4)))
    counts: dict[str, int] = {}
    for r in results.values():
        counts[r] = counts.get(r, 0) + 1
    print(f"{len(cases)} clamps: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    print("letters: . followed, o overshoots past yield, X exceeds capacity, p Eq. 5.10's pole")
    for viscosity, ramp in itertools.product(VISCOSITIES, RAMPS_MS):
        kind = "step" if ramp == 0.0 else f"{ramp:g} ms ramp"
        print(f"\n{kind}, viscosity {viscosity:g} T0/V_m\n")
        print("| mass [T0] | muscle | " + " | ".join(f"{x:g}" for x in LOADS) + " |")
        print("| --- | --- | " + " | ".join("---" for _ in LOADS) + " |")
        for mass, mm in itertools.product(MASSES, MUSCLES_MM):
            cells = [LETTER.get(results[(load, mass, mm, ramp, viscosity)], "?") for load in LOADS]
            name = "prop." if mass is None else f"{mass:g}"
            print(f"| {name} | {mm:g} mm | " + " | ".join(cells) + " |")
    others = {k: v for k, v in results.items() if v.startswith("other")}
    for case, message in others.items():
        print("other:", case, message)


if __name__ == "__main__":
    main()

"""Timings of the dynamic model on the three cases of issue 3, after compilation.

    python benchmarks/bench_dynamics.py

Cases: a 0.5 s tetanus from rest; one 0.2 ms step with 50 ms of recovery; a 20-step ladder
(-10..+4 nm, 0.2 ms, 40 ms recovery each). Each is run once to compile and warm up, then
timed as the best of REPEAT runs. The baseline, in the same process, is the same protocol
through the same runner with ``engine="lsoda"``: scipy's solve_ivp (LSODA) on the same
(numba-compiled) equations, with the same segments and events, driven from Python.
"""

from __future__ import annotations

import time

import numpy as np

from powerstroke.experiments import step_ladder
from powerstroke.protocols.schema import Activate, Hold, LengthStep, Protocol
from powerstroke.simulation import simulate

REPEAT = 3
LADDER = list(np.linspace(-10, 4, 20))


def best_of(fn):
    fn()
    times = []
    for _ in range(REPEAT):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    cases = {
        "tetanus 0.5 s": lambda engine: simulate(Protocol(steps=(Activate(500.0),)), engine=engine),
        "0.2 ms step + 50 ms": lambda engine: simulate(Protocol(steps=(Hold(1.0), LengthStep(-4.0, 0.2, 50.0))),
                                                       engine=engine),
        "20-step ladder": lambda engine: step_ladder(LADDER, 0.2, recovery_ms=40.0, engine=engine),
    }
    print(f"{'case':<22} {'compiled [ms]':>14} {'LSODA [ms]':>11} {'speed-up':>9}")
    for name, fn in cases.items():
        ours = best_of(lambda: fn("compiled"))
        base = best_of(lambda: fn("lsoda"))
        print(f"{name:<22} {ours * 1e3:14.2f} {base * 1e3:11.1f} {base / ours:9.1f}")


if __name__ == "__main__":
    main()

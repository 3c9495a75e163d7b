"""Timings of the dynamic model on the three cases of issue 3, after compilation.

    python benchmarks/bench_dynamics.py

Cases: a 0.5 s tetanus from rest; one 0.2 ms step with 50 ms of recovery; a 20-step ladder
(-10..+4 nm, 0.2 ms, 40 ms recovery each). Each is run once to compile and warm up, then
timed as the best of REPEAT runs. The baseline, in the same process, is the same equations
through scipy's solve_ivp (LSODA) with a plain-Python right-hand side and no events: the
ratio says what the production runner gains over the naive way of integrating them.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_ivp

from powerstroke import THESIS
from powerstroke.experiments import step_ladder
from powerstroke.model import transient as tr
from powerstroke.protocols.schema import Activate, Hold, LengthStep, Protocol
from powerstroke.protocols.profiles import quintic_velocity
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


def baseline(kind):
    """Naive solve_ivp(LSODA) on the same equations: Python RHS calling the (compiled) model."""
    c = tr.build_constants(THESIS)
    F, G = tr.reference_F_G(0.0, c)
    iso = [c.Z * F / (F + G), c.x_0]

    def rhs(t, y, command):
        r = tr.derivatives(max(y[1], 0.0), y[0], command(t), c)
        return [r.N_dot, r.x_dot]

    def run_step(amplitude):
        command = lambda t: quintic_velocity(t - 1.0, amplitude, 0.2)  # noqa: E731
        solve_ivp(rhs, (0.0, 51.2), iso, method="LSODA", args=(command,), rtol=1e-8, atol=1e-10, max_step=0.002)

    if kind == "tetanus":
        solve_ivp(rhs, (0.0, 500.0), [0.0, 0.0], method="LSODA", args=(lambda t: 0.0,), rtol=1e-8, atol=1e-10)
    elif kind == "step":
        run_step(-4.0)
    else:
        for amplitude in LADDER:
            run_step(amplitude)


def main():
    cases = {
        "tetanus 0.5 s": lambda: simulate(Protocol(steps=(Activate(500.0),))),
        "0.2 ms step + 50 ms": lambda: simulate(Protocol(steps=(Hold(1.0), LengthStep(-4.0, 0.2, 50.0)))),
        "20-step ladder": lambda: step_ladder(LADDER, 0.2),
    }
    kinds = {"tetanus 0.5 s": "tetanus", "0.2 ms step + 50 ms": "step", "20-step ladder": "ladder"}
    print(f"{'case':<22} {'powerstroke [ms]':>17} {'baseline [ms]':>14} {'speed-up':>9}")
    for name, fn in cases.items():
        ours = best_of(fn)
        base = best_of(lambda: baseline(kinds[name]))
        print(f"{name:<22} {ours * 1e3:17.1f} {base * 1e3:14.1f} {base / ours:9.2f}")


if __name__ == "__main__":
    main()

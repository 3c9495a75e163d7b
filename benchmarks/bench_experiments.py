"""Benchmark of the lab experiments (issue 27): a 12-point force-pCa curve with k_tr at each pCa for the thesis model
(one simulate_many batch for the steady tensions, one simulate per k_tr), warm (the engine compiled or loaded and
each experiment run once first); then one k_tr, a 10-load power-load curve, a 10-frequency sinusoidal analysis,
stiffness at 6 velocities and history dependence at 8 ramps.
The issue's target: the force-pCa curve with k_tr in under 1 s warm on this machine.

    python benchmarks/bench_experiments.py [--repeat N]
"""

from __future__ import annotations

import argparse
import time


def timed(fn, repeat: int) -> float:
    """The best of ``repeat`` wall times [s] (the machine is shared: the minimum is the least disturbed)."""
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    from powerstroke import lab

    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=5)
    repeat = parser.parse_args().repeat
    cases = [("force-pCa, 12 points, with k_tr at each", lambda: lab.run("force-pca", "thesis", points=12, with_ktr=True)),
             ("force-pCa, 12 points", lambda: lab.run("force-pca", "thesis", points=12)),
             ("k_tr, one", lambda: lab.run("ktr", "thesis")),
             ("power-load, 10 loads", lambda: lab.run("power-load", "thesis")),
             ("sinusoid, 10 frequencies 1 Hz-1 kHz", lambda: lab.run("sinusoid", "thesis")),
             ("stiffness, 6 velocities", lambda: lab.run("stiffness", "thesis")),
             ("history, 4 amplitudes x 2 speeds", lambda: lab.run("history", "thesis"))]
    for label, fn in cases:
        fn()  # warm: compiled engine loaded, imports done
        print(f"thesis, {label}: {timed(fn, repeat):.3f} s (best of {repeat}, warm)")


if __name__ == "__main__":
    main()

"""Where a length step's time goes (issue 11, item 2: "measure where the evaluations go before choosing"):
the thesis model's 0.2 ms step with 50 ms of recovery, segment by segment, in one process.

    python benchmarks/where_time_goes.py

For each segment (the 1 ms isometric hold, the quintic step, the recovery): the engine's steps, rejected
steps, right-hand-side evaluations, samples written and wall time (best of REPEAT), and the share of the
evaluations spent on the dense-output samples (one evaluation each) against the steps themselves; then the
runner's own time (simulate minus the engine).
"""

from __future__ import annotations

import sys
import time

import numpy as np

from powerstroke.protocols.schema import Hold, LengthStep, Protocol
from powerstroke.simulation import run, simulate
from powerstroke.solvers.build import engine_for

REPEAT = 20


def main():
    protocol = Protocol(steps=(Hold(1.0), LengthStep(float(sys.argv[1]) if len(sys.argv) > 1 else -4.0, 0.2, 50.0)))
    eng = engine_for("thesis")
    calls = []
    original = eng.integrate

    def timed(*args):
        start = time.perf_counter()
        out = original(*args)
        calls.append((time.perf_counter() - start, out))
        return out

    simulate(protocol)  # compile / load
    eng.integrate = timed
    best_total, best_segments = np.inf, None
    try:
        for _ in range(REPEAT):
            calls.clear()
            start = time.perf_counter()
            simulate(protocol)
            total = time.perf_counter() - start
            if total < best_total:
                best_total, best_segments = total, list(calls)
    finally:
        eng.integrate = original
    print(f"{'segment':<22} {'steps':>6} {'rejected':>8} {'nfev':>6} {'samples':>8} {'time [ms]':>10} "
          f"{'us/eval':>8}")
    engine_time = 0.0
    for name, (seconds, (block, _, _, info, _, _)) in zip(("hold 1 ms", "quintic 0.2 ms", "recovery 50 ms"),
                                                          best_segments):
        engine_time += seconds
        steps, rejected, nfev = info[eng.I_STEPS], info[eng.I_REJECTED], info[eng.I_NFEV]
        print(f"{name:<22} {steps:>6} {rejected:>8} {nfev:>6} {block.shape[1]:>8} {seconds * 1e3:>10.3f} "
              f"{seconds / max(nfev, 1) * 1e6:>8.3f}")
    samples = sum(out[0].shape[1] for _, out in best_segments)
    nfev = sum(out[3][eng.I_NFEV] for _, out in best_segments)
    print(f"engine {engine_time * 1e3:.3f} ms of simulate {best_total * 1e3:.3f} ms (runner "
          f"{(best_total - engine_time) * 1e3:.3f} ms); {samples} samples are {samples / nfev:.0%} of the "
          f"{nfev} evaluations (RTOL {run.RTOL:g})")


if __name__ == "__main__":
    main()

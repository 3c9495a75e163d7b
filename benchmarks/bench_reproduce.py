"""How long `powerstroke reproduce` takes on this machine, compilation included (issue: < 60 s).

Runs the command in fresh processes: first with an empty numba cache (a new environment:
everything is compiled), then again with the cache that run left (a later run). The budget
ratio is the time over the 60 s target. Run on demand: python benchmarks/bench_reproduce.py
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

BUDGET_S = 60.0


def timed_run(env: dict, out: str) -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "powerstroke", "reproduce", "--out", out], env=env, check=True,
                   stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        env = {**os.environ, "XDG_CACHE_HOME": os.path.join(tmp, "cache")}  # an empty numba cache
        env.pop("NUMBA_CACHE_DIR", None)
        cold = timed_run(env, os.path.join(tmp, "cold"))
        warm = timed_run(env, os.path.join(tmp, "warm"))
    print(f"{'case':<34} {'seconds':>8} {'/ 60 s budget':>14}")
    for name, seconds in (("new environment (compiles)", cold), ("later run (numba cache warm)", warm)):
        print(f"{name:<34} {seconds:8.1f} {seconds / BUDGET_S:14.2f}")


if __name__ == "__main__":
    main()

"""Start-up time of fresh processes: `import powerstroke` and `powerstroke --help`.

    python benchmarks/bench_startup.py [--repeat N]

Each command runs in a new interpreter REPEAT times (default 9), interleaved with the baseline
`python -c pass` so that a busy machine slows all of them alike; the median wall time of each
is reported, with its excess over the baseline and the ratio to it. The targets of issue 14
(import under 0.2 s, --help under 0.3 s) are wall times on this machine, checked on the median.
`python -X importtime -c "import powerstroke"` says where the time goes.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

CASES = {
    "python -c pass (baseline)": [sys.executable, "-c", "pass"],
    "import numpy (for scale)": [sys.executable, "-c", "import numpy"],
    "import powerstroke": [sys.executable, "-c", "import powerstroke"],
    "powerstroke --help": [sys.executable, "-m", "powerstroke", "--help"],
}
TARGETS = {"import powerstroke": 0.2, "powerstroke --help": 0.3}


def wall(argv: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, env=os.environ)
    return time.perf_counter() - start


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=9)
    args = parser.parse_args()
    for argv in CASES.values():  # warm the file cache (and numba's, if a command compiled)
        wall(argv)
    times: dict[str, list[float]] = {name: [] for name in CASES}
    for _ in range(args.repeat):
        for name, argv in CASES.items():
            times[name].append(wall(argv))
    base = statistics.median(times["python -c pass (baseline)"])
    print(f"{'case':<28} {'median':>8} {'min':>8} {'- base':>8} {'ratio':>6}  target")
    ok = True
    for name, ts in times.items():
        med = statistics.median(ts)
        target = TARGETS.get(name)
        verdict = "" if target is None else f"< {target:g} s: {'yes' if med < target else 'NO'}"
        ok &= target is None or med < target
        print(f"{name:<28} {med:8.3f} {min(ts):8.3f} {med - base:8.3f} {med / base:6.1f}  {verdict}")
    print(f"(seconds, {args.repeat} runs each; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

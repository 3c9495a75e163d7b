"""A command's time in two source trees of powerstroke, alternated A/B in new processes: the ratio B/A.

    python benchmarks/bench_ab.py BASELINE_TREE CANDIDATE_TREE [--repeat N] -- powerstroke reproduce --out {out}

Each tree is a checkout (``git worktree add /tmp/base <commit>``); its ``src`` goes first on PYTHONPATH, so
the installed powerstroke's dependencies serve both. ``{out}`` in the command becomes a fresh folder per run.
One warm-up run per tree first (numba compiles each tree's engines into its own cache), then N rounds of
A then B; prints each time, the medians and the ratio of medians. Ratios, not absolute times, carry from
one machine load to another.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time


def run(tree: str, command: list[str], tmp: str, i: int) -> float:
    env = {**os.environ, "PYTHONPATH": os.path.join(os.path.abspath(tree), "src")}
    out = os.path.join(tmp, f"{os.path.basename(os.path.abspath(tree))}-{i}")
    argv = [part.replace("{out}", out) for part in command]
    if argv[0] == "powerstroke":
        argv = [sys.executable, "-m", "powerstroke", *argv[1:]]
    start = time.perf_counter()
    subprocess.run(argv, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("baseline")
    parser.add_argument("candidate")
    parser.add_argument("--repeat", type=int, default=5)
    if "--" not in sys.argv:
        parser.error("give the command after --")
    split = sys.argv.index("--")
    args, command = parser.parse_args(sys.argv[1:split]), sys.argv[split + 1:]
    times = {args.baseline: [], args.candidate: []}
    with tempfile.TemporaryDirectory() as tmp:
        for tree in times:
            run(tree, command, tmp, -1)  # warm-up: compile or load this tree's engines
        for i in range(args.repeat):
            for tree in times:
                times[tree].append(run(tree, command, tmp, i))
    a, b = (statistics.median(times[t]) for t in times)
    for tree, ts in times.items():
        print(f"{tree}: " + " ".join(f"{t:.2f}" for t in ts) + f" s; median {statistics.median(ts):.2f} s")
    print(f"candidate / baseline (medians): {b / a:.3f}")


if __name__ == "__main__":
    main()

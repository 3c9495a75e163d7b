"""The README's Quick start on a fresh clone, timed: the install, the first command's reproduce, the test suite.

    python benchmarks/bench_quickstart.py [--skip-tests]

Clones this checkout's HEAD into a temporary folder, makes a new virtual environment there and an empty cache
folder (XDG_CACHE_HOME: pip downloads every package again, numba compiles every engine), then times
``pip install ".[test]"``, ``powerstroke reproduce --out results`` (and once more, warm) and ``python -m pytest``,
each as the README gives it. Prints the three times; the README quotes them with the date and the machine's load.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def timed(argv, cwd, env) -> float:
    start = time.perf_counter()
    subprocess.run(argv, cwd=cwd, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        clone = Path(tmp) / "powerstroke"
        subprocess.run(["git", "clone", "-q", str(REPO), str(clone)], check=True)
        subprocess.run([sys.executable, "-m", "venv", str(Path(tmp) / "venv")], check=True)
        bin_dir = Path(tmp) / "venv" / "bin"
        env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "NUMBA_CACHE_DIR", "VIRTUAL_ENV")}
        env.update(PATH=f"{bin_dir}{os.pathsep}{env.get('PATH', '')}", XDG_CACHE_HOME=str(Path(tmp) / "cache"))
        install = timed([str(bin_dir / "pip"), "install", "-q", ".[test]"], clone, env)
        reproduce = timed([str(bin_dir / "powerstroke"), "reproduce", "--out", "results"], clone, env)
        again = timed([str(bin_dir / "powerstroke"), "reproduce", "--out", "results2"], clone, env)
        print(f"install (pip install \".[test]\"): {install:.0f} s")
        print(f"first command's reproduce, new environment (numba compiles): {reproduce:.0f} s")
        print(f"reproduce again (numba's cache warm): {again:.0f} s")
        if "--skip-tests" not in sys.argv:
            tests = timed([str(bin_dir / "python"), "-m", "pytest", "-q"], clone, env)
            print(f"test suite (python -m pytest): {tests:.0f} s")
    print(f"load average at the end: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()

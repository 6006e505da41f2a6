"""Start-up time of the command line against ``python -c pass`` in the same run.

Usage::

    .venv/bin/python benchmarks/bench_startup.py [--repeat 7]

Prints, for ``singletrack --help``, ``singletrack --version`` and ``singletrack vehicles``, the
best of ``--repeat`` wall-clock times, the baseline (the interpreter starting and doing
nothing), and the difference. Goal (the release issue): ``--help`` and ``vehicles`` under
0.5 s on a 2-core machine.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time

CASES = {
    "python -c pass": [sys.executable, "-c", "pass"],
    "singletrack --help": [sys.executable, "-m", "singletrack.cli", "--help"],
    "singletrack --version": [sys.executable, "-m", "singletrack.cli", "--version"],
    "singletrack vehicles": [sys.executable, "-m", "singletrack.cli", "vehicles"],
}
GOAL = 0.5  # s


def best_time(argv: list[str], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True)
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    base = best_time(CASES["python -c pass"], args.repeat)
    print(f"{'case':24s} {'best (s)':>9s} {'minus python (s)':>17s}  goal {GOAL} s")
    for name, argv in CASES.items():
        t = base if name == "python -c pass" else best_time(argv, args.repeat)
        flag = "" if name == "python -c pass" else ("ok" if t < GOAL else "SLOW")
        print(f"{name:24s} {t:9.3f} {t - base:17.3f}  {flag}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

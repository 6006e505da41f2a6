"""What every ``bench_*.py`` module shares: the case record and a timer.

A module's ``cases(quick: bool = False) -> list[dict]`` returns one dict per case with the keys
``case``, ``time_s``, ``baseline``, ``baseline_time_s``, ``ratio`` (baseline time / singletrack's
time), ``goal`` (text), ``met`` (bool) and optionally ``note`` (what was measured, and why a
missed goal is the limit); ``benchmarks/run.py`` collects them into one table.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

__all__ = ["best_time", "case"]


def best_time(f: Callable[[], Any], repeats: int) -> tuple[float, Any]:
    """Best wall time of ``repeats`` calls of ``f`` (``time.perf_counter``) and the last result."""
    best, out = float("inf"), None
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


def case(name: str, time_s: float, baseline: str, baseline_time_s: float, goal: str, met: bool,
         note: str = "", ratio: float | None = None) -> dict[str, Any]:  # fmt: skip
    """One row of the table (``ratio`` defaults to baseline / singletrack)."""
    if ratio is None:
        ratio = baseline_time_s / time_s if time_s > 0 else float("nan")
    out = {"case": name, "time_s": float(time_s), "baseline": baseline,
           "baseline_time_s": float(baseline_time_s), "ratio": float(ratio), "goal": goal,
           "met": bool(met)}  # fmt: skip
    if note:
        out["note"] = note
    return out

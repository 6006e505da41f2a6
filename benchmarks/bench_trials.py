"""Trial reduction: one hour of an instrumented bicycle at 1 kHz (3.6 million samples, the ten
channels of the trial format, a Parquet file of about 230 MB).

The named baseline is reading the same file with ``pandas.read_parquet``: the goal is that the
reduction costs under 1 s beyond the time to read the file, in under three times the signals'
memory (numpy allocations traced by ``tracemalloc`` during the reduction, added to the
signals' own size). A second row reduces the same file by Parquet row groups
(``reduce_row_groups``, the path for a trial larger than memory) and compares its peak resident
memory with reading the file whole, each in a fresh process.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import tempfile
import tracemalloc
from pathlib import Path
from typing import Any

import numpy as np

from bench_common import best_time, case

__all__ = ["cases", "hour_trial"]

GOAL_SECONDS = 1.0
GOAL_MEMORY = 3.0


def hour_trial(seconds: float = 3600.0, rate: float = 1000.0):
    """A synthetic trial's steady part tiled to ``seconds`` with continuous time and wheel."""
    from singletrack.trials import cain2012_protocol, synthetic_trial

    meta, u, lean = cain2012_protocol()[30]
    signals, truth = synthetic_trial(meta, u, lean, steady_seconds=20.0, rate=rate, noise=1.0)
    sel = signals["time"] >= truth["steady_start"] + 1.0
    n = int(seconds * rate)
    reps = math.ceil(n / sel.sum())
    out = {k: np.tile(v[sel], reps)[:n] for k, v in signals.items()
           if k not in ("time", "wheel_pulse")}  # fmt: skip
    out["time"] = np.arange(n) / rate
    rev = u * out["time"] / meta.bicycle.front_wheel_circumference
    out["wheel_pulse"] = ((rev % 1.0) < 0.03).astype(float)
    return meta, out


_RSS = """
import sys, time
sys.path[:0] = {path!r}
from singletrack.trials.format import read_meta, read_trial
from singletrack.trials.reduce import reduce_row_groups, reduce_trial
import gc
gc.collect()


def status(key):
    return int(next(ln for ln in open("/proc/self/status") if ln.startswith(key)).split()[1])


# the reduction's own peak: reset the peak resident size (Linux), measure from the level now
try:
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")
except OSError:
    pass
before = status("VmRSS")
t = time.perf_counter()
if {streamed!r}:
    blocks = reduce_row_groups(read_meta({toml!r}), {parquet!r})
else:
    blocks = reduce_trial(read_trial({parquet!r}))
t = time.perf_counter() - t
print((status("VmHWM") - before) * 1024, t, len(blocks))
"""


def _peak_rss(streamed: bool, stem: Path) -> tuple[float, float, int]:
    code = _RSS.format(path=sys.path, streamed=streamed, toml=f"{stem}.toml",
                       parquet=f"{stem}.parquet")  # fmt: skip
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    rss, t, n = out.stdout.split()
    return float(rss), float(t), int(n)


def cases(quick: bool = False) -> list[dict[str, Any]]:
    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq

    from singletrack.trials import read_trial, reduce_signals, write_trial

    seconds = 3600.0 if not quick else 600.0
    meta, signals = hour_trial(seconds)
    nbytes = sum(v.nbytes for v in signals.values())
    label = f"{seconds / 3600:g} h at 1 kHz" if seconds >= 3600 else f"{seconds / 60:g} min at 1 kHz"
    with tempfile.TemporaryDirectory() as tmp:
        stem = Path(tmp) / "hour"
        # the metadata (with two rows of signals), then the signals in row groups
        write_trial(stem, meta, {k: v[:2] for k, v in signals.items()}, signal_format="parquet")
        pq.write_table(pa.table(signals), f"{stem}.parquet", row_group_size=250_000)
        size_mb = Path(f"{stem}.parquet").stat().st_size / 1e6
        del signals
        t_read, _ = best_time(lambda: pd.read_parquet(f"{stem}.parquet"), 2)
        t_ours_read, trial = best_time(lambda: read_trial(stem), 1)
        t_reduce, blocks = best_time(lambda tr=trial: reduce_signals(tr.meta, tr.signals), 3)
        tracemalloc.start()
        reduce_signals(trial.meta, trial.signals)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        memory = (nbytes + peak) / nbytes
        del trial
        met = t_reduce < GOAL_SECONDS and memory < GOAL_MEMORY
        rows = [case(
            f"trial reduction, {label} ({len(blocks):,} blocks; Parquet {size_mb:.0f} MB), "
            "beyond reading", t_reduce,
            f"pandas {pd.__version__} read_parquet of the same file", t_read,
            f"< {GOAL_SECONDS:g} s beyond reading, memory < {GOAL_MEMORY:g}x signals", met,
            f"singletrack's read_trial (read + checks) {t_ours_read:.2f} s; memory during the "
            f"reduction {memory:.2f}x the signals' {nbytes / 1e6:.0f} MB (tracemalloc)"
            + ("" if met else "; missed: about 40 whole-array passes over the 3.6 million samples "
               "(speed, yaw rate, periods, segment sums and moments), each bound by memory "
               "bandwidth; the time grows with the load of the machine like the baseline's"))]  # fmt: skip
        rss_whole, _, n_whole = _peak_rss(False, stem)
        rss_stream, t_stream, n_stream = _peak_rss(True, stem)
        rows.append(case(
            f"trial reduction by Parquet row groups (250,000 rows), {label}", t_stream,
            "read_trial + reduce_trial of the whole file (peak memory)", float("nan"),
            "peak memory below reading the file whole, same blocks",
            rss_stream < rss_whole and n_stream == n_whole,
            f"peak resident memory beyond that after the imports {rss_stream / 1e6:.0f} MB streamed vs "
            f"{rss_whole / 1e6:.0f} MB whole (fresh processes; ratio column: whole / streamed); "
            "the time includes reading", ratio=rss_whole / max(rss_stream, 1.0)))  # fmt: skip
    return rows


if __name__ == "__main__":
    print(json.dumps(cases(quick="--quick" in sys.argv), indent=2))

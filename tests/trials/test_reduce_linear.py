"""The O(samples) trial reduction against the implementation it replaced, kept here (and only
here) as the reference: the textbook loop over blocks, a boolean mask over the whole trial,
``np.polyfit`` and means per block (O(samples x blocks)). The new reduction must give the same
blocks and the same numbers (1e-12) on the synthetic batch; read by Parquet row groups it must
give the same again; and a generated one-hour 1 kHz trial must reduce (slow)."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pandas as pd
import pytest

from singletrack.trials import (
    cain2012_protocol,
    process_folder,
    read_trial,
    reduce_signals,
    synthetic_trial,
    write_trial,
)
from singletrack.trials.format import TrialMeta
from singletrack.trials.reduce import (
    BLOCK_SECONDS,
    BLOCK_STEP,
    MAX_FORWARD_ACCELERATION,
    MAX_STEER_STD_DEG,
    G,
    reduce_row_groups,
    speed_from_pulses,
)

COLUMNS = ["trial", "subject", "lean_condition", "speed_condition", "direction",
           "nominal_radius", "start", "end", "speed", "yaw_rate", "radius",
           "lateral_acceleration", "roll", "steer", "steer_measured", "steer_torque",
           "forward_acceleration", "steer_std", "steady", "reason"]  # fmt: skip
NUMBERS = ["nominal_radius", "start", "end", "speed", "yaw_rate", "radius", "lateral_acceleration",
           "roll", "steer", "steer_measured", "steer_torque", "forward_acceleration", "steer_std"]
PROTOCOL = cain2012_protocol()


# --- the reference: the reduction as it was (commit 3c42ab4), verbatim but for its name -------

def _bicycle_frame(signals: Mapping[str, np.ndarray], seat_tube_deg: float,
                   prefix: str) -> np.ndarray:  # fmt: skip
    lam = math.radians(seat_tube_deg)
    s1, s2, s3 = (signals[f"{prefix}_{k}"] for k in (1, 2, 3))
    return np.stack([math.cos(lam) * s1 - math.sin(lam) * s3, s2,
                     math.sin(lam) * s1 + math.cos(lam) * s3], -1)  # fmt: skip


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[start, stop) index runs where ``mask`` is true."""
    d = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.nonzero(d == 1)[0], np.nonzero(d == -1)[0], strict=True))


def old_reduce_signals(meta: TrialMeta, signals: Mapping[str, np.ndarray], g: float = G) -> pd.DataFrame:
    """Steady blocks of one trial (one row per block, steady or not, with ``steady`` and
    ``reason``), turn-relative, SI (angles in rad)."""
    t = signals["time"]
    b = meta.bicycle
    u = speed_from_pulses(t, signals["wheel_pulse"], b.front_wheel_circumference)
    w = _bicycle_frame(signals, b.seat_tube_angle, "gyro")
    f = _bicycle_frame(signals, b.seat_tube_angle, "acc")
    r_all = np.sign(w[:, 2]) * np.hypot(w[:, 1], w[:, 2])
    dt = float(np.median(np.diff(t)))
    n_block = round(BLOCK_SECONDS / dt)
    if meta.steady_periods:
        periods = [(max(t[0], s), min(t[-1], e)) for s, e in meta.steady_periods]
    else:
        # 1 s moving means, so that sensor noise does not break the runs
        k = max(1, round(1.0 / dt))
        r_smooth = np.convolve(r_all, np.ones(k) / k, mode="same")
        with np.errstate(divide="ignore", invalid="ignore"):
            smooth = u / np.abs(r_smooth)
        ok = (np.sign(r_smooth) == meta.turn_sign) & (smooth > 0.5 * meta.nominal_radius) \
            & (smooth < 2.0 * meta.nominal_radius)  # fmt: skip
        periods = []
        for i, j in _runs(np.nan_to_num(ok, nan=0).astype(bool)):
            if j - i < n_block:
                continue
            # keep the part of the run whose yaw rate is within 10 % of the run's median (the
            # turn-in and turn-out are not steady)
            med = np.median(r_smooth[i:j])
            for a, b_ in _runs(np.abs(r_smooth[i:j] - med) <= 0.1 * abs(med)):
                if b_ - a >= n_block:
                    periods.append((t[i + a], t[i + b_ - 1]))
    rows = []
    s = meta.turn_sign
    for start, end in periods:
        t0 = start
        while t0 + BLOCK_SECONDS <= end + 1e-9:
            sel = (t >= t0) & (t < t0 + BLOCK_SECONDS)
            if sel.sum() < 3:  # a block needs samples to average
                t0 += BLOCK_STEP
                continue
            tb, ub = t[sel], u[sel]
            reason = ""
            if np.isnan(ub).any():
                reason = "no speed: too few wheel revolutions"
            fit_ok = np.isfinite(ub)
            slope = np.polyfit(tb[fit_ok], ub[fit_ok], 1)[0] if fit_ok.sum() > 2 else np.nan
            steer_meas = np.radians(signals["steer_angle"][sel])
            torque = signals["steer_torque"][sel]
            steer_std = float(np.degrees(np.std(steer_meas)))
            if not reason and abs(slope) > MAX_FORWARD_ACCELERATION:
                reason = (f"forward acceleration {slope:.3f} m/s^2: expected |du/dt| <= "
                          f"{MAX_FORWARD_ACCELERATION}")
            if not reason and steer_std > MAX_STEER_STD_DEG:
                reason = f"steer standard deviation {steer_std:.2f} deg > {MAX_STEER_STD_DEG}"
            u_m = float(np.mean(ub[fit_ok])) if fit_ok.any() else np.nan
            wm, fm = w[sel].mean(0), f[sel].mean(0)
            r = float(np.sign(wm[2]) * np.hypot(wm[1], wm[2]))
            if not reason and np.sign(r) != s:
                reason = "yaw rate against the trial's direction"
            roll_iso = float(np.arctan2(fm[1], fm[2]) - np.arctan(u_m * r / g))
            T = float(torque.mean())
            delta_meas = float(steer_meas.mean())
            delta = delta_meas - math.radians(T / b.torque_sensor_stiffness)  # Eq. 5
            radius = u_m / abs(r) if r != 0 else np.inf
            rows.append({
                "trial": meta.id, "subject": meta.subject, "lean_condition": meta.lean_condition,
                "speed_condition": meta.speed_condition, "direction": meta.direction,
                "nominal_radius": meta.nominal_radius, "start": float(t0),
                "end": float(t0 + BLOCK_SECONDS), "speed": u_m, "yaw_rate": abs(r),
                "radius": radius, "lateral_acceleration": u_m**2 / radius,
                "roll": -s * roll_iso, "steer": s * delta, "steer_measured": s * delta_meas,
                "steer_torque": s * T, "forward_acceleration": float(slope),
                "steer_std": math.radians(steer_std), "steady": reason == "", "reason": reason,
            })  # fmt: skip
            t0 += BLOCK_STEP
    return pd.DataFrame(rows, columns=COLUMNS)




# --- the comparisons ----------------------------------------------------------------------------


def assert_same_blocks(new: pd.DataFrame, old: pd.DataFrame, tol: float = 1e-12) -> None:
    assert list(new.columns) == COLUMNS
    assert len(new) == len(old)
    for c in ("trial", "subject", "lean_condition", "speed_condition", "direction", "steady",
              "reason"):
        assert list(new[c]) == list(old[c]), c
    for c in NUMBERS:
        a, b = new[c].to_numpy(float), old[c].to_numpy(float)
        np.testing.assert_allclose(a, b, rtol=tol, atol=tol, err_msg=c)


def _batch(noise: float, every: int = 1) -> list[tuple[TrialMeta, dict]]:
    out = []
    for k, (meta, u, lean) in enumerate(PROTOCOL[::every]):
        signals, _ = synthetic_trial(meta, u, lean, noise=noise, tyres="roland", seed=k)
        out.append((meta, signals))
    return out


@pytest.mark.parametrize("noise", [0.0, 1.0])
def test_same_blocks_and_numbers_as_the_old_reduction_on_the_synthetic_batch(noise):
    n_blocks = 0
    batch = _batch(noise, every=1 if noise == 0 else 3)
    for meta, signals in batch:
        new, old = reduce_signals(meta, signals), old_reduce_signals(meta, signals)
        assert_same_blocks(new, old)
        n_blocks += len(new)
    assert n_blocks > 10 * len(batch)


def test_same_with_given_periods_unsteady_blocks_and_missing_speed():
    """Periods from the metadata (one starting before the first wheel revolution, so its first
    blocks have no speed; one over the turn-in, so some blocks accelerate or turn the wrong
    way), and a rider who moves the steering (steer standard deviation beyond 3 deg)."""
    import dataclasses

    meta, u, lean = PROTOCOL[7]
    signals, _ = synthetic_trial(meta, u, lean, noise=1.0, tyres="roland", seed=7)
    t = signals["time"]
    signals = dict(signals)
    # speed ramps down in the last seconds (forward acceleration), the steer wobbles at the end
    late = t > t[-1] - 6
    signals["steer_angle"] = signals["steer_angle"] + np.where(late, 8 * np.sin(9 * t), 0.0)
    meta = dataclasses.replace(meta, steady_periods=((0.0, 9.3), (2.0, 14.0), (10.0, 99.0)))
    new, old = reduce_signals(meta, signals), old_reduce_signals(meta, signals)
    assert_same_blocks(new, old)
    reasons = set(new.reason)
    assert any(r.startswith("no speed") for r in reasons)
    assert any(r.startswith("steer standard deviation") for r in reasons)
    assert new.steady.any()


def test_parquet_row_groups_give_the_same_blocks(tmp_path):
    """A trial written with tiny row groups, reduced by row groups (and by batches of 333 rows),
    gives the blocks of the whole file in memory."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    meta, u, lean = PROTOCOL[20]
    signals, _ = synthetic_trial(meta, u, lean, noise=1.0, tyres="roland", seed=3)
    stem = tmp_path / "small-groups"
    write_trial(stem, meta, signals, signal_format="parquet")
    table = pa.table({k: signals[k] for k in signals})
    pq.write_table(table, f"{stem}.parquet", row_group_size=250)
    assert pq.ParquetFile(f"{stem}.parquet").num_row_groups > 10
    whole = reduce_signals(read_trial(stem).meta, read_trial(stem).signals)
    assert_same_blocks(whole, old_reduce_signals(meta, signals))
    for rows in (None, 333):
        assert_same_blocks(reduce_row_groups(meta, f"{stem}.parquet", rows=rows), whole, 1e-11)


def test_row_groups_checked_like_the_whole_file(tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    from singletrack.errors import DataFormatError

    meta, u, lean = PROTOCOL[0]
    signals, _ = synthetic_trial(meta, u, lean)
    signals = {k: np.array(v) for k, v in signals.items()}
    signals["time"][1000] = signals["time"][999]  # a repeated time, in the 5th row group
    pq.write_table(pa.table(signals), tmp_path / "t.parquet", row_group_size=200)
    with pytest.raises(DataFormatError, match=r"column time, row 1001: expected strictly"):
        reduce_row_groups(meta, tmp_path / "t.parquet")


def test_folder_reduces_trial_by_trial_with_large_parquet_by_row_groups(tmp_path, monkeypatch):
    """process_folder reads one trial at a time; a Parquet trial above the in-memory limit (set
    tiny here) is reduced by row groups, with the same blocks."""
    import singletrack.trials.batch as batch

    trials = _batch(0.0, every=18)
    for meta, signals in trials:
        write_trial(tmp_path / meta.id, meta, signals, signal_format="parquet")
    full = process_folder(tmp_path)
    monkeypatch.setattr(batch, "MAX_ROWS_IN_MEMORY", 1000)
    streamed = process_folder(tmp_path)
    assert full.problems == streamed.problems == []
    assert_same_blocks(streamed.blocks, full.blocks, 1e-11)


def _hour_at_1khz() -> tuple[TrialMeta, dict[str, np.ndarray]]:
    """One hour at 1 kHz (3.6 million samples): a 10 s synthetic trial's steady part tiled with
    a continuous time and wheel angle (steady turning for an hour)."""
    meta, u, lean = PROTOCOL[30]
    signals, truth = synthetic_trial(meta, u, lean, steady_seconds=20.0, rate=1000.0, noise=1.0)
    t = signals["time"]
    sel = t >= truth["steady_start"] + 1.0
    n_rep = math.ceil(3.6e6 / sel.sum())
    n = int(3.6e6)
    out = {k: np.tile(v[sel], n_rep)[:n] for k, v in signals.items() if k not in ("time", "wheel_pulse")}
    out["time"] = np.arange(n) / 1000.0
    revolutions = u * out["time"] / meta.bicycle.front_wheel_circumference
    out["wheel_pulse"] = ((revolutions % 1.0) < 0.03).astype(float)
    return meta, out


@pytest.mark.slow
def test_one_hour_at_1khz_reduces():
    meta, signals = _hour_at_1khz()
    blocks = reduce_signals(meta, signals)
    # one steady period over the whole hour: blocks every 0.5 s
    assert len(blocks) == pytest.approx((3600 - BLOCK_SECONDS) / BLOCK_STEP, abs=12)
    assert blocks.steady.mean() > 0.99
    assert blocks.speed[blocks.steady].mean() == pytest.approx(PROTOCOL[30][1], rel=1e-3)
    # the old loop on the first two minutes gives the same blocks there
    ten = {k: v[:120_000] for k, v in signals.items()}
    assert_same_blocks(reduce_signals(meta, ten), old_reduce_signals(meta, ten), 1e-10)

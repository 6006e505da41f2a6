"""Data reduction of an instrumented-bicycle trial (seed 000 section 2.3).

From the signals of :mod:`singletrack.trials.format` to steady-turning blocks:

* IMU to bicycle frame, seed 000 Eq. 1 in the spec's axes: ``v_b1 = cos(l) v_s1 - sin(l)
  v_s3``, ``v_b2 = v_s2``, ``v_b3 = sin(l) v_s1 + cos(l) v_s3`` (``l`` the seat-tube angle);
* speed ``u`` from the front-wheel reed switch: the circumference over the time between
  successive rising edges, at the interval's midpoint, interpolated to the samples;
* yaw rate ``r = sign(w_b3) sqrt(w_b2^2 + w_b3^2)`` (the numerator of Eq. 2, pitch rate
  neglected) and radius ``R = u / |r|``. (Eq. 2 is printed as ``R = sqrt(...)/u``, which is the
  curvature, dimensionally 1/m: the departure is in the reproduction notes.)
* roll from the specific force ``f = a - g`` (accelerometer), Eqs 3-4 in one form: in a steady
  turn ``f`` lies in the vertical plane across the path at ``theta = atan(u r / g)`` from the
  vertical, and the frame reads it at ``theta + phi`` from ``b3``, so
  ``phi = atan2(f_b2, f_b3) - atan(u r / g)`` (ISO roll, positive leaning right);
* true steer angle, Eq. 5: ``delta = delta_measured - T / k`` (``k`` the torque sensor's
  stiffness, N m/deg);
* steady periods: the metadata's ``[[steady_period]]``, or found: runs of at least one block
  length where the yaw rate has the trial's direction and ``R`` (1 s moving mean) is within a
  factor of 2 of the nominal radius, trimmed to where the (1 s mean) yaw rate is within 10 % of
  the run's median (this replaces the seed's visual inspection);
* blocks: 5 s windows starting every 0.5 s in each period, averaged; a block is steady when
  ``|du/dt| <= 0.1 m/s^2`` (slope of a line fitted to ``u``) and the steer angle's standard
  deviation is at most 3 deg (the seed's criteria).

Results are turn-relative, as the spec and seed 000 report them: roll, steer, torque positive
into the turn (the turn direction is in the ``direction`` column).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from singletrack.errors import DataFormatError
from singletrack.trials.format import Trial, TrialMeta

__all__ = ["BLOCK_SECONDS", "BLOCK_STEP", "G", "reduce_signals", "reduce_trial", "speed_from_pulses"]

BLOCK_SECONDS, BLOCK_STEP = 5.0, 0.5  # seed 000: five-second blocks shifted by 0.5 s
MAX_FORWARD_ACCELERATION = 0.1  # m/s^2
MAX_STEER_STD_DEG = 3.0
G = 9.81


def speed_from_pulses(t: np.ndarray, pulse: np.ndarray, circumference: float) -> np.ndarray:
    """Front-wheel speed at every sample (NaN outside the first and last full revolution)."""
    rising = np.nonzero((pulse[1:] > 0.5) & (pulse[:-1] < 0.5))[0] + 1
    if rising.size < 2:
        return np.full_like(t, np.nan)
    edges = t[rising]
    mid = 0.5 * (edges[1:] + edges[:-1])
    speed = circumference / np.diff(edges)
    out = np.interp(t, mid, speed)
    out[(t < mid[0]) | (t > mid[-1])] = np.nan
    return out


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


def reduce_signals(meta: TrialMeta, signals: Mapping[str, np.ndarray], g: float = G) -> pd.DataFrame:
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
        k = max(1, min(round(1.0 / dt), len(r_all)))  # a short trial: no longer than it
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
    return pd.DataFrame(rows, columns=_COLUMNS)


_COLUMNS = ["trial", "subject", "lean_condition", "speed_condition", "direction",
            "nominal_radius", "start", "end", "speed", "yaw_rate", "radius",
            "lateral_acceleration", "roll", "steer", "steer_measured", "steer_torque",
            "forward_acceleration", "steer_std", "steady", "reason"]  # fmt: skip


def reduce_trial(trial: Trial, **options: Any) -> pd.DataFrame:
    """:func:`reduce_signals` of a :class:`~singletrack.trials.format.Trial`."""
    blocks = reduce_signals(trial.meta, trial.signals, **options)
    if blocks.empty:
        t = trial.signals["time"]
        if trial.meta.steady_periods:
            raise DataFormatError(
                f"{trial.meta_file}: steady_period: no period of at least {BLOCK_SECONDS:g} s "
                f"lies within the data ({t[0]:g}-{t[-1]:g} s): expected periods inside it")
        raise DataFormatError(f"{trial.signal_file}: no steady-turning period of at least "
                              f"{BLOCK_SECONDS:g} s found in the trial's direction "
                              f"({trial.meta.direction}) near its nominal radius "
                              f"({trial.meta.nominal_radius:g} m): give steady_period tables in "
                              f"{trial.meta_file.name}")  # fmt: skip
    return blocks

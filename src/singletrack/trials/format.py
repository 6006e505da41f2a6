"""The instrumented-bicycle trial format, version 1 (docs/trial-format.md).

A trial is ``NAME.csv`` or ``NAME.parquet`` (signals, one row per sample) with ``NAME.toml``
(metadata) beside it. :func:`read_trial` reads and validates one; :func:`find_trials` pairs
the files of a folder and reports those that do not pair. Every error names the file, the
column or key, and what was expected (:class:`~singletrack.errors.DataFormatError`).
"""

from __future__ import annotations

import dataclasses
import math
import os
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from singletrack.errors import DataFormatError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = [
    "FORMAT",
    "SIGNAL_COLUMNS",
    "Trial",
    "TrialBicycle",
    "TrialMeta",
    "find_trials",
    "read_trial",
    "write_trial",
]

FORMAT = "singletrack-trial/1"
#: Required signal columns and their units (extra columns are allowed and ignored).
SIGNAL_COLUMNS = {
    "time": "s", "steer_torque": "N m", "steer_angle": "deg", "wheel_pulse": "0 or 1",
    "acc_1": "m/s^2", "acc_2": "m/s^2", "acc_3": "m/s^2",
    "gyro_1": "rad/s", "gyro_2": "rad/s", "gyro_3": "rad/s",
}  # fmt: skip
LEAN_CONDITIONS = ("normal", "into", "out")


@dataclasses.dataclass(frozen=True)
class TrialBicycle:
    """``[bicycle]``: SI lengths, angles in degrees as in the file."""

    wheelbase: float
    head_angle: float
    trail: float
    front_wheel_radius: float
    front_wheel_circumference: float
    seat_tube_angle: float
    torque_sensor_stiffness: float  # N m/deg


@dataclasses.dataclass(frozen=True)
class TrialMeta:
    """The metadata of a trial (``NAME.toml``)."""

    id: str
    subject: str
    nominal_radius: float
    direction: str  # "cw" or "ccw"
    speed_condition: str
    lean_condition: str  # "normal", "into" or "out"
    bicycle: TrialBicycle
    front_load: float
    rear_load: float
    steady_periods: tuple[tuple[float, float], ...] = ()

    @property
    def turn_sign(self) -> int:
        """+1 for a counter-clockwise (left) turn, -1 for clockwise, in ISO axes."""
        return 1 if self.direction == "ccw" else -1


@dataclasses.dataclass(frozen=True)
class Trial:
    """A validated trial: metadata, the signals as float arrays by column, and the files."""

    meta: TrialMeta
    signals: Mapping[str, np.ndarray]
    signal_file: Path
    meta_file: Path


def _number(table: Mapping[str, Any], key: str, src: str, where: str) -> float:
    if key not in table:
        raise DataFormatError(f"{src}: missing key {where}{key}: expected a number")
    v = table[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise DataFormatError(f"{src}: {where}{key} = {v!r}: expected a finite number")
    return float(v)


def _text(table: Mapping[str, Any], key: str, src: str, where: str) -> str:
    if key not in table:
        raise DataFormatError(f"{src}: missing key {where}{key}: expected a string")
    v = table[key]
    if not isinstance(v, str) or not v:
        raise DataFormatError(f"{src}: {where}{key} = {v!r}: expected a non-empty string")
    return v


def _table(data: Mapping[str, Any], key: str, src: str) -> Mapping[str, Any]:
    if key not in data:
        raise DataFormatError(f"{src}: missing table [{key}]: expected the trial-format keys")
    t = data[key]
    if not isinstance(t, dict):
        raise DataFormatError(f"{src}: {key} = {t!r}: expected a table [{key}]")
    return t


def read_meta(path: str | os.PathLike[str]) -> TrialMeta:
    """Read and validate ``NAME.toml``."""
    path = Path(path)
    src = str(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise DataFormatError(f"{src}: cannot read the file ({exc.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise DataFormatError(f"{src}: not valid TOML: {exc}") from None
    if "format" not in data:
        raise DataFormatError(f"{src}: missing key format: expected format = {FORMAT!r}")
    if data["format"] != FORMAT:
        raise DataFormatError(f"{src}: format = {data['format']!r}: expected {FORMAT!r}")
    t, b, lo = (_table(data, k, src) for k in ("trial", "bicycle", "loads"))
    direction = _text(t, "direction", src, "trial.")
    if direction not in ("cw", "ccw"):
        raise DataFormatError(f"{src}: trial.direction = {direction!r}: expected 'cw' or 'ccw'")
    lean = _text(t, "lean_condition", src, "trial.")
    if lean not in LEAN_CONDITIONS:
        raise DataFormatError(f"{src}: trial.lean_condition = {lean!r}: expected one of "
                              f"{', '.join(LEAN_CONDITIONS)}")  # fmt: skip
    radius = _number(t, "nominal_radius", src, "trial.")
    bike = TrialBicycle(*(_number(b, k, src, "bicycle.") for k in (
        "wheelbase", "head_angle", "trail", "front_wheel_radius", "front_wheel_circumference",
        "seat_tube_angle", "torque_sensor_stiffness")))  # fmt: skip
    checks = (
        ("trial.nominal_radius", radius, radius > 0, "a positive radius (m)"),
        ("bicycle.wheelbase", bike.wheelbase, bike.wheelbase > 0, "a positive length (m)"),
        ("bicycle.head_angle", bike.head_angle, 45 <= bike.head_angle <= 90,
         "an angle in [45, 90] deg"),
        ("bicycle.trail", bike.trail, abs(bike.trail) < bike.wheelbase, "|trail| < wheelbase"),
        ("bicycle.front_wheel_radius", bike.front_wheel_radius, bike.front_wheel_radius > 0,
         "a positive length (m)"),
        ("bicycle.front_wheel_circumference", bike.front_wheel_circumference,
         bike.front_wheel_circumference > 0, "a positive length (m)"),
        ("bicycle.seat_tube_angle", bike.seat_tube_angle, 0 <= bike.seat_tube_angle < 90,
         "an angle in [0, 90) deg from vertical"),
        ("bicycle.torque_sensor_stiffness", bike.torque_sensor_stiffness,
         bike.torque_sensor_stiffness > 0, "a positive stiffness (N m/deg)"),
    )  # fmt: skip
    front, rear = _number(lo, "front", src, "loads."), _number(lo, "rear", src, "loads.")
    checks += (("loads.front", front, front > 0, "a positive load (N)"),
               ("loads.rear", rear, rear > 0, "a positive load (N)"))  # fmt: skip
    for where, value, ok, expected in checks:
        if not ok:
            raise DataFormatError(f"{src}: {where} = {value!r}: expected {expected}")
    periods = []
    raw_periods = data.get("steady_period", [])
    if not isinstance(raw_periods, list):
        raise DataFormatError(f"{src}: steady_period = {raw_periods!r}: expected [[steady_period]] "
                              "tables with start and end (s)")  # fmt: skip
    for k, p in enumerate(raw_periods):
        if not isinstance(p, dict):
            raise DataFormatError(f"{src}: steady_period[{k}]: expected a table with start, end")
        start = _number(p, "start", src, f"steady_period[{k}].")
        end = _number(p, "end", src, f"steady_period[{k}].")
        if not end > start:
            raise DataFormatError(f"{src}: steady_period[{k}]: end {end} <= start {start}: "
                                  "expected end > start (s)")  # fmt: skip
        periods.append((start, end))
    return TrialMeta(
        id=_text(t, "id", src, "trial."), subject=_text(t, "subject", src, "trial."),
        nominal_radius=radius, direction=direction,
        speed_condition=_text(t, "speed_condition", src, "trial."), lean_condition=lean,
        bicycle=bike, front_load=front, rear_load=rear, steady_periods=tuple(periods),
    )  # fmt: skip


def read_signals(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Read and validate ``NAME.csv`` or ``NAME.parquet``: the required columns as float64."""
    path = Path(path)
    src = str(path)
    try:
        if path.suffix.lower() == ".parquet":
            frame = pd.read_parquet(path)
        elif path.suffix.lower() == ".csv":
            frame = pd.read_csv(path, sep=",", decimal=".")
        else:
            raise DataFormatError(f"{src}: expected a .csv or .parquet signal file")
    except DataFormatError:
        raise
    except (OSError, ValueError, pd.errors.ParserError) as exc:
        raise DataFormatError(f"{src}: cannot read the signals ({exc})") from None
    missing = [c for c in SIGNAL_COLUMNS if c not in frame.columns]
    if missing:
        raise DataFormatError(f"{src}: missing column(s) {', '.join(missing)}: expected the "
                              f"columns {', '.join(SIGNAL_COLUMNS)}")  # fmt: skip
    out = {}
    parquet = path.suffix.lower() == ".parquet"
    for column, unit in SIGNAL_COLUMNS.items():
        series = frame[column]
        if parquet:
            # the spec: float64 columns (wheel_pulse may be integer or boolean)
            allowed = (pd.api.types.is_float_dtype(series)
                       or (column == "wheel_pulse" and (pd.api.types.is_integer_dtype(series)
                                                        or pd.api.types.is_bool_dtype(series))))  # fmt: skip
            if not allowed:
                raise DataFormatError(f"{src}: column {column} has type {series.dtype}: expected "
                                      "float64" + (" (or integer/boolean)" if column == "wheel_pulse"
                                                   else ""))  # fmt: skip
        values = pd.to_numeric(series, errors="coerce").to_numpy(dtype=float)
        bad = ~np.isfinite(values)
        if bad.any():
            row = int(np.argmax(bad))
            where = f"line {row + 2}" if not parquet else f"row {row + 1}"
            raise DataFormatError(f"{src}: column {column}, {where}: {str(series.iloc[row])!r}: "
                                  f"expected a finite number ({unit})")  # fmt: skip
        out[column] = values
    if len(out["time"]) < 2 or not np.all(np.diff(out["time"]) > 0):
        row = int(np.argmax(np.diff(out["time"]) <= 0)) + 2 if len(out["time"]) >= 2 else 1
        where = f"line {row + 1}" if not parquet else f"row {row}"
        raise DataFormatError(f"{src}: column time, {where}: expected strictly increasing "
                              "sample times (s), at least two samples")  # fmt: skip
    pulse = out["wheel_pulse"]
    if not np.all((pulse == 0) | (pulse == 1)):
        row = int(np.argmax((pulse != 0) & (pulse != 1)))
        where = f"line {row + 2}" if not parquet else f"row {row + 1}"
        raise DataFormatError(f"{src}: column wheel_pulse, {where}: {float(pulse[row]):g}: "
                              "expected 0 or 1")  # fmt: skip
    return out


def _with(base: Path, suffix: str) -> Path:
    return base.parent / f"{base.name}{suffix}"


def _find(base: Path, suffix: str) -> Path | None:
    """``base`` + ``suffix`` in any letter case (``.CSV`` pairs like ``.csv``)."""
    exact = _with(base, suffix)
    if exact.exists():
        return exact
    if base.parent.is_dir():
        for p in base.parent.iterdir():
            if p.stem == base.name and p.suffix.lower() == suffix:
                return p
    return None


def read_trial(stem: str | os.PathLike[str]) -> Trial:
    """The trial ``STEM.toml`` with ``STEM.csv`` or ``STEM.parquet`` (``stem`` may name any of
    them)."""
    stem = Path(stem)
    # names may contain dots (S1-R09.14-...): add suffixes to the name, never with_suffix
    base = stem.with_suffix("") if stem.suffix.lower() in (".csv", ".parquet", ".toml") else stem
    meta_file = _find(base, ".toml") or _with(base, ".toml")
    signal_files = [p for p in (_find(base, ".csv"), _find(base, ".parquet")) if p is not None]
    if not meta_file.exists():
        raise DataFormatError(f"{meta_file}: missing: a trial needs NAME.toml beside its signals")
    if len(signal_files) != 1:
        raise DataFormatError(f"{base}: expected exactly one of {base.name}.csv or "
                              f"{base.name}.parquet, found {len(signal_files)}")  # fmt: skip
    return Trial(read_meta(meta_file), read_signals(signal_files[0]), signal_files[0], meta_file)


def find_trials(folder: str | os.PathLike[str]) -> tuple[list[Path], list[str]]:
    """The trial stems of a folder (sorted) and a message for every file that does not pair."""
    folder = Path(folder)
    if not folder.is_dir():
        raise DataFormatError(f"{folder}: expected a folder of trials")
    by_stem: dict[str, set[str]] = {}
    for p in folder.iterdir():
        if p.is_file() and p.suffix.lower() in (".csv", ".parquet", ".toml"):
            by_stem.setdefault(p.stem, set()).add(p.suffix.lower())
    stems, problems = [], []
    for stem, kinds in sorted(by_stem.items()):
        signals = kinds & {".csv", ".parquet"}
        if ".toml" not in kinds:
            problems.append(f"{folder / stem}{sorted(signals)[0]}: no {stem}.toml beside it")
        elif not signals:
            problems.append(f"{folder / stem}.toml: no {stem}.csv or {stem}.parquet beside it")
        elif len(signals) == 2:
            problems.append(f"{folder / stem}: both .csv and .parquet: expected one")
        else:
            stems.append(folder / stem)
    return stems, problems


def write_trial(stem: str | os.PathLike[str], meta: TrialMeta, signals: Mapping[str, Any],
                signal_format: str = "csv") -> tuple[Path, Path]:  # fmt: skip
    """Write a trial in the format (used for synthetic trials); returns (signals, metadata)."""
    import tomli_w

    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    frame = pd.DataFrame({k: np.asarray(signals[k]) for k in SIGNAL_COLUMNS})
    sig = _with(stem, f".{signal_format}")
    if signal_format == "parquet":
        frame.to_parquet(sig, index=False)
    else:
        frame.to_csv(sig, index=False, float_format="%.9g")
    b = meta.bicycle
    doc: dict[str, Any] = {
        "format": FORMAT,
        "trial": {"id": meta.id, "subject": meta.subject, "nominal_radius": meta.nominal_radius,
                  "direction": meta.direction, "speed_condition": meta.speed_condition,
                  "lean_condition": meta.lean_condition},
        "bicycle": dataclasses.asdict(b),
        "loads": {"front": meta.front_load, "rear": meta.rear_load},
    }  # fmt: skip
    if meta.steady_periods:
        doc["steady_period"] = [{"start": s, "end": e} for s, e in meta.steady_periods]
    toml = _with(stem, ".toml")
    toml.write_text(tomli_w.dumps(doc), encoding="utf-8")
    return sig, toml

"""Reading and writing vehicle parameter files.

Two formats:

* singletrack TOML: top-level ``name``, ``description``, ``source``, ``notes``, a
  ``[benchmark]`` table with the 25 parameters (SI, radians, z down) and an optional
  ``[uncertainty]`` table with the same keys.
* BicycleParameters ``*Benchmark.txt``: one ``name = value+/-uncertainty`` per line.

Every error names the file, and the line or field, and what was expected.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

import tomli_w

from singletrack import files
from singletrack.errors import DataFormatError, ParameterError
from singletrack.vehicles.parameters import BENCHMARK_PARAMETER_NAMES, BenchmarkParameters

__all__ = [
    "TXT_EXTRAS",
    "read_benchmark_txt",
    "read_rider_txt",
    "read_toml",
    "read_vehicle_file",
    "write_toml",
]

_TOP_KEYS = {"name", "description", "source", "notes", "convention", "benchmark", "uncertainty"}
_LINE = re.compile(r"^\s*([A-Za-z][A-Za-z0-9_]*)\s*=\s*([^#]*?)\s*(?:#.*)?$")


def read_toml(path: str | os.PathLike[str], waive: tuple[str, ...] = ()) -> BenchmarkParameters:
    """Read a singletrack vehicle TOML file.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from singletrack.vehicles import load_vehicle
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "bike.toml"
    >>> write_toml(load_vehicle("benchmark"), f)
    >>> read_toml(f)["lam"] == load_vehicle("benchmark")["lam"]
    True
    """
    path = Path(path)
    data = files.read_toml(path)
    unknown = sorted(set(data) - _TOP_KEYS)
    if unknown:
        raise ParameterError(
            f"{path}: unknown top-level key(s) {unknown}: expected some of {sorted(_TOP_KEYS)}"
        )
    convention = data.get("convention", "meijaard2007")
    if convention != "meijaard2007":
        raise ParameterError(
            f"{path}: field 'convention' = {convention!r}: expected 'meijaard2007' (z down)"
        )
    table = data.get("benchmark")
    if not isinstance(table, dict):
        raise ParameterError(f"{path}: missing table [benchmark] with the 25 parameters")
    table = {key: benchmark_value(value, f"benchmark.{key}", str(path))
             for key, value in table.items()}  # fmt: skip
    unc = data.get("uncertainty", {})
    if not isinstance(unc, dict):
        raise ParameterError(f"{path}: 'uncertainty' = {unc!r}: expected a table of the "
                             "parameters' uncertainties")  # fmt: skip
    for key, value in unc.items():
        if key not in BENCHMARK_PARAMETER_NAMES:
            raise ParameterError(f"{path}: unknown field 'uncertainty.{key}': expected one of "
                                 f"{', '.join(BENCHMARK_PARAMETER_NAMES)}")  # fmt: skip
        files.check_number(value, f"field 'uncertainty.{key}'", minimum=0,
                           maximum=BENCHMARK_MAGNITUDE, source=str(path))
    return BenchmarkParameters(
        values=table,
        name=str(data.get("name", path.stem)),
        description=str(data.get("description", "")),
        source=str(path),
        uncertainties={k: float(v) for k, v in unc.items()},
        notes=str(data.get("notes", "")),
        waived=tuple(waive),
    )


def write_toml(vehicle: BenchmarkParameters, path: str | os.PathLike[str]) -> None:
    """Write ``vehicle`` as singletrack TOML, atomically (no half-written file on failure)."""
    path = Path(path)
    doc: dict[str, Any] = {
        "name": vehicle.name,
        "description": vehicle.description,
        "convention": "meijaard2007",
    }
    if vehicle.notes:
        doc["notes"] = vehicle.notes
    doc["benchmark"] = {k: vehicle.values[k] for k in BENCHMARK_PARAMETER_NAMES}
    if vehicle.uncertainties:
        doc["uncertainty"] = dict(vehicle.uncertainties)
    _atomic_write(path, tomli_w.dumps(doc))


#: Largest magnitude accepted for any benchmark parameter or uncertainty (SI): far beyond any
#: vehicle (a motorcycle is a few hundred kg, its inertias a few hundred kg m^2), small enough
#: that the models' products of parameters cannot overflow.
BENCHMARK_MAGNITUDE = 1e6


def benchmark_value(value: Any, field: str, source: str) -> float:
    """A benchmark parameter as a float: finite, ``|value| <= BENCHMARK_MAGNITUDE``."""
    return files.check_number(value, f"field '{field}'", minimum=-BENCHMARK_MAGNITUDE,
                              maximum=BENCHMARK_MAGNITUDE, source=source)  # fmt: skip


def _read_text(path: Path) -> str:
    return files.read_text(path)


def _atomic_write(path: Path, text: str) -> None:
    files.atomic_write_text(path, text)


def _parse_number(text: str, path: Path, lineno: int, key: str) -> tuple[float, float]:
    nominal, _, unc = text.partition("+/-")
    try:
        value = float(nominal)
        uncertainty = float(unc) if unc.strip() else 0.0
    except ValueError:
        raise DataFormatError(
            f"{path}:{lineno}: field '{key}' = {text!r}: expected 'value' or 'value+/-uncertainty'"
        ) from None
    value = benchmark_value(value, key, f"{path}:{lineno}")
    files.check_number(uncertainty, f"field '{key}' uncertainty", minimum=0,
                       maximum=BENCHMARK_MAGNITUDE, source=f"{path}:{lineno}")  # fmt: skip
    return value, uncertainty


#: Fields BicycleParameters writes beside the 25: lateral offsets (must be 0 by symmetry),
#: the wheels' IRzz/IFzz (must equal IRxx/IFxx) and a fork (S) and handlebar (G) measured
#: separately, which BicycleParameters has already combined into H (kept as extras only).
_SPLIT_FORK = tuple(
    f"{prefix}{part}{suffix}"
    for part in "GS"
    for prefix, suffix in (
        ("m", ""),
        ("x", ""),
        ("z", ""),
        ("I", "xx"),
        ("I", "xz"),
        ("I", "yy"),
        ("I", "zz"),
    )
)
TXT_EXTRAS = ("yB", "yH", "IRzz", "IFzz", *_SPLIT_FORK)


def _check_txt_extras(values: dict[str, float], extras: dict[str, float], path: Path) -> None:
    for key in ("yB", "yH"):
        if key in extras and abs(extras[key]) > 1e-6:
            raise ParameterError(
                f"{path}: field '{key}' = {extras[key]:g}: expected 0 (the "
                "benchmark model needs a laterally symmetric bicycle)"
            )
    for zz, xx in (("IRzz", "IRxx"), ("IFzz", "IFxx")):
        if zz in extras and xx in values and abs(extras[zz] - values[xx]) > 1e-9 * abs(values[xx]):
            raise ParameterError(
                f"{path}: field '{zz}' = {extras[zz]:g}: expected {xx} = "
                f"{values[xx]:g} (an axisymmetric wheel)"
            )


def read_benchmark_txt(
    path: str | os.PathLike[str], waive: tuple[str, ...] = ()
) -> BenchmarkParameters:
    """Read a BicycleParameters ``<Name>Benchmark.txt`` file (``name = value+/-uncertainty``).

    The vehicle is named after the file: ``BrowserBenchmark.txt`` becomes ``browser``. The
    extra fields BicycleParameters writes (:data:`TXT_EXTRAS`) are checked and set aside.
    """
    path = Path(path)
    lines = _read_text(path).splitlines()
    values: dict[str, float] = {}
    uncertainties: dict[str, float] = {}
    for lineno, line in enumerate(lines, start=1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        match = _LINE.match(line)
        if not match:
            raise DataFormatError(
                f"{path}:{lineno}: cannot parse {line.strip()!r}: expected 'name = value+/-unc'"
            )
        key, text = match.groups()
        if key in values:
            raise DataFormatError(f"{path}:{lineno}: field '{key}' given twice")
        values[key], uncertainties[key] = _parse_number(text, path, lineno, key)
    extras = {k: values.pop(k) for k in TXT_EXTRAS if k in values}
    for k in extras:
        uncertainties.pop(k, None)
    _check_txt_extras(values, extras, path)
    stem = path.name.removesuffix(".txt").removesuffix("Benchmark") or path.stem
    return BenchmarkParameters(
        values=values,
        name=stem.lower(),
        description=f"BicycleParameters measured set '{stem}'",
        source=str(path),
        uncertainties=uncertainties,
        waived=tuple(waive),
    )


def read_vehicle_file(
    path: str | os.PathLike[str], waive: tuple[str, ...] = ()
) -> BenchmarkParameters:
    """Read a vehicle from ``.toml`` or ``*.txt`` (BicycleParameters) by its suffix."""
    path = Path(path)
    if path.suffix.lower() == ".toml":
        return read_toml(path, waive)
    if path.suffix.lower() == ".txt":
        return read_benchmark_txt(path, waive)
    raise DataFormatError(
        f"{path}: unknown vehicle file type {path.suffix!r}: expected .toml or *Benchmark.txt"
    )


RIDER_FIELDS = ("mB", "xB", "yB", "zB", "IBxx", "IBxz", "IByy", "IBzz")


def read_rider_txt(path: str | os.PathLike[str]) -> dict[str, float]:
    """Read a BicycleParameters rider file (``<Rider><Bicycle>Benchmark.txt``): the rider's mass,
    mass centre and inertia in the bicycle's benchmark frame (fields :data:`RIDER_FIELDS`)."""
    path = Path(path)
    values: dict[str, float] = {}
    lines = _read_text(path).splitlines()
    for lineno, line in enumerate(lines, start=1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        match = _LINE.match(line)
        if not match:
            raise DataFormatError(f"{path}:{lineno}: cannot parse {line.strip()!r}")
        key, text = match.groups()
        if key not in RIDER_FIELDS:
            raise ParameterError(
                f"{path}:{lineno}: unknown rider field '{key}': expected one "
                f"of {', '.join(RIDER_FIELDS)}"
            )
        values[key] = _parse_number(text, path, lineno, key)[0]
    missing = [k for k in RIDER_FIELDS if k not in values]
    if missing:
        raise ParameterError(f"{path}: missing rider field(s) {missing}")
    if values["mB"] <= 0:
        raise ParameterError(f"{path}: field 'mB' = {values['mB']:g}: expected a positive mass")
    return values

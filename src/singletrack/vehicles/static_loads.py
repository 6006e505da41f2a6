"""Geometry and static wheel loads: the view of a vehicle that the simple steady model takes.

Cain & Perkins's (2012) steady-turn model needs the wheelbase, the steer-axis tilt, the trail and the static
normal loads on the two wheels, nothing else (no inertias). :class:`StaticLoads` holds exactly
that, with any number of named **load cases** (rider and posture) and a default one. Any
benchmark bicycle converts with :func:`static_loads_from_benchmark`; the static loads follow
from its total mass ``mT``, mass-centre distance ``xT`` ahead of the rear contact, wheelbase ``w``
and gravity ``g``: ``F_zf = mT g xT / w`` and ``F_zr = mT g (w - xT) / w``.

Steady TOML format
------------------
A steady-kind file is marked by the top-level key ``kind = "steady"`` and has a ``[geometry]``
table and one ``[load_cases.<name>]`` table per load case. SI units and radians, except keys
ending in ``_deg`` (degrees)::

    kind = "steady"                  # required: marks this format
    name = "mtb-instrumented"        # optional (default: the file stem)
    description = "..."              # optional, one line
    source = "..."                   # optional, provenance
    notes = "..."                    # optional
    g = 9.81                         # optional, m/s^2 (default 9.81)
    default_load_case = "subject-1"  # required when there is more than one load case

    [geometry]
    wheelbase = 1.047                # m, > 0
    head_angle_deg = 72.0            # exactly one of: steer_axis_tilt (rad),
                                     #   steer_axis_tilt_deg, head_angle_deg
    trail = 0.058                    # m; exactly one of: trail, mechanical_trail, fork_offset
    front_wheel_radius = 0.3302      # m, >= 0 (needed with fork_offset)
    rear_wheel_radius = 0.3302       # m, >= 0
    mass_centre_height = 1.1         # m, optional (not used by the paper-000 model)

    [load_cases.subject-1]
    front = 267.0                    # N, static normal load on the front wheel
    rear = 508.0                     # N, static normal load on the rear wheel (sum > 0)
    description = "..."              # optional

:func:`write_steady_toml` writes ``steer_axis_tilt`` (rad) and ``trail`` (m), so a written file
reads back to the identical object. Every error names the file, the field, the value found and
the value expected.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import tomli_w

from singletrack.errors import ParameterError
from singletrack.vehicles.derived import derived_quantities
from singletrack.vehicles.geometry import (
    fork_offset_from_trail,
    head_angle_from_steer_axis_tilt,
    mechanical_trail,
    steer_axis_tilt_from_head_angle,
    trail_from_fork_offset,
    trail_from_mechanical_trail,
)
from singletrack.vehicles.parameters import BenchmarkParameters

__all__ = [
    "STEADY_KIND",
    "LoadCase",
    "StaticLoads",
    "SteadyVehicle",
    "is_steady_file",
    "read_steady_toml",
    "static_loads_from_benchmark",
    "steady_vehicle_from_benchmark",
    "write_steady_toml",
]

#: The value of the top-level ``kind`` key that marks a steady-kind vehicle file.
STEADY_KIND = "steady"

_TOP_KEYS = {
    "kind",
    "name",
    "description",
    "source",
    "notes",
    "g",
    "default_load_case",
    "geometry",
    "load_cases",
}
_TILT_KEYS = ("steer_axis_tilt", "steer_axis_tilt_deg", "head_angle_deg")
_TRAIL_KEYS = ("trail", "mechanical_trail", "fork_offset")
_GEOMETRY_KEYS = {
    "wheelbase",
    *_TILT_KEYS,
    *_TRAIL_KEYS,
    "front_wheel_radius",
    "rear_wheel_radius",
    "mass_centre_height",
}


@dataclasses.dataclass(frozen=True)
class LoadCase:
    """Static normal loads on the wheels (N) for one rider and posture.

    Both must be finite with a positive sum. A wheel load <= 0 is representable (a benchmark
    vehicle with its mass centre ahead of the front contact, like the two-mass-skate, has one);
    the steady model then reports every operating point as non-physical.
    """

    front: float
    rear: float
    description: str = ""

    @property
    def total(self) -> float:
        """Total weight, N."""
        return self.front + self.rear


def _number(value: Any, source: str, field: str, expected: str) -> float:
    from singletrack.files import check_number

    try:
        # |x| <= 1e6 in SI: far beyond any vehicle, and no overflow in the model's products
        return check_number(value, f"field '{field}'", minimum=-1e6, maximum=1e6, source=source)
    except ParameterError:
        raise ParameterError(f"{source}: field '{field}' = {value!r} is invalid: expected "
                             f"{expected} (finite, |value| <= 1e6)") from None  # fmt: skip


def _require(ok: bool, source: str, field: str, value: float, expected: str) -> None:
    if not ok:
        raise ParameterError(
            f"{source}: field '{field}' = {value:.6g} is invalid: expected {expected}"
        )


@dataclasses.dataclass(frozen=True)
class StaticLoads:
    """Geometry and static wheel loads of a single-track vehicle (SI units, radians).

    Parameters
    ----------
    name : str
    wheelbase : float
        ``l``, m.
    steer_axis_tilt : float
        ``eps`` from the vertical, rad (the head angle is ``pi/2 - eps``).
    trail : float
        ``t``, m, positive with the front contact behind the steer axis's ground point.
    front_wheel_radius, rear_wheel_radius : float
        m (0 allowed: point contacts, e.g. the two-mass-skate).
    load_cases : mapping of str to LoadCase
        Named static loads; at least one.
    default_load_case : str
        The case used when none is named; defaults to the only one when there is one.
    mass_centre_height : float or None
        m, optional; the paper-000 model does not need it.
    g : float
        Gravitational acceleration, m/s^2.

    Examples
    --------
    >>> import math
    >>> bike = StaticLoads("demo", 1.0, math.radians(18.0), 0.06, 0.33, 0.33,
    ...                      {"rider": LoadCase(300.0, 500.0)})
    >>> bike.loads()
    (300.0, 500.0)
    >>> round(math.degrees(bike.head_angle), 9), round(bike.mechanical_trail, 6)
    (72.0, 0.057063)
    """

    name: str
    wheelbase: float
    steer_axis_tilt: float
    trail: float
    front_wheel_radius: float
    rear_wheel_radius: float
    load_cases: Mapping[str, LoadCase]
    default_load_case: str = ""
    mass_centre_height: float | None = None
    g: float = 9.81
    description: str = ""
    source: str = ""
    notes: str = ""

    def __post_init__(self) -> None:
        src = self.source or self.name
        for field, expected in (
            ("wheelbase", "a positive length (m)"),
            ("steer_axis_tilt", "a tilt in (-pi/2, pi/2) rad"),
            ("trail", "a length (m)"),
            ("front_wheel_radius", "a non-negative radius (m)"),
            ("rear_wheel_radius", "a non-negative radius (m)"),
            ("g", "a positive gravitational acceleration (m/s^2)"),
        ):
            object.__setattr__(
                self, field, _number(getattr(self, field), src, f"geometry.{field}", expected)
            )
        _require(self.wheelbase > 0, src, "geometry.wheelbase", self.wheelbase, "a length > 0 m")
        _require(
            abs(self.steer_axis_tilt) < math.pi / 2,
            src,
            "geometry.steer_axis_tilt",
            self.steer_axis_tilt,
            "a tilt in (-pi/2, pi/2) rad",
        )
        for field in ("front_wheel_radius", "rear_wheel_radius"):
            value = getattr(self, field)
            _require(value >= 0, src, f"geometry.{field}", value, "a radius >= 0 m")
        _require(self.g > 0, src, "g", self.g, "a positive value (m/s^2)")
        if self.mass_centre_height is not None:
            h = _number(self.mass_centre_height, src, "geometry.mass_centre_height", "a height (m)")
            _require(h > 0, src, "geometry.mass_centre_height", h, "a height > 0 m")
            object.__setattr__(self, "mass_centre_height", h)
        if not self.load_cases:
            raise ParameterError(f"{src}: no load cases: expected at least one [load_cases.NAME]")
        cases: dict[str, LoadCase] = {}
        for key, case in self.load_cases.items():
            if not isinstance(case, LoadCase):
                raise ParameterError(
                    f"{src}: load case {key!r} = {case!r}: expected a LoadCase(front, rear)"
                )
            front = _number(case.front, src, f"load_cases.{key}.front", "a load in N")
            rear = _number(case.rear, src, f"load_cases.{key}.rear", "a load in N")
            # a wheel load <= 0 is kept (the two-mass-skate's rear wheel is held down by its
            # bilateral contact); the steady model reports such a case as non-physical per point
            _require(
                front + rear > 0,
                src,
                f"load_cases.{key}.rear",
                rear,
                f"a total weight front + rear > 0 N (front = {front:.6g} N)",
            )
            cases[str(key)] = LoadCase(front, rear, str(case.description))
        object.__setattr__(self, "load_cases", cases)
        default = self.default_load_case
        if not default:
            if len(cases) > 1:
                raise ParameterError(
                    f"{src}: field 'default_load_case' missing: expected one of {sorted(cases)} "
                    "(needed when there is more than one load case)"
                )
            default = next(iter(cases))
        if default not in cases:
            raise ParameterError(
                f"{src}: field 'default_load_case' = {default!r}: expected one of {sorted(cases)}"
            )
        object.__setattr__(self, "default_load_case", default)

    @property
    def head_angle(self) -> float:
        """Head angle from the ground, ``pi/2 - steer_axis_tilt``, rad."""
        return float(head_angle_from_steer_axis_tilt(self.steer_axis_tilt))

    @property
    def mechanical_trail(self) -> float:
        """Mechanical (normal) trail ``t cos(eps)``, m (Cain & Perkins (2012) Eq. 16)."""
        return float(mechanical_trail(self.trail, self.steer_axis_tilt))

    @property
    def fork_offset(self) -> float:
        """Fork offset (rake) ``r_f sin(eps) - t cos(eps)``, m (Cain & Perkins (2012) Eq. 15 inverted)."""
        return float(
            fork_offset_from_trail(self.front_wheel_radius, self.steer_axis_tilt, self.trail)
        )

    def load_case(self, name: str | None = None) -> LoadCase:
        """The named load case (the default one for ``None``)."""
        key = self.default_load_case if name is None else name
        if key not in self.load_cases:
            raise ParameterError(
                f"{self.name}: load case {key!r} is unknown: expected one of "
                f"{', '.join(self.load_cases)}"
            )
        return self.load_cases[key]

    def loads(self, name: str | None = None) -> tuple[float, float]:
        """``(F_zf, F_zr)`` of the named (or default) load case, N."""
        case = self.load_case(name)
        return case.front, case.rear

    def replace(self, **changes: Any) -> StaticLoads:
        """A new, validated vehicle with some fields changed."""
        return dataclasses.replace(self, **changes)


def static_loads_from_benchmark(
    bike: BenchmarkParameters, name: str | None = None
) -> StaticLoads:
    """The geometry and static loads of a benchmark parameter set, as one load case ``static``.

    Trail ``c``, tilt ``lam``, wheelbase ``w``, radii ``rF``, ``rR`` and ``g`` are taken as is;
    ``F_zf = mT g xT / w``, ``F_zr = mT g (w - xT) / w`` and ``mass_centre_height = -zT``
    (Meijaard et al. 2007, Eqs A1-A3). A mass centre outside the wheelbase gives a wheel load
    <= 0, which the steady model reports as non-physical.

    Examples
    --------
    >>> from singletrack.vehicles import load_vehicle
    >>> v = static_loads_from_benchmark(load_vehicle("benchmark"))
    >>> [round(x, 6) for x in v.loads()], round(sum(v.loads()), 6)  # 94 kg * 9.81 m/s^2
    ([309.303529, 612.836471], 922.14)
    """
    d = derived_quantities(bike)
    mT, xT, w, g = float(d["mT"]), float(d["xT"]), bike["w"], bike["g"]
    front, rear = mT * g * xT / w, mT * g * (w - xT) / w
    return StaticLoads(
        name=name or bike.name,
        wheelbase=w,
        steer_axis_tilt=bike["lam"],
        trail=bike["c"],
        front_wheel_radius=bike["rF"],
        rear_wheel_radius=bike["rR"],
        load_cases={"static": LoadCase(front, rear, "static loads of the benchmark parameter set")},
        default_load_case="static",
        mass_centre_height=float(d["h"]) if float(d["h"]) > 0 else None,
        g=g,
        description=bike.description,
        source=bike.source,
        notes=f"converted from the benchmark parameter set {bike.name!r}",
    )


def _read_toml_dict(path: Path) -> dict[str, Any]:
    from singletrack.files import read_toml

    return read_toml(path)


def is_steady_file(path: str | os.PathLike[str]) -> bool:
    """True if ``path`` is a TOML file with the top-level key ``kind = "steady"``."""
    path = Path(path)
    if path.suffix.lower() != ".toml":
        return False
    return _read_toml_dict(path).get("kind") == STEADY_KIND


def _one_of(table: Mapping[str, Any], keys: tuple[str, ...], src: str, what: str) -> str:
    given = [k for k in keys if k in table]
    if len(given) != 1:
        found = f"found {', '.join(given)}" if given else "found none"
        raise ParameterError(
            f"{src}: [geometry] {what}: expected exactly one of {', '.join(keys)} ({found})"
        )
    return given[0]


def read_steady_toml(path: str | os.PathLike[str]) -> StaticLoads:
    """Read a steady-kind vehicle TOML file (format in the module docstring).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "mtb.toml"
    >>> from singletrack.vehicles import load_vehicle
    >>> write_steady_toml(load_vehicle("mtb-instrumented").static_loads(), f)
    >>> read_steady_toml(f).loads("subject-2")
    (311.0, 556.0)
    """
    path = Path(path)
    src = str(path)
    data = _read_toml_dict(path)
    kind = data.get("kind")
    if kind != STEADY_KIND:
        raise ParameterError(
            f"{src}: field 'kind' = {kind!r}: expected {STEADY_KIND!r} for a steady-kind file"
        )
    unknown = sorted(set(data) - _TOP_KEYS)
    if unknown:
        raise ParameterError(
            f"{src}: unknown top-level key(s) {unknown}: expected some of {sorted(_TOP_KEYS)}"
        )
    geo = data.get("geometry")
    if not isinstance(geo, dict):
        raise ParameterError(f"{src}: missing table [geometry] (wheelbase, tilt, trail, radii)")
    unknown = sorted(set(geo) - _GEOMETRY_KEYS)
    if unknown:
        raise ParameterError(
            f"{src}: unknown [geometry] key(s) {unknown}: expected some of {sorted(_GEOMETRY_KEYS)}"
        )
    for key in ("wheelbase", "front_wheel_radius", "rear_wheel_radius"):
        if key not in geo:
            raise ParameterError(f"{src}: [geometry] missing field '{key}' (m)")
    num = {k: _number(v, src, f"geometry.{k}", "a number") for k, v in geo.items()}
    tilt_key = _one_of(geo, _TILT_KEYS, src, "steer-axis direction")
    if tilt_key == "steer_axis_tilt":
        eps = num[tilt_key]
    elif tilt_key == "steer_axis_tilt_deg":
        eps = math.radians(num[tilt_key])
    else:
        _require(
            0 < num[tilt_key] < 180,
            src,
            "geometry.head_angle_deg",
            num[tilt_key],
            "a head angle in (0, 180) deg",
        )
        eps = float(steer_axis_tilt_from_head_angle(math.radians(num[tilt_key])))
    _require(
        abs(eps) < math.pi / 2,
        src,
        f"geometry.{tilt_key}",
        num[tilt_key],
        "a steer-axis tilt within +-90 deg of the vertical",
    )
    trail_key = _one_of(geo, _TRAIL_KEYS, src, "trail")
    if trail_key == "trail":
        trail = num["trail"]
    elif trail_key == "mechanical_trail":
        trail = float(trail_from_mechanical_trail(num["mechanical_trail"], eps))
    else:
        trail = float(trail_from_fork_offset(num["front_wheel_radius"], eps, num["fork_offset"]))
    raw_cases = data.get("load_cases")
    if not isinstance(raw_cases, dict) or not raw_cases:
        raise ParameterError(
            f"{src}: missing [load_cases.NAME] tables: expected at least one, with 'front' and "
            "'rear' static normal loads in N"
        )
    cases: dict[str, LoadCase] = {}
    for key, table in raw_cases.items():
        if not isinstance(table, dict):
            raise ParameterError(
                f"{src}: field 'load_cases.{key}' = {table!r}: expected a table with front, rear"
            )
        extra = sorted(set(table) - {"front", "rear", "description"})
        if extra:
            raise ParameterError(
                f"{src}: unknown key(s) {extra} in [load_cases.{key}]: expected front, rear, "
                "description"
            )
        for wheel in ("front", "rear"):
            if wheel not in table:
                raise ParameterError(
                    f"{src}: [load_cases.{key}] missing field '{wheel}' (static normal load, N)"
                )
        cases[key] = LoadCase(
            _number(table["front"], src, f"load_cases.{key}.front", "a load in N"),
            _number(table["rear"], src, f"load_cases.{key}.rear", "a load in N"),
            str(table.get("description", "")),
        )
    g = _number(data.get("g", 9.81), src, "g", "a gravitational acceleration (m/s^2)")
    height = geo.get("mass_centre_height")
    return StaticLoads(
        name=str(data.get("name", path.stem)),
        wheelbase=num["wheelbase"],
        steer_axis_tilt=eps,
        trail=trail,
        front_wheel_radius=num["front_wheel_radius"],
        rear_wheel_radius=num["rear_wheel_radius"],
        load_cases=cases,
        default_load_case=str(data.get("default_load_case", "")),
        mass_centre_height=None if height is None else num["mass_centre_height"],
        g=g,
        description=str(data.get("description", "")),
        source=src,
        notes=str(data.get("notes", "")),
    )


def write_steady_toml(vehicle: StaticLoads, path: str | os.PathLike[str]) -> None:
    """Write ``vehicle`` as a steady-kind TOML file, atomically."""
    from singletrack.files import atomic_write_text

    doc: dict[str, Any] = {"kind": STEADY_KIND, "name": vehicle.name}
    if vehicle.description:
        doc["description"] = vehicle.description
    if vehicle.notes:
        doc["notes"] = vehicle.notes
    doc["g"] = vehicle.g
    doc["default_load_case"] = vehicle.default_load_case
    geometry: dict[str, float] = {
        "wheelbase": vehicle.wheelbase,
        "steer_axis_tilt": vehicle.steer_axis_tilt,
        "trail": vehicle.trail,
        "front_wheel_radius": vehicle.front_wheel_radius,
        "rear_wheel_radius": vehicle.rear_wheel_radius,
    }
    if vehicle.mass_centre_height is not None:
        geometry["mass_centre_height"] = vehicle.mass_centre_height
    doc["geometry"] = geometry
    cases: dict[str, dict[str, Any]] = {}
    for key, case in vehicle.load_cases.items():
        cases[key] = {"front": case.front, "rear": case.rear}
        if case.description:
            cases[key]["description"] = case.description
    doc["load_cases"] = cases
    atomic_write_text(Path(path), tomli_w.dumps(doc))


#: Former names (kept for other code; see CHANGELOG.md).
SteadyVehicle = StaticLoads
steady_vehicle_from_benchmark = static_loads_from_benchmark

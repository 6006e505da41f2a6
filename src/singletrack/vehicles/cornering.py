"""Vehicles for the steady-cornering trim: the benchmark's four bodies plus what cornering needs.

A :class:`CorneringVehicle` is a benchmark parameter set (rear wheel R, rear frame B with the
rigid rider and locked suspension, front frame H, front wheel F; benchmark axes, z down) and:

* toroidal tyres: ``rR``/``rF`` stay the wheels' rolling radii upright (centre to ground), and
  ``rear_crown_radius``/``front_crown_radius`` are the tyre cross-section radii rho (0 = knife
  edge, the benchmark); the torus's major radius is r - rho;
* a contact law per wheel (:mod:`singletrack.tyres.contact`);
* optionally the rider's upper body as its own body (excluded from B) that can lean about a
  longitudinal axis fixed in the rear frame, and aerodynamic drag and lift.

TOML format (``kind = "cornering"``)::

    kind = "cornering"
    name = "tourer"
    description = "..."
    [benchmark]            # the 25 parameters (B without the upper body if one is given)
    w = 1.414 ...
    [tyres]
    rear_crown_radius = 0.07
    front_crown_radius = 0.049
    rear = "no-slip"       # a name from tyres.contact.CONTACT_TYRES or a table:
    front = { model = "linear", c_alpha = 14.8, c_gamma = 1.37, pneumatic_trail = 0.03 }
    [upper_body]           # optional: mass, x, z (z down), Ixx, Iyy, Izz, Ixz, lean_axis_z
    [aero]                 # optional: drag_area (CdA, m^2), lift_area (ClA, m^2),
                           # air_density (kg/m^3), x, z (centre of pressure, z down)
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path
from typing import Any

import numpy as np

from singletrack import files
from singletrack.errors import ParameterError, SingletrackError
from singletrack.tyres.contact import ContactTyre, NoSlipContact, contact_tyre
from singletrack.vehicles.parameters import BenchmarkParameters

__all__ = [
    "Aerodynamics",
    "CorneringVehicle",
    "UpperBody",
    "is_cornering_file",
    "load_cornering_vehicle",
    "read_cornering_toml",
]


@dataclasses.dataclass(frozen=True)
class UpperBody:
    """The rider's upper body as its own rigid body (benchmark axes, z down; inertia about its
    mass centre). It leans by the trim's rider-lean angle about the rear frame's longitudinal
    axis through (x, lean_axis_z)."""

    mass: float
    x: float
    z: float
    Ixx: float
    Iyy: float
    Izz: float
    Ixz: float = 0.0
    lean_axis_z: float = 0.0

    def check(self, source: str) -> None:
        for field in ("mass", "Ixx", "Iyy", "Izz"):
            value = getattr(self, field)
            if not (np.isfinite(value) and value > 0):
                raise ParameterError(f"{source}: upper_body.{field} = {value!r}: expected > 0")
        if self.Ixx * self.Izz <= self.Ixz**2:
            raise ParameterError(f"{source}: upper_body.Ixz = {self.Ixz!r}: expected |Ixz| < "
                                 "sqrt(Ixx Izz) (positive definite inertia)")  # fmt: skip


@dataclasses.dataclass(frozen=True)
class Aerodynamics:
    """Drag D = rho CdA V^2 / 2 against the motion and lift L = rho ClA V^2 / 2 upward, both at
    the centre of pressure (x, z) of the rear frame (benchmark axes, z down)."""

    drag_area: float = 0.0
    lift_area: float = 0.0
    air_density: float = 1.2
    x: float = 0.0
    z: float = 0.0

    def check(self, source: str) -> None:
        if not (np.isfinite(self.drag_area) and self.drag_area >= 0):
            raise ParameterError(f"{source}: aero.drag_area = {self.drag_area!r}: expected >= 0")
        if not (np.isfinite(self.air_density) and self.air_density > 0):
            raise ParameterError(f"{source}: aero.air_density = {self.air_density!r}: "
                                 "expected > 0")  # fmt: skip
        if not np.isfinite(self.lift_area):
            raise ParameterError(f"{source}: aero.lift_area: expected a finite number")


@dataclasses.dataclass(frozen=True)
class CorneringVehicle:
    """A vehicle for :func:`singletrack.steady.trim` (see the module docstring)."""

    bicycle: BenchmarkParameters
    rear_crown_radius: float = 0.0
    front_crown_radius: float = 0.0
    rear_tyre: ContactTyre = dataclasses.field(default_factory=NoSlipContact)
    front_tyre: ContactTyre = dataclasses.field(default_factory=NoSlipContact)
    upper_body: UpperBody | None = None
    aero: Aerodynamics | None = None
    name: str = ""
    description: str = ""
    source: str = ""

    def __post_init__(self) -> None:
        src = self.source or self.name or self.bicycle.name
        for field, radius in (("rear_crown_radius", "rR"), ("front_crown_radius", "rF")):
            rho = getattr(self, field)
            r = self.bicycle[radius]
            if not r > 0:
                raise ParameterError(f"{src}: {radius} = {r!r}: the cornering trim needs wheels "
                                     "of positive radius (a point-mass model such as the "
                                     "two-mass-skate has none)")  # fmt: skip
            if not (np.isfinite(rho) and 0 <= rho < r):
                raise ParameterError(f"{src}: tyres.{field} = {rho!r}: expected 0 <= crown "
                                     f"radius < wheel radius {radius} = {r}")  # fmt: skip
        if self.upper_body is not None:
            self.upper_body.check(src)
        if self.aero is not None:
            self.aero.check(src)
        if not self.name:
            object.__setattr__(self, "name", self.bicycle.name)

    @classmethod
    def from_benchmark(cls, bicycle: BenchmarkParameters, **changes: Any) -> CorneringVehicle:
        """A benchmark bicycle as a cornering vehicle: knife-edge wheels, no-slip tyres."""
        return cls(bicycle=bicycle, name=bicycle.name, description=bicycle.description,
                   source=bicycle.source, **changes)  # fmt: skip

    def replace(self, **changes: Any) -> CorneringVehicle:
        return dataclasses.replace(self, **changes)

    def rigid_bicycle(self) -> BenchmarkParameters:
        """The benchmark parameter set with the upper body (unleaned) merged into the rear
        frame B by the parallel-axis theorem: the whole vehicle as the benchmark's four bodies,
        e.g. for the linear model of a motorcycle with its rider.

        Examples
        --------
        >>> v = load_cornering_vehicle("sharp-limebeer-tourer")
        >>> round(v.rigid_bicycle()["mB"], 1), round(v.bicycle["mB"], 1)
        (254.1, 209.6)
        """
        if self.upper_body is None:
            return self.bicycle
        from singletrack.vehicles.motorcycles import Body, combine_bodies

        p, u = self.bicycle, self.upper_body
        frame = Body("B", p["mB"], p["xB"], p["zB"], p["IBxx"], p["IByy"], p["IBzz"], p["IBxz"])
        upper = Body("upper", u.mass, u.x, u.z, u.Ixx, u.Iyy, u.Izz, u.Ixz)
        both = combine_bodies([frame, upper], "B")
        return dataclasses.replace(p, values={
            **p.values, "mB": both.mass, "xB": both.x, "zB": both.z, "IBxx": both.Ixx,
            "IByy": both.Iyy, "IBzz": both.Izz, "IBxz": both.Ixz}, name=f"{p.name}+rider")  # fmt: skip

    @property
    def total_mass(self) -> float:
        from singletrack.vehicles.derived import derived_quantities

        m = float(derived_quantities(self.bicycle)["mT"])
        return m + (self.upper_body.mass if self.upper_body else 0.0)


def is_cornering_file(path: str | os.PathLike[str]) -> bool:
    """True if ``path`` is a readable TOML file with ``kind = "cornering"`` (False for any file
    that cannot be read: its own reader then says why)."""
    path = Path(path)
    if path.suffix.lower() != ".toml" or not path.exists():
        return False
    try:
        return files.read_toml(path).get("kind") == "cornering"
    except SingletrackError:
        return False


_TOP = {"kind", "name", "description", "source", "notes", "convention", "benchmark", "tyres",
        "upper_body", "aero"}  # fmt: skip
_TEXT_KEYS = ("kind", "name", "description", "source", "notes", "convention")


def _tyre_spec(spec: Any, where: str) -> Any:
    """A tyre given in a file: a law's name or a table of numbers (and ``model``)."""
    if isinstance(spec, str):
        return spec
    if not isinstance(spec, dict):
        raise ParameterError(f"{where} = {spec!r}: expected a tyre law name or a table "
                             '{model = "linear", c_alpha = ..., c_gamma = ...}')  # fmt: skip
    out: dict[str, Any] = {}
    for key, value in spec.items():
        if key == "model":
            if not isinstance(value, str):
                raise ParameterError(f"{where}.model = {value!r}: expected 'linear' or 'no-slip'")
            out[key] = value
        else:
            out[key] = files.check_number(value, f"{where}.{key}", minimum=-1e9, maximum=1e9)
    return out


def read_cornering_toml(path: str | os.PathLike[str]) -> CorneringVehicle:
    """Read a ``kind = "cornering"`` vehicle file (see the module docstring)."""
    from singletrack.vehicles.io import benchmark_value

    path = Path(path)
    src = str(path)
    data = files.read_toml(path)
    if data.get("kind") != "cornering":
        raise ParameterError(f"{path}: field 'kind' = {data.get('kind')!r}: expected 'cornering'")
    unknown = sorted(set(data) - _TOP)
    if unknown:
        raise ParameterError(f"{path}: unknown top-level key(s) {unknown}: expected some of "
                             f"{sorted(_TOP)}")  # fmt: skip
    for key in _TEXT_KEYS:
        if key in data and not isinstance(data[key], str):
            raise ParameterError(f"{path}: field '{key}' = {data[key]!r}: expected a string")
    table = data.get("benchmark")
    if not isinstance(table, dict):
        raise ParameterError(f"{path}: missing table [benchmark] with the 25 parameters")
    table = {k: benchmark_value(v, f"benchmark.{k}", src) for k, v in table.items()}
    bicycle = BenchmarkParameters(values=table, name=str(data.get("name", path.stem)),
                                  description=str(data.get("description", "")),
                                  source=str(path))  # fmt: skip
    tyres = data.get("tyres", {})
    if not isinstance(tyres, dict):
        raise ParameterError(f"{path}: field 'tyres' = {tyres!r}: expected a table [tyres] "
                             "(rear_crown_radius, front_crown_radius, rear, front)")  # fmt: skip
    known_tyre = {"rear_crown_radius", "front_crown_radius", "rear", "front"}
    bad = sorted(set(tyres) - known_tyre)
    if bad:
        raise ParameterError(f"{path}: unknown [tyres] field(s) {bad}: expected some of "
                             f"{sorted(known_tyre)}")  # fmt: skip
    crowns = {k: files.check_number(tyres.get(k, 0.0), f"field 'tyres.{k}'", minimum=0,
                                    maximum=10.0, unit="m", source=src)
              for k in ("rear_crown_radius", "front_crown_radius")}  # fmt: skip

    def section(name: str, cls: type) -> Any:
        if name not in data:
            return None
        if not isinstance(data[name], dict):
            raise ParameterError(f"{path}: field '{name}' = {data[name]!r}: expected a table "
                                 f"[{name}]")  # fmt: skip
        fields = {f.name for f in dataclasses.fields(cls)}
        extra = sorted(set(data[name]) - fields)
        if extra:
            raise ParameterError(f"{path}: unknown [{name}] field(s) {extra}: expected some of "
                                 f"{sorted(fields)}")  # fmt: skip
        values = {k: files.check_number(v, f"field '{name}.{k}'", minimum=-1e6, maximum=1e6,
                                        source=src) for k, v in data[name].items()}  # fmt: skip
        try:
            return cls(**values)
        except (TypeError, ValueError) as exc:
            raise ParameterError(f"{path}: [{name}]: {exc}") from None

    rear_spec = _tyre_spec(tyres.get("rear", "no-slip"), f"{path}: tyres.rear")
    front_spec = _tyre_spec(tyres.get("front", "no-slip"), f"{path}: tyres.front")
    return CorneringVehicle(
        bicycle=bicycle,
        rear_crown_radius=crowns["rear_crown_radius"],
        front_crown_radius=crowns["front_crown_radius"],
        rear_tyre=contact_tyre(rear_spec, "rear", f"{path}: tyres.rear"),
        front_tyre=contact_tyre(front_spec, "front", f"{path}: tyres.front"),
        upper_body=section("upper_body", UpperBody),
        aero=section("aero", Aerodynamics),
        name=str(data.get("name", path.stem)),
        description=str(data.get("description", "")),
        source=str(path),
    )


def _library_dir() -> Path:
    from importlib import resources

    return Path(str(resources.files("singletrack.vehicles") / "library"))


def cornering_catalogue() -> dict[str, Path]:
    """Built-in cornering vehicles (``library/*.toml`` with ``kind = "cornering"``)."""
    return {p.stem: p for p in sorted(_library_dir().glob("*.toml")) if is_cornering_file(p)}


def load_cornering_vehicle(
    name_or_path: str | os.PathLike[str], tyre: str | None = None
) -> CorneringVehicle:
    """A cornering built-in or file, or any benchmark vehicle (knife edges, no-slip tyres).

    ``tyre``, a contact-law name (``no-slip``, ``mf-mc``, ...), replaces both tyres.

    Examples
    --------
    >>> load_cornering_vehicle("benchmark").front_crown_radius
    0.0
    """
    v = _load_cornering(str(name_or_path))
    if tyre:
        v = v.replace(rear_tyre=contact_tyre(tyre, "rear", "--tyre"),
                      front_tyre=contact_tyre(tyre, "front", "--tyre"))  # fmt: skip
    return v


def _load_cornering(key: str) -> CorneringVehicle:
    catalogue = cornering_catalogue()
    if key in catalogue:
        v = read_cornering_toml(catalogue[key])
        return dataclasses.replace(v, source=f"built-in:{key}", name=key)
    if is_cornering_file(key):
        return read_cornering_toml(key)
    from singletrack.vehicles.library import load_vehicle

    return CorneringVehicle.from_benchmark(load_vehicle(key))


__all__ += ["cornering_catalogue"]

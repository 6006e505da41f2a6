"""Vehicles: one description (:class:`Vehicle`), its loaders, validation, the built-in library
and the views analyses take (benchmark parameters, static loads and geometry).

Modules: :mod:`~singletrack.vehicles.description` (the :class:`Vehicle`),
:mod:`~singletrack.vehicles.parameters` (the benchmark parameters and their validation),
:mod:`~singletrack.vehicles.static_loads` (geometry and static wheel loads),
:mod:`~singletrack.vehicles.library` (the catalogue and :func:`load_vehicle`),
:mod:`~singletrack.vehicles.io` (benchmark TOML and BicycleParameters files),
:mod:`~singletrack.vehicles.motorcycles` (lumping multibody motorcycle data),
:mod:`~singletrack.vehicles.geometry` (steering geometry), :mod:`~singletrack.vehicles.derived`,
:mod:`~singletrack.vehicles.rider`, :mod:`~singletrack.vehicles.rear_steered`.
"""

from singletrack.vehicles.derived import derived_quantities
from singletrack.vehicles.description import Aerodynamics, CorneringVehicle, UpperBody, Vehicle
from singletrack.vehicles.io import (
    read_benchmark_txt,
    read_rider_txt,
    read_toml,
    read_vehicle_file,
    write_toml,
)
from singletrack.vehicles.library import (
    as_benchmark,
    builtin_vehicles,
    load_cornering_vehicle,
    load_steady_vehicle,
    load_vehicle,
)
from singletrack.vehicles.parameters import (
    BENCHMARK_PARAMETER_NAMES,
    PARAMETER_UNITS,
    BenchmarkParameters,
    validate_parameters,
)
from singletrack.vehicles.rider import add_rider
from singletrack.vehicles.static_loads import (
    LoadCase,
    StaticLoads,
    SteadyVehicle,
    read_steady_toml,
    static_loads_from_benchmark,
    steady_vehicle_from_benchmark,
    write_steady_toml,
)

__all__ = [
    "BENCHMARK_PARAMETER_NAMES",
    "PARAMETER_UNITS",
    "Aerodynamics",
    "BenchmarkParameters",
    "CorneringVehicle",
    "LoadCase",
    "StaticLoads",
    "SteadyVehicle",
    "UpperBody",
    "Vehicle",
    "add_rider",
    "as_benchmark",
    "builtin_vehicles",
    "derived_quantities",
    "load_cornering_vehicle",
    "load_steady_vehicle",
    "load_vehicle",
    "read_benchmark_txt",
    "read_rider_txt",
    "read_steady_toml",
    "read_toml",
    "read_vehicle_file",
    "static_loads_from_benchmark",
    "steady_vehicle_from_benchmark",
    "validate_parameters",
    "write_steady_toml",
    "write_toml",
]

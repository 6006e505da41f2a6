"""singletrack: handling of single-track vehicles (bicycles and motorcycles).

The public API is flat and concept-named::

    >>> import singletrack as st
    >>> bike = st.load_vehicle("benchmark")
    >>> round(st.critical_speeds(bike).weave[0], 6)
    4.292383
"""

from __future__ import annotations

from singletrack.errors import (
    ConvergenceError,
    DataFormatError,
    ParameterError,
    SingletrackError,
    UnknownVehicleError,
)

# the flat API is imported on first use (PEP 562), so that ``import singletrack`` and
# ``singletrack --help`` do not pay for scipy, python-control or xarray
_LAZY = {
    **dict.fromkeys(("BenchmarkMatrices", "CriticalSpeeds", "EigenSweep", "ValidationModel",
                     "benchmark_matrices", "critical_speeds", "eigen_sweep", "state_space",
                     "validation_model"), "singletrack.linear"),
    **dict.fromkeys(("SteadyTurn", "steady_turn", "steady_turn_forward", "steady_turn_from_roll"),
                    "singletrack.steady"),
    **dict.fromkeys(("BENCHMARK_PARAMETER_NAMES", "BenchmarkParameters", "SteadyVehicle",
                     "builtin_vehicles", "derived_quantities", "load_steady_vehicle",
                     "load_vehicle", "read_benchmark_txt", "read_toml", "write_toml"),
                    "singletrack.vehicles"),
}  # fmt: skip


def __getattr__(name: str) -> object:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'singletrack' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


__version__ = "0.1.0"

__all__ = [
    "BENCHMARK_PARAMETER_NAMES",
    "BenchmarkMatrices",
    "BenchmarkParameters",
    "ConvergenceError",
    "CriticalSpeeds",
    "DataFormatError",
    "EigenSweep",
    "ParameterError",
    "SingletrackError",
    "SteadyTurn",
    "SteadyVehicle",
    "UnknownVehicleError",
    "ValidationModel",
    "benchmark_matrices",
    "builtin_vehicles",
    "critical_speeds",
    "derived_quantities",
    "eigen_sweep",
    "load_steady_vehicle",
    "load_vehicle",
    "read_benchmark_txt",
    "read_toml",
    "state_space",
    "steady_turn",
    "steady_turn_forward",
    "steady_turn_from_roll",
    "validation_model",
    "write_toml",
]

"""The exception hierarchy that every singletrack module raises.

The command line turns any :class:`SingletrackError` into one line on stderr and exit status 2.
Messages name the file, field or operating point, the value found and the value expected.
"""

from __future__ import annotations

__all__ = [
    "ConvergenceError",
    "DataFormatError",
    "MeasurementWarning",
    "ParameterError",
    "SingletrackError",
    "UnknownVehicleError",
]


class SingletrackError(Exception):
    """Base class of every error singletrack raises on purpose."""


class ParameterError(SingletrackError, ValueError):
    """A vehicle parameter is missing, unknown or physically invalid."""


class DataFormatError(SingletrackError, ValueError):
    """A file cannot be parsed in the format it claims."""


class UnknownVehicleError(SingletrackError, LookupError):
    """A vehicle name is neither built in nor a readable file."""


class ConvergenceError(SingletrackError, RuntimeError):
    """A numerical solve did not converge at a named operating point."""


class MeasurementWarning(UserWarning):
    """Measured data break a check that real measurements routinely break (the triangle
    inequality of principal moments): the computation goes on. ``strict=True`` (``--strict``
    on the command line) makes it a :class:`ParameterError`."""

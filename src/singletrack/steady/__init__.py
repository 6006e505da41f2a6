"""Steady turning: Cain & Perkins's (2012) simple model with rider lean (:mod:`singletrack.steady.simple`)
and its handling ratios (:mod:`singletrack.steady.ratios`)."""

from singletrack.steady.simple import (
    DEFAULT_MAX_STEER,
    QUANTITY_UNITS,
    STATUSES,
    SteadyTurn,
    steady_turn,
    steady_turn_forward,
    steady_turn_from_roll,
)

__all__ = [
    "DEFAULT_MAX_STEER",
    "QUANTITY_UNITS",
    "STATUSES",
    "SteadyTurn",
    "steady_turn",
    "steady_turn_forward",
    "steady_turn_from_roll",
]

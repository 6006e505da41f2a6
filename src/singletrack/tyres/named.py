"""Lateral tyre laws by name for the simple steady model, and a per-wheel pair from any tyre
specification (names from :mod:`singletrack.tyres.registry`)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from singletrack.errors import ParameterError
from singletrack.tyres.base import TyreModel
from singletrack.tyres.registry import TYRES, lateral_tyre

__all__ = ["TYRE_MODEL_NAMES", "TyreSpec", "tyre_model", "tyre_pair"]

#: The named lateral laws (Cain & Perkins 2012 Table 1) the simple steady model takes.
TYRE_MODEL_NAMES: tuple[str, ...] = tuple(n for n, e in TYRES.items() if e.lateral is not None)

#: A tyre specification: a name, one law for both wheels, or a (front, rear) pair of either.
TyreSpec = str | TyreModel | Sequence[str | TyreModel]


def tyre_model(name: str) -> TyreModel:
    """The named lateral law of Cain & Perkins (2012) Table 1 (``no-slip``, ``roland`` or
    ``cain2012-sharp``; former names such as ``idealized`` and ``sharp`` are accepted).

    Examples
    --------
    >>> tyre_model("cain2012-sharp").name
    'cain2012-sharp'
    >>> tyre_model("michelin")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    singletrack.errors.ParameterError: tyre: tyre 'michelin': expected one of no-slip, roland, ...
    """
    return lateral_tyre(name)


def tyre_pair(spec: Any) -> tuple[TyreModel, TyreModel]:
    """``(front, rear)`` tyre laws from a name, one law for both wheels, or a pair.

    Examples
    --------
    >>> [t.name for t in tyre_pair("roland")]
    ['roland', 'roland']
    >>> [t.name for t in tyre_pair(("cain2012-sharp", "no-slip"))]
    ['cain2012-sharp', 'no-slip']
    """
    if isinstance(spec, (str, TyreModel)):
        tyre = lateral_tyre(spec)
        return tyre, tyre
    if isinstance(spec, Sequence) and len(spec) == 2:
        return lateral_tyre(spec[0]), lateral_tyre(spec[1])
    raise ParameterError(
        f"tyres = {spec!r}: expected a tyre name, a TyreModel or a (front, rear) pair"
    )

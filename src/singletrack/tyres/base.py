"""The one protocol every tyre force law follows, and the result of its inverse.

Signs (ISO 8855 at the contact, or Cain & Perkins's (2012) turn-relative form): the lateral force ``F_y``,
slip angle ``alpha`` and camber ``gamma`` are positive toward the same side, so that a positive
slip or camber gives a positive force on a normal tyre. ``normal_load`` ``F_z`` is the (positive,
upward) ground reaction, N. Angles in radians.

Every method is vectorised: its arguments broadcast together, and each instance describes one
wheel's tyre (give a vehicle two instances for different front and rear tyres).
"""

from __future__ import annotations

import dataclasses
from typing import Any, Protocol, runtime_checkable

import numpy as np

__all__ = ["SlipSolution", "TyreModel", "broadcast_inputs", "empty_reasons"]


@dataclasses.dataclass(frozen=True)
class SlipSolution:
    """The slip angle a tyre needs for a lateral force, per point.

    ``slip`` (rad) is NaN exactly where ``ok`` is False, and there ``reason`` says why the law
    cannot give that force (``reason`` is ``""`` where ``ok``).
    """

    slip: np.ndarray
    ok: np.ndarray
    reason: np.ndarray


@runtime_checkable
class TyreModel(Protocol):
    """A lateral tyre force law ``F_y = F(alpha, gamma, F_z)`` and its inverse in ``alpha``.

    Implementations: :class:`~singletrack.tyres.Idealized` (no slip),
    :class:`~singletrack.tyres.Linear` (Cain & Perkins (2012) Eq. 10, Table 1). A Magic Formula law adds
    itself by providing the same four methods and a ``name``.
    """

    name: str

    def lateral_force(self, slip: Any, camber: Any, normal_load: Any) -> np.ndarray:
        """Lateral force (N) at slip ``alpha`` (rad), camber ``gamma`` (rad), load ``F_z`` (N)."""
        ...

    def slip_for_force(self, lateral_force: Any, camber: Any, normal_load: Any) -> SlipSolution:
        """The slip that gives ``lateral_force`` at this camber and load, or why none does."""
        ...

    def cornering_stiffness(self, normal_load: Any) -> np.ndarray:
        """``dF_y/dalpha`` at zero slip and camber, N/rad (``inf`` for the idealised tyre)."""
        ...

    def camber_stiffness(self, normal_load: Any) -> np.ndarray:
        """``dF_y/dgamma`` at zero slip and camber, N/rad."""
        ...


def broadcast_inputs(*arrays: Any) -> list[np.ndarray]:
    """Float arrays of one broadcast shape (a helper for implementations)."""
    return list(np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in arrays)))


def empty_reasons(shape: tuple[int, ...]) -> np.ndarray:
    """An empty reason array (object dtype, so that messages are never truncated)."""
    return np.full(shape, "", dtype=object)

"""Tyre contact laws for the full steady-cornering trim: forces and moments at each contact.

Axes (ISO 8855 wheel/contact axes): x along the wheel's heading on the ground (the intersection
of the wheel plane with the road), y to its left on the road, z up. Inputs, all vectorised:

* ``kappa``: longitudinal slip (positive when driving), dimensionless;
* ``alpha``: slip angle, positive when the contact slides to the *right* of the heading, so that
  a positive slip gives a positive (leftward) lateral force: alpha = -atan(v_y / v_x);
* ``gamma``: camber (inclination), positive when the wheel top leans to the left (+y), so that a
  positive camber gives a positive camber thrust;
* ``normal_load``: the upward ground reaction F_z (N); ``speed``: contact forward speed (m/s).

Outputs (:class:`ContactForces`): ``Fx``, ``Fy`` (N) and the moments about the contact point's
axes, ``Mz`` (aligning moment, N m, about the vertical: negative for a positive slip = aligning;
positive camber twisting torque turns the wheel toward its lean) and ``My`` (rolling resistance,
N m, about the contact y axis, opposing forward rolling: positive).

A law with ``no_slip = True`` has no lateral slip: its lateral force is a constraint reaction
that the trim solves for (alpha = 0), and only its ``Fx``, ``Mz`` and ``My`` come from the law.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Protocol, runtime_checkable

import numpy as np

from singletrack.errors import ParameterError
from singletrack.tyres.base import TyreModel, broadcast_inputs

__all__ = [
    "ContactForces",
    "ContactTyre",
    "LateralLawContact",
    "LinearContact",
    "NoSlipContact",
]

#: Longitudinal slip stiffness per unit load used when a law has none of its own, 1/(unit slip):
#: a load-proportional stiffness makes Cossalter et al.'s (2010) equal-slip braking split the braking force in
#: proportion to the normal loads.
DEFAULT_LONGITUDINAL_STIFFNESS = 15.0


@dataclasses.dataclass(frozen=True)
class ContactForces:
    """Contact forces (N) and moments (N m) in ISO contact axes."""

    Fx: np.ndarray
    Fy: np.ndarray
    Mz: np.ndarray
    My: np.ndarray


@runtime_checkable
class ContactTyre(Protocol):
    """A tyre law for the trim (see the module docstring for axes and signs)."""

    name: str
    no_slip: bool

    def contact_forces(self, kappa: Any, alpha: Any, gamma: Any, normal_load: Any,
                       speed: Any) -> ContactForces:  # fmt: skip
        """Forces and moments at the given slips, camber, load and speed."""
        ...

    def relaxation_length(self, normal_load: Any, speed: Any) -> np.ndarray:
        """Lateral relaxation length, m (NaN where the data give none; 0 without slip)."""
        ...


def _check_positive(name: str, field: str, value: float) -> None:
    if not (np.isfinite(value) and value >= 0):
        raise ParameterError(f"tyre {name!r}: {field} = {value!r}: expected a finite value >= 0")


@dataclasses.dataclass(frozen=True)
class NoSlipContact:
    """The idealised tyre: no lateral slip (the lateral force is a reaction), a linear
    load-proportional longitudinal law, optional rolling resistance ``My = f_r r N``.

    Examples
    --------
    >>> t = NoSlipContact()
    >>> float(t.contact_forces(0.01, 0.0, 0.2, 1000.0, 10.0).Fx)
    150.0
    """

    longitudinal_stiffness: float = DEFAULT_LONGITUDINAL_STIFFNESS
    rolling_resistance_arm: float = 0.0  # f_r times the rolling radius, m
    name: str = "no-slip"
    no_slip: bool = True

    def __post_init__(self) -> None:
        _check_positive(self.name, "longitudinal_stiffness", self.longitudinal_stiffness)
        _check_positive(self.name, "rolling_resistance_arm", self.rolling_resistance_arm)

    def relaxation_length(self, normal_load: Any = None, speed: Any = 0.0) -> np.ndarray:
        """0 m: a tyre without slip builds its force at once."""
        return np.zeros(np.broadcast_shapes(np.shape(normal_load), np.shape(speed)))

    def contact_forces(self, kappa: Any, alpha: Any, gamma: Any, normal_load: Any,
                       speed: Any) -> ContactForces:  # fmt: skip
        k, _, _, n, _ = broadcast_inputs(kappa, alpha, gamma, normal_load, speed)
        zero = np.zeros_like(k)
        return ContactForces(Fx=self.longitudinal_stiffness * n * k, Fy=zero, Mz=zero,
                             My=self.rolling_resistance_arm * n)  # fmt: skip


@dataclasses.dataclass(frozen=True)
class LinearContact:
    """A linear law with load-proportional coefficients (per newton of load)::

        Fy = N (c_alpha alpha + c_gamma gamma),   Mz = N (-t_p c_alpha alpha + c_twist gamma)

    ``t_p`` is the pneumatic trail (m), ``c_twist`` a twisting-torque coefficient (m/rad),
    ``rolling_resistance_arm`` f_r r (m); ``Fx = c_kappa N kappa``.

    Examples
    --------
    >>> t = LinearContact(c_alpha=14.325, c_gamma=1.0)   # Cain & Perkins (2012) Table 1, Sharp
    >>> float(t.contact_forces(0.0, 0.01, 0.1, 500.0, 5.0).Fy)
    121.625
    """

    c_alpha: float
    c_gamma: float
    pneumatic_trail: float = 0.0
    c_twist: float = 0.0
    rolling_resistance_arm: float = 0.0
    c_kappa: float = DEFAULT_LONGITUDINAL_STIFFNESS
    relaxation: float = np.nan  # lateral relaxation length, m, where the data give one
    name: str = "linear"
    no_slip: bool = False

    def relaxation_length(self, normal_load: Any = None, speed: Any = 0.0) -> np.ndarray:
        """The ``relaxation`` field, m (NaN: not given)."""
        return np.full(np.broadcast_shapes(np.shape(normal_load), np.shape(speed)),
                       self.relaxation)  # fmt: skip

    def __post_init__(self) -> None:
        for field in ("c_alpha", "c_kappa"):
            value = getattr(self, field)
            if not (np.isfinite(value) and value > 0):
                raise ParameterError(f"tyre {self.name!r}: {field} = {value!r}: expected > 0")
        for field in ("c_gamma", "pneumatic_trail", "c_twist", "rolling_resistance_arm"):
            if not np.isfinite(getattr(self, field)):
                raise ParameterError(f"tyre {self.name!r}: {field}: expected a finite number")

    def contact_forces(self, kappa: Any, alpha: Any, gamma: Any, normal_load: Any,
                       speed: Any) -> ContactForces:  # fmt: skip
        k, a, g, n, _ = broadcast_inputs(kappa, alpha, gamma, normal_load, speed)
        fy = n * (self.c_alpha * a + self.c_gamma * g)
        mz = n * (-self.pneumatic_trail * self.c_alpha * a + self.c_twist * g)
        return ContactForces(Fx=self.c_kappa * n * k, Fy=fy, Mz=mz,
                             My=self.rolling_resistance_arm * n)  # fmt: skip


@dataclasses.dataclass(frozen=True)
class LateralLawContact:
    """Any seed-000 lateral law (:class:`~singletrack.tyres.TyreModel`) used in the trim: its
    ``lateral_force`` gives Fy; no aligning or rolling moments; linear longitudinal law.
    An idealised law (infinite cornering stiffness) becomes :class:`NoSlipContact`."""

    law: TyreModel
    c_kappa: float = DEFAULT_LONGITUDINAL_STIFFNESS
    no_slip: bool = False

    @property
    def name(self) -> str:
        return self.law.name

    def contact_forces(self, kappa: Any, alpha: Any, gamma: Any, normal_load: Any,
                       speed: Any) -> ContactForces:  # fmt: skip
        k, a, g, n, _ = broadcast_inputs(kappa, alpha, gamma, normal_load, speed)
        fy = np.asarray(self.law.lateral_force(a, g, n), float)
        zero = np.zeros_like(k)
        return ContactForces(Fx=self.c_kappa * n * k, Fy=fy, Mz=zero, My=zero)

    def relaxation_length(self, normal_load: Any = None, speed: Any = 0.0) -> np.ndarray:
        return np.asarray(self.law.relaxation_length(normal_load, speed), float)  # type: ignore[attr-defined]

    @classmethod
    def wrap(cls, law: TyreModel) -> ContactTyre:
        if not np.all(np.isfinite(law.cornering_stiffness(1000.0))):
            return NoSlipContact(name=law.name)
        return cls(law)

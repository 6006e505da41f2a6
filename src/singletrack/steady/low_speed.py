"""Low-speed, large-radius limits of the steady-turn steering torque: T R as V -> 0, R -> inf.

Three closed forms, all for the rider's torque times the path radius (N m^2) in a turn to the
benchmark's positive side (a right turn, z down; ISO left-turn values are the same numbers, the
mirror and the axis flip cancelling):

* :func:`linear_zero_speed_torque_radius`: the linear benchmark's zero-speed steady relation,
  the roll row of ``g K0 q = [0, T]`` with the no-slip steer ``delta = w / (R cos(lam))``;
* :func:`karanam_chatterjee_eq13`: Karanam & Chatterjee's (Karanam & Chatterjee (2011)) Eq. (13) for a vehicle
  whose front assembly's mass centre is on the steer axis, as printed or with the sign of its
  lean term corrected (their Eq. (8) leans the frame the wrong way; see
  docs/reproduction-notes.md, Karanam & Chatterjee (2011));
* :func:`generalised_low_speed_torque_radius`: the same derivation with the front crown's
  contact migration under steer, ``e = t cos(psi) - r_f sin(psi)`` (what the full trim gives
  with toroidal tyres).

All three need the front assembly's mass on the steer axis (Coller's (2025) assumption A3) to agree
with one another; the linear relation holds for any benchmark bicycle with knife-edge wheels.
"""

from __future__ import annotations

import numpy as np

from singletrack.linear import benchmark_matrices
from singletrack.vehicles.derived import derived_quantities
from singletrack.vehicles.parameters import BenchmarkParameters

__all__ = [
    "generalised_low_speed_torque_radius",
    "karanam_chatterjee_eq13",
    "linear_zero_speed_torque_radius",
]


def linear_zero_speed_torque_radius(bike: BenchmarkParameters) -> float:
    """``T R`` from the roll row of ``g K0 q = [0, T]`` with ``delta = w / (R cos(lam))``.

    Examples
    --------
    >>> from singletrack.vehicles import load_vehicle
    >>> round(linear_zero_speed_torque_radius(load_vehicle("benchmark")), 4)
    -7.5733
    """
    m = benchmark_matrices(bike)
    K0 = m.K0
    return float(m.g * bike["w"] / np.cos(bike["lam"])
                 * (K0[1, 1] - K0[1, 0] * K0[0, 1] / K0[0, 0]))  # fmt: skip


def _mass_centre(bike: BenchmarkParameters) -> tuple[float, float, float]:
    d = derived_quantities(bike)
    return float(d["mT"]), float(d["xT"]), float(d["h"])


def karanam_chatterjee_eq13(bike: BenchmarkParameters, rf: float = 0.0, rr: float = 0.0,
                            as_printed: bool = False) -> float:  # fmt: skip
    """Karanam & Chatterjee (2011) Eq. (13) as the rider's torque times R (N m^2), the convention of
    this module.

    Eq. (13) is ``T = M g a t [L + sin(psi)]`` with ``L = a (t cos psi - rf sin psi) / (h P -
    a rf - (P - a) rr)`` (trail ``t``, tilt ``psi``, wheelbase ``P``, mass ``M``, mass centre
    ``(a, h)``). K&C derive ``T`` as the moment of the ground's contact force about the steer
    axis (their Eqs 10-12), which the rider balances: the rider's torque is ``-T``. The lean
    term ``L`` carries the lean of their Eq. (8), which has the wrong sign: at vanishing speed
    the steer moves the front contact out of the turn and the frame leans *outward* (the full
    trim shows it), so the corrected bracket is ``[-L + sin(psi)]``. ``as_printed=True`` keeps
    the printed ``+L``.

    Examples
    --------
    >>> from singletrack.balance.assumptions import apply_assumptions
    >>> from singletrack.vehicles import load_vehicle
    >>> bike = apply_assumptions(load_vehicle("benchmark"), ["A3"])
    >>> round(karanam_chatterjee_eq13(bike, as_printed=True), 4), round(karanam_chatterjee_eq13(bike), 4)
    (-8.5473, -7.0514)
    >>> round(linear_zero_speed_torque_radius(bike), 4)
    -7.0514
    """
    M, a, h = _mass_centre(bike)
    t, P, psi, g = bike["c"], bike["w"], bike["lam"], bike["g"]
    lean = a * (t * np.cos(psi) - rf * np.sin(psi)) / (h * P - a * rf - (P - a) * rr)
    ground_moment = M * g * a * t * ((lean if as_printed else -lean) + np.sin(psi))
    return float(-ground_moment)


def generalised_low_speed_torque_radius(bike: BenchmarkParameters, rf: float = 0.0,
                                        rr: float = 0.0) -> float:  # fmt: skip
    """``T R = M g a e / cos(psi) [a e / (h P - a rf - (P - a) rr) - sin(psi)]`` with
    ``e = t cos(psi) - rf sin(psi)``: steering an upright torus about the tilted axis also
    cambers it, so its contact moves sideways by ``e delta``, not ``t cos(psi) delta``.
    Equals :func:`karanam_chatterjee_eq13` (lean sign corrected) for ``rf = 0``.

    Examples
    --------
    >>> from singletrack.balance.assumptions import apply_assumptions
    >>> from singletrack.vehicles import load_vehicle
    >>> bike = apply_assumptions(load_vehicle("benchmark"), ["A3"])
    >>> round(generalised_low_speed_torque_radius(bike, rf=0.03, rr=0.05), 4)
    -6.2417
    """
    M, a, h = _mass_centre(bike)
    t, P, psi, g = bike["c"], bike["w"], bike["lam"], bike["g"]
    e = t * np.cos(psi) - rf * np.sin(psi)
    return float(M * g * a * e / np.cos(psi) * (a * e / (h * P - a * rf - (P - a) * rr)
                                                - np.sin(psi)))  # fmt: skip

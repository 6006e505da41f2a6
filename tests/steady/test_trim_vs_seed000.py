"""Issue 5 (d): under Cain & Perkins's (2012) assumptions (knife-edge wheels, no front-assembly mass, no
gyroscopic terms, small steer, idealised tyres) the full trim reproduces the simple
steady-turn model of Cain & Perkins (2012) (singletrack.steady.simple), except for one first-order effect
the simple model leaves out, derived and tested here.

The vehicle: the benchmark's total mass as one point mass at its mass centre on the rear
frame; massless front assembly and wheels (no spin inertia, so no gyroscopic torque).

What the simple model leaves out. Steering by delta about the tilted axis moves the front
contact sideways relative to the rear frame by t_c delta (t_c = c cos(eps), the normal trail).
The support line (the line through both contacts) turns, and under the mass centre (at x_T
from the rear contact, height h) it moves sideways by t_c delta x_T / w. In equilibrium the
mass centre's roll over the support line is atan(a_n / g) (Cain & Perkins (2012) Eq. 7); the rear frame's
roll is therefore smaller by

    d_phi = t_c x_T delta / (w h)       (first order in delta).

Cain & Perkins (2012) uses the frame roll in Eq. 7 and Eq. 9 (the front camber), so its front camber is too
large by d_phi, and its torque (Eq. 17), which is itself first order in delta
(T ~ -t_c F_zf delta sin(eps)), too large by the factor

    T_trim / T_cain2012 -> 1 - t_c x_T / (w h sin(eps))      (R -> infinity),

-9.6 % for the benchmark's geometry. Eq. 17 itself holds on the trim's own state.
"""

import numpy as np
import pytest

from singletrack.steady.simple import steady_turn
from singletrack.steady.trim import trim
from singletrack.vehicles import derived_quantities, load_vehicle
from singletrack.vehicles.description import CorneringVehicle
from singletrack.vehicles.parameters import BenchmarkParameters
from singletrack.vehicles.static_loads import steady_vehicle_from_benchmark

BENCH = load_vehicle("benchmark")
D = derived_quantities(BENCH)
MASSLESS = dict.fromkeys(("mR", "mF", "mH", "IRxx", "IRyy", "IFxx", "IFyy", "IHxx", "IHyy",
                          "IHzz", "IHxz", "IBxx", "IByy", "IBzz", "IBxz"), 0.0)  # fmt: skip
POINT = BenchmarkParameters(
    {**BENCH.as_dict(), **MASSLESS, "mB": float(D["mT"]), "xB": float(D["xT"]),
     "zB": float(D["zT"])},
    name="benchmark-point-mass", waived=("point_bodies",),
)  # fmt: skip
TRIM_VEHICLE = CorneringVehicle.from_benchmark(POINT)  # knife edges, no-slip contact
SIMPLE_VEHICLE = steady_vehicle_from_benchmark(POINT)  # idealised tyres by default
SPEEDS = np.array([2.0, 5.0, 10.0, 20.0])
T_C = POINT["c"] * np.cos(POINT["lam"])
X_T, H = float(D["xT"]), -float(D["zT"])


def close(actual, expected, rtol):
    """Element-wise relative agreement with a per-element tolerance."""
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    rel = np.abs(actual - expected) / np.abs(expected)
    assert np.all(rel <= rtol), (rel, rtol)


def both(radius):
    # the trim's ISO left turn (R > 0) is the simple model's turn-relative positive turn
    t = trim(TRIM_VEHICLE, SPEEDS, radius=radius)
    s = steady_turn(SIMPLE_VEHICLE, SPEEDS, radius)
    assert (t.status == "ok").all() and (s.status == "ok").all()
    return t, s


@pytest.mark.parametrize("radius", [100.0, 1000.0, 1.0e4])
def test_loads_forces_and_steer_agree(radius):
    t, s = both(radius)
    front, rear = t.tyres["front"], t.tyres["rear"]
    # Cain & Perkins (2012) keeps the static loads; the trim's shift by O(delta (delta + phi))
    tol = 2 * np.abs(s.steer) * (np.abs(s.steer) + np.abs(s.roll)) + 1e-9
    close(front["N"], s.front_normal_load, tol)
    close(rear["N"], s.rear_normal_load, tol)
    close(front["Fy"], s.front_lateral_force, tol)
    close(rear["Fy"], s.rear_lateral_force, tol)
    # steer: the same no-slip kinematics (Eqs 13-14); differences are second order in 1/R
    np.testing.assert_allclose(t.steer, s.steer, rtol=3e3 / radius**2 + 2e-7 * 1e4 / radius)
    np.testing.assert_allclose(t.ground_steer, s.ground_steer, rtol=3e3 / radius**2 + 2e-6)


@pytest.mark.parametrize("radius", [1000.0, 1.0e4])
def test_frame_roll_differs_by_the_support_line_shift(radius):
    t, s = both(radius)
    d_phi = T_C * X_T * s.steer / (POINT["w"] * H)
    tol = 2e-3 + 30 * s.roll**2  # the first-order form loses O(phi^2)
    close(t.roll - s.roll, d_phi, tol)  # both ISO: into the turn is -roll
    close(s.front_camber - t.tyres["front"]["gamma"], d_phi, tol)


def test_eq17_holds_on_the_trims_own_state():
    t, _ = both(1.0e4)
    f = t.tyres["front"]
    eq17 = T_C * f["Fy"] * np.cos(f["gamma"]) - T_C * f["N"] * np.sin(f["gamma"])
    np.testing.assert_allclose(t.steer_torque, eq17, rtol=1e-5)


def test_torque_ratio_tends_to_the_derived_factor():
    factor = 1.0 - T_C * X_T / (POINT["w"] * H * np.sin(POINT["lam"]))
    assert factor == pytest.approx(0.904, abs=1e-3)
    t, s = both(1.0e4)
    np.testing.assert_allclose(t.steer_torque / s.steer_torque, factor, rtol=2e-4)
    # and the simple model's own small-angle asymptote, T/a_n = -t_c F_zf l sin(eps) /
    # (u^2 cos(eps)) (issue 4 prints it without the 1/cos(eps) of delta = l/(R cos(eps)))
    an = SPEEDS**2 / 1.0e4
    Fzf = s.front_normal_load
    np.testing.assert_allclose(s.steer_torque / an,
                               -T_C * Fzf * POINT["w"] * np.tan(POINT["lam"]) / SPEEDS**2,
                               rtol=2e-3)  # fmt: skip

"""The rider's upper body leaning on its own (issue 5, item 1; Cain & Perkins's (2012) rider lean in the
full trim): the rear frame rolls so that the whole mass centre is balanced over the support
line, in straight running and in a turn, checked against a closed form for point masses."""

import dataclasses

import numpy as np
import pytest
from scipy.optimize import brentq

from singletrack.errors import ParameterError
from singletrack.steady.trim import COMPONENTS, trim
from singletrack.vehicles import derived_quantities, load_vehicle
from singletrack.vehicles.description import CorneringVehicle, UpperBody
from singletrack.vehicles.parameters import BenchmarkParameters

BENCH = load_vehicle("benchmark")
D = derived_quantities(BENCH)
M_FRAME, M_UPPER = 60.0, 34.0
H_FRAME, H_UPPER, H_AXIS = 0.70, 1.20, 0.90  # heights above the ground (m)
MASSLESS = dict.fromkeys(("mR", "mF", "mH", "IRxx", "IRyy", "IFxx", "IFyy", "IHxx", "IHyy",
                          "IHzz", "IHxz", "IBxx", "IByy", "IBzz", "IBxz"), 0.0)  # fmt: skip
FRAME = BenchmarkParameters({**BENCH.as_dict(), **MASSLESS, "mB": M_FRAME, "xB": 0.4,
                             "zB": -H_FRAME}, name="frame-point-mass",
                            waived=("point_bodies",))  # fmt: skip
TINY = 1e-9  # the upper body must have a positive-definite inertia; make it negligible
VEHICLE = CorneringVehicle.from_benchmark(FRAME).replace(
    upper_body=UpperBody(mass=M_UPPER, x=0.4, z=-H_UPPER, Ixx=TINY, Iyy=TINY, Izz=TINY,
                         lean_axis_z=-H_AXIS))  # fmt: skip


def balanced_roll(lean, a_over_g):
    """ISO roll phi of the frame for which the mass centre's lateral offset over its height is
    a_y / g (left turn positive), with the upper body leaned by ``lean`` (ISO) about the axis
    at H_AXIS: y = y_f cos(phi) - z_f sin(phi), z = y_f sin(phi) + z_f cos(phi)."""
    yf, zf = -(H_UPPER - H_AXIS) * np.sin(lean), H_AXIS + (H_UPPER - H_AXIS) * np.cos(lean)

    def offset(phi):
        y = -M_FRAME * H_FRAME * np.sin(phi) + M_UPPER * (yf * np.cos(phi) - zf * np.sin(phi))
        z = M_FRAME * H_FRAME * np.cos(phi) + M_UPPER * (yf * np.sin(phi) + zf * np.cos(phi))
        return y - a_over_g * z

    return brentq(offset, -1.2, 1.2, xtol=1e-15)


@pytest.mark.parametrize("lean_deg", [-10.0, -3.0, 3.0, 10.0])
def test_straight_running_with_a_leaning_rider(lean_deg):
    lean = np.radians(lean_deg)
    r = trim(VEHICLE, 4.0, lateral_acceleration=0.0, rider_lean=lean)
    assert r.status == "ok"
    assert float(r.roll) == pytest.approx(balanced_roll(lean, 0.0), abs=1e-10)
    assert abs(float(r.steer)) < 1e-10  # a straight path needs no steer
    # leaning the body right (positive ISO) rolls the frame left
    assert np.sign(float(r.roll)) == -np.sign(lean)


@pytest.mark.parametrize("lean_deg", [-5.0, 0.0, 5.0])
def test_turn_with_a_leaning_rider(lean_deg):
    # large radius: the steer (1e-4 rad) moves the support line negligibly (2e-6 rad of roll)
    lean, V, R = np.radians(lean_deg), 40.0, 1.0e4
    r = trim(VEHICLE, V, radius=R, rider_lean=lean)
    assert r.status == "ok"
    assert float(r.roll) == pytest.approx(balanced_roll(lean, V**2 / R / BENCH["g"]), abs=5e-6)


def test_leaning_into_the_turn_reduces_the_frame_roll_and_mirrors():
    lean = np.radians(np.array([-4.0, 0.0, 4.0]))  # ISO: negative leans left, into a left turn
    left = trim(VEHICLE, 6.0, radius=15.0, rider_lean=lean)
    right = trim(VEHICLE, 6.0, radius=-15.0, rider_lean=-lean)
    assert (left.status == "ok").all()
    roll = -left.roll  # leaning left is negative ISO roll
    assert roll[0] < roll[1] < roll[2]  # body in -> frame more upright; body out -> more roll
    np.testing.assert_allclose(right.roll, -left.roll, rtol=1e-10)
    np.testing.assert_allclose(right.steer_torque, -left.steer_torque, rtol=1e-8, atol=1e-12)
    total = -sum(left.components[k] for k in COMPONENTS)
    np.testing.assert_allclose(left.steer_torque, total, rtol=1e-9)


def test_upper_body_validation_names_the_field():
    bad = dataclasses.replace(VEHICLE.upper_body, mass=-1.0)
    with pytest.raises(ParameterError, match=r"upper_body\.mass"):
        VEHICLE.replace(upper_body=bad)


def test_lean_by_offset():
    # a sideways offset d of the upper body's mass centre (positive left) is the lean
    # asin(-d / l), l its height above the lean axis; straight running balances it as above
    arm = H_UPPER - H_AXIS
    for d in (-0.05, 0.08):
        by_offset = trim(VEHICLE, 4.0, lateral_acceleration=0.0, rider_offset=d)
        lean = np.arcsin(-d / arm)
        assert float(by_offset.rider_lean) == pytest.approx(lean, rel=1e-14)
        assert float(by_offset.roll) == pytest.approx(balanced_roll(lean, 0.0), abs=1e-10)
    with pytest.raises(ParameterError, match="rider_offset"):
        trim(VEHICLE, 4.0, lateral_acceleration=0.0, rider_offset=1.0)

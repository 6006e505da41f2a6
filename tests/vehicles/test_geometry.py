"""Front-end geometry (singletrack.vehicles.geometry): trail, fork offset, mechanical trail, and
the steer kinematics of Cain & Perkins (2012) Eqs 9 and 14, against drawn cases and an explicit rotation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from singletrack.errors import ParameterError
from singletrack.vehicles import geometry as geo

DEG = math.pi / 180


def _drawn_trail(r_f: float, eps: float, offset: float) -> tuple[float, float]:
    """The construction of Cain & Perkins (2012) Fig. 9 with vectors: contact at the origin, x forward, z up,
    axle at (0, r_f); the steer axis passes the axle at the offset, tilted back by eps. Returns
    (trail, mechanical trail): where the axis meets the ground, and the contact's distance from
    the axis line."""
    up = np.array([-math.sin(eps), math.cos(eps)])  # along the axis, upwards
    normal = np.array([math.cos(eps), math.sin(eps)])  # forward normal of the axis
    point = np.array([0.0, r_f]) - offset * normal  # a point of the axis
    s = point[1] / up[1]  # go down the axis to z = 0
    ground = point - s * up
    rel = -point  # contact (origin) relative to the axis point
    distance = abs(rel[0] * up[1] - rel[1] * up[0])
    return float(ground[0]), distance


def test_drawn_case_45_degrees():
    """A 45-deg axis through the axle of a 1 m wheel: trail 1 m, mechanical trail 1/sqrt(2) m."""
    assert geo.trail_from_fork_offset(1.0, math.pi / 4, 0.0) == pytest.approx(1.0, abs=1e-15)
    assert geo.mechanical_trail(1.0, math.pi / 4) == pytest.approx(1 / math.sqrt(2), abs=1e-15)
    assert _drawn_trail(1.0, math.pi / 4, 0.0)[0] == pytest.approx(1.0, abs=1e-15)


def test_drawn_case_3_4_5():
    """sin(eps) = 0.6, cos(eps) = 0.8, r_f = 0.5 m, offset 0.1 m: by hand
    t = (0.5 * 0.6 - 0.1) / 0.8 = 0.25 m and t_c = 0.25 * 0.8 = 0.2 m = r_f sin(eps) - l_R."""
    eps = math.asin(0.6)
    assert geo.trail_from_fork_offset(0.5, eps, 0.1) == pytest.approx(0.25, abs=1e-15)
    assert geo.mechanical_trail(0.25, eps) == pytest.approx(0.2, abs=1e-15)
    assert _drawn_trail(0.5, eps, 0.1) == pytest.approx((0.25, 0.2), abs=1e-15)


def test_vertical_axis_trail_is_minus_offset():
    """A vertical steer axis with the axle 40 mm ahead of it: the contact is 40 mm ahead of the
    axis's ground point, i.e. trail -40 mm."""
    assert geo.trail_from_fork_offset(0.35, 0.0, 0.04) == pytest.approx(-0.04, abs=1e-15)


@settings(max_examples=200, deadline=None)
@given(
    r_f=st.floats(0.05, 1.0),
    eps=st.floats(-60 * DEG, 60 * DEG),
    offset=st.floats(-0.2, 0.2),
)
def test_trail_formula_equals_the_construction(r_f, eps, offset):
    """t = (r_f sin eps - l_R)/cos eps and t_c = t cos eps equal the vector construction."""
    t, t_c = _drawn_trail(r_f, eps, offset)
    assert geo.trail_from_fork_offset(r_f, eps, offset) == pytest.approx(t, abs=1e-12)
    assert abs(geo.mechanical_trail(t, eps)) == pytest.approx(t_c, abs=1e-12)


@settings(max_examples=200, deadline=None)
@given(r_f=st.floats(0.05, 1.0), eps=st.floats(-80 * DEG, 80 * DEG), t=st.floats(-0.3, 0.3))
def test_round_trips(r_f, eps, t):
    offset = geo.fork_offset_from_trail(r_f, eps, t)
    assert geo.trail_from_fork_offset(r_f, eps, offset) == pytest.approx(t, abs=1e-12)
    t_c = geo.mechanical_trail(t, eps)
    assert geo.trail_from_mechanical_trail(t_c, eps) == pytest.approx(t, abs=1e-12)
    head = geo.head_angle_from_steer_axis_tilt(eps)
    assert geo.steer_axis_tilt_from_head_angle(head) == pytest.approx(eps, abs=1e-15)


def test_cain2012_bicycle_and_the_printed_eq15():
    """Cain & Perkins (2012) section 2.1.1: head angle 72 deg (eps = 18 deg), trail 58 mm, 26 in (660.4 mm)
    wheels. Our fork offset is 46.9 mm, a normal mountain-bike offset. The printed Eq. 15,
    t = (r_f cos(pi - eps) - l_R)/sin(pi - eps), gives a negative trail for that bicycle; with the
    head angle pi/2 - eps in place of pi - eps it is our formula."""
    eps = float(geo.steer_axis_tilt_from_head_angle(math.radians(72.0)))
    assert math.degrees(eps) == pytest.approx(18.0, abs=1e-12)
    r_f = 0.6604 / 2
    offset = float(geo.fork_offset_from_trail(r_f, eps, 0.058))
    assert offset == pytest.approx(0.046876, abs=1e-6)
    printed = (r_f * math.cos(math.pi - eps) - offset) / math.sin(math.pi - eps)
    assert printed < -0.5
    head = math.pi / 2 - eps
    assert (r_f * math.cos(head) - offset) / math.sin(head) == pytest.approx(0.058, abs=1e-15)


def test_benchmark_bicycle_offset():
    """Meijaard et al. (2007): c = 0.08 m, lam = pi/10, rF = 0.35 m; offset
    0.35 sin(pi/10) - 0.08 cos(pi/10) = 0.108156 - 0.076085 = 0.032071 m (by hand)."""
    assert geo.fork_offset_from_trail(0.35, math.pi / 10, 0.08) == pytest.approx(
        0.35 * math.sin(math.pi / 10) - 0.08 * math.cos(math.pi / 10), abs=1e-15
    )
    assert float(geo.fork_offset_from_trail(0.35, math.pi / 10, 0.08)) == pytest.approx(
        0.032071, abs=1e-6
    )


def _rotated_front_wheel(delta: float, phi: float, eps: float) -> tuple[float, float]:
    """Exact camber and ground steer by explicit rotations (scipy): x forward, y toward the
    turn centre, z up; the front wheel's spin axis (y) turned by delta about the steer axis
    (-sin eps, 0, cos eps), then the whole bicycle rolled by phi toward +y (a rotation of -phi
    about x). Pitch is neglected, as in Cain & Perkins (2012)."""
    axis = np.array([-math.sin(eps), 0.0, math.cos(eps)])
    spin = (
        Rotation.from_rotvec(-phi * np.array([1.0, 0, 0])) * Rotation.from_rotvec(delta * axis)
    ).apply([0.0, 1.0, 0.0])
    camber = math.asin(-spin[2])
    heading = np.cross(spin, [0.0, 0.0, 1.0])  # the wheel's rolling direction on the ground
    return camber, math.atan2(heading[1], heading[0])


@settings(max_examples=200, deadline=None)
@given(
    delta=st.floats(-40 * DEG, 40 * DEG),
    phi=st.floats(-50 * DEG, 50 * DEG),
    eps=st.floats(0, 35 * DEG),
)
def test_exact_forms_equal_explicit_rotation(delta, phi, eps):
    camber, heading = _rotated_front_wheel(delta, phi, eps)
    assert geo.front_camber(delta, phi, eps, exact=True) == pytest.approx(camber, abs=1e-12)
    assert geo.ground_steer_angle(delta, phi, eps, exact=True) == pytest.approx(heading, abs=1e-12)


@settings(max_examples=200, deadline=None)
@given(
    delta=st.floats(-20 * DEG, 20 * DEG),
    phi=st.floats(-45 * DEG, 45 * DEG),
    eps=st.floats(0, 30 * DEG),
)
def test_inverse_ground_steer(delta, phi, eps):
    for exact in (False, True):
        dp = geo.ground_steer_angle(delta, phi, eps, exact)
        assert geo.steer_from_ground_steer(dp, phi, eps, exact) == pytest.approx(delta, abs=1e-13)


def test_small_angle_forms_error_orders():
    """Eqs 9 and 14 (small steer) against the exact forms: Eq. 14's error is O(delta^3) (both
    sin(delta) ~ delta and cos(delta) ~ 1 enter only at relative order delta^2), so the gap
    shrinks ~1000-fold when delta shrinks 10-fold; Eq. 9's is O(delta^2) (the dropped
    -delta^2/2 sin(phi) term), ~100-fold. At Cain & Perkins's (2012) bound delta = 10 deg the ground steer
    angle differs by under 1.5 % (phi = 0-40 deg, eps = 18 deg) and the camber by the dropped
    terms (up to 0.78 deg at phi = 40 deg).
    """
    eps = math.radians(18.0)
    phi = np.radians(np.linspace(5.0, 40.0, 36))
    steer_gaps, camber_gaps = [], []
    for d in (1e-2, 1e-3):
        steer_gaps.append(
            np.max(
                np.abs(
                    geo.ground_steer_angle(d, phi, eps) - geo.ground_steer_angle(d, phi, eps, True)
                )
            )
        )
        camber_gaps.append(
            np.max(np.abs(geo.front_camber(d, phi, eps) - geo.front_camber(d, phi, eps, True)))
        )
    assert 500 < steer_gaps[0] / steer_gaps[1] < 2000
    assert 50 < camber_gaps[0] / camber_gaps[1] < 200
    d = math.radians(10.0)
    phi = np.radians(np.linspace(0.0, 40.0, 41))
    small, exact = geo.ground_steer_angle(d, phi, eps), geo.ground_steer_angle(d, phi, eps, True)
    assert np.max(np.abs(small / exact - 1)) < 0.015
    # Eq. 9 drops -delta^2/2 sin(phi) and -delta^3/6 sin(eps) cos(phi) from sin(gamma_f):
    # gamma_f is over-estimated by about that over cos(gamma_f) (0.78 deg at phi = 40 deg)
    camber_gap = geo.front_camber(d, phi, eps) - geo.front_camber(d, phi, eps, True)
    dropped = d**2 / 2 * np.sin(phi) + d**3 / 6 * math.sin(eps) * np.cos(phi)
    np.testing.assert_allclose(camber_gap, dropped / np.cos(phi), rtol=0.1)


def test_unsteered_and_upright_limits():
    """delta = 0: camber = roll, no ground steer; phi = 0: delta' = delta cos(eps) (Eq. 14)."""
    eps = math.radians(18.0)
    phi = np.radians([-30.0, 0.0, 25.0])
    for exact in (False, True):
        np.testing.assert_allclose(geo.front_camber(0.0, phi, eps, exact), phi, atol=1e-15)
        np.testing.assert_allclose(geo.ground_steer_angle(0.0, phi, eps, exact), 0.0, atol=1e-15)
    assert geo.ground_steer_angle(0.1, 0.0, eps) == pytest.approx(0.1 * math.cos(eps), abs=1e-15)


def test_vectorised_broadcasting():
    delta = np.radians(np.linspace(-5, 5, 7))[:, None]
    phi = np.radians(np.linspace(-20, 20, 5))[None, :]
    out = geo.ground_steer_angle(delta, phi, np.radians(18.0))
    assert out.shape == (7, 5)
    np.testing.assert_allclose(out[3], 0.0, atol=1e-15)  # delta = 0 row
    np.testing.assert_allclose(out[::-1, ::-1], -out, atol=1e-15)  # odd in (delta, phi)


def test_errors_name_the_value():
    with pytest.raises(ParameterError, match=r"steer_axis_tilt = 1\.6.*\(-pi/2, pi/2\)"):
        geo.trail_from_fork_offset(0.3, 1.6, 0.04)
    with pytest.raises(ParameterError, match="expected a number"):
        geo.mechanical_trail("long", 0.3)
    with pytest.raises(ParameterError, match=r"sin\(gamma_f\)"):
        geo.front_camber(0.5, math.radians(89.0), 0.3)

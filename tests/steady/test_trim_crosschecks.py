"""Cross-checks of the full steady-cornering trim (issue 5, (a)-(e)) against independent
results: the linear benchmark's steady relation, its zero-speed limit, Karanam & Chatterjee's
Eq. (13), the toroidal-tyre closed form, and mirror symmetry."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from singletrack.balance.assumptions import apply_assumptions
from singletrack.linear import benchmark_matrices
from singletrack.steady.low_speed import (
    generalised_low_speed_torque_radius,
    karanam_chatterjee_eq13,
)
from singletrack.steady.low_speed import (
    linear_zero_speed_torque_radius as zero_speed_torque_times_radius,
)
from singletrack.steady.trim import COMPONENTS, trim
from singletrack.vehicles import (
    BenchmarkParameters,
    CorneringVehicle,
    derived_quantities,
    load_cornering_vehicle,
    load_vehicle,
)

BENCH = load_vehicle("benchmark")


def linear_steady_ratios(bike, v, with_scale=False):
    """(g K0 + v^2 K2) q = [0, T]: delta/phi and T/phi from the roll row (benchmark signs);
    with the scale |K10| + |K11 delta/phi| of T/phi's two terms."""
    m = benchmark_matrices(bike)
    K = m.g * m.K0 + v**2 * m.K2
    d_over_phi = -K[0, 0] / K[0, 1]
    t_phi = K[1, 0] + K[1, 1] * d_over_phi
    if with_scale:
        return d_over_phi, t_phi, abs(K[1, 0]) + abs(K[1, 1] * d_over_phi)
    return d_over_phi, t_phi


@pytest.mark.parametrize("v", [2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0])
def test_a_small_roll_matches_linear_steady_relation(v):
    # issue 5 (a): benchmark, no-slip knife-edge wheels, roll 0.1 deg. ISO steer and torque are
    # minus the benchmark's (z up vs z down); roll has the same sign in both. Near 6 m/s the
    # steady torque passes through zero (T/phi = -0.0165 N m/rad from terms of about 4.6), so
    # the torque is compared relative to the size of its two terms there.
    roll = np.radians(-0.1)
    r = trim(load_cornering_vehicle("benchmark"), v, roll=roll)
    assert r.status == "ok"
    d_phi, t_phi, scale = linear_steady_ratios(BENCH, v, with_scale=True)
    assert float(-r.steer / r.roll) == pytest.approx(d_phi, rel=1e-4)
    assert float(-r.steer_torque / r.roll) == pytest.approx(t_phi, rel=1e-4, abs=1e-4 * scale)


def test_a_at_one_metre_per_second_the_difference_is_second_order():
    # at 1 m/s the steady steer is 15.5 times the roll, so 0.1 deg of roll needs 1.55 deg of
    # steer and the O(delta^2) terms of the exact trim reach 7e-4 relative. They vanish as
    # roll^2: 100 times smaller at 0.01 deg, which is within the 1e-4 of (a).
    d_phi, t_phi = linear_steady_ratios(BENCH, 1.0)
    errors = []
    for roll_deg in (0.1, 0.01):
        r = trim(load_cornering_vehicle("benchmark"), 1.0, roll=np.radians(-roll_deg), tol=1e-14)
        errors.append(abs(float(-r.steer / r.roll) / d_phi - 1))
    assert errors[0] / errors[1] == pytest.approx(100, rel=0.02)
    r = trim(load_cornering_vehicle("benchmark"), 1.0, roll=np.radians(-0.01), tol=1e-14)
    assert float(-r.steer / r.roll) == pytest.approx(d_phi, rel=1e-4)
    assert float(-r.steer_torque / r.roll) == pytest.approx(t_phi, rel=1e-4)


def test_b_low_speed_large_radius_torque_tends_to_linear_zero_speed_relation():
    # issue 5 (b): T R -> the linear model's zero-speed steady relation; the gap closes as 1/R
    # benchmark right turn -> ISO left turn: the mirror flips T_bench, z-up flips it back
    expected = zero_speed_torque_times_radius(BENCH)
    gaps = []
    for R in (100.0, 1000.0):
        # V^2 K2 must vanish too: at 0.05 m/s it still moves T by 1e-4 relative
        r = trim(load_cornering_vehicle("benchmark"), 0.002, radius=R, tol=1e-14)
        gaps.append(abs(float(r.steer_torque) * R - expected))
    assert gaps[1] < gaps[0] / 5
    assert gaps[1] / abs(expected) < 1e-4


def test_b_karanam_chatterjee_eq13_sign_of_its_lean_term():
    # With the front assembly's mass centre on the steer axis (assumption A3 of Coller (2025)), the
    # trim, the linear benchmark and K&C's Eq. (13) should agree. They do only when the sign of
    # the lean term in Eq. (13)'s bracket is reversed. K&C's T is the moment of the ground's
    # contact force about the steer axis (the rider's torque is -T); their Eq. (8) leans the
    # frame into the turn where it leans out (asserted below from the trim's own state). As
    # printed, the rider's torque would be -8.55 N m^2; the two independent results give -7.05.
    bike = apply_assumptions(BENCH, ["A3"])
    trim_TR = float(trim(CorneringVehicle.from_benchmark(bike), 0.05, radius=2000.0).steer_torque) * 2000.0
    linear_TR = zero_speed_torque_times_radius(bike)  # ISO, left turn (see above)
    kc_printed = karanam_chatterjee_eq13(bike, as_printed=True)
    kc_fixed = karanam_chatterjee_eq13(bike)
    assert trim_TR == pytest.approx(linear_TR, rel=1e-4)
    assert kc_fixed == pytest.approx(linear_TR, rel=1e-12)
    assert kc_printed == pytest.approx(-8.5473, abs=1e-3)
    # the frame leans out of the turn at vanishing speed (ISO: a left turn, positive = right)
    slow = trim(CorneringVehicle.from_benchmark(bike), 0.01, radius=1000.0)
    assert float(slow.steer) > 0 and float(slow.roll) > 0
    # and K&C's T (ground moment) with the corrected lean is minus the normal-load component
    # times R, the only front-contact force left at vanishing speed
    assert float(slow.components["N"]) * 1000.0 == pytest.approx(-kc_fixed, rel=1e-3)


@pytest.mark.parametrize("rf,rr", [(0.03, 0.05), (0.0, 0.05), (0.03, 0.0), (0.06, 0.09)])
def test_b_karanam_chatterjee_with_toroidal_tyres(rf, rr):
    # With thick tyres Eq. (13) keeps the front crown radius only in its lean term. Steering an
    # upright torus about a tilted axis also cambers it, so its contact moves sideways by
    # (t cos psi - rf sin psi) delta, not t cos psi delta (checked on the trim's geometry in
    # test_front_contact_moves_with_crown_migration). Carrying that into Eqs (7) and (11):
    #   T R = M g a e / cos(psi) [a e / (hP - a rf - (P - a) rr) - sin(psi)],
    #   e = t cos(psi) - rf sin(psi),
    # which the trim reproduces to 3e-4; Eq. (13) (sign corrected) misses by up to 30 %.
    bike = apply_assumptions(BENCH, ["A3"])
    d = derived_quantities(bike)
    M, a, h = float(d["mT"]), float(d["xT"]), float(d["h"])
    t, P, psi, g = bike["c"], bike["w"], bike["lam"], bike["g"]
    v = CorneringVehicle.from_benchmark(bike, rear_crown_radius=rr, front_crown_radius=rf)
    trim_TR = float(trim(v, 0.05, radius=5000.0).steer_torque) * 5000.0
    e = t * np.cos(psi) - rf * np.sin(psi)
    generalised = M * g * a * e / np.cos(psi) * (a * e / (h * P - a * rf - (P - a) * rr) - np.sin(psi))
    assert generalised == pytest.approx(generalised_low_speed_torque_radius(bike, rf, rr), rel=1e-14)
    assert trim_TR == pytest.approx(generalised, rel=3e-4)
    kc = karanam_chatterjee_eq13(bike, rf=rf, rr=rr)
    if rf > 0:
        assert abs(kc / trim_TR - 1) > 0.1
    else:
        assert kc == pytest.approx(generalised, rel=1e-12)


def test_front_contact_moves_with_crown_migration():
    from scipy.optimize import brentq

    from singletrack.steady.trim import _Model

    for rf in (0.0, 0.03):
        model = _Model(CorneringVehicle.from_benchmark(BENCH, front_crown_radius=rf), "rear-contact")
        d = 1e-6

        def height(mu, d=d, model=model):
            return float(model.configure(np.array(0.0), np.array(d), np.array(mu))["contact"]["front"][2])

        mu = brentq(height, -1e-3, 1e-3, xtol=1e-15)
        P = model.configure(np.array(0.0), np.array(d), np.array(mu))["contact"]["front"]
        e = BENCH["c"] * np.cos(BENCH["lam"]) - rf * np.sin(BENCH["lam"])
        assert -P[1] / d == pytest.approx(e, rel=1e-6)


def point_mass_bicycle(rho):
    """The benchmark with point masses and no spin (no inertial torques) and crown radii rho."""
    p = BENCH.as_dict()
    for k in ("IRxx", "IRyy", "IBxx", "IByy", "IBzz", "IBxz", "IHxx", "IHyy", "IHzz", "IHxz",
              "IFxx", "IFyy"):
        p[k] = 0.0
    bike = BenchmarkParameters(values=p, name="point-mass benchmark",
                           waived=("point_bodies", "triangle_inequality"))  # fmt: skip
    return CorneringVehicle.from_benchmark(bike, rear_crown_radius=rho, front_crown_radius=rho)


@pytest.mark.parametrize("ay", [1.0, 3.0, 5.0])
def test_c_toroidal_tyres_extra_roll_closed_form(ay):
    # issue 5 (c): with crown radius rho and mass-centre height h (upright), the line from the
    # contact line to the mass centre leans by atan(a_y/g); the wheels lean further by
    # asin(rho sin(phi') / (h - rho)) (Cossalter, Motorcycle Dynamics, sec. 2.2). Large radius
    # keeps the steer (and the front contact's offset) small; point masses remove inertial torques.
    # (R = 1e5 m: at 2 km the y/R spread of the bodies' centripetal accelerations still shows)
    rho, R = 0.06, 1.0e5
    v = point_mass_bicycle(rho)
    r = trim(v, np.sqrt(ay * R), radius=R)
    h = float(derived_quantities(v.bicycle)["h"])
    phi_prime = np.arctan(ay / 9.81)
    expected_extra = np.arcsin(rho * np.sin(phi_prime) / (h - rho))
    extra = -float(r.roll) - phi_prime
    assert extra == pytest.approx(expected_extra, rel=2e-3)
    # the steer angle tends to the kinematic P cos(phi) / (R cos(eps)) (Cossalter sec. 1.10)
    kinematic = BENCH["w"] * np.cos(float(r.roll)) / (R * np.cos(BENCH["lam"]))
    assert float(r.steer) == pytest.approx(kinematic, rel=0.05)


def test_c_steer_tends_to_kinematic_value_on_large_radii():
    v = load_cornering_vehicle("benchmark")
    errs = []
    for R in (200.0, 2000.0):
        r = trim(v, 0.05, radius=R)
        kinematic = BENCH["w"] * np.cos(float(r.roll)) / (R * np.cos(BENCH["lam"]))
        errs.append(abs(float(r.steer) / kinematic - 1))
    assert errs[1] < 1e-3 and errs[1] < errs[0]


@settings(max_examples=25, deadline=None)
@given(v=st.floats(2.0, 12.0), ay=st.floats(0.2, 5.0), ax=st.floats(-3.0, 3.0),
       rho=st.floats(0.0, 0.08))
def test_e_left_and_right_turns_mirror_exactly(v, ay, ax, rho):
    # issue 5 (e): mirror symmetry. Lateral, yaw and steer quantities change sign; loads,
    # longitudinal forces and pitch do not.
    veh = load_cornering_vehicle("benchmark").replace(rear_crown_radius=rho,
                                                      front_crown_radius=rho / 2)  # fmt: skip
    left = trim(veh, v, lateral_acceleration=ay, longitudinal_acceleration=ax)
    right = trim(veh, v, lateral_acceleration=-ay, longitudinal_acceleration=ax)
    assert left.status == right.status == "ok"
    for odd in ("roll", "steer", "sideslip", "yaw_rate", "steer_torque", "ground_steer"):
        assert float(getattr(right, odd)) == pytest.approx(-float(getattr(left, odd)), abs=1e-10)
    for k in COMPONENTS:
        assert float(right.components[k]) == pytest.approx(-float(left.components[k]), abs=1e-9)
    for wheel in ("rear", "front"):
        for even in ("N", "Fx", "kappa"):
            assert float(right.tyres[wheel][even]) == pytest.approx(
                float(left.tyres[wheel][even]), rel=1e-10, abs=1e-9)
        assert float(right.tyres[wheel]["Fy"]) == pytest.approx(-float(left.tyres[wheel]["Fy"]), abs=1e-8)
    assert float(right.pitch) == pytest.approx(float(left.pitch), abs=1e-12)


def test_components_sum_to_minus_rider_torque():
    r = trim(load_cornering_vehicle("benchmark"), np.linspace(2, 12, 6)[:, None],
             lateral_acceleration=np.linspace(0.5, 5, 4), longitudinal_acceleration=-2.0)  # fmt: skip
    total = sum(r.components[k] for k in COMPONENTS)
    np.testing.assert_allclose(-total, r.steer_torque, rtol=1e-9, atol=1e-12)


def test_reference_points_are_consistent():
    # the same turn specified by the rear contact's radius or by the mass centre's radius
    v = load_cornering_vehicle("benchmark").replace(rear_crown_radius=0.04, front_crown_radius=0.03)
    rc = trim(v, 6.0, radius=15.0, reference="rear-contact")
    mc = trim(v, float(rc.speed_mass_centre), radius=float(rc.radius_mass_centre),
              reference="mass-centre")
    for name in ("roll", "steer", "pitch", "steer_torque", "radius_rear_contact"):
        assert float(getattr(mc, name)) == pytest.approx(float(getattr(rc, name)), rel=1e-9)


def test_bad_points_get_a_status_not_nan_silence():
    r = trim(load_cornering_vehicle("benchmark"), np.array([5.0, -1.0, 5.0]),
             radius=np.array([20.0, 20.0, 0.5]))  # fmt: skip
    assert r.status.tolist() == ["ok", "failed", "failed"]
    assert "speed" in r.reason[1] and "radius" in r.reason[2]
    assert np.isnan(r.roll[1]) and np.isfinite(r.roll[0])


def test_beyond_friction_flagged():
    r = trim(load_cornering_vehicle("benchmark"), 10.0, lateral_acceleration=9.0, friction=0.8)
    assert str(r.status) == "infeasible" and "friction" in str(r.reason)

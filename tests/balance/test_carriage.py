"""Pendulum-on-carriage kinematics (Coller (2025) Eqs 7-11, Figs 7-10)."""

import numpy as np
import pytest
from scipy.integrate import quad

from singletrack.balance.carriage import (
    PAPER_EZRSB,
    PAPER_RSB1,
    LogisticSteer,
    PendulumCarriage,
    carriage_paths,
    lateral_acceleration,
)
from singletrack.errors import ParameterError
from singletrack.vehicles import load_vehicle

T = np.linspace(-1.0, 1.5, 2501)


def test_logistic_rise_time_is_half_a_second():
    # Coller (2025) Eq. (14) and Fig 7: A = 30 deg, k = 8.79 1/s, 10-90 % rise time 0.5 s
    steer = LogisticSteer()
    t10 = -np.log(9) / steer.rate
    t90 = np.log(9) / steer.rate
    assert steer(t10) == pytest.approx(0.1 * np.pi / 6)
    assert steer(t90) == pytest.approx(0.9 * np.pi / 6)
    assert steer.rise_time == pytest.approx(0.5, abs=5e-4)


def test_logistic_derivatives_match_finite_differences():
    steer = LogisticSteer()
    h = 1e-5
    t = np.linspace(-1, 1, 41)
    fd1 = (steer(t + h) - steer(t - h)) / (2 * h)
    fd2 = (steer(t + h) - 2 * steer(t) + steer(t - h)) / h**2
    np.testing.assert_allclose(steer.derivative(t), fd1, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(steer.second_derivative(t), fd2, rtol=1e-4, atol=1e-4)


@pytest.mark.parametrize("steering", ["front", "rear"])
def test_heading_change_is_integral_of_yaw_rate(steering):
    # psi' = v tan(delta)/beta (Eq. 7); checked against an independent quadrature
    v, beta = 1.1, 1.09
    steer = LogisticSteer()
    p = carriage_paths(v, beta, 0.665, steering, T)
    expected, _ = quad(lambda t: v * np.tan(steer(t)) / beta, T[0], T[-1], epsabs=1e-13)
    assert p.psi[-1] == pytest.approx(expected, rel=1e-9)


def test_both_carriages_end_with_the_same_heading_and_unsteered_path():
    front = carriage_paths(1.1, 1.09, 0.665, "front", T)
    rear = carriage_paths(1.1, 1.09, 0.665, "rear", T)
    np.testing.assert_allclose(front.psi, rear.psi, rtol=0, atol=1e-12)
    np.testing.assert_allclose(front.u, rear.u, rtol=0, atol=1e-12)


def test_rear_steered_wheel_swings_out_first():
    # Coller (2025) Fig 8B: a left turn of the rear-steered carriage swings the steered wheel right
    rear = carriage_paths(1.1, 1.09, 0.665, "rear", T)
    front = carriage_paths(1.1, 1.09, 0.665, "front", T)
    assert rear.s[:, 1].min() < -0.2  # 0.278 m to the right
    first_move = np.argmax(np.abs(rear.s[:, 1]) > 1e-3)
    assert rear.s[first_move, 1] < 0
    assert front.s[:, 1].min() > -1e-9  # the front-steered wheel never goes right
    assert rear.s[-1, 1] > rear.s[:, 1].min()  # ... and then comes back left


@pytest.mark.parametrize("steering", ["front", "rear"])
@pytest.mark.parametrize("point", ["s", "c"])
def test_accelerations_equal_second_derivative_of_paths(steering, point):
    # Eqs (10)-(11) against finite differences of the integrated ground paths
    p = carriage_paths(1.1, 1.09, 0.665, steering, T)
    dt = T[1] - T[0]
    path = getattr(p, point)
    acc = np.gradient(np.gradient(path, dt, axis=0), dt, axis=0)
    e1 = np.stack([np.cos(p.psi), np.sin(p.psi)], -1)
    e2 = np.stack([-np.sin(p.psi), np.cos(p.psi)], -1)
    model = getattr(p, f"accel_{point}")
    inner = slice(10, -10)
    np.testing.assert_allclose((acc * e2).sum(-1)[inner], model["lateral"][inner], atol=1e-4)
    np.testing.assert_allclose((acc * e1).sum(-1)[inner], model["longitudinal"][inner], atol=1e-4)


def test_lateral_split_and_signs():
    a_f = lateral_acceleration(1.1, 0.2, 1.5, 0.665, 1.09, "front")
    a_r = lateral_acceleration(1.1, 0.2, 1.5, 0.665, 1.09, "rear")
    assert a_f["centripetal"] == pytest.approx(1.1**2 * np.tan(0.2) / 1.09)
    assert a_f["swing"] == pytest.approx(0.665 * 1.1 * 1.5 / (1.09 * np.cos(0.2) ** 2))
    assert a_r["swing"] == pytest.approx(-a_f["swing"])
    assert a_r["lateral"] == pytest.approx(a_r["centripetal"] + a_r["swing"])
    # at the unsteered wheel (alpha = 0) only the centripetal part is left (Eq. 8)
    a_u = lateral_acceleration(1.1, 0.2, 1.5, 0.0, 1.09, "rear")
    assert a_u["swing"] == 0 and a_u["longitudinal"] == 0


def test_crossover_speeds_quoted_by_seed():
    # Coller (2025): "approximately 2.1 m/s" (RSB1) and "approximately 0.4 m/s" (EZRSB), Eq. (23)
    assert PAPER_RSB1.crossover_speed == pytest.approx(
        0.61 * 1.09 * np.sqrt(94 * 9.81 * 0.861 / 80.8)
    )
    assert PAPER_RSB1.crossover_speed == pytest.approx(2.1, abs=0.05)
    assert PAPER_EZRSB.crossover_speed == pytest.approx(0.4, abs=0.05)


def test_from_benchmark_uses_total_mass_centre_and_roll_inertia():
    c = PendulumCarriage.from_benchmark(load_vehicle("benchmark"))
    assert c.m == pytest.approx(94.0)
    assert c.m * c.h == pytest.approx(80.95)  # -mT zT, Meijaard et al. (2007) K0[0,0]
    assert c.I_c1 == pytest.approx(80.81722)  # ITxx, Meijaard et al. (2007) M[0,0]
    assert c.beta == 1.02


@pytest.mark.parametrize(
    "field,value", [("m", -1.0), ("h", 0.0), ("I_c1", np.nan), ("beta", -1.0), ("alpha", np.inf)]
)
def test_bad_carriage_parameters(field, value):
    with pytest.raises(ParameterError, match=field):
        PAPER_RSB1.replace(**{field: value})


def test_carriage_paths_rejects_bad_time_grid():
    with pytest.raises(ParameterError, match="time grid"):
        carriage_paths(1.1, 1.09, 0.665, "rear", [0.0, 0.0, 1.0])
    with pytest.raises(ParameterError, match="steering"):
        carriage_paths(1.1, 1.09, 0.665, "sideways", T)

"""(h) Two independent formulations of the no-slip model's accelerations agree to round-off:
Kane's method on sympy-derived kinematics (rear-contact coordinates, Euler-angle rates;
singletrack.dynamics.whipple) against numerical Newton-Euler body by body (rear-wheel-centre
floating base with angular velocity, transport formulas, contact forces as multipliers;
singletrack.dynamics.newton_euler)."""

from __future__ import annotations

import numpy as np
import pytest

from singletrack.dynamics import whipple_model
from singletrack.dynamics.newton_euler import front_contact_height, newton_euler_accelerations

CASES = [
    ("benchmark", {}),
    ("benchmark", {"rhoR": 0.03, "rhoF": 0.02}),
    ("sharp-limebeer-tourer", {}),  # toroidal tyres of the data set, rider merged into B
    ("browser-jason", {}),
]


@pytest.mark.parametrize(("vehicle", "overrides"), CASES)
def test_accelerations_and_contact_forces_agree(vehicle, overrides):
    """Random states (roll up to 1 rad, steer up to 1.2 rad, rates, torques): roll, steer,
    wheel-spin, yaw and pitch accelerations, the dependent speeds, the contact forces (and the
    rear normal load, implicit in the Kane formulation) agree to 1e-9 relative."""
    model = whipple_model(vehicle, **overrides)
    rng = np.random.default_rng(7)
    for _ in range(8):
        roll, steer = rng.uniform(-1, 1), rng.uniform(-1.2, 1.2)
        rates = rng.normal(0, 1, 3) * np.array([1.0, 20.0, 2.0])
        torques = rng.normal(0, 3, 3)
        pitch = float(model.pitch(roll, steer))
        assert abs(front_contact_height(model, roll, pitch, steer)) < 1e-14
        q = np.array([roll, pitch, steer])
        u = model.dependent_speeds(q, rates)
        du, forces = model.accelerations(q, u, *torques)
        ne = newton_euler_accelerations(model, roll, pitch, steer, *rates, *torques)
        kane = np.array([du[3], du[6], du[5], du[2], du[4], du[7], u[2], u[4], u[7]])
        other = np.array([ne[k] for k in ("roll_acc", "steer_acc", "rear_acc", "yaw_acc", "pitch_acc",
                                          "front_acc", "yaw_rate", "pitch_rate", "front_rate")])  # fmt: skip
        assert np.max(np.abs(kane - other)) < 1e-9 * (1 + np.max(np.abs(other)))
        rear_load, _ = model.contact_normal_loads(q, u, du, forces)
        f_kane = np.array([*forces[:2], -rear_load, *forces[2:]])
        f_ne = np.concatenate([ne["rear_force"], ne["front_force"]])
        assert np.max(np.abs(f_kane - f_ne)) < 1e-9 * np.max(np.abs(f_ne))


def test_one_state_path_equals_the_array_path():
    """The simulation's one-state float path (speeds_and_accelerations) and the vectorised array
    path give the same speeds, accelerations and contact forces to round-off."""
    model = whipple_model("sharp-limebeer-tourer")
    rng = np.random.default_rng(3)
    for _ in range(5):
        roll, steer = rng.uniform(-1, 1), rng.uniform(-1, 1)
        q = np.array([roll, float(model.pitch(roll, steer)), steer])
        ui, torques = rng.normal(0, 1, 3) * np.array([1.0, 20.0, 2.0]), rng.normal(0, 3, 3)
        u1, du1, f1 = model.speeds_and_accelerations(q, ui, *torques)
        u = model.dependent_speeds(q[None], ui[None])
        du, f = model.accelerations(q[None], u, *torques[:, None])
        assert np.allclose(u1, u[0], rtol=1e-13, atol=1e-12)
        assert np.allclose(du1, du[0], rtol=1e-12, atol=1e-10)
        assert np.allclose(f1, f[0], rtol=1e-12, atol=1e-9)

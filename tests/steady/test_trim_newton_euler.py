"""Issue 5 (f): the trim against a second, independent formulation of the same statics.

The trim balances the whole vehicle's forces and moments about the rear contact point in the
frame rotating with the yaw rate, using Omega z x H for the inertial torques. Here, from the
trim's angles and contact forces alone, every body is placed again with scipy's rotations, the
contact points are found again from the torus geometry, and each of the two assemblies (rear:
rear wheel and frame; front: front frame and wheel) gets its own Newton-Euler equations in the
ground frame about the turn centre, with linear momentum rates from the circular motion and
angular momentum rates by differentiating H(t) of the rotating configuration numerically. The
front assembly's six equations give the joint reaction (force, and moment normal to the steer
axis) and the rider's torque; the rear assembly's six equations must then hold to round-off, and
so must the whole-vehicle yaw-moment balance, which no equation was solved for here.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from singletrack.steady.trim import trim
from singletrack.vehicles import load_vehicle
from singletrack.vehicles.description import CorneringVehicle

BENCH = load_vehicle("benchmark")
G = 9.81


def bodies(p):
    """(name, assembly, mass, mass centre, inertia) in ISO body axes, upright; built anew."""
    def inertia(ixx, iyy, izz, ixz):
        # benchmark (z down) to ISO (z up): Ixz changes sign
        return np.array([[ixx, 0, -ixz], [0, iyy, 0], [-ixz, 0, izz]])

    return [
        ("R", "rear", p["mR"], np.array([0, 0, p["rR"]]), inertia(p["IRxx"], p["IRyy"], p["IRxx"], 0)),
        ("B", "rear", p["mB"], np.array([p["xB"], 0, -p["zB"]]),
         inertia(p["IBxx"], p["IByy"], p["IBzz"], p["IBxz"])),
        ("H", "front", p["mH"], np.array([p["xH"], 0, -p["zH"]]),
         inertia(p["IHxx"], p["IHyy"], p["IHzz"], p["IHxz"])),
        ("F", "front", p["mF"], np.array([p["w"], 0, p["rF"]]), inertia(p["IFxx"], p["IFyy"], p["IFxx"], 0)),
    ]  # fmt: skip


def place(p, roll, steer, pitch, rho_r=0.0, rho_f=0.0):
    """Rotations and positions of every body at the trim's angles (rear contact at the origin)."""
    R_B = Rotation.from_euler("XY", [roll, pitch])  # roll about x, then pitch about the new y
    axle_r = R_B.apply([0, 1, 0])
    down = -np.array([0, 0, 1.0]) + axle_r[2] * axle_r
    down /= np.linalg.norm(down)
    c_rear = -(p["rR"] - rho_r) * down + np.array([0, 0, rho_r])
    s_body = np.array([-np.sin(p["lam"]), 0, np.cos(p["lam"])])
    A_body = np.array([p["w"] + p["c"], 0, 0])
    R_steer = Rotation.from_rotvec(steer * s_body)
    R_H = R_B * R_steer

    def world(point, front):
        local = A_body + R_steer.apply(point - A_body) if front else point
        return c_rear + R_B.apply(local - np.array([0, 0, p["rR"]]))

    return R_B, R_H, world, c_rear, R_B.apply(A_body - [0, 0, p["rR"]]) + c_rear, R_B.apply(s_body)


@pytest.mark.parametrize("roll_deg", [10.0, 25.0, 40.0])
@pytest.mark.parametrize("speed", [5.0, 8.0])
def test_body_by_body_newton_euler(roll_deg, speed):
    v = CorneringVehicle.from_benchmark(BENCH)
    r = trim(v, speed, roll=-np.radians(roll_deg))
    assert r.status == "ok"
    p = BENCH.values
    roll, steer, pitch = float(r.roll), float(r.steer), float(r.pitch)
    R_B, R_H, world, c_rear, A, s_axis = place(p, roll, steer, pitch)
    Omega = float(r.yaw_rate)
    beta = float(r.sideslip)
    # turn centre: perpendicular to the rear contact's velocity, radius V / Omega
    n = np.array([-np.sin(beta), np.cos(beta), 0.0])
    O = (speed / Omega) * n
    z = np.array([0, 0, 1.0])

    def vel(X):
        return np.cross(Omega * z, X - O)

    # contact forces from the trim (world components from the headings at the contacts)
    axle_f = R_H.apply([0, 1, 0])
    down_f = -z + axle_f[2] * axle_f
    down_f /= np.linalg.norm(down_f)
    c_front = world(np.array([p["w"], 0, p["rF"]]), True)
    P_F = c_front + p["rF"] * down_f
    assert abs(P_F[2]) < 1e-12  # the front wheel touches the ground at the trim's pitch
    h_f = np.cross(axle_f, z)
    h_f /= np.linalg.norm(h_f)
    l_f = np.cross(z, h_f)
    t = r.tyres
    F_R = np.array([float(t["rear"]["Fx"]), float(t["rear"]["Fy"]), float(t["rear"]["N"])])
    F_F = float(t["front"]["Fx"]) * h_f + float(t["front"]["Fy"]) * l_f + float(t["front"]["N"]) * z
    P_R = np.zeros(3)

    def momentum_rates(name, mass, com, inertia, front):
        X = world(com, front)
        a = np.cross(Omega * z, vel(X))  # circular motion about the vertical through O
        R = R_H if front else R_B
        spin_axis = R.apply([0, 1, 0])
        omega_frame = Omega * z
        if name in ("R", "F"):
            centre, contact = (c_rear, P_R) if name == "R" else (c_front, P_F)
            heading = np.cross(spin_axis, z)
            heading /= np.linalg.norm(heading)
            rr = contact - centre
            spin = -(vel(centre) @ heading + np.cross(omega_frame, rr) @ heading) / (
                np.cross(spin_axis, rr) @ heading)
            omega = omega_frame + spin * spin_axis
        else:
            omega = omega_frame

        def H(time):
            rot = Rotation.from_rotvec(Omega * time * z)  # the configuration turns rigidly
            Rw = (rot * R).as_matrix()
            return Rw @ inertia @ Rw.T @ rot.apply(omega)

        dt = 1e-4
        Hdot = (H(dt) - H(-dt)) / (2 * dt)  # second-order central difference, exact here to ~1e-9
        return X, mass * a, Hdot

    eqs = {"rear": [np.zeros(3), np.zeros(3)], "front": [np.zeros(3), np.zeros(3)]}
    for name, assembly, mass, com, inertia in bodies(p):
        X, ma, Hdot = momentum_rates(name, mass, com, inertia, assembly == "front")
        weight = mass * G * -z
        eqs[assembly][0] += weight - ma
        eqs[assembly][1] += np.cross(X - O, weight - ma) - Hdot
    eqs["rear"][0] += F_R
    eqs["rear"][1] += np.cross(P_R - O, F_R)
    eqs["front"][0] += F_F
    eqs["front"][1] += np.cross(P_F - O, F_F)
    # front assembly: + joint force J at A, joint moment M_perp (normal to s) and rider torque tau s
    J = -eqs["front"][0]
    M_total = -(eqs["front"][1] + np.cross(A - O, J))
    tau = M_total @ s_axis
    assert tau == pytest.approx(float(r.steer_torque), rel=1e-7, abs=1e-8)  # Newton tol.
    # rear assembly receives -J and -M_total: its own six equations must now hold
    force_res = eqs["rear"][0] - J
    moment_res = eqs["rear"][1] - np.cross(A - O, J) - M_total
    scale_f, scale_m = 94 * G, 94 * G * p["w"]
    assert np.max(np.abs(force_res)) < 1e-9 * scale_f
    assert np.max(np.abs(moment_res)) < 1e-9 * scale_m  # the Newton tolerance, 1e-12 scaled
    # whole-vehicle yaw moment (about the vertical through O): implied, at round-off
    yaw = (eqs["rear"][1] + eqs["front"][1])[2]
    assert abs(yaw) < 1e-11 * scale_m

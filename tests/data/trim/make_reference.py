"""Regenerate ``trim_reference.npz``: trim maps computed by singletrack's trim solver as it was
before the vectorised-Newton rewrite (branch ``speed``, parent commit 3c42ab4, finite-difference
Jacobian). tests/steady/test_trim_speed.py checks the rewritten solver against these numbers.

Run from the repository root: ``PYTHONPATH=src python tests/data/trim/make_reference.py``
(only to record a deliberate change of the solution: the file pins the old solver's numbers).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from singletrack.steady.trim import COMPONENTS, trim
from singletrack.steady.trim_commands import resolve_vehicle

#: name -> (vehicle, tyre, trim keyword arguments); grids are small except the benchmark map's
CASES = {
    "tourer_mfmc_map": ("sharp-limebeer-tourer", "mf-mc", dict(
        speed=np.linspace(5, 30, 26)[:, None], lateral_acceleration=np.linspace(0, 6, 13)[None],
        reference="mass-centre")),
    "tourer_radius_braking": ("sharp-limebeer-tourer", None, dict(
        speed=np.array([8.0, 15.0, 25.0])[:, None], radius=np.array([30.0, 80.0, -150.0])[None],
        longitudinal_acceleration=np.array([-4.0, -1.0, 0.0, 1.5])[:, None, None])),
    "big_sports_roll_lean": ("bikesim-big-sports", None, dict(
        speed=np.array([10.0, 20.0, 35.0])[:, None], roll=np.radians([-10.0, -30.0, 20.0])[None],
        rider_lean=np.radians(5.0))),
    "benchmark_no_slip": ("benchmark", None, dict(
        speed=np.array([3.0, 5.0, 8.0])[:, None], lateral_acceleration=np.array([0.5, 2.0, -3.0])[None])),
}


def compute(name: str) -> dict[str, np.ndarray]:
    vehicle, tyre, kwargs = CASES[name]
    r = trim(resolve_vehicle(vehicle, tyre), **kwargs)
    out = {"steer_torque": r.steer_torque, "roll": r.roll, "steer": r.steer, "pitch": r.pitch,
           "sideslip": r.sideslip, "yaw_rate": r.yaw_rate,
           "status": (r.status == "converged").astype(np.int8)}
    out.update({f"component_{k}": np.broadcast_to(r.components[k], r.status.shape) for k in COMPONENTS})
    for wheel in ("rear", "front"):
        for k in ("N", "Fx", "Fy", "kappa"):
            out[f"{wheel}_{k}"] = r.tyres[wheel][k]
    return out


if __name__ == "__main__":
    data = {f"{name}/{k}": v for name in CASES for k, v in compute(name).items()}
    np.savez_compressed(Path(__file__).with_name("trim_reference.npz"), **data)

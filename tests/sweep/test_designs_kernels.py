"""Derived quantities and the sweep kernels against the library's own per-vehicle analyses."""

from __future__ import annotations

import numpy as np
import pytest
from singletrack.vehicles.cornering import CorneringVehicle

from singletrack import critical_speeds, load_vehicle, validation_model
from singletrack.balance.controllability import balance_analysis
from singletrack.steady.trim import trim
from singletrack.sweep.designs import apply_quantities, physical_designs
from singletrack.sweep.kernels import balance_kernel, linear_kernel, trim_kernel
from singletrack.vehicles import derived_quantities
from singletrack.vehicles.geometry import fork_offset_from_trail
from singletrack.vehicles.motorcycles import Body, combine_bodies
from singletrack.vehicles.parameters import BenchmarkParameters

from .helpers import random_designs

BIKE = load_vehicle("benchmark")


def _bike(p, i):
    return BenchmarkParameters(values={k: float(v[i]) for k, v in p.items()}, name="d")


def test_head_angle_and_fork_offset():
    """head angle 72 deg is lam = 18 deg (Meijaard et al. 2007: lam = pi/10); a fork offset
    gives back the trail by vehicles.geometry's inverse formula."""
    p, why = apply_quantities(BIKE, {"head_angle_deg": np.array([72.0, 70.0]),
                                     "fork_offset_m": np.array([0.04, 0.05])})
    np.testing.assert_allclose(p["lam"], np.radians([18.0, 20.0]), rtol=1e-15)
    np.testing.assert_allclose(fork_offset_from_trail(p["rF"], p["lam"], p["c"]), [0.04, 0.05],
                               rtol=1e-12)
    assert list(why) == ["", ""]


def test_mass_centre_targets_are_reached():
    p, _ = apply_quantities(BIKE, {"mass_centre_x_m": np.array([0.25, 0.4]),
                                   "mass_centre_height_m": np.array([0.9, 1.2])})
    d = derived_quantities(p)
    np.testing.assert_allclose(d["xT"], [0.25, 0.4], rtol=1e-12)
    np.testing.assert_allclose(-d["zT"], [0.9, 1.2], rtol=1e-12)
    np.testing.assert_allclose(d["mT"], 94.0)


def test_rider_move_is_the_parallel_axis_theorem():
    """Rider as a point mass at B's centre moved by (dx, dz up): the result equals combining
    the rest of B with the moved point by vehicles.motorcycles.combine_bodies."""
    mr, dx, dz = 60.0, 0.1, -0.2
    p, why = apply_quantities(BIKE, {"rider_dx_m": np.array([dx]), "rider_dz_m": np.array([dz])},
                              rider_mass_kg=mr)
    b = BIKE
    rest = Body("rest", b["mB"] - mr, b["xB"], b["zB"], b["IBxx"], b["IByy"], b["IBzz"], b["IBxz"])
    rider = Body("rider", mr, b["xB"] + dx, b["zB"] - dz)
    both = combine_bodies([rest, rider], "B")
    for key, want in (("xB", both.x), ("zB", both.z), ("IBxx", both.Ixx), ("IByy", both.Iyy),
                      ("IBzz", both.Izz), ("IBxz", both.Ixz), ("mB", both.mass)):
        assert p[key][0] == pytest.approx(want, rel=1e-12), key
    assert why[0] == ""


def test_infeasible_designs_get_a_reason():
    p, why = apply_quantities(BIKE, {"mass_centre_height_m": np.array([1.0, -0.5]),
                                     "mB": np.array([85.0, 85.0])})
    assert why[0] == "" and "not above the ground" in why[1]
    q = {k: np.repeat(v[:1], 4) for k, v in p.items()}
    q["IBxz"] = np.array([2.0, 0.0, 50.0, 2.0])  # |IBxz| > sqrt(IBxx IBzz) at index 2
    ok, reason = physical_designs(q)
    assert ok.tolist() == [True, True, False, True]
    assert "IBxz" in reason[2] and reason[0] == ""


def test_linear_kernel_ranges_match_critical_speeds():
    """Self-stable ranges forward and backward against critical_speeds per design (polynomial
    roots of Eq. 5.3's determinant and an eigenvalue test inside each interval)."""
    p = random_designs(40, seed=11)
    out = linear_kernel(p, np.linspace(-10.0, 10.0, 5))
    for i in range(15):
        cs = critical_speeds(_bike(p, i), (-10.0, 10.0))
        fwd = [r for r in cs.stable_ranges if r[0] >= 0]
        bwd = [r for r in cs.stable_ranges if r[1] <= 0]
        lo, hi = out["forward_stable_min_speed_mps"][1][i], out["forward_stable_max_speed_mps"][1][i]
        if fwd:
            assert (lo, hi) == pytest.approx(fwd[0], rel=1e-9)
        else:
            assert np.isnan(lo) and np.isnan(hi)
        if bwd:
            assert out["backward_stable_min_speed_mps"][1][i] == pytest.approx(-bwd[-1][1], rel=1e-9)
        else:
            assert np.isnan(out["backward_stable_min_speed_mps"][1][i])
        want_w = [w for w in cs.weave if w > 0]
        w = out["weave_speed_mps"][1][i]
        assert (w == pytest.approx(want_w[0], rel=1e-9)) if want_w else np.isnan(w)


def test_linear_kernel_eigenvalues_on_request():
    p = {k: np.array([v]) for k, v in BIKE.values.items()}
    out = linear_kernel(p, np.array([5.0]), eigenvalues=True)
    # Meijaard et al. (2007), Table 2 at 5 m/s: capsize -0.322866429, weave -0.775341882
    # +- 4.46486771i, castor -14.0783909
    re = out["eigenvalue_real_per_s"][1][0, 0]
    im = out["eigenvalue_imag_per_s"][1][0, 0]
    np.testing.assert_allclose(re, [-0.322866429, -0.775341882, -0.775341882, -14.0783909],
                               atol=1e-8)
    np.testing.assert_allclose(im, [0.0, 4.46486771, -4.46486771, 0.0], atol=1e-8)
    assert out["max_real_eigenvalue_per_s"][1][0, 0] < 0


def test_balance_kernel_matches_balance_analysis():
    """Vectorised balance measures vs singletrack.balance (Coller 2025) per design, forward
    (front-steered) and backward (rear-steered)."""
    p = random_designs(20, seed=12)
    speeds = np.array([-4.0, -1.5, 0.7, 3.0])
    out = balance_kernel(p, speeds)
    for i in range(6):
        bike = _bike(p, i)
        for j, v in enumerate(speeds):
            steering = "front" if v > 0 else "rear"
            a = balance_analysis(validation_model(bike, abs(v), steering), [abs(v)])
            assert out["balance_authority"][1][i, j] == pytest.approx(a.b_u[0], rel=1e-10)
            z = a.rhp_zero[0]
            got = out["rhp_zero_per_s"][1][i, j]
            assert (np.isnan(z) and np.isnan(got)) or got == pytest.approx(z, rel=1e-9)
            assert out["pole_per_s"][1][i] == pytest.approx(a.pole, rel=1e-12)
        front = balance_analysis(validation_model(bike, 1.0, "front"), [1.0]).crossover_speeds
        rear = balance_analysis(validation_model(bike, 1.0, "rear"), [1.0]).crossover_speeds
        for got, want in ((out["crossover_speed_mps"][1][i], front),
                          (out["crossover_speed_backward_mps"][1][i], rear)):
            assert (np.isnan(got) and not want) or got == pytest.approx(want[0], rel=1e-9)


def test_trim_kernel_matches_trim():
    p = {k: np.array([v, v]) for k, v in BIKE.values.items()}
    p["c"] = np.array([0.08, 0.06])
    v, a = np.array([-1.0, 5.0, 8.0]), np.array([1.0, 3.0])
    out = trim_kernel(p, v, a)
    r = trim(CorneringVehicle.from_benchmark(_bike(p, 1)), 8.0, lateral_acceleration=3.0)
    assert out["steer_torque_Nm"][1][1, 2, 1] == pytest.approx(float(r.steer_torque), rel=1e-12)
    assert out["acceleration_index_Nm_s2_per_m"][1][1, 2, 1] == pytest.approx(
        float(r.steer_torque) / 3.0, rel=1e-9)
    assert set(out["point_status"][1][:, 0].ravel()) == {"infeasible"}  # backwards
    assert "positive" in out["point_reason"][1][0, 0, 0]
    assert set(out["point_status"][1][:, 1:].ravel()) == {"ok"}


def test_backward_ranges_mirror_forward_ranges():
    """Negating the odd-in-v coefficients (e3, e11, e13) gives the quartic at -v: the backward
    ranges of the mirrored designs must be the forward ranges of the originals (this exercises
    the backward branch, which designs near the benchmark never reach)."""
    import dataclasses

    from singletrack import benchmark_matrices
    from singletrack.linear.routh_hurwitz import boundary_speeds, quartic_coefficients
    from singletrack.sweep.kernels import _stable_ranges

    p = random_designs(200, seed=13)
    q = quartic_coefficients(benchmark_matrices(BIKE, **p))
    mq = dataclasses.replace(q, e3=-q.e3, e11=-q.e11, e13=-q.e13)
    cap, hopf, _ = boundary_speeds(q)
    fwd = _stable_ranges(q, cap, hopf, -10.0, 10.0)
    cap2, hopf2, _ = boundary_speeds(mq)
    np.testing.assert_allclose(cap2, cap, rtol=1e-12)
    bwd = _stable_ranges(mq, cap2, hopf2, -10.0, 10.0)
    has = np.isfinite(fwd["forward_stable_min_speed_mps"][1])
    assert has.sum() > 50
    for a, b in (("forward_stable_min_speed_mps", "backward_stable_min_speed_mps"),
                 ("forward_stable_max_speed_mps", "backward_stable_max_speed_mps"),
                 ("forward_stable_extent_mps", "backward_stable_extent_mps")):
        np.testing.assert_allclose(bwd[b][1], fwd[a][1], rtol=1e-12, equal_nan=True)

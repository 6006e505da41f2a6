"""Karanam & Chatterjee (2011) master curves: T - f1(0)/R and the steer less
P cos(atan(a/g))/(R cos psi) collapse
onto one curve each of V^2/R; f1(0) from the trim equals the independent low-speed limits."""

import json

import numpy as np
import pytest

from singletrack.balance.assumptions import apply_assumptions
from singletrack.steady.low_speed import (
    generalised_low_speed_torque_radius,
    linear_zero_speed_torque_radius,
)
from singletrack.steady.master import f1_zero, kinematic_steer, master_curves
from singletrack.steady.trim import trim
from singletrack.vehicles import CorneringVehicle, load_cornering_vehicle, load_vehicle

RADII = [30.0, 40.0, 50.0, 75.0, 100.0]  # Karanam & Chatterjee (2011) Figs 7-8
LATERAL = np.linspace(0.5, 8.0, 16)


@pytest.fixture(scope="module")
def tourer():
    v = load_cornering_vehicle("sharp-limebeer-tourer", "mf-mc")
    return v, master_curves(v, RADII, LATERAL, reference="mass-centre")


def test_curves_collapse(tourer):
    # Karanam & Chatterjee (2011) Eq. 3 and Eq. 18: the shift removes most of the radius dependence (here 85 %
    # or more of the torque spread, 98 % below 2 m/s^2, and 88 % of the steer spread) up to
    # 8 m/s^2; what remains grows with slip, as the paper says
    _, ds = tourer
    assert (ds.status == "ok").all()
    assert (ds.torque_shifted_spread < 0.15 * ds.torque_spread).all()
    assert (ds.torque_shifted_spread.isel(lateral_acceleration=slice(0, 4))
            < 0.02 * ds.torque_spread.isel(lateral_acceleration=slice(0, 4))).all()  # fmt: skip
    assert (ds.steer_shifted_spread < 0.12 * ds.steer_spread).all()


def test_one_radius_predicts_another(tourer):
    # the use Karanam & Chatterjee (2011) proposes: simulate one large radius, predict the others
    v, ds = tourer
    master = ds.sel(radius=100.0)
    predicted = master.torque_shifted + ds.attrs["f1_zero"] / 30.0
    direct = trim(v, np.sqrt(LATERAL * 30.0), radius=30.0, reference="mass-centre")
    err = np.abs(predicted.values - direct.steer_torque)
    assert err.max() < 0.5  # N m, against torques of 3-10 N m and a 3 N m radius effect
    steer = master.steer_shifted + kinematic_steer(v, 30.0, LATERAL)
    assert np.degrees(np.abs(steer.values - direct.steer)).max() < 0.2


def test_f1_zero_equals_the_linear_limit_for_any_bicycle():
    for name in ("benchmark", "browser", "rsb1"):
        f1 = f1_zero(load_cornering_vehicle(name))
        assert f1 == pytest.approx(linear_zero_speed_torque_radius(load_vehicle(name)), rel=3e-4)


@pytest.mark.parametrize("rf,rr", [(0.0, 0.0), (0.03, 0.05)])
def test_f1_zero_equals_the_corrected_eq13(rf, rr):
    # front mass on the steer axis (A3): Karanam & Chatterjee's (2011) Eq. 13 (sign corrected) and, with thick
    # tyres, its generalisation
    bike = apply_assumptions(load_vehicle("benchmark"), ["A3"])
    v = CorneringVehicle.from_benchmark(bike, rear_crown_radius=rr, front_crown_radius=rf)
    assert f1_zero(v) == pytest.approx(generalised_low_speed_torque_radius(bike, rf, rr), rel=3e-4)


def test_straight_line_limit_f0_zero_is_zero():
    # f0(0) = 0: the shifted torque vanishes with the lateral acceleration
    # (Karanam & Chatterjee (2011) sec. 3.2)
    ds = master_curves(load_cornering_vehicle("benchmark"), [50.0, 100.0], [0.01, 0.1, 1.0])
    t = np.abs(ds.torque_shifted.values)
    assert (t[:, 0] < t[:, 1] / 5).all() and (t[:, 1] < t[:, 2] / 5).all()


def test_kinematic_steer_is_the_no_slip_steer_on_large_radii():
    v = load_cornering_vehicle("benchmark")
    r = trim(v, 10.0, radius=1.0e4)
    assert float(r.steer) == pytest.approx(float(kinematic_steer(v, 1.0e4, 0.01)), rel=1e-4)


def test_cli_master_json_equals_api(run_cli, tmp_path):
    v = load_cornering_vehicle("benchmark", None)
    api = master_curves(v, [30.0, 60.0], [0.5, 1.0], reference="mass-centre")
    code, out, _ = run_cli(["master", "benchmark", "--radii", "30,60", "--lateral-accelerations",
                            "0.5,1", "--json", "--out", tmp_path / "m.csv"])  # fmt: skip
    assert code == 0
    data = json.loads(out)
    assert data["f1_zero_Nm2"] == pytest.approx(api.attrs["f1_zero"], rel=1e-12)
    np.testing.assert_allclose(data["torque_shifted_Nm"], api.torque_shifted.values, rtol=1e-12)
    # units in the CSV header (docs/conventions.md)
    assert (tmp_path / "m.csv").read_text().startswith("radius_m,lateral_acceleration_mps2")


def test_cli_master_bad_input(run_cli, tmp_path):
    code, _, err = run_cli(["master", "benchmark", "--radii", "-30,60"])
    assert code == 2 and "--radii -30: expected a finite number in (0, 100000] m" in err
    code, _, err = run_cli(["master", "benchmark", "--out", tmp_path / "m.txt"])
    assert code == 2 and "expected a .nc or .csv" in err
    assert not (tmp_path / "m.txt").exists()


@pytest.mark.parametrize("name", ["sharp-limebeer-tourer", "bikesim-touring"])
def test_f1_zero_of_a_motorcycle_with_its_rider_equals_the_linear_limit(name):
    # no-slip knife edges: the trim (upper body as its own body) against the linear relation
    # of the rigid bicycle (upper body merged into B by the parallel-axis theorem)
    v = load_cornering_vehicle(name, "no-slip").replace(front_crown_radius=0.0, rear_crown_radius=0.0)
    assert f1_zero(v) == pytest.approx(linear_zero_speed_torque_radius(v.rigid_bicycle()),
                                       rel=3e-5)  # fmt: skip


def test_master_curves_reject_what_they_cannot_mean(run_cli):
    from singletrack.errors import ParameterError

    v = load_cornering_vehicle("benchmark")
    with pytest.raises(ParameterError, match="at least two"):
        master_curves(v, [30.0, 30.0], [1.0])
    with pytest.raises(ParameterError, match="rider_lean"):
        master_curves(v, [30.0, 60.0], [1.0], rider_lean=0.02)
    with pytest.raises(ParameterError, match="finite"):
        master_curves(v, [30.0, 60.0], [1.0], f1=float("nan"))
    code, _, err = run_cli(["master", "benchmark", "--radii", "30", "--json"])
    assert code == 2 and len(err.strip().splitlines()) == 1


def test_failed_columns_give_nan_spreads_quietly(recwarn):
    ds = master_curves(load_cornering_vehicle("benchmark"), [30.0, 60.0], [1.0, 60.0])
    assert np.isnan(ds.torque_spread.values[1]) and np.isfinite(ds.torque_spread.values[0])
    assert not [w for w in recwarn.list if issubclass(w.category, RuntimeWarning)]

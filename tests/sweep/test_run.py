"""Execution: the same Dataset in-process, in other chunkings and on a 2-worker LocalCluster;
resuming an interrupted run; atomic NetCDF and Zarr outputs."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from singletrack.sweep import run_sweep, spec_from_dict

SPEC = {
    "vehicle": "benchmark",
    "analysis": "linear",
    "speeds": "-10:10:41",
    "grid": {"c": [0.04, 0.08], "head_angle_deg": "66:76:3"},
    "sample": {"method": "sobol", "n": 8, "seed": 1, "ranges": {"xB": [0.2, 0.5],
                                                              "mB": [60.0, 110.0]}},
}


def _spec(**changes):
    data = {k: v for k, v in {**SPEC, **changes}.items() if v is not None}
    return spec_from_dict(data, "test.toml")


def test_dimensions_and_units():
    ds = run_sweep(_spec()).dataset
    assert dict(ds["weave_speed_mps"].sizes) == {"c": 2, "head_angle_deg": 3, "design": 8}
    assert ds["unstable_count"].dims == ("c", "head_angle_deg", "design", "speed_mps")
    assert ds["speed_mps"].attrs["units"] == "m/s"
    assert ds["head_angle_deg"].attrs["units"] == "deg" and ds["xB"].attrs["units"] == "m"
    assert ds["capsize_speed_mps"].attrs["units"] == "m/s"
    # the sampled xB reached the parameters
    np.testing.assert_array_equal(ds["param_xB"].values[0, 0], ds["xB"].values)


def test_chunking_does_not_change_the_result():
    a = run_sweep(_spec(chunk_designs=48)).dataset
    b = run_sweep(_spec(chunk_designs=5)).dataset
    c = run_sweep(_spec(chunk_designs=1)).dataset
    xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())
    xr.testing.assert_identical(a.drop_attrs(), c.drop_attrs())


@pytest.mark.slow
def test_local_cluster_gives_the_same_dataset():
    spec = _spec(chunk_designs=7)
    here = run_sweep(spec).dataset
    there = run_sweep(spec, workers=2)
    assert there.chunks_total == 7 and there.chunks_computed == 7
    xr.testing.assert_identical(here, there.dataset)


def test_resume_after_interruption(tmp_path):
    spec = _spec(chunk_designs=6)
    out = tmp_path / "run.nc"
    seen = []

    def stop_after_three(done, total):
        seen.append(done)
        if done == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, out, progress=stop_after_three)
    assert not out.exists()  # whole or absent
    journal = tmp_path / ".run.nc.partial"
    assert len(list(journal.glob("chunk-*.npz"))) == 3
    resumed = run_sweep(spec, out)
    assert resumed.chunks_total == 8 and resumed.chunks_computed == 5
    assert out.exists() and not journal.exists()
    fresh = run_sweep(spec).dataset
    xr.testing.assert_identical(resumed.dataset, fresh)
    on_disk = xr.load_dataset(out)
    np.testing.assert_array_equal(on_disk["weave_speed_mps"].values, fresh["weave_speed_mps"].values)
    np.testing.assert_array_equal(on_disk["self_stable"].values.astype(bool),
                                  fresh["self_stable"].values)


def test_a_changed_spec_does_not_reuse_the_journal(tmp_path):
    out = tmp_path / "run.zarr"

    def stop(done, total):
        if done == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(_spec(chunk_designs=6), out, progress=stop)
    other = run_sweep(_spec(chunk_designs=6, speeds="0:10:11"), out)
    assert other.chunks_computed == other.chunks_total == 8


def test_zarr_round_trip_and_overwrite(tmp_path):
    out = tmp_path / "res.zarr"
    run_sweep(_spec(analysis="balance", sample=None, chunk_designs=2), out)
    r = run_sweep(_spec(analysis="balance", sample=None, chunk_designs=2), out)  # overwrite
    back = xr.open_zarr(out).load()
    np.testing.assert_array_equal(back["crossover_speed_mps"].values,
                                  r.dataset["crossover_speed_mps"].values)
    assert back["status"].values.tolist() == r.dataset["status"].values.tolist()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["res.zarr"]


def test_infeasible_designs_do_not_stop_the_sweep():
    ds = run_sweep(spec_from_dict({"vehicle": "benchmark", "analysis": "linear",
                                   "speeds": [5.0], "grid": {"mass_centre_height_m":
                                                             [1.0, -0.2, 0.0]}})).dataset
    assert ds["status"].values.tolist() == ["ok", "infeasible", "infeasible"]
    assert "above the ground" in str(ds["reason"].values[1])
    assert np.isnan(ds["weave_speed_mps"].values[1:]).all()
    assert ds["unstable_count"].values[1:].tolist() == [[-2], [-2]]


def test_trim_sweep_to_netcdf(tmp_path):
    spec = spec_from_dict({"vehicle": "benchmark", "analysis": "trim", "speeds": [-2.0, 5.0],
                           "grid": {"c": [0.06, 0.08]},
                           "trim": {"lateral_accelerations_mps2": [1.25, 2.5]}})
    r = run_sweep(spec, tmp_path / "t.nc")
    ds = r.dataset
    assert ds["steer_torque_Nm"].dims == ("c", "speed_mps", "lateral_acceleration_mps2")
    assert ds["steer_torque_Nm"].attrs["units"] == "N m"
    assert set(ds["point_status"].sel(speed_mps=-2.0).values.ravel()) == {"infeasible"}
    assert set(ds["point_status"].sel(speed_mps=5.0).values.ravel()) == {"ok"}
    # the benchmark at 5 m/s on R = 20 m (a_y = 1.25): the trim's own doctest value, -0.1058 N m
    t = float(ds["steer_torque_Nm"].sel(c=0.08, speed_mps=5.0, lateral_acceleration_mps2=1.25))
    assert round(t, 4) == -0.1058
    back = xr.load_dataset(tmp_path / "t.nc")
    assert back["point_status"].values.tolist() == ds["point_status"].values.tolist()

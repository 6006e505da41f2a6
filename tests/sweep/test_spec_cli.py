"""Sweep specifications: errors name the file and the key (exit 2 from the CLI); the CLI's
JSON summary equals the library's Dataset."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from singletrack.errors import DataFormatError, ParameterError
from singletrack.sweep import read_spec, run_sweep

GOOD = '''vehicle = "benchmark"
analysis = "linear"
speeds = "-10:10:21"

[grid]
c = [0.06, 0.08]
head_angle_deg = "70:74:3"
'''


def _write(tmp_path, text, name="s.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize(
    "text, key",
    [
        (GOOD.replace('analysis = "linear"', 'analysis = "stable"'), "analysis"),
        (GOOD.replace('"-10:10:21"', '"-10:10"'), "speeds"),
        (GOOD.replace('"70:74:3"', '"70:74:x"'), "grid.head_angle_deg"),
        (GOOD.replace("c = [0.06, 0.08]", "trail = [0.06]"), "trail"),
        (GOOD.replace("c = [0.06, 0.08]", "lam = [0.3]"), "head_angle_deg"),  # both set lam
        (GOOD.replace("c = [0.06, 0.08]", 'c = [0.06, "a"]'), "grid.c"),
        (GOOD + "colour = 1\n", "colour"),
        (GOOD.replace('vehicle = "benchmark"\n', ""), "vehicle"),
        (GOOD + '[sample]\nmethod = "grid"\nn = 4\nranges = { w = [1.0, 1.1] }\n', "sample.method"),
        (GOOD + "[sample]\nn = 0\nranges = { w = [1.0, 1.1] }\n", "sample.n"),
        (GOOD + "[sample]\nn = 4\nranges = { w = [1.1, 1.0] }\n", "sample.ranges.w"),
        (GOOD + "[sample]\nn = 4\nranges = { c = [0.05, 0.1] }\n", "sample.ranges.c"),
        (GOOD.replace("c = [0.06, 0.08]", "rider_dx_m = [0.1]"), "rider_mass_kg"),
        (GOOD + "eigenvalues = 1\n", "eigenvalues"),
    ],
)
def test_spec_errors_name_file_and_key(tmp_path, text, key, run_cli):
    path = _write(tmp_path, text)
    with pytest.raises(ParameterError) as info:
        read_spec(path)
    msg = str(info.value)
    assert str(path) in msg and key in msg, msg
    code, _out, err = run_cli(["sweep", path])
    assert code == 2 and err.count("\n") == 1 and str(path) in err and "Traceback" not in err


def test_toml_syntax_and_unknown_vehicle(tmp_path, run_cli):
    bad = _write(tmp_path, "vehicle = \n")
    with pytest.raises(DataFormatError, match="not valid TOML"):
        read_spec(bad)
    unknown = _write(tmp_path, GOOD.replace('"benchmark"', '"penny-farthing"'), "u.toml")
    code, _, err = run_cli(["sweep", unknown])
    assert code == 2 and "vehicle" in err and "penny-farthing" in err


def test_bad_out_is_refused_before_computing(tmp_path, run_cli):
    path = _write(tmp_path, GOOD)
    code, _, err = run_cli(["sweep", path, "--out", tmp_path / "x.csv"])
    assert code == 2 and ".nc" in err


def test_cli_json_matches_the_dataset(tmp_path, run_cli):
    path = _write(tmp_path, GOOD)
    out = tmp_path / "r.nc"
    code, stdout, err = run_cli(["sweep", path, "--out", out, "--json"])
    assert code == 0, err
    summary = json.loads(stdout)
    ds = xr.load_dataset(out)
    lib = run_sweep(read_spec(path)).dataset
    np.testing.assert_array_equal(ds["weave_speed_mps"].values, lib["weave_speed_mps"].values)
    w = lib["weave_speed_mps"].values
    assert summary["weave_speed_range_mps"] == [float(w.min()), float(w.max())]
    assert summary["designs"] == 6 and summary["dims"]["speed_mps"] == 21
    # the benchmark's own design (c = 0.08, head angle 72) gives Meijaard et al. (2007)'s speed
    assert abs(float(ds["weave_speed_mps"].sel(c=0.08, head_angle_deg=72.0)) - 4.292382) < 1e-6


def test_relative_vehicle_file_is_found_beside_the_spec(tmp_path):
    from singletrack.vehicles import load_vehicle, write_toml

    write_toml(load_vehicle("benchmark"), tmp_path / "mybike.toml")
    path = _write(tmp_path, GOOD.replace('"benchmark"', '"mybike.toml"'))
    ds = run_sweep(read_spec(path)).dataset
    assert abs(float(ds["weave_speed_mps"].sel(c=0.08, head_angle_deg=72.0)) - 4.292382) < 1e-6

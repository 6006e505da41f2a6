"""The Cossalter et al. (2010) report section, the API and the CLI give the same numbers (issue 5, item 6)."""

import json

import pytest

from singletrack.report.sections.trim import QUOTED_EXAMPLE, TOURER, quoted_example_rows
from singletrack.steady.trim import COMPONENTS, trim
from singletrack.vehicles import load_cornering_vehicle


def test_quoted_example_rows_equal_api_and_cli(run_cli):
    rows = quoted_example_rows()
    assert rows[0][2:4] == ["+42.3", "-51.8"]  # the paper's printed values, as printed
    q = QUOTED_EXAMPLE
    for row, tyre in zip(rows[1:], (None, "mf-mc"), strict=True):
        r = trim(load_cornering_vehicle(TOURER, tyre), q["speed"],
                 lateral_acceleration=q["lateral_acceleration"], reference="mass-centre")  # fmt: skip
        assert row[1] == "ok"
        assert float(row[2]) == pytest.approx(float(r.components["N"]), abs=0.05)
        assert float(row[3]) == pytest.approx(float(r.components["F"]), abs=0.05)
        argv = ["trim", TOURER, "--speed", q["speed"], "--lateral-acceleration",
                q["lateral_acceleration"], "--reference", "mass-centre", "--json"]  # fmt: skip
        if tyre:
            argv += ["--tyre", tyre]
        code, out, _ = run_cli(argv)
        assert code == 0
        data = json.loads(out)
        assert data["steer_torque_Nm"] == pytest.approx(float(r.steer_torque), rel=1e-12)
        for k in COMPONENTS:
            assert data["components_Nm"][k] == pytest.approx(float(r.components[k]), rel=1e-12)


def test_cli_trim_point_without_equilibrium_exits_1(run_cli):
    code, out, err = run_cli(["trim", "benchmark", "--speed", "5", "--radius", "0.5", "--json"])
    assert code == 1
    data = json.loads(out)
    assert data["status"] == "failed" and "wheelbase" in data["reason"]
    code, out, err = run_cli(["trim", "benchmark", "--speed", "5", "--radius", "0.5"])
    assert code == 1 and "failed" in out + err
    # beyond friction keeps its numbers and is a success
    code, out, _ = run_cli(["trim", "benchmark", "--speed", "20", "--radius", "5", "--json"])
    assert code == 0 and json.loads(out)["status"] == "infeasible"


def test_cli_map_carries_on_past_failed_points(run_cli, tmp_path):
    import xarray as xr

    out_file = tmp_path / "m.nc"
    code, _out, err = run_cli(["map", "benchmark", "--speeds", "1:5:3", "--lateral-accelerations",
                               "0:30:3", "--out", out_file])  # fmt: skip
    # the points without an equilibrium are listed on stderr, exit 1; the file is whole
    assert code == 1 and out_file.exists() and "no result" in err
    ds = xr.open_dataset(out_file, engine="scipy")
    assert (ds.status.values != 0).any() and (ds.status.values == 0).any()

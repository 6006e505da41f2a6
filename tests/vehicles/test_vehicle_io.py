"""Vehicle files: singletrack TOML round trip and the BicycleParameters *Benchmark.txt reader."""

from __future__ import annotations

import pytest

from singletrack.errors import DataFormatError, ParameterError
from singletrack.vehicles import (
    BENCHMARK_PARAMETER_NAMES,
    load_vehicle,
    read_benchmark_txt,
    read_rider_txt,
    read_toml,
    read_vehicle_file,
    write_toml,
)


@pytest.mark.parametrize("name", ["benchmark", "rsb1", "ezrsb", "browser", "pista", "tms"])
def test_toml_round_trip_is_exact(name, tmp_path):
    """write_toml then read_toml gives back the same 25 floats bit for bit, and the same name,
    description, notes, uncertainties (measured sets carry them) and waivers (given again)."""
    bike = load_vehicle(name)
    path = tmp_path / f"{name}.toml"
    write_toml(bike, path)
    back = read_toml(path, waive=bike.waived)
    assert back.as_dict() == bike.as_dict()
    assert list(back.values) == list(BENCHMARK_PARAMETER_NAMES)
    assert (back.name, back.description, back.notes) == (bike.name, bike.description, bike.notes)
    assert dict(back.uncertainties) == dict(bike.uncertainties)
    assert back.waived == bike.waived
    assert back.source == str(path)
    # a second round trip writes the identical file
    again = tmp_path / "again.toml"
    write_toml(back, again)
    assert again.read_text(encoding="utf-8") == path.read_text(encoding="utf-8")


def test_write_toml_leaves_no_temporary_files(tmp_path):
    write_toml(load_vehicle("benchmark"), tmp_path / "sub" / "b.toml")
    assert [p.name for p in (tmp_path / "sub").iterdir()] == ["b.toml"]


def test_benchmark_txt_equals_builtin_benchmark(bp_dir):
    """BicycleParameters' BenchmarkBenchmark.txt (Meijaard et al. 2007 Table 1) read by
    read_benchmark_txt equals the built-in benchmark.toml to 1e-15, with zero uncertainties."""
    txt = read_benchmark_txt(bp_dir / "BenchmarkBenchmark.txt")
    builtin = load_vehicle("benchmark")
    assert txt.name == "benchmark"
    for key in BENCHMARK_PARAMETER_NAMES:
        assert abs(txt[key] - builtin[key]) <= 1e-15 * max(1.0, abs(builtin[key])), key
    assert set(txt.uncertainties.values()) == {0.0}


def test_benchmark_txt_uncertainties_and_extras(bp_dir):
    """``value+/-uncertainty`` is split; Silver's extra yB, yH, IRzz, IFzz fields are checked
    (lateral offsets 0, axisymmetric wheels) and set aside, not kept as parameters."""
    browser = read_benchmark_txt(bp_dir / "BrowserBenchmark.txt")
    assert browser["w"] == 1.121
    assert browser.uncertainties["w"] == 0.002
    assert browser.uncertainties["IByy"] == 0.00400774617153
    silver_text = (bp_dir / "SilverBenchmark.txt").read_text(encoding="utf-8")
    assert "IRzz" in silver_text and "yB" in silver_text
    silver = read_benchmark_txt(bp_dir / "SilverBenchmark.txt")
    assert set(silver.values) == set(BENCHMARK_PARAMETER_NAMES)
    assert set(silver.uncertainties) <= set(BENCHMARK_PARAMETER_NAMES)


def test_read_vehicle_file_dispatches_on_suffix(tmp_path, bp_dir):
    write_toml(load_vehicle("rsb1"), tmp_path / "x.toml")
    assert read_vehicle_file(tmp_path / "x.toml").as_dict() == load_vehicle("rsb1").as_dict()
    assert read_vehicle_file(bp_dir / "FisherBenchmark.txt").name == "fisher"
    with pytest.raises(DataFormatError, match=r"x\.yaml"):
        read_vehicle_file(tmp_path / "x.yaml")


def test_rider_file(bp_dir):
    """A BicycleParameters rider file: mass, mass centre and inertia of the rider alone."""
    rider = read_rider_txt(bp_dir / "JasonBrowserBenchmark.txt")
    assert rider["mB"] == 72.0
    assert rider["zB"] == -1.1091
    with pytest.raises(ParameterError, match=r"unknown rider field 'IFxx'"):
        read_rider_txt(bp_dir / "BrowserBenchmark.txt")  # not a rider file


def test_missing_file_names_it(tmp_path):
    with pytest.raises(DataFormatError, match=r"nothere\.toml"):
        read_toml(tmp_path / "nothere.toml")
    with pytest.raises(DataFormatError, match=r"NothereBenchmark\.txt"):
        read_benchmark_txt(tmp_path / "NothereBenchmark.txt")

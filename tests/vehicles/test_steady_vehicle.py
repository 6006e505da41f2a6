"""SteadyVehicle: the built-in mtb-instrumented (Cain & Perkins (2012) section 2.1.1, Table 2), conversion of
benchmark bicycles, the steady TOML format and its errors, and the two-kind library."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest

from singletrack.errors import DataFormatError, ParameterError, UnknownVehicleError
from singletrack.vehicles import (
    builtin_vehicles,
    derived_quantities,
    load_steady_vehicle,
    load_vehicle,
)
from singletrack.vehicles.static_loads import (
    LoadCase,
    SteadyVehicle,
    is_steady_file,
    read_steady_toml,
    steady_vehicle_from_benchmark,
    write_steady_toml,
)

MTB = """\
kind = "steady"
name = "my-mtb"
default_load_case = "a"

[geometry]
wheelbase = 1.047
{tilt}
{trail}
front_wheel_radius = 0.3302
rear_wheel_radius = 0.3302

[load_cases.a]
front = 267.0
rear = 508.0

[load_cases.b]
front = 311.0
rear = 556.0
"""


def _write(tmp_path: Path, text: str, name: str = "bike.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_mtb_instrumented_is_the_seed_bicycle():
    """Cain & Perkins (2012) section 2.1.1: head angle 72 deg, trail 58 mm, wheelbase 1.047 m, 660.4 mm
    (26 in) tyres; Table 2: subject 1 267 N front / 508 N rear (default), subject 2 311 / 556 N."""
    v = load_steady_vehicle("mtb-instrumented")
    assert math.degrees(v.head_angle) == pytest.approx(72.0, abs=1e-12)
    assert math.degrees(v.steer_axis_tilt) == pytest.approx(18.0, abs=1e-12)
    assert (v.trail, v.wheelbase) == (0.058, 1.047)
    assert v.front_wheel_radius == v.rear_wheel_radius == pytest.approx(0.6604 / 2)
    assert v.default_load_case == "subject-1"
    assert v.loads() == (267.0, 508.0)
    assert v.loads("subject-2") == (311.0, 556.0)
    assert v.mechanical_trail == pytest.approx(0.058 * math.cos(math.radians(18.0)), abs=1e-15)
    assert v.source == "built-in:mtb-instrumented"


def test_library_lists_both_kinds_and_keeps_benchmark_names():
    every = builtin_vehicles()
    assert "mtb-instrumented" in every and every["mtb-instrumented"].startswith("[steady]")
    assert "mtb-instrumented" not in builtin_vehicles("benchmark")
    assert set(builtin_vehicles("steady")) == {"mtb-instrumented"}
    cornering = set(builtin_vehicles("cornering"))  # the motorcycles (vehicles/motorcycles.py)
    assert set(builtin_vehicles("benchmark")) | {"mtb-instrumented"} | cornering == set(every)
    assert load_vehicle("benchmark")["w"] == 1.02  # benchmark names unaffected
    # one loader for every kind; the linear model says in one line why it cannot take it
    assert load_vehicle("mtb-instrumented").static_loads().loads() == (267.0, 508.0)
    from singletrack.vehicles import as_benchmark

    with pytest.raises(ParameterError, match="geometry and static wheel loads only"):
        as_benchmark("mtb-instrumented")


@pytest.mark.parametrize("name", sorted(builtin_vehicles("benchmark")))
def test_every_benchmark_bicycle_converts(name):
    """Static loads from mT, xT, w, g (Meijaard et al. 2007, A1-A2): they sum to the weight and
    balance the moments about the rear contact."""
    bike = load_vehicle(name)
    v = load_steady_vehicle(name)
    d = derived_quantities(bike)
    fzf, fzr = v.loads("static")
    assert fzf + fzr == pytest.approx(float(d["mT"]) * bike["g"], rel=1e-12)
    assert fzf * bike["w"] == pytest.approx(float(d["mT"] * d["xT"]) * bike["g"], rel=1e-12)
    assert (v.wheelbase, v.steer_axis_tilt, v.trail) == (bike["w"], bike["lam"], bike["c"])
    assert (v.front_wheel_radius, v.rear_wheel_radius) == (bike["rF"], bike["rR"])


def test_benchmark_conversion_numbers():
    """The benchmark bicycle: mT = 94 kg, xT = 32.16/94 m, w = 1.02 m, g = 9.81:
    F_zf = 94 g xT / w = 309.3035 N (by hand), h = -zT = 80.95/94 m."""
    v = steady_vehicle_from_benchmark(load_vehicle("benchmark"))
    assert v.loads()[0] == pytest.approx(9.81 * 32.16 / 1.02, rel=1e-12)
    assert v.loads()[0] == pytest.approx(309.3035, abs=1e-4)
    assert v.mass_centre_height == pytest.approx(80.95 / 94, rel=1e-12)


def test_two_mass_skate_keeps_its_negative_rear_load():
    """The two-mass-skate's mass centre is ahead of its front contact (xT > w): the rear load is
    negative. It converts (the steady model then reports every point as non-physical)."""
    v = load_steady_vehicle("tms")
    assert v.loads()[1] < 0 < v.loads()[0]


def test_toml_round_trip(tmp_path):
    v = load_steady_vehicle("mtb-instrumented")
    path = tmp_path / "mtb.toml"
    write_steady_toml(v, path)
    assert is_steady_file(path)
    back = read_steady_toml(path)
    assert dataclasses.replace(back, source=v.source) == v


def test_tilt_and_trail_spellings_agree(tmp_path):
    """Exactly one of steer_axis_tilt (rad), steer_axis_tilt_deg, head_angle_deg; one of trail,
    mechanical_trail, fork_offset; all describe the same bicycle."""
    eps = math.radians(18.0)
    t_c = 0.058 * math.cos(eps)
    offset = 0.3302 * math.sin(eps) - 0.058 * math.cos(eps)
    tilts = [f"steer_axis_tilt = {eps!r}", "steer_axis_tilt_deg = 18.0", "head_angle_deg = 72.0"]
    trails = ["trail = 0.058", f"mechanical_trail = {t_c!r}", f"fork_offset = {offset!r}"]
    for i, tilt in enumerate(tilts):
        for j, trail in enumerate(trails):
            v = read_steady_toml(
                _write(tmp_path, MTB.format(tilt=tilt, trail=trail), f"{i}{j}.toml")
            )
            assert v.steer_axis_tilt == pytest.approx(eps, abs=1e-15)
            assert v.trail == pytest.approx(0.058, abs=1e-15)
            assert v.loads() == (267.0, 508.0)


def test_load_by_path_of_each_kind(tmp_path, bp_dir):
    steady = _write(tmp_path, MTB.format(tilt="head_angle_deg = 72.0", trail="trail = 0.058"))
    assert load_steady_vehicle(steady).name == "my-mtb"
    assert (
        load_steady_vehicle(bp_dir / "PistaBenchmark.txt").loads()
        == load_steady_vehicle("pista").loads()
    )
    with pytest.raises(UnknownVehicleError, match="no-such-bike"):
        load_steady_vehicle("no-such-bike")


@pytest.mark.parametrize(
    ("edit", "error", "pattern"),
    [
        (lambda t: t.replace('kind = "steady"', 'kind = "benchmark"'), ParameterError, "'kind'"),
        (lambda t: "colour = 'red'\n" + t, ParameterError, r"unknown top-level key.*colour"),
        (
            lambda t: t.replace("trail = 0.058", "trail = 0.058\nfork_offset = 0.04"),
            ParameterError,
            r"exactly one of trail, mechanical_trail, fork_offset \(found trail, fork_offset\)",
        ),
        (
            lambda t: t.replace("head_angle_deg = 72.0\n", ""),
            ParameterError,
            "exactly one of steer_axis_tilt",
        ),
        (
            lambda t: t.replace("wheelbase = 1.047", "wheelbase = -1.0"),
            ParameterError,
            r"'geometry.wheelbase' = -1 is invalid: expected a length > 0 m",
        ),
        (
            lambda t: t.replace("wheelbase = 1.047", 'wheelbase = "long"'),
            ParameterError,
            r"'geometry.wheelbase' = 'long' is invalid: expected a number",
        ),
        (
            lambda t: t.replace("head_angle_deg = 72.0", "head_angle_deg = 200.0"),
            ParameterError,
            r"head_angle_deg' = 200 is invalid: expected a head angle in \(0, 180\) deg",
        ),
        (
            lambda t: t.replace('default_load_case = "a"\n', ""),
            ParameterError,
            r"'default_load_case' missing: expected one of \['a', 'b'\]",
        ),
        (
            lambda t: t.replace('default_load_case = "a"', 'default_load_case = "z"'),
            ParameterError,
            r"'default_load_case' = 'z': expected one of",
        ),
        (
            lambda t: t.replace("front = 311.0\n", ""),
            ParameterError,
            r"\[load_cases.b\] missing field 'front'",
        ),
        (
            lambda t: t.replace("rear = 556.0", "rear = -400.0"),
            ParameterError,
            r"load_cases.b.rear' = -400 is invalid: expected a total weight front \+ rear > 0 N",
        ),
        (lambda t: t.replace("[geometry]", "[geometree]"), ParameterError, "unknown top-level key"),
        (lambda t: t.replace("[geometry]", "[geometry"), DataFormatError, "not valid TOML"),
    ],
)
def test_errors_name_file_field_and_expectation(tmp_path, edit, error, pattern):
    text = edit(MTB.format(tilt="head_angle_deg = 72.0", trail="trail = 0.058"))
    path = _write(tmp_path, text)
    with pytest.raises(error, match=pattern) as info:
        read_steady_toml(path)
    assert str(path) in str(info.value)


def test_constructor_validates():
    good = dict(
        name="x",
        wheelbase=1.0,
        steer_axis_tilt=0.3,
        trail=0.06,
        front_wheel_radius=0.3,
        rear_wheel_radius=0.3,
        load_cases={"only": LoadCase(300.0, 500.0)},
    )
    assert SteadyVehicle(**good).default_load_case == "only"
    with pytest.raises(ParameterError, match=r"steer_axis_tilt' = 2 is invalid"):
        SteadyVehicle(**{**good, "steer_axis_tilt": 2.0})
    with pytest.raises(ParameterError, match="no load cases"):
        SteadyVehicle(**{**good, "load_cases": {}})
    with pytest.raises(ParameterError, match=r"load case 'other' is unknown"):
        SteadyVehicle(**good).loads("other")
    with pytest.raises(ParameterError, match=r"front_wheel_radius' = -0.1 is invalid"):
        SteadyVehicle(**{**good, "front_wheel_radius": -0.1})

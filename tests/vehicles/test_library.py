"""The built-in vehicle library: the measured BicycleParameters sets, their documented
inconsistencies (KNOWN_INCONSISTENCIES), rider combinations and name resolution."""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from singletrack.errors import ParameterError, UnknownVehicleError
from singletrack.vehicles import builtin_vehicles, load_vehicle, read_benchmark_txt
from singletrack.vehicles.library import KNOWN_INCONSISTENCIES, RIDER_COMBINATIONS

LIBRARY = Path(str(resources.files("singletrack.vehicles") / "library"))
TRIANGLE = sorted(k for k, v in KNOWN_INCONSISTENCIES.items() if "triangle_inequality" in v)
_BODY_FIELDS = {"rear frame": "B", "front frame": "H"}


def _file(bp_dir: Path, key: str) -> Path:
    (path,) = [p for p in bp_dir.glob("*Benchmark.txt") if p.name.lower() == f"{key}benchmark.txt"]
    return path


def test_known_triangle_inequality_entries():
    assert TRIANGLE == ["browser", "yellow", "yellowrev"]


@pytest.mark.parametrize("key", TRIANGLE)
def test_known_inconsistency_is_real(key, bp_dir):
    """Reading the measured file without the waiver raises ParameterError naming the file and
    a field of the body the KNOWN_INCONSISTENCIES text names; with the waiver it loads."""
    text = KNOWN_INCONSISTENCIES[key]["triangle_inequality"]
    body = next(b for b in _BODY_FIELDS if b in text)
    path = _file(bp_dir, key)
    with pytest.raises(ParameterError) as info:
        read_benchmark_txt(path)
    message = str(info.value)
    assert path.name in message
    assert "triangle inequality" in message
    field = re.search(r"field '(\w+)'", message).group(1)
    assert field.startswith("I" + _BODY_FIELDS[body]), (field, body)
    if "(IByy)" in text:
        assert field == "IByy"
    bike = read_benchmark_txt(path, waive=("triangle_inequality",))
    assert bike.waived == ("triangle_inequality",)
    assert load_vehicle(key).waived == ("triangle_inequality",)


def _decimals(token: str) -> int:
    return len(token.split(".")[1]) if "." in token else 0


def _same_to_printed(printed: str, value: float) -> bool:
    return round(value, _decimals(printed)) == float(printed)


@pytest.mark.parametrize("key", TRIANGLE)
def test_known_inconsistency_numbers(key, bp_dir):
    """The numbers quoted in each KNOWN_INCONSISTENCIES text (principal moments, the excess of the
    largest over the sum of the other two, its percentage and its ratio to the stated Iyy
    uncertainty) equal what the measured file gives, to the printed digits."""
    text = KNOWN_INCONSISTENCIES[key]["triangle_inequality"]
    body = _BODY_FIELDS[next(b for b in _BODY_FIELDS if b in text)]
    bike = read_benchmark_txt(_file(bp_dir, key), waive=("triangle_inequality",))
    ixx, izz, ixz, iyy = (bike[f"I{body}{a}"] for a in ("xx", "zz", "xz", "yy"))
    xz_principal = np.linalg.eigvalsh([[ixx, ixz], [ixz, izz]])
    moments = np.sort([*xz_principal, iyy])
    excess = moments[2] - moments[0] - moments[1]
    printed = re.search(r"principal moments ([\d.]+), ([\d.]+) and ([\d.]+)", text).groups()
    for token, value in zip(printed, moments, strict=True):
        assert _same_to_printed(token, value), (token, value)
    by = re.search(r" by ([\d.]+) kg m\^2", text).group(1)
    assert _same_to_printed(by, excess), (by, excess)
    assert excess > 0
    unc = bike.uncertainties[f"I{body}yy"]
    if pct := re.search(r"\(([\d.]+) %\)", text):
        assert _same_to_printed(pct.group(1), 100 * excess / moments[2]), pct.group(1)
    if stated := re.search(r"uncertainty \(([\d.]+)\)|uncertainties \(([\d.]+)\)", text):
        token = next(t for t in stated.groups() if t)
        assert _same_to_printed(token, unc), (token, unc)
    if times := re.search(r"about ([\d.]+) (?:times|stated)", text):
        assert _same_to_printed(times.group(1), excess / unc), (times.group(1), excess / unc)
    if "about one" in text:
        assert round(excess / unc) == 1


def test_two_mass_skate_needs_its_waiver(bp_dir):
    """KNOWN_INCONSISTENCIES["tms"]: zero radii and masses by design (Kooijman et al. 2011)."""
    assert set(KNOWN_INCONSISTENCIES["tms"]) == {"point_bodies"}
    with pytest.raises(ParameterError, match="'rR'"):
        read_benchmark_txt(bp_dir / "TmsBenchmark.txt")
    assert load_vehicle("tms")["rR"] == 0.0


def test_every_other_measured_file_loads_without_waivers(bp_dir, measured_files):
    """Only the files listed in KNOWN_INCONSISTENCIES need a waiver."""
    loaded = []
    for name in measured_files:
        key = name.removesuffix("Benchmark.txt").lower()
        if key in KNOWN_INCONSISTENCIES:
            continue
        bike = read_benchmark_txt(bp_dir / name)
        assert bike.waived == ()
        loaded.append(key)
    assert len(loaded) == len(measured_files) - len(KNOWN_INCONSISTENCIES) >= 8


@pytest.mark.parametrize("name", sorted(RIDER_COMBINATIONS))
def test_rider_combinations_validate_without_waivers(name):
    """A bicycle plus a rigid rider is a physical body: the combined sets pass every check
    (even browser-jason, whose bicycle alone breaks the triangle inequality)."""
    from singletrack.vehicles import BenchmarkParameters

    bike = load_vehicle(name)
    BenchmarkParameters(bike.values, name=name)  # raises if invalid
    assert bike["mB"] > load_vehicle(RIDER_COMBINATIONS[name][0])["mB"] + 50


def test_library_copies_equal_shared_data(bp_dir):
    """The package ships copies of tests/data/reference/bicycleparameters (BSD-3-Clause); they are
    byte-identical to the reference data (BenchmarkBenchmark.txt is built in as benchmark.toml)."""
    shipped = sorted(p.name for p in (LIBRARY / "bicycleparameters").glob("*.txt"))
    assert "LICENSE.txt" in shipped
    for name in shipped:
        assert (LIBRARY / "bicycleparameters" / name).read_bytes() == (bp_dir / name).read_bytes()
    reference = {p.name for p in bp_dir.glob("*.txt")}
    assert reference - set(shipped) == {"BenchmarkBenchmark.txt"}


def test_builtin_names():
    """Issue 2: at least benchmark, rsb1, ezrsb, the measured bicycles and the rider sets."""
    names = set(builtin_vehicles())
    measured = {
        "balanceassistv1",
        "browser",
        "browserins",
        "crescendo",
        "fisher",
        "pista",
        "rigid",
        "silver",
        "tms",
        "yellow",
        "yellowrev",
    }
    assert {"benchmark", "rsb1", "ezrsb"} | measured | set(RIDER_COMBINATIONS) <= names
    for name in {"benchmark", "rsb1", "ezrsb"} | measured | set(RIDER_COMBINATIONS):
        bike = load_vehicle(name)
        assert bike.name == name
        if name in RIDER_COMBINATIONS:
            assert bike.source == f"built-in:{RIDER_COMBINATIONS[name][0]} + rider"
        else:
            assert bike.source == f"built-in:{name}"


def test_unknown_vehicle_names_the_choices():
    with pytest.raises(UnknownVehicleError, match="no-such-bike") as info:
        load_vehicle("no-such-bike")
    assert "benchmark" in str(info.value)


def test_load_vehicle_by_path(bp_dir):
    """A path is read by its suffix; a measured file by path equals the built-in."""
    by_path = load_vehicle(bp_dir / "PistaBenchmark.txt")
    assert by_path.as_dict() == load_vehicle("pista").as_dict()
    assert by_path.name == "pista"

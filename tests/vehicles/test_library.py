"""The built-in vehicle library: the measured BicycleParameters sets, their measurement
inconsistencies (warnings, errors with strict), rider combinations and name resolution."""

from __future__ import annotations

import re
import warnings
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from singletrack.errors import MeasurementWarning, ParameterError, UnknownVehicleError
from singletrack.vehicles import builtin_vehicles, load_vehicle, read_benchmark_txt
from singletrack.vehicles.library import RIDER_COMBINATIONS

LIBRARY = Path(str(resources.files("singletrack.vehicles") / "library"))

#: The measured sets that break the triangle inequality of a body's principal moments, with the
#: body, the principal moments and the excess as BicycleParameters' files give them (computed
#: independently below with numpy's eigvalsh).
TRIANGLE = {
    "browser": ("B", ("0.481", "0.806", "1.316"), "0.030"),
    "yellow": ("H", ("0.0261", "0.1200", "0.1484"), "0.0023"),
    "yellowrev": ("H", ("0.0269", "0.1195", "0.1499"), "0.0035"),
}


def _file(bp_dir: Path, key: str) -> Path:
    (path,) = [p for p in bp_dir.glob("*Benchmark.txt") if p.name.lower() == f"{key}benchmark.txt"]
    return path


def _decimals(token: str) -> int:
    return len(token.split(".")[1]) if "." in token else 0


def _same_to_printed(printed: str, value: float) -> bool:
    return round(value, _decimals(printed)) == float(printed)


@pytest.mark.parametrize("key", sorted(TRIANGLE))
def test_measurement_inconsistency_warns_and_strict_raises(key, bp_dir):
    """Reading the measured file gives one warning naming the file, a field of the right body
    and the size of the violation; the set computes; strict=True raises ParameterError."""
    body, moments_printed, excess_printed = TRIANGLE[key]
    path = _file(bp_dir, key)
    bike = read_benchmark_txt(path)
    (message,) = bike.measurement_warnings
    assert path.name in message and "triangle inequality" in message
    field = re.search(r"field '(\w+)", message).group(1)
    assert field.startswith("I" + body), (field, body)
    ixx, izz, ixz, iyy = (bike[f"I{body}{a}"] for a in ("xx", "zz", "xz", "yy"))
    moments = np.sort([*np.linalg.eigvalsh([[ixx, ixz], [ixz, izz]]), iyy])
    excess = moments[2] - moments[0] - moments[1]
    for token, value in zip(moments_printed, moments, strict=True):
        assert _same_to_printed(token, value), (token, value)
    assert _same_to_printed(excess_printed, excess) and excess > 0
    size = float(re.search(r" by ([\d.e-]+) kg m\^2", message).group(1))
    assert size == pytest.approx(excess, rel=2e-3)
    with pytest.warns(MeasurementWarning, match=re.escape(path.name)):
        load_vehicle(path)
    with pytest.raises(ParameterError, match=r"triangle inequality.*strict"):
        load_vehicle(path, strict=True)
    with pytest.raises(ParameterError, match="strict"):
        load_vehicle(key, strict=True)
    assert load_vehicle(key).measurement_warnings


def test_two_mass_skate_loads_as_point_bodies(bp_dir):
    """The two-mass-skate (Kooijman et al. 2011): zero radii, masses and inertias by design are
    consistent point bodies, accepted from the file without any waiver; an inconsistent zero
    (a wheel of zero radius that has mass) is still an error."""
    tms = read_benchmark_txt(bp_dir / "TmsBenchmark.txt")
    assert tms["rR"] == 0.0 and tms.waived == () and tms.measurement_warnings == ()
    assert load_vehicle("tms")["rR"] == 0.0
    with pytest.raises(ParameterError, match="'rR'"):
        tms.replace(mR=1.0, IRxx=0.1, IRyy=0.1)


def test_every_other_measured_file_loads_without_warnings(bp_dir, measured_files):
    """Only the files of TRIANGLE carry a measurement warning."""
    clean = []
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeasurementWarning)
        for name in measured_files:
            key = name.removesuffix("Benchmark.txt").lower()
            bike = read_benchmark_txt(bp_dir / name)
            assert bool(bike.measurement_warnings) == (key in TRIANGLE), key
            if key not in TRIANGLE:
                load_vehicle(bp_dir / name)
                clean.append(key)
    assert len(clean) == len(measured_files) - len(TRIANGLE) >= 8


@pytest.mark.parametrize("name", sorted(RIDER_COMBINATIONS))
def test_rider_combinations_validate_without_waivers(name):
    """A bicycle plus a rigid rider is a physical body: the combined sets pass every check
    (even browser-jason, whose bicycle alone breaks the triangle inequality)."""
    from singletrack.vehicles import BenchmarkParameters

    bike = load_vehicle(name)
    assert BenchmarkParameters(bike.values, name=name, strict=True).measurement_warnings == ()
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

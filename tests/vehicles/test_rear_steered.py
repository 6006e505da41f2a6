"""The rear-steered bicycles rsb1 and ezrsb, built from the benchmark as Coller (2025) describes
them (Coller (2025) S7 Table 1: beta = 1.09 m, alpha = 0.61 beta, d = 0.025 m; Fig 16: beta = 0.62 m,
alpha = 0.2 beta)."""

from __future__ import annotations

import math
import sys
from importlib import resources
from pathlib import Path

import pytest

from singletrack.vehicles import (
    BENCHMARK_PARAMETER_NAMES,
    derived_quantities,
    load_vehicle,
    read_toml,
)
from singletrack.vehicles.rear_steered import EZRSB, RSB1, rear_steered_from_benchmark

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

SPECS = {"rsb1": RSB1, "ezrsb": EZRSB}
LIBRARY = Path(str(resources.files("singletrack.vehicles") / "library"))


@pytest.mark.parametrize("name", ["rsb1", "ezrsb"])
def test_library_toml_equals_the_construction(name):
    """vehicles/library/{rsb1,ezrsb}.toml hold what rear_steered_from_benchmark returns: all 25
    values to 1e-15 (the construction rounds moved coordinates to 1e-15 m), same name and
    notes."""
    built = rear_steered_from_benchmark(load_vehicle("benchmark"), SPECS[name])
    path = LIBRARY / f"{name}.toml"
    stored = read_toml(path)
    assert set(stored.values) == set(BENCHMARK_PARAMETER_NAMES)
    for key in BENCHMARK_PARAMETER_NAMES:
        assert abs(stored[key] - built[key]) <= 1e-15 * max(1.0, abs(built[key])), key
    assert stored.name == built.name == name
    assert stored.notes == built.notes
    assert stored.description == built.description
    raw = tomllib.loads(path.read_text(encoding="utf-8"))
    assert raw["convention"] == "meijaard2007"
    # the built-in is the file
    assert load_vehicle(name).as_dict() == stored.as_dict()


@pytest.mark.parametrize(
    ("name", "wheelbase", "fraction"), [("rsb1", 1.09, 0.61), ("ezrsb", 0.62, 0.2)]
)
def test_geometry_as_seed_001(name, wheelbase, fraction):
    """Coller (2025): S7 Table 1 caption (rsb1: beta = 1.09 m, alpha = 0.61 beta, d = 0.025 m) and Fig
    16 (ezrsb: beta = 0.62 m, alpha = 0.2 beta). alpha is the benchmark's x_T (the unsteered
    wheel is the benchmark's rear wheel), rounded to the millimetre (rear_steered.py choice 4)."""
    bike = load_vehicle(name)
    d = derived_quantities(bike)
    assert bike["w"] == wheelbase
    assert bike["c"] == 0.025
    assert round(float(d["xT"] / bike["w"]), 2) == fraction
    assert abs(float(d["xT"]) - fraction * wheelbase) <= 0.0005 + 1e-12  # to the millimetre
    assert float(d["xT"]) == pytest.approx(SPECS[name].mass_centre, abs=1e-12)


@pytest.mark.parametrize("name", ["rsb1", "ezrsb"])
def test_pendulum_terms_are_the_benchmarks(name):
    """Coller (2025) S7 Table 1: I_c1 and m h "have the same value" as the benchmark's: ITxx and
    mT zT are unchanged by the construction (rear frame moved horizontally only)."""
    b, r = derived_quantities(load_vehicle("benchmark")), derived_quantities(load_vehicle(name))
    assert float(r["ITxx"]) == pytest.approx(float(b["ITxx"]), rel=1e-12)
    assert float(r["mT"] * r["zT"]) == pytest.approx(float(b["mT"] * b["zT"]), rel=1e-12)
    assert float(r["mT"]) == float(b["mT"])


@pytest.mark.parametrize(("name", "published"), [("rsb1", 2.1), ("ezrsb", 0.4)])
def test_crossover_speed_seed_001(name, published):
    """Coller (2025) Eq. (23): v_cr = alpha sqrt(m g h / I_c1), with alpha = x_T; the text gives
    "approximately 2.1 m/s" for RSB1 and "approximately 0.4 m/s" for EZRSB (Fig 16)."""
    d = derived_quantities(load_vehicle(name))
    g = load_vehicle(name)["g"]
    v_cr = float(d["xT"]) * math.sqrt(float(d["mT"] * d["h"]) * g / float(d["ITxx"]))
    assert abs(v_cr - published) < 0.05, v_cr


def test_only_the_documented_parameters_change():
    """The construction changes w, c, xH and xB only (rear_steered.py choices 1-3)."""
    bench = load_vehicle("benchmark")
    for name in ("rsb1", "ezrsb"):
        bike = load_vehicle(name)
        changed = {k for k in BENCHMARK_PARAMETER_NAMES if bike[k] != bench[k]}
        assert changed == {"w", "c", "xH", "xB"}, (name, changed)
        # the front frame moves with the front wheel (choice 2)
        assert bike["xH"] - bike["w"] == pytest.approx(bench["xH"] - bench["w"], abs=1e-12)

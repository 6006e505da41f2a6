"""Validation of the 25-parameter benchmark description (Meijaard et al. 2007, Table 1) and
the derived quantities of its Appendix A."""

from __future__ import annotations

import math

import numpy as np
import pytest

from singletrack.errors import ParameterError
from singletrack.vehicles import (
    BENCHMARK_PARAMETER_NAMES,
    PARAMETER_UNITS,
    BenchmarkParameters,
    derived_quantities,
    load_vehicle,
    validate_parameters,
)

BENCH = load_vehicle("benchmark")


def test_names_and_units():
    """The 25 BicycleParameters names (issue 2 lists them), each with a unit."""
    assert len(BENCHMARK_PARAMETER_NAMES) == 26  # the 25 of Meijaard et al. (2007) Table 1, + g
    assert set(PARAMETER_UNITS) == set(BENCHMARK_PARAMETER_NAMES)
    assert PARAMETER_UNITS["lam"] == "rad"


@pytest.mark.parametrize(
    ("changes", "field"),
    [
        ({"mB": -1.0}, "mB"),
        ({"mF": 0.0}, "mF"),
        ({"rF": -0.1}, "rF"),
        ({"w": 0.0}, "w"),
        ({"lam": math.pi / 2}, "lam"),
        ({"lam": -1.6}, "lam"),
        ({"IHxz": 0.03}, "IHxz"),  # IHxx IHzz = 4.2e-4 < 9e-4
        ({"IRxx": -0.06}, "IRxx"),
        ({"zH": float("nan")}, "zH"),
        ({"xB": float("inf")}, "xB"),
        ({"c": "long"}, "c"),
    ],
)
def test_invalid_parameter_names_the_field(changes, field):
    p = {**BENCH.as_dict(), **changes}
    with pytest.raises(ParameterError, match=f"my.toml: field '{field}'"):
        validate_parameters(p, "my.toml")


@pytest.mark.parametrize(("changes", "field"), [({"IByy": 13.0}, "IByy"), ({"IFyy": 0.3}, "IFyy")])
def test_triangle_inequality_is_a_measurement_warning(changes, field):
    """The triangle inequality of principal moments (IFyy > 2 IFxx for a wheel) is what measured
    data routinely break: one message naming the file, the field and the excess, no error;
    strict=True raises it."""
    p = {**BENCH.as_dict(), **changes}
    (message,) = validate_parameters(p, "my.toml")
    assert message.startswith(f"my.toml: field '{field}'") and "triangle inequality" in message
    excess = {"IByy": 13.0 - (9.2 + 2.8), "IFyy": 0.3 - 2 * 0.1405}[field]
    if field == "IFyy":
        assert f"by {excess:.3g} kg m^2" in message
    with pytest.raises(ParameterError, match=f"my.toml: field '{field}'.*strict"):
        validate_parameters(p, "my.toml", strict=True)
    assert BenchmarkParameters(p, source="my.toml").measurement_warnings == (message,)


def test_missing_and_unknown_keys():
    p = BENCH.as_dict()
    del p["IFyy"]
    with pytest.raises(ParameterError, match=r"missing field.*'IFyy'"):
        validate_parameters(p, "f")
    with pytest.raises(ParameterError, match=r"unknown field.*'mZ'"):
        validate_parameters({**BENCH.as_dict(), "mZ": 1.0}, "f")


def test_boolean_is_not_a_number():
    with pytest.raises(ParameterError, match="'mR'"):
        validate_parameters({**BENCH.as_dict(), "mR": True}, "f")


def test_array_values_checked_elementwise():
    p = {**BENCH.as_dict(), "mB": np.array([80.0, 85.0, -2.0])}
    with pytest.raises(ParameterError, match=r"'mB' at index \(2,\) = -2"):
        validate_parameters(p, "f")
    validate_parameters({**BENCH.as_dict(), "mB": np.array([80.0, 85.0])}, "f")


def test_waivers():
    """Only the documented checks can be waived; a waiver skips exactly its check."""
    broken = {**BENCH.as_dict(), "IByy": 13.0}
    validate_parameters(broken, "f", waive=("triangle_inequality",))
    with pytest.raises(ParameterError, match="lam"):
        validate_parameters({**broken, "lam": 2.0}, "f", waive=("triangle_inequality",))
    with pytest.raises(ParameterError, match="cannot waive"):
        validate_parameters(BENCH.as_dict(), "f", waive=("positivity",))


def test_dataclass_behaviour():
    assert BENCH["w"] == 1.02
    d = BENCH.as_dict()
    d["w"] = 5.0
    assert BENCH["w"] == 1.02  # as_dict is a copy
    assert BENCH.replace(c=0.1)["c"] == 0.1
    with pytest.raises(ParameterError):
        BENCH.replace(c=-0.1, mB=-1.0)
    with pytest.raises(ParameterError, match="unknown"):
        BENCH.replace(mZ=1.0)
    with pytest.raises(ParameterError):
        BenchmarkParameters({**BENCH.as_dict(), "rR": 0.0})


def test_derived_quantities_of_the_benchmark():
    """Meijaard et al. (2007) Appendix A / Table 1 / Eq. (5.5): m_T = 94 kg, m_T z_T = K0[0,0] =
    -80.95 kg m, I_Txx = M[0,0] = 80.81722 kg m^2, head angle 72 deg (lam = pi/10), mechanical
    trail c cos(lam)."""
    d = derived_quantities(BENCH)
    assert float(d["mT"]) == 94.0
    assert float(d["mT"] * d["zT"]) == pytest.approx(-80.95, rel=1e-14)
    assert float(d["h"]) == pytest.approx(80.95 / 94, rel=1e-14)
    assert float(d["ITxx"]) == pytest.approx(80.81722, rel=1e-14)
    assert math.degrees(float(d["head_angle"])) == pytest.approx(72.0, rel=1e-14)
    assert float(d["mechanical_trail"]) == pytest.approx(0.08 * math.cos(math.pi / 10), rel=1e-14)
    assert float(d["mu"]) == pytest.approx(0.08 / 1.02 * math.cos(math.pi / 10), rel=1e-14)


def test_derived_quantities_broadcast():
    p = BENCH.with_overrides(mB=np.array([70.0, 85.0, 100.0]))
    d = derived_quantities(p)
    assert d["mT"].shape == (3,)
    np.testing.assert_allclose(d["mT"], [79.0, 94.0, 109.0], rtol=1e-15)

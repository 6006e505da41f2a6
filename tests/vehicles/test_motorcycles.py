"""Built-in motorcycles lumped from tests/data/reference/motorcycles (issue 5, item 1): the library
files are what the lumping writes, mass and mass centre are those of the raw bodies, the steer
geometry follows from the files' points, and the parallel-axis lumping preserves inertia."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from singletrack.errors import SingletrackError
from singletrack.vehicles import derived_quantities, load_cornering_vehicle
from singletrack.vehicles.motorcycles import (
    LIBRARY_FILES,
    Body,
    combine_bodies,
    library_lumpings,
    regenerate_library,
    sharp_limebeer_lumping,
    static_wheel_loads,
)

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

SHARED = Path(__file__).resolve().parents[2] / "tests" / "data" / "reference" / "motorcycles"
TOURER_RAW = tomllib.loads((SHARED / "sharp-limebeer-2001-tourer.toml").read_text())
G = 9.81


def test_library_files_are_the_lumping_of_the_shared_data(tmp_path):
    # the package ships its own copies; regenerating them from the data changes nothing
    written = regenerate_library(SHARED, tmp_path)
    assert sorted(p.stem for p in written) == sorted(LIBRARY_FILES)
    for path in written:
        shipped = load_cornering_vehicle(path.stem)
        fresh = load_cornering_vehicle(path)
        assert shipped.bicycle.as_dict() == fresh.bicycle.as_dict()
        assert shipped.upper_body == fresh.upper_body and shipped.aero == fresh.aero


def test_tourer_mass_and_mass_centre_from_the_raw_bodies():
    # independent sums over the file's bodies (z down): total mass and first moments
    raw = TOURER_RAW
    m, pts = raw["masses"], raw["points"]
    parts = [
        (m["main_frame"], pts["main_frame_mass_centre"]),
        (m["rider_upper_body"], pts["rider_upper_body_mass_centre"]),
        (m["front_frame_steer_body"], pts["steer_body_mass_centre"]),
        (m["front_frame_suspension_body"], pts["front_suspension_mass_centre"]),
        (m["front_wheel"], pts["front_wheel_centre"]),
        (m["rear_wheel"], pts["rear_wheel_centre"]),
        (m["swing_arm"], pts["swing_arm_mass_centre"]),
    ]
    mass = math.fsum(p[0] for p in parts)
    x = math.fsum(p[0] * p[1][0] for p in parts) / mass
    v = load_cornering_vehicle("sharp-limebeer-tourer")
    assert v.total_mass == pytest.approx(mass, rel=1e-12)
    w = pts["front_wheel_centre"][0]
    front, rear = static_wheel_loads(v)
    assert front == pytest.approx(mass * G * x / w, rel=1e-12)
    assert front + rear == pytest.approx(mass * G, rel=1e-12)


def test_tourer_steer_geometry_from_the_twist_axis_joint():
    # the axis through the twist-axis joint (x_j, z_j) with tilt eps meets the ground at
    # x_j + |z_j| tan(eps); the trail is that minus the front contact (below the wheel centre)
    raw = TOURER_RAW
    eps = raw["epsilon"]
    xj, zj = raw["points"]["twist_axis_joint"]
    w = raw["points"]["front_wheel_centre"][0]
    trail = xj + (-zj) * math.tan(eps) - w
    v = load_cornering_vehicle("sharp-limebeer-tourer")
    assert v.bicycle["lam"] == eps and v.bicycle["w"] == w
    assert v.bicycle["c"] == pytest.approx(trail, rel=1e-12)
    assert v.bicycle["c"] == pytest.approx(0.1065, abs=5e-5)
    assert (v.front_crown_radius, v.rear_crown_radius) == (raw["front_crown_radius"],
                                                           raw["rear_crown_radius"])  # fmt: skip


@pytest.mark.parametrize("name,cls", [("bikesim-big-sports", "big_sports"),
                                      ("bikesim-touring", "touring"),
                                      ("bikesim-cruiser", "cruiser")])  # fmt: skip
def test_bikesim_trail_mass_and_wheel_loads(name, cls):
    raw = tomllib.loads((SHARED / "bikesim-style-sport-touring-cruiser.toml").read_text())[cls]
    v = load_cornering_vehicle(name)
    head, rF = raw["steering_head"], raw["front_tyre"]["rolling_radius"]
    eps = math.radians(head["caster_deg"])
    # rake read as the perpendicular fork offset: c = (rF sin(eps) - rake) / cos(eps)
    assert v.bicycle["c"] == pytest.approx((rF * math.sin(eps) - head["rake"]) / math.cos(eps),
                                           rel=1e-12)  # fmt: skip
    assert v.bicycle["lam"] == pytest.approx(eps, rel=1e-15)
    assert v.bicycle["w"] == raw["sprung"]["wheelbase"]
    mass = math.fsum(raw[k]["mass"] for k in ("sprung", "rider_upper", "rider_lower",
                                              "steering_head", "fork", "front_tyre",
                                              "swing_arm", "rear_tyre"))  # fmt: skip
    assert v.total_mass == pytest.approx(mass, rel=1e-12)
    front, rear = static_wheel_loads(v)
    assert front + rear == pytest.approx(mass * G, rel=1e-12)
    assert 0.35 < front / (mass * G) < 0.6  # a plausible front share, the reading's check
    checks = library_lumpings(SHARED)[name].checks
    assert checks["upper_body_behind_head"] > 0  # the rider sits behind the steering head


def test_every_builtin_motorcycle_trims_at_a_moderate_point():
    for name in LIBRARY_FILES:
        from singletrack.steady.trim import trim

        r = trim(load_cornering_vehicle(name), 15.0, lateral_acceleration=3.0,
                 reference="mass-centre")  # fmt: skip
        assert r.status == "ok", (name, r.reason)
        d = derived_quantities(load_cornering_vehicle(name).bicycle)
        assert float(d["mT"]) > 100.0


bodies = st.lists(
    st.tuples(st.floats(0.1, 50), st.floats(-1, 2), st.floats(-1.5, 0),
              st.floats(0, 5), st.floats(0, 5), st.floats(-1, 1)),
    min_size=2, max_size=6,
)  # fmt: skip


@settings(max_examples=60, deadline=None)
@given(bodies)
def test_combining_preserves_mass_centre_and_inertia_about_any_point(parts):
    bs = [Body(f"b{i}", m, x, z, Ixx=a, Iyy=a + b, Izz=b, Ixz=c * math.sqrt(a * b))
          for i, (m, x, z, a, b, c) in enumerate(parts)]  # fmt: skip
    one = combine_bodies(bs, "all")
    assert one.mass == pytest.approx(sum(b.mass for b in bs), rel=1e-12)
    for point in ((0.0, 0.0), (0.7, -0.4)):
        whole = np.array(one.shifted_inertia(*point))
        summed = np.sum([b.shifted_inertia(*point) for b in bs], axis=0)
        np.testing.assert_allclose(whole, summed, rtol=1e-9, atol=1e-9)


def test_a_bad_data_file_names_the_field(tmp_path):
    text = (SHARED / "sharp-limebeer-2001-tourer.toml").read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("main_frame = 209.6", "main_frame = -209.6"))
    with pytest.raises(SingletrackError, match="main_frame"):
        sharp_limebeer_lumping(bad)

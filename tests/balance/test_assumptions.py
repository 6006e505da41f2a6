"""Coller (2025) S7: assumptions A1-A4 as parameter transformations, Table 1, uprighting moment."""

import numpy as np
import pytest

from singletrack.balance.assumptions import (
    S7_TABLE1,
    apply_assumptions,
    assumption_table,
    uprighting_moment,
)
from singletrack.balance.carriage import LogisticSteer
from singletrack.errors import ParameterError
from singletrack.linear import benchmark_matrices, validation_model
from singletrack.vehicles import derived_quantities, load_vehicle

COEFFS = ("I_c1", "mh", "M_delta", "K_0", "C_1", "K_2")


@pytest.fixture(scope="module")
def table():
    return {r.row: r for r in assumption_table(load_vehicle("rsb1"))}


@pytest.mark.parametrize("row", ["A2+A3+A4", "All"])
def test_table1_rows_reproduced_to_printed_digits(table, row):
    # Coller (2025) S7 Table 1: A2+A3+A4 -> C_1 50.19, K_2 75.37; All -> 49.39, 74.27
    for k, printed in zip(COEFFS, S7_TABLE1[row], strict=True):
        digits = 2 if k in ("I_c1", "mh", "C_1", "K_2") else 3
        assert round(table[row].ours[k], digits) == pytest.approx(printed, abs=1e-12), k


def test_table1_pendulum_columns_unchanged_by_any_assumption(table):
    for r in table.values():
        assert round(r.ours["I_c1"], 2) == 80.82 and round(r.ours["mh"], 2) == 80.95


def test_table1_none_row(table):
    # I_c1, mh, C_1, K_2 to the printed digits; M_delta and K_0 differ (Coller (2025) S7 kept the
    # benchmark's steer-assembly terms, see test_rear_steered and the reproduction notes)
    ours = table["None"].ours
    assert round(ours["C_1"], 2) == 51.48 and round(ours["K_2"], 2) == 71.68
    assert ours["M_delta"] == pytest.approx(1.586, abs=1e-3)
    assert ours["K_0"] == pytest.approx(1.930, abs=1e-3)
    # and they are Coller (2025) S7 Eq. (5)-(6), M_delta = I_Alx + mu I_Txz and K_0 = m_A u_A + mu m alpha,
    # evaluated with rsb1's own steer-assembly terms (MPRS's derived quantities)
    d = derived_quantities(load_vehicle("rsb1"))
    mu = float(d["mu"])
    assert ours["M_delta"] == pytest.approx(float(d["IAlx"] + mu * d["ITxz"]), rel=1e-12)
    assert ours["K_0"] == pytest.approx(float(d["mA"] * d["uA"] + mu * d["mT"] * d["xT"]),
                                        rel=1e-12)  # fmt: skip


def test_table1_a3_a4_row_static_and_inertial_terms(table):
    # with the steer assembly lumped into the pendulum, M_delta = mu m alpha h and
    # K_0 = mu m alpha (Coller (2025) S7 Eq. 5-6 with u_A = 0): the printed 1.174 and 1.364
    r = table["A3+A4"].ours
    assert round(r["M_delta"], 3) == 1.174
    assert round(r["K_0"], 3) == 1.364
    d = derived_quantities(load_vehicle("rsb1"))
    mu, m, alpha, h = float(d["mu"]), float(d["mT"]), float(d["xT"]), float(d["h"])
    assert r["M_delta"] == pytest.approx(mu * m * alpha * h, rel=1e-12)
    assert r["K_0"] == pytest.approx(mu * m * alpha, rel=1e-12)
    # C_1 then follows as mu(S_T + m h) + S_F cos(lam) + m alpha h cos(lam)/beta = 49.52, not
    # the printed 51.49, which needs the unlumped ITxz (Coller (2025) S7 used two different ITxz in one row)
    assert r["C_1"] == pytest.approx(49.52, abs=5e-3)
    # the symbolic form, C1_phidelta = mu S_T + S_F cos(lam) + I_Txz cos(lam)/beta + mu m h
    # (MPRS Eq. A.?), on the lumped set: its I_Txz is the point mass's, not the benchmark's
    lumped = apply_assumptions(load_vehicle("rsb1"), ["A3", "A4"])
    dl = derived_quantities(lumped)
    lam, beta = lumped["lam"], lumped["w"]
    c1 = (mu * float(dl["ST"]) + float(dl["SF"]) * np.cos(lam)
          + float(dl["ITxz"]) * np.cos(lam) / beta + mu * m * h)  # fmt: skip
    assert r["C_1"] == pytest.approx(c1, rel=1e-12)


def test_all_assumptions_give_the_symbolic_row():
    # Coller (2025) S7 Table 1 "All, Symbolic": M_delta = K_0 = 0, C_1 = m h alpha / beta, K_2 = m h / beta
    for name in ("rsb1", "ezrsb", "benchmark", "browser"):
        bike = load_vehicle(name)
        d = derived_quantities(bike)
        m = validation_model(apply_assumptions(bike, ["A1", "A2", "A3", "A4"]), steering="rear")
        mh, alpha, beta = float(d["mT"] * d["h"]), float(d["xT"]), bike["w"]
        assert float(m.M_delta) == pytest.approx(0, abs=1e-12)
        assert float(m.K_0) == pytest.approx(0, abs=1e-12)
        assert float(m.C_1) == pytest.approx(mh * alpha / beta, rel=1e-12)
        assert float(m.K_2) == pytest.approx(mh / beta, rel=1e-12)
        assert float(m.I_c1) == pytest.approx(float(d["ITxx"]), rel=1e-12)


def test_each_assumption_kills_its_terms():
    bike = load_vehicle("rsb1")
    d = derived_quantities(apply_assumptions(bike, ["A3"]))
    assert float(d["uA"]) == pytest.approx(0, abs=1e-12)  # A3: steer mass centre on the axis
    assert float(d["xT"]) == pytest.approx(float(derived_quantities(bike)["xT"]))
    a1 = apply_assumptions(bike, ["A1"])
    assert a1["IRyy"] == 0 and a1["IFyy"] == 0  # A1: no spin inertia
    mats = benchmark_matrices(a1)
    d1 = derived_quantities(a1)
    assert float(mats.C1[1, 0]) == pytest.approx(-float(d1["mu"]) * 0)  # -(mu S_T + S_F cos)
    a2 = apply_assumptions(bike, ["A2"])
    assert a2["lam"] == 0 and a2["c"] == 0
    a4 = derived_quantities(apply_assumptions(bike, ["A4"]))
    mT, xT, zT = float(a4["mT"]), float(a4["xT"]), float(a4["zT"])
    assert float(a4["ITxz"]) == pytest.approx(-mT * xT * zT, rel=1e-12)  # ITxz = m alpha h
    assert float(a4["mA"]) == 0


def test_unknown_assumption_is_an_error():
    with pytest.raises(ParameterError, match="A5"):
        apply_assumptions(load_vehicle("rsb1"), ["A5"])


def test_uprighting_moment_terms_sum_and_simplified_form():
    # Coller (2025) S7 Eq. (11): with A1-A4 the moment is -v m h alpha/beta delta' + v^2 m h/beta delta
    steer = LogisticSteer()
    t = np.linspace(-1, 1.5, 201)
    bike = load_vehicle("rsb1")
    lumped = validation_model(apply_assumptions(bike, ["A1", "A2", "A3", "A4"]), steering="rear")
    d = derived_quantities(bike)
    mh, alpha, beta, v = float(d["mT"] * d["h"]), float(d["xT"]), bike["w"], 1.1
    terms = uprighting_moment(lumped, v, steer(t), steer.derivative(t), steer.second_derivative(t))
    expected = -v * mh * alpha / beta * steer.derivative(t) + v**2 * mh / beta * steer(t)
    np.testing.assert_allclose(terms["total"], expected, rtol=1e-12, atol=1e-12)
    full = validation_model(bike, steering="rear")
    tf = uprighting_moment(full, v, steer(t), steer.derivative(t), steer.second_derivative(t))
    parts = tf["inertial"] + tf["static"] + tf["swing"] + tf["centripetal"]
    np.testing.assert_allclose(tf["total"], parts, rtol=1e-14)
    # non-minimum phase: the total is first negative (destabilising) then positive
    assert tf["total"][np.argmax(np.abs(tf["total"]) > 1)] < 0 and tf["total"][-1] > 0
    # the assumptions are small effects: the sign change happens at about the same time
    cross_full = t[np.argmax(tf["total"] > 0)]
    cross_simple = t[np.argmax(terms["total"] > 0)]
    assert abs(cross_full - cross_simple) < 0.1

"""The reproduction table: every entry complete, every "reproduced" verdict within its stated
tolerance, and the key numbers recomputed here independently of the code that made them."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from singletrack.linear.published import CRITICAL_SPEEDS, EIGENVALUES, MATRICES, SPEEDS
from singletrack.reproduce import PAPERS, reproduction_table

NOTES = Path(__file__).resolve().parents[2] / "docs" / "reproduction-notes.md"
KEYS = {"paper", "quantity", "location", "published", "computed", "unit", "verdict", "note"}


@pytest.fixture(scope="module")
def table():
    return reproduction_table()


@pytest.fixture(scope="module")
def rows(table):
    return table.to_dict()


def _find(rows, paper, text):
    found = [r for r in rows if r["paper"] == paper and r["quantity"].startswith(text)]
    assert found, f"no {paper} entry starting {text!r}"
    return found


def test_every_entry_has_the_keys_and_a_known_paper(rows):
    assert {r["paper"] for r in rows} == set(PAPERS)
    for r in rows:
        assert set(r) >= KEYS, r
        assert r["verdict"] in ("reproduced", "differs")
        assert r["location"] and r["quantity"]
        if r["verdict"] == "differs":
            assert r["note"], f"{r['quantity']}: a difference needs its reason"
    json.dumps(rows, allow_nan=False)  # JSON as printed: no NaN


def test_every_note_link_is_an_anchor_of_the_reproduction_notes(table):
    anchors = set(re.findall(r"\{#([a-z0-9-]+)\}", NOTES.read_text(encoding="utf-8")))
    for e in table:
        if e.anchor:
            assert e.anchor in anchors, f"{e.quantity}: anchor {e.anchor!r} not in {NOTES.name}"


def test_reproduced_entries_agree_within_their_tolerance(rows):
    for r in rows:
        if r["verdict"] != "reproduced":
            continue
        c = r["computed"]
        assert c is not None and math.isfinite(c)
        if r["comparison"] == "equal":
            assert abs(c - r["published"]) <= r["tolerance"] * (1 + 1e-9) + 1e-15 * max(
                1, abs(r["published"])), r
        else:
            assert isinstance(r["published"], str)  # a claim, checked against a stated bound


def test_differing_entries_really_differ(rows):
    for r in rows:
        if r["verdict"] == "differs" and r["computed"] is not None and r["comparison"] == "equal":
            assert abs(r["computed"] - r["published"]) > r["tolerance"], r


def _published_eigenvalues(v: float) -> np.ndarray:
    """Eigenvalues of M s^2 + v C1 s + g K0 + v^2 K2 from the *published* matrices (numpy)."""
    M, C1, K0, K2 = (MATRICES[k] for k in ("M", "C1", "K0", "K2"))
    g = 9.81
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ (g * K0 + v**2 * K2), -v * Minv @ C1]])
    return np.linalg.eigvals(A)


def test_meijaard2007_eigenvalues_from_the_published_matrices(rows):
    # Meijaard et al. (2007) Table 2: an independent eigen-solve of the published matrices
    for k, v in enumerate(SPEEDS):
        ev = _published_eigenvalues(v)
        np.testing.assert_allclose(np.sort_complex(ev), np.sort_complex(EIGENVALUES[k]), atol=1e-11)
        capsize = _find(rows, "meijaard2007", f"capsize eigenvalue, v = {v:g} m/s")[0]
        assert capsize["computed"] == pytest.approx(EIGENVALUES[k][2].real, abs=1e-11)


def test_meijaard2007_critical_speeds_by_root_finding(rows):
    def weave_real(v):
        ev = _published_eigenvalues(v)
        return ev[np.abs(ev.imag) > 1e-9].real.max()

    def capsize_real(v):
        ev = _published_eigenvalues(v)
        return ev[np.abs(ev.imag) <= 1e-9].real.max()

    v_w = brentq(weave_real, 3.0, 5.0, xtol=1e-14)
    v_c = brentq(capsize_real, 5.0, 7.0, xtol=1e-14)
    assert v_w == pytest.approx(CRITICAL_SPEEDS["weave"], abs=1e-10)
    assert v_c == pytest.approx(CRITICAL_SPEEDS["capsize"], abs=1e-10)
    assert _find(rows, "meijaard2007", "weave speed")[0]["computed"] == pytest.approx(v_w, abs=1e-10)
    assert _find(rows, "meijaard2007", "capsize speed")[0]["computed"] == pytest.approx(v_c, abs=1e-10)


def test_coller2025_crossover_and_balance_authority_closed_forms(rows):
    # Coller (2025) Eq. (23) v_cr = alpha sqrt(m g h / I_c1) and Eq. (24) for the rear-steered
    # simplified model, b_u = (v^2 - v v_cr) / (2 g beta), with its Fig 15 parameters
    m, h, I, g = 94.0, 0.861, 80.8, 9.81
    v_rsb1 = 0.61 * 1.09 * math.sqrt(m * g * h / I)
    v_ez = 0.2 * 0.62 * math.sqrt(m * g * h / I)
    assert _find(rows, "coller2025", "RSB1 crossover speed")[0]["computed"] == pytest.approx(v_rsb1)
    assert _find(rows, "coller2025", "EZRSB crossover speed")[0]["computed"] == pytest.approx(v_ez)
    b_16 = abs(1.6**2 - 1.6 * v_rsb1) / (2 * g * 1.09)
    assert _find(rows, "coller2025", "RSB1 at 1.6 m/s: |b_u|")[0]["computed"] == pytest.approx(b_16)
    b_ez = (2.1**2 - 2.1 * v_ez) / (2 * g * 0.62)
    entry = _find(rows, "coller2025", "EZRSB at 2.1 m/s: b_u")[0]
    assert entry["computed"] == pytest.approx(b_ez) and entry["verdict"] == "differs"


def test_coller2025_s7_table1_closed_form_rows(rows):
    # Coller (2025) S7 Table 1 "All": C_1 = m h alpha / beta with alpha = x_T = 0.665 m, beta = 1.09 m;
    # "A2, A3 & A4": C_1 = S_F + m h alpha / beta (S_F = I_Fyy / r_F of the benchmark wheel)
    import singletrack as st

    rsb = st.load_vehicle("rsb1")
    mh = 80.95
    c1_all = mh * 0.665 / 1.09
    s_f = rsb["IFyy"] / rsb["rF"]
    found = _find(rows, "coller2025", "Coller (2025) S7 Eq. (4) coefficient C_1 of rsb1, all")
    assert found[0]["computed"] == \
        pytest.approx(c1_all, rel=1e-12)
    found = _find(rows, "coller2025", "Coller (2025) S7 Eq. (4) coefficient C_1 of rsb1, A2, A3")
    assert found[0]["computed"] == \
        pytest.approx(s_f + c1_all, rel=1e-12)


def test_cossalter2010_sum_is_the_sum_of_its_parts(rows):
    n, f, s = (_find(rows, "cossalter2010", k)[0]["computed"]
               for k in ("normal-load", "lateral-force", "N + F"))
    assert s == pytest.approx(n + f, abs=1e-12)
    # the paper's signs: N misaligning (> 0), F aligning (< 0)
    assert n > 0 > f


def test_karanam2011_table3_is_listed_but_not_computed(rows):
    cases = _find(rows, "karanam2011", "f1(0), Case")
    assert len(cases) == 9
    assert all(r["computed"] is None and r["verdict"] == "differs" for r in cases)


def test_paper_filter_and_unknown_key():
    from singletrack.errors import ParameterError

    only = reproduction_table("cossalter2010")
    assert {e.paper for e in only} == {"cossalter2010"}
    with pytest.raises(ParameterError, match="expected one of"):
        reproduction_table("no-such-paper")


def test_cli_reproduce_json(run_cli):
    code, out, err = run_cli(["reproduce", "--json", "--paper", "coller2025"])
    assert code == 0, err
    rows = json.loads(out)
    assert len(rows) == len(reproduction_table("coller2025"))
    assert all(set(r) >= KEYS for r in rows)
    code, out, err = run_cli(["reproduce", "--paper", "nope"])
    assert code == 2 and "expected one of" in err and "Traceback" not in err

"""The report section of Coller (2025) holds the quotes, S7 Table 1 and the figures, with the
API's numbers."""

import pytest

from singletrack.balance.assumptions import assumption_table
from singletrack.balance.carriage import PAPER_RSB1
from singletrack.balance.quotes import coller2025_quotes
from singletrack.report.sections.balance import balance_section
from singletrack.vehicles import load_vehicle


@pytest.fixture(scope="module")
def section():
    return balance_section()


def _tables(section):
    return [it for it in section.items if it.kind == "table"]


def _captions(section):
    return " ".join(f"{it.caption} {it.reproduces}" for it in section.items if it.kind == "figure")


def test_quotes_table_is_the_api(section):
    quotes = next(t for t in _tables(section) if "quoted number" in t.caption)
    api = coller2025_quotes()
    assert len(quotes.rows) == len(api)
    for row, q in zip(quotes.rows, api, strict=True):
        assert float(row[1]) == q.printed
        assert float(row[2]) == pytest.approx(q.computed, abs=1e-4)
        assert row[3].lower() == ("yes" if q.follows else "no")


def test_table1_rows_in_the_report(section):
    t1 = next(t for t in _tables(section) if "Coller (2025) S7 Table 1" in t.caption)
    api = {r.row: r for r in assumption_table(load_vehicle("rsb1"))}
    by_row = {row[0]: row for row in t1.rows}
    # the closed-form rows, to the printed digits (Coller (2025) S7 Table 1)
    assert by_row["A2+A3+A4"][5] == "50.19 / 50.19" and by_row["A2+A3+A4"][6] == "75.37 / 75.37"
    assert by_row["All"][5] == "49.39 / 49.39" and by_row["All"][6] == "74.27 / 74.27"
    assert set(by_row) == set(api)


def test_figures_and_crossover_in_the_report(section):
    caps = _captions(section)
    for needed in ("Fig 7", "Figs 8-10", "Fig 15", "Fig 17", "Uprighting", "Closed-loop rides",
                   "robustness"):
        assert needed in caps, needed
    assert f"{PAPER_RSB1.crossover_speed:.3f}" in caps
    ctrb = next(t for t in _tables(section) if "Controllability" in t.caption)
    rsb1 = next(r for r in ctrb.rows if r[0] == "RSB1")
    assert rsb1[-1] == "NO"  # unstabilisable at the crossover (PBH)

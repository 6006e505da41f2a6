"""The built report as a reader gets it: every section and reproduction table, valid ids,
figures captioned with what they reproduce and the command that regenerates them, no internal
words, numbers shown to chosen digits, text columns left-aligned."""

from __future__ import annotations

import re
from html.parser import HTMLParser
from pathlib import Path

import pytest

from singletrack.report.build import figure_names
from singletrack.report.document import Figure, Section, Table, prefix_svg_ids, render_html
from singletrack.reproduce import PAPERS


class _Page(HTMLParser):
    """Ids, sections, figures and the text outside SVGs of a page."""

    def __init__(self) -> None:
        super().__init__()
        self.ids: list[str] = []
        self.sections: list[str] = []
        self.figures: list[dict[str, str]] = []
        self.cells: list[tuple[str, str]] = []  # (class, text) of each td
        self.text: list[str] = []
        self._svg = 0
        self._cell: list[str] | None = None
        self._cell_class = ""

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.append(a["id"])
        if tag == "svg":
            self._svg += 1
        elif tag == "section":
            self.sections.append(a.get("id", ""))
        elif tag == "figure":
            self.figures.append(a)
        elif tag == "td":
            self._cell, self._cell_class = [], a.get("class", "")

    def handle_endtag(self, tag):
        if tag == "svg":
            self._svg -= 1
        elif tag == "td" and self._cell is not None:
            self.cells.append((self._cell_class, "".join(self._cell).strip()))
            self._cell = None

    def handle_data(self, data):
        if self._svg:
            return
        self.text.append(data)
        if self._cell is not None:
            self._cell.append(data)


@pytest.fixture(scope="module")
def page(report_html: Path) -> _Page:
    p = _Page()
    p.feed(report_html.read_text(encoding="utf-8"))
    return p


def test_every_section_and_reproduction_table_is_there(page):
    for key in PAPERS:
        assert f"reproduction-{key}" in page.sections
    for anchor in ("reproduction", "linear", "balance", "steady-cain2012", "trials-cain2012",
                   "trim-cossalter2010", "trim-longitudinal", "master-karanam2011"):
        assert anchor in page.sections, anchor


def test_no_element_id_repeats(page):
    seen: dict[str, int] = {}
    for i in page.ids:
        seen[i] = seen.get(i, 0) + 1
    repeated = {k: n for k, n in seen.items() if n > 1}
    assert not repeated, f"{len(repeated)} ids repeat, e.g. {list(repeated)[:5]}"


def test_every_figure_can_be_regenerated_alone(page, report_html):
    names = [f.get("data-name") for f in page.figures]
    assert len(names) >= 30 and all(names)
    assert sorted(names) == sorted(figure_names())
    text = " ".join(page.text)
    for name in names:
        assert f"singletrack report --figure {name} --out figures" in text


def test_no_internal_words_and_no_literal_backticks(page):
    text = " ".join(page.text)
    for pattern in (r"\b[Ss]eed \d", r"\b[Ii]ssue \d", r"tests/", r"`"):
        found = re.search(pattern, text)
        context = text[max(0, found.start() - 60):found.end() + 60] if found else ""
        assert found is None, f"{pattern!r} in the report: ...{context}..."


def test_numbers_are_shown_to_chosen_digits(page):
    # float round-off printed in full (80.81722000000001, 0.29999999999999999) is a fault
    noisy = [t for _, t in page.cells if re.search(r"\.\d*(0{7,}|9{7,})\d", t)]
    assert not noisy, noisy[:5]


def test_text_cells_left_and_number_cells_right(page):
    classes = {t: c for c, t in page.cells}
    assert classes.get("ok", "") == "" and classes.get("reproduced", "") == ""
    numbers = [c for c, t in page.cells if re.fullmatch(r"-?\d+\.\d+", t)]
    assert numbers and all(c == "num" for c in numbers)


def test_ids_are_prefixed_per_figure_when_rendered():
    svg = '<svg><defs><path id="g"/></defs><use xlink:href="#g"/><g clip-path="url(#g)"/></svg>'
    section = Section("s", "s", [Figure(svg, "a", "x"), Figure(svg, "b", "y"), Table(["c"], [[1]])])
    html = render_html([section], "t", {})
    assert html.count('id="fig1-g"') == 1 and html.count('id="fig2-g"') == 1
    assert 'href="#fig2-g"' in html and "url(#fig1-g)" in html
    assert prefix_svg_ids('<svg><a href="#other"/></svg>', "p-") == '<svg><a href="#other"/></svg>'


def test_figure_cli_regenerates_one_figure(run_cli, tmp_path):
    code, out, err = run_cli(["report", "--list-figures"])
    assert code == 0 and out.split() == figure_names()
    code, out, err = run_cli(["report", "--figure", "balance-steer-input", "--out", tmp_path])
    assert code == 0, err
    svg = (tmp_path / "balance-steer-input.svg").read_text(encoding="utf-8")
    assert svg.startswith("<svg") and svg.rstrip().endswith("</svg>")
    code, out, err = run_cli(["report", "--figure", "nope", "--out", tmp_path])
    assert code == 2 and "expected one of" in err and "Traceback" not in err
    (tmp_path / "file").write_text("x")
    code, out, err = run_cli(["report", "--out", tmp_path / "file"])
    assert code == 2 and "expected a directory" in err

"""The reproduction tables: a summary, then one section per paper, from
:func:`singletrack.reproduce.reproduction_table` (computed on every build)."""

from __future__ import annotations

from typing import Any

from markupsafe import Markup, escape

from singletrack.report.document import Section, Table, Text

__all__ = ["DOCS_SITE", "number_text", "reproduction_sections"]

#: Where the docs site is, relative to the report's folder (``make docs`` builds it into site/).
DOCS_SITE = "../site"


def _significant(value: float) -> int:
    """Significant digits of a published value as printed (its shortest repr)."""
    text = repr(abs(float(value))).lower()
    mantissa = text.split("e")[0].replace(".", "").lstrip("0")
    return max(1, len(mantissa.rstrip("0")) if "." not in text.split("e")[0] else len(mantissa))


def number_text(value: Any, digits: int = 4) -> str:
    """A value for the table: a published number as printed, ours to ``digits`` significant
    figures, text as it is, ``None`` as "not computed".

    Examples
    --------
    >>> number_text(2.08455146), number_text(None), number_text(0.05, 2)
    ('2.085', 'not computed', '0.05')
    """
    if value is None:
        return "not computed"
    if isinstance(value, str):
        return value
    return f"{float(value):.{digits}g}"


def _note(entry: Any) -> Markup:
    """The note and where its reproduction note is (the report stands alone, so the pointer is
    the docs page and anchor, also the docs site's ``reproduction-notes.html#anchor``)."""
    note = escape(entry.note)
    if not entry.anchor:
        return Markup(note)
    return Markup(f'{note} See <code title="{escape(DOCS_SITE)}/reproduction-notes.html#'
                  f'{escape(entry.anchor)}">{escape(entry.link)}</code>.')  # fmt: skip


def _rows(table: Any) -> list[list[Any]]:
    rows = []
    for e in table:
        pub = e.published
        digits = max(4, _significant(pub)) if isinstance(pub, (int, float)) else 4
        published = repr(float(pub)) if isinstance(pub, (int, float)) else number_text(pub)
        diff = e.difference
        rows.append([e.quantity, e.location, published, number_text(e.computed, digits),
                     "-" if diff is None else f"{diff:+.2g}", e.unit or "-", e.verdict,
                     _note(e)])  # fmt: skip
    return rows


def reproduction_sections() -> list[Section]:
    """The summary section and one section per paper."""
    from singletrack.reproduce import PAPERS, reproduction_table

    table = reproduction_table()
    summary = table.summary()
    total = len(table)
    reproduced = sum(row["reproduced"] for row in summary)
    intro = Text(
        "<p>Every number that the papers singletrack implements print and singletrack computes, "
        "with the paper's value, ours (computed while this report was built), the difference "
        "and a verdict: <i>reproduced</i> when ours agrees within the stated tolerance (half a "
        "unit in the printed digit, or the paper's 'about'; round-off for Meijaard et al. "
        "2007), <i>differs</i> with the reason and a link to its reproduction note. Where the "
        "paper states a trend or a bound instead of a number, ours is checked against it. "
        f"{reproduced} of {total} entries are reproduced. The same list: "
        "<code>singletrack reproduce --json</code>.</p>")
    rows = [[Markup(f'<a href="#reproduction-{row["paper"]}">{escape(row["citation"])}</a>'),
             row["paper"], row["entries"], row["reproduced"], row["differs"]]
            for row in summary]  # fmt: skip
    sections = [Section("Reproduction of published numbers: summary", "reproduction", [
        intro,
        Table(["paper", "key", "entries", "reproduced", "differs"], rows,
              "Reproduction summary per paper (full references in the docs, references page)."),
    ], "singletrack.reproduce; singletrack reproduce")]  # fmt: skip
    columns = ["quantity", "location", "published", "singletrack", "difference", "unit", "verdict",
               "note"]  # fmt: skip
    for row in summary:
        key = row["paper"]
        mine = table.for_paper(key)
        sections.append(Section(
            f"Reproduction: {PAPERS[key]}", f"reproduction-{key}",
            [Table(columns, _rows(mine),
                   f"{PAPERS[key]}: {row['reproduced']} of {row['entries']} reproduced. "
                   f"`singletrack reproduce --paper {key}`")],
            f"singletrack.reproduce.{key}"))  # fmt: skip
    return sections

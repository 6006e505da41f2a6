"""CLI verb ``reproduce``: the reproduction table (published numbers against ours)."""

from __future__ import annotations

from typing import Annotated

import typer

from singletrack.cli._common import JsonOpt, console, emit_json

__all__ = ["format_value", "register"]


def format_value(value: object, digits: int = 6) -> str:
    """A published or computed value for a table: numbers to ``digits`` significant figures,
    text unchanged, ``None`` as a dash.

    Examples
    --------
    >>> format_value(80.81722000000001), format_value(None), format_value("negative")
    ('80.8172', '-', 'negative')
    """
    if value is None:
        return "-"
    if isinstance(value, (int, float)):
        return f"{float(value):.{digits}g}"
    return str(value)


def register(app: typer.Typer) -> None:
    @app.command()
    def reproduce(
        as_json: JsonOpt = False,
        paper: Annotated[
            str | None,
            typer.Option(help="one paper by reference key: meijaard2007, coller2025, cain2012, "
                              "cossalter2010 or karanam2011 (default: all)"),
        ] = None,
    ) -> None:
        """Every number the papers print that singletrack computes: published, ours, the
        difference and the verdict (reproduced / differs, with the reason)."""
        from rich.table import Table

        from singletrack.reproduce import PAPERS, reproduction_table

        table = reproduction_table(paper)
        if as_json:
            emit_json(table.to_dict())
            return
        for row in table.summary():
            key = row["paper"]
            out = Table("quantity", "location", "published", "computed", "unit", "verdict",
                        title=f"{PAPERS[key]} ({key}): {row['reproduced']} of {row['entries']} "
                              "reproduced")  # fmt: skip
            for e in table.for_paper(key):
                verdict = "reproduced" if e.verdict == "reproduced" else "[bold]differs[/bold]"
                out.add_row(e.quantity, e.location, format_value(e.published),
                            format_value(e.computed), e.unit, verdict)  # fmt: skip
            console.print(out)
        console.print("Reasons for each 'differs': singletrack reproduce --json (key 'note') and "
                      "docs/reproduction-notes.md.")  # fmt: skip

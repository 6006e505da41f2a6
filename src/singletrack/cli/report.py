"""CLI verb ``report``: the HTML report."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from singletrack.cli._common import check_out, err_console

__all__ = ["register"]


def register(app: typer.Typer) -> None:
    @app.command()
    def report(
        out: Annotated[Path, typer.Option(
            help="output folder for index.html (made if missing; index.html is replaced "
            "whole)")] = Path("report"),
    ) -> None:
        """Write the HTML report (every section, figures embedded) to OUT/index.html."""
        from rich.progress import Progress

        from singletrack.report.build import SECTION_BUILDERS, build_report

        check_out(out, (), "--out", folder=True)
        with Progress(console=err_console, transient=True) as bar:
            task = bar.add_task("report", total=len(SECTION_BUILDERS))
            started: list[str] = []

            def progress(title: str) -> None:
                if started:
                    bar.advance(task)
                started.append(title)
                bar.update(task, description=f"section: {title}")

            path = build_report(out, progress)
            bar.advance(task)
        err_console.print(f"wrote {path}")

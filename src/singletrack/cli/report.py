"""CLI verb ``report``: the HTML report."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

__all__ = ["register"]


def register(app: typer.Typer) -> None:
    @app.command()
    def report(
        out: Annotated[Path, typer.Option(help="output directory for index.html")] = Path("report"),
    ) -> None:
        """Write the HTML report (every section, figures embedded) to OUT/index.html."""
        from rich.progress import Progress

        from singletrack.report.build import SECTION_BUILDERS, build_report

        with Progress(console=Console(stderr=True)) as bar:
            task = bar.add_task("report", total=len(SECTION_BUILDERS))
            started: list[str] = []

            def progress(title: str) -> None:
                if started:
                    bar.advance(task)
                started.append(title)
                bar.update(task, description=f"section: {title}")

            path = build_report(out, progress)
            bar.advance(task)
        Console(stderr=True).print(f"wrote {path}")



"""Building blocks of the HTML report: sections of text, tables and embedded figures.

Each package that owns numbers writes its own section function returning a :class:`Section`;
this module only renders. Figures are embedded as inline SVG, so ``index.html`` stands alone.
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import io
import os
from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from typing import Any

import jinja2
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

__all__ = ["Figure", "Section", "Table", "Text", "figure_svg", "render_html", "write_report"]


@dataclasses.dataclass(frozen=True)
class Text:
    html: str
    kind: str = "text"


@dataclasses.dataclass(frozen=True)
class Table:
    columns: Sequence[str]
    rows: Sequence[Sequence[Any]]
    caption: str = ""
    kind: str = "table"


@dataclasses.dataclass(frozen=True)
class Figure:
    svg: str
    caption: str = ""
    kind: str = "figure"


@dataclasses.dataclass(frozen=True)
class Section:
    title: str
    anchor: str
    items: Sequence[Text | Table | Figure]
    source: str = ""


def figure_svg(fig: Any) -> str:
    """A matplotlib figure as an inline SVG string (the figure is closed)."""
    buf = io.StringIO()
    fig.savefig(buf, format="svg", bbox_inches="tight")
    plt.close(fig)
    text = buf.getvalue()
    return text[text.find("<svg") :]


def fmt(value: Any, digits: int = 6) -> str:
    """Numbers for tables: ``digits`` significant figures; text (including numbers a section
    formatted itself, with the digits and sign it chose) unchanged."""
    if isinstance(value, str):
        return value
    if isinstance(value, (int,)) and not isinstance(value, bool):
        return str(value)
    try:
        x = float(value)
    except (TypeError, ValueError):
        return str(value)
    return f"{x:.{digits}g}"


def render_html(sections: Sequence[Section], title: str, meta: dict[str, str]) -> str:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(resources.files("singletrack.report") / "templates")),
        autoescape=jinja2.select_autoescape(["html"]),
    )
    env.filters["fmt"] = fmt
    template = env.get_template("report.html")
    return template.render(
        sections=sections,
        title=title,
        meta=meta,
        generated=_dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
    )


def write_report(
    sections: Sequence[Section], out_dir: str | os.PathLike[str], title: str, meta: dict[str, str]
) -> Path:
    """Write ``out_dir/index.html`` atomically and return its path."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    html = render_html(sections, title, meta)
    from singletrack.files import atomic_write_text

    atomic_write_text(out / "index.html", html)
    return out / "index.html"

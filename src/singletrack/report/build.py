"""Assemble the report from each package's section."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

from singletrack.report.document import Section, write_report

__all__ = ["SECTION_BUILDERS", "build_report"]


def _linear() -> Section:
    from singletrack.report.sections.linear import linear_section

    return linear_section()


def _balance() -> Section:
    from singletrack.report.sections.balance import balance_section

    return balance_section()


def _steady() -> Section:
    from singletrack.report.sections.steady import steady_section

    return steady_section()


def _trim() -> Section:
    from singletrack.report.sections.trim import trim_section

    return trim_section()


def _master() -> Section:
    from singletrack.report.sections.master import master_section

    return master_section()


def _trials() -> Section:
    from singletrack.report.sections.trials import trials_section

    return trials_section()


def _sweep() -> Section:
    from singletrack.report.sections.sweep import sweep_section

    return sweep_section()


def _dynamics() -> Section:
    from singletrack.report.sections.dynamics import dynamics_section

    return dynamics_section()


#: (title, builder) in report order; later capabilities append theirs here.
SECTION_BUILDERS: list[tuple[str, Callable[[], Section]]] = [
    ("linear model", _linear),
    ("balance (seed 001)", _balance),
    ("steady turning (seed 000)", _steady),
    ("trials (seed 000)", _trials),
    ("cornering trim (seed 003)", _trim),
    ("master curves (seed 004)", _master),
    ("nonlinear dynamics", _dynamics),
    ("design-space sweeps", _sweep),
]


def build_report(
    out_dir: str | os.PathLike[str], progress: Callable[[str], None] | None = None
) -> Path:
    """Build every section and write ``out_dir/index.html``; returns its path."""
    from singletrack import __version__

    sections = []
    for title, builder in SECTION_BUILDERS:
        if progress:
            progress(title)
        sections.append(builder())
    return write_report(sections, out_dir, "singletrack report", {"singletrack": __version__})

"""The report, built once per test session (every section, in worker processes)."""

from __future__ import annotations

from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def report_html(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``index.html`` of a freshly built report."""
    from singletrack.report.build import build_report

    return build_report(tmp_path_factory.mktemp("report"))

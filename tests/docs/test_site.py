"""The docs site builds in strict mode (no broken links, anchors or API references), offline,
and covers what it must: install, conventions, a tutorial per capability, the API reference,
the reproduction notes and the references."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    pytest.importorskip("mkdocs", reason="mkdocs not installed (docs extra)")
    out = tmp_path_factory.mktemp("site")
    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir",
                           str(out), "-f", str(REPO / "mkdocs.yml")], capture_output=True,
                          text=True, cwd=REPO, env={**os.environ, "NO_MKDOCS_2_WARNING": "1"})  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-4000:]
    return out


def test_strict_build_has_every_page(site):
    for page in ("index", "install", "conventions", "vehicles", "linear", "balance", "steady",
                 "trials", "trim", "master", "tyres", "reproduction", "reproduction-notes",
                 "references", "cli", "api/index", "api/reproduce", "api/steady"):
        assert (site / f"{page}.html").is_file(), page


def test_api_reference_is_rendered_from_docstrings(site):
    html = (site / "api" / "reproduce.html").read_text(encoding="utf-8")
    assert "reproduction_table" in html and "ReproductionEntry" in html
    assert "Every published number singletrack computes" in html  # the docstring's summary


def test_references_have_the_keys(site):
    text = (REPO / "docs" / "references.md").read_text(encoding="utf-8")
    for key in ("meijaard2007", "cain2012", "coller2025", "cossalter2010", "karanam2011",
                "sharp2001"):
        assert re.search(rf"^`{key}`$", text, re.M), key


def test_no_page_fetches_from_the_network(site):
    # no web fonts, no CDN scripts or styles: everything a page loads is in the site
    for page in site.rglob("*.html"):
        html = page.read_text(encoding="utf-8")
        remote = re.findall(r'<(?:script|img|link|iframe)\b[^>]*\b(?:src|href)="((?:https?:)?//[^"]+)"',
                            html)
        assert not remote, (page.name, remote[:3])

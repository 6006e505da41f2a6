"""The generated report and the docs site in a real browser (Debian's headless Chromium driven
by Selenium): no console errors, every figure drawn with a size, every section and the
reproduction tables present, a screenshot that is not blank.

Skipped, with the reason, only where Chromium or its driver is not installed (CI installs the
``chromium`` and ``chromium-driver`` packages)."""

from __future__ import annotations

import io
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from singletrack.reproduce import PAPERS

REPO = Path(__file__).resolve().parents[2]
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-dev-shm-usage", "--window-size=1280,1600", "--hide-scrollbars")  # fmt: skip

if not (Path(CHROMIUM).exists() and Path(CHROMEDRIVER).exists()):
    pytest.skip("Chromium or chromedriver not installed (apt-get install chromium "
                "chromium-driver)", allow_module_level=True)  # fmt: skip
webdriver = pytest.importorskip("selenium.webdriver", reason="selenium not installed (test extra)")


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in FLAGS:
        options.add_argument(flag)
    options.add_argument(f"--user-data-dir={tmp_path_factory.mktemp('chromium-profile')}")
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(options=options, service=Service(CHROMEDRIVER))
    driver.set_page_load_timeout(180)
    driver.set_script_timeout(60)
    yield driver
    driver.quit()


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    pytest.importorskip("mkdocs", reason="mkdocs not installed (docs extra)")
    out = tmp_path_factory.mktemp("site")
    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--site-dir", str(out), "-f",
                           str(REPO / "mkdocs.yml")], capture_output=True, text=True, cwd=REPO,
                          env={**__import__("os").environ, "NO_MKDOCS_2_WARNING": "1"})  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    return out


@pytest.fixture(scope="module")
def site_url(site):
    """The site served on the loopback interface (as a reader's browser would get it: the
    search worker does not start from file://), for the duration of the module."""
    import functools
    import http.server
    import threading

    handler = functools.partial(_QuietHandler, directory=str(site))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


class _QuietHandler(__import__("http.server").server.SimpleHTTPRequestHandler):
    def log_message(self, *args):  # no request log on stderr
        pass


def _open(driver, where: Path | str) -> list[dict]:
    """Load a file from disk (a Path) or a URL and return the console messages of that page."""
    driver.get_log("browser")  # drop what came before
    driver.get(where.resolve().as_uri() if isinstance(where, Path) else where)
    driver.execute_script("return document.readyState")
    import time

    time.sleep(1.0)  # let late scripts (search worker) report
    return driver.get_log("browser")


def _errors(logs: list[dict]) -> list[str]:
    return [entry["message"] for entry in logs if entry.get("level") == "SEVERE"]


def _not_blank(png: bytes) -> tuple[float, float]:
    """(share of non-white pixels, standard deviation of the grey levels) of a screenshot."""
    import matplotlib.image as mpimg

    img = mpimg.imread(io.BytesIO(png), format="png")[..., :3]
    grey = img.mean(axis=-1)
    return float(np.mean(grey < 0.95)), float(grey.std())


def test_report_in_the_browser(browser, report_html):
    logs = _open(browser, report_html)
    assert not _errors(logs), _errors(logs)
    sizes = browser.execute_script(
        "return Array.from(document.querySelectorAll('figure svg')).map(s => {"
        " const r = s.getBoundingClientRect(); return [r.width, r.height]; });")
    n_figures = report_html.read_text(encoding="utf-8").count("<figure ")
    assert len(sizes) == n_figures >= 30
    assert all(w > 100 and h > 50 for w, h in sizes), [s for s in sizes if min(s) <= 50]
    sections = browser.execute_script(
        "return Array.from(document.querySelectorAll('section')).map(s => s.id);")
    for key in PAPERS:
        assert f"reproduction-{key}" in sections
        rows = browser.execute_script(
            f"return document.querySelectorAll('#reproduction-{key} table tbody tr').length;")
        assert rows > 0, key
    assert len(sections) >= 13
    share, spread = _not_blank(browser.get_screenshot_as_png())
    assert share > 0.02 and spread > 0.05, (share, spread)
    # one figure scrolled into view and drawn: its own screenshot has ink
    fig = browser.find_element("css selector", "#figure-1 svg")
    browser.execute_script("arguments[0].scrollIntoView();", fig)
    share, spread = _not_blank(fig.screenshot_as_png)
    assert share > 0.02 and spread > 0.05, (share, spread)
    # nothing wider than the page: tables scroll inside their own box
    overflow = browser.execute_script(
        "return document.documentElement.scrollWidth - document.documentElement.clientWidth;")
    assert overflow <= 1, overflow


@pytest.mark.parametrize("page", ["index.html", "balance.html"])
def test_docs_site_in_the_browser(browser, site_url, page):
    logs = _open(browser, f"{site_url}/{page}")
    assert not _errors(logs), _errors(logs)
    title = browser.execute_script("return document.querySelector('h1').textContent;")
    assert title.strip()
    links = browser.execute_script("return document.querySelectorAll('nav a').length;")
    assert links > 10
    share, spread = _not_blank(browser.get_screenshot_as_png())
    assert share > 0.02 and spread > 0.05, (share, spread)

"""The explorer in a real browser: Debian's headless chromium driven by Selenium (chromedriver).

Starts ``singletrack explore`` on a free loopback
port, loads the page, moves the trail slider through BokehJS's model API, and checks that the
plotted weave speed becomes what ``singletrack critical-speeds`` prints for a vehicle file with
that trail; uploads a broken file and reads the CLI's message in the page; downloads the
vehicle and reads it back; undoes the changes; refuses a path sent by the page; checks that the page
loads every script from the server itself and logs no console error; saves docs/explore.png;
stops the server. The update times after each slider move are measured and reported (the
goals, 200 ms for stability/balance and 1 s for steady turning, are checked only with
SINGLETRACK_EXPLORE_TIMING=strict: a shared machine's load makes wall-clock asserts flaky).
"""

from __future__ import annotations

import json
import os
import queue
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request
from pathlib import Path

import pytest

import singletrack
from singletrack.cli import main as cli_main
from singletrack.explore.server import free_port
from singletrack.vehicles import load_vehicle, read_vehicle_file, write_toml

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"
REPO = Path(__file__).resolve().parents[2]
SCREENSHOT = REPO / "docs" / "explore.png"

pytestmark = pytest.mark.skipif(
    not (os.path.exists(CHROMIUM) and os.path.exists(CHROMEDRIVER)),
    reason="Debian's chromium and chromium-driver are not installed (apt-get install chromium "
    "chromium-driver); the browser test needs them",
)

# the console script `singletrack`, run with this interpreter
CLI = "import sys; from singletrack.cli import main; sys.exit(main(sys.argv[1:]))"

FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--window-size=1440,1180")  # fmt: skip

# set a model's value; wait for a data source to change (ms from the move, in the browser)
MOVE_JS = """
const [name, value, source, attr, done] = arguments.length === 5 ? arguments
  : [arguments[0], arguments[1], arguments[2], "value", arguments[3]];
const doc = Bokeh.documents[0];
const s = doc.get_model_by_name(source);
const t0 = performance.now(); let fired = false;
s.properties.data.change.connect(() => {
  if (!fired) { fired = true; done(performance.now() - t0); } });
doc.get_model_by_name(name)[attr] = value;
"""


def _model(driver, name: str, attr: str):
    return driver.execute_script(
        "const m = Bokeh.documents[0].get_model_by_name(arguments[0]); const v = m[arguments[1]];"
        "return (v && v.length !== undefined && typeof v !== 'string') ? Array.from(v) : v;",
        name, attr)  # fmt: skip


def _data(driver, source: str, column: str) -> list[float]:
    return driver.execute_script(
        "return Array.from(Bokeh.documents[0].get_model_by_name(arguments[0]).data[arguments[1]])",
        source, column)  # fmt: skip


def _wait(predicate, timeout: float = 30.0, what: str = "condition"):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.1)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def _severe(driver) -> list[dict]:
    return [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]


@pytest.fixture(scope="module")
def server():
    port = free_port()
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(Path(singletrack.__file__).parents[1]), os.environ.get("PYTHONPATH", "")]))  # fmt: skip
    env.pop("BOKEH_RESOURCES", None)
    command = [sys.executable, "-c", CLI, "explore", "benchmark", "--port", str(port)]
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env=env)  # fmt: skip
    lines: queue.Queue[str] = queue.Queue()
    threading.Thread(target=lambda: [lines.put(x) for x in proc.stdout], daemon=True).start()
    url = None
    end = time.monotonic() + 120
    seen = []
    while url is None and time.monotonic() < end and proc.poll() is None:
        try:
            line = lines.get(timeout=1)
        except queue.Empty:
            continue
        seen.append(line)
        if "serving" in line:
            url = line.split(" at ")[1].split()[0]
    if url is None:
        proc.kill()
        raise AssertionError(f"the explorer did not start: {''.join(seen)}")
    assert url == f"http://127.0.0.1:{port}/"  # loopback by default, address printed
    yield url
    proc.terminate()
    try:
        proc.wait(timeout=20)
    except subprocess.TimeoutExpired:  # pragma: no cover
        proc.kill()
        raise
    assert proc.returncode is not None  # the server is stopped


@pytest.fixture(scope="module")
def browser(server):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in FLAGS:
        options.add_argument(flag)
    profile = tempfile.mkdtemp(prefix="singletrack-chromium-")
    options.add_argument(f"--user-data-dir={profile}")
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.set_script_timeout(60)
    try:
        driver.get(server)
        _wait(lambda: driver.execute_script(
            "const d = window.Bokeh && Bokeh.documents[0];"
            "const s = d && d.get_model_by_name('weave_speeds');"
            "return !!(s && s.data.speed_mps.length)"),
            timeout=90, what="the page's first plots")  # fmt: skip
        yield driver
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


def _cli(argv: list[str], capsys) -> tuple[int, str, str]:
    capsys.readouterr()
    code = cli_main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_page_is_served_from_the_package(server, browser):
    """Every script comes from the server's /static/ route (no CDN), and the page is clean."""
    html = urllib.request.urlopen(server, timeout=30).read().decode()
    sources = browser.execute_script(
        "return Array.from(document.scripts).map(s => s.src).filter(s => s)")
    assert sources and all(s.startswith(server + "static/") for s in sources), sources
    assert "cdn.bokeh.org" not in html
    assert _model(browser, "weave_speeds", "name") == "weave_speeds"
    assert _severe(browser) == []


def _show_tab(driver, index: int, source: str) -> None:
    """Show a tab and wait for its plots (a tab is drawn when shown)."""
    driver.execute_async_script(MOVE_JS, "tabs", index, source, "active")


def test_trail_slider_moves_the_weave_speed(browser, tmp_path, capsys, record_property):
    """The plotted weave speed follows the trail as `singletrack critical-speeds` gives it;
    the update times of each tab after a slider move are measured with that tab shown."""
    bike = load_vehicle("benchmark")
    before = _data(browser, "weave_speeds", "speed_mps")
    assert max(before) == pytest.approx(4.292383, abs=1e-6)  # Meijaard et al. (2007)
    times: dict[str, list[float]] = {"stability": [], "balance": [], "steady": []}
    for trail in (0.10, 0.09, 0.07, 0.06, 0.05):
        times["stability"].append(browser.execute_async_script(MOVE_JS, "trail_m", trail,
                                                               "weave_speeds"))  # fmt: skip
        # the same trail through the command line: a vehicle file with c changed
        path = tmp_path / f"trail-{trail}.toml"
        write_toml(bike.replace(c=trail), path)
        code, out, err = _cli(["critical-speeds", str(path), "--json"], capsys)
        assert code == 0, err
        expected = json.loads(out)["weave_speeds_mps"]
        plotted = sorted(x for x in _data(browser, "weave_speeds", "speed_mps") if x > 0)
        assert plotted == pytest.approx(expected, rel=1e-9), (trail, plotted, expected)
    assert plotted[0] != pytest.approx(max(before), rel=1e-3)  # it did move
    summary = _model(browser, "stability_summary", "text")
    assert f"weave {expected[0]:.3f} m/s" in summary
    SCREENSHOT.parent.mkdir(exist_ok=True)
    browser.save_screenshot(str(SCREENSHOT))
    assert SCREENSHOT.stat().st_size > 10_000
    for tab, source in ((1, "balance_authority"), (2, "steady_curves")):
        _show_tab(browser, tab, source)
        name = ("stability", "balance", "steady")[tab]
        for trail in (0.06, 0.07, 0.09, 0.10, 0.08):
            times[name].append(browser.execute_async_script(MOVE_JS, "trail_m", trail, source))
    browser.save_screenshot(str(SCREENSHOT.with_name("explore-steady.png")))
    _show_tab(browser, 0, "weave_speeds")
    assert max(_data(browser, "weave_speeds", "speed_mps")) == pytest.approx(4.292383, abs=1e-6)
    medians = {k: statistics.median(v) for k, v in times.items()}
    record_property("explore_update_ms", {"medians": medians, "all": times})
    print("\nexplore update after a slider move (ms, median and all): " + "; ".join(
        f"{k} {medians[k]:.0f} {[round(x) for x in v]}" for k, v in times.items()))  # fmt: skip
    if os.environ.get("SINGLETRACK_EXPLORE_TIMING") == "strict":
        assert medians["stability"] < 200 and medians["balance"] < 200
        assert medians["steady"] < 1000
    assert _severe(browser) == []


def _file_input(driver):
    """The <input type=file> of the upload widget (inside Bokeh's shadow DOM)."""
    return driver.execute_script("""
        const model = Bokeh.documents[0].get_model_by_name('upload');
        for (const root of Object.values(Bokeh.index)) {
            const view = root.owner.get_one ? root.owner.get_one(model) : root.owner.find_one(model);
            if (view) { return view.shadow_el.querySelector('input[type=file]'); }
        }
        return null;""")


def test_broken_upload_shows_the_cli_message(browser, tmp_path, capsys):
    """A broken file: the page shows the message the CLI prints, and the server goes on."""
    broken = tmp_path / "broken.toml"
    broken.write_text('name = "broken"\n[benchmark]\nw = "wide"\n', encoding="utf-8")
    code, _, err = _cli(["show", str(broken)], capsys)
    assert code == 2
    cli_message = err.removeprefix("singletrack: error: ").strip().replace(str(broken), broken.name)
    _file_input(browser).send_keys(str(broken))
    shown = _wait(lambda: _model(browser, "message", "text"), what="the upload's error message")
    assert shown.replace("&#x27;", "'").replace("&quot;", '"') == cli_message
    assert "broken.toml" in shown and "benchmark.w" in shown
    # the server still answers: the vehicle is unchanged and a slider still updates the plots
    assert browser.execute_async_script(MOVE_JS, "trail_m", 0.1, "weave_speeds") > 0
    browser.execute_async_script(MOVE_JS, "trail_m", 0.08, "weave_speeds")
    assert max(_data(browser, "weave_speeds", "speed_mps")) == pytest.approx(4.292383, abs=1e-6)
    assert _severe(browser) == []


def test_page_cannot_name_a_path(browser, tmp_path):
    """The vehicle menu takes built-in names only: a path sent by the page is refused."""
    path = tmp_path / "other.toml"
    write_toml(load_vehicle("benchmark").replace(c=0.2), path)
    browser.execute_script(
        "Bokeh.documents[0].get_model_by_name('vehicle').value = arguments[0]", str(path))
    shown = _wait(lambda: _model(browser, "message", "text"), what="the refusal")
    assert "expected one of the built-in vehicles" in shown
    assert max(_data(browser, "weave_speeds", "speed_mps")) == pytest.approx(4.292383, abs=1e-6)
    assert _severe(browser) == []


def test_download_gives_the_current_vehicle(browser, tmp_path):
    """The download button saves the vehicle as shown, as a file the CLI reads back."""
    browser.execute_cdp_cmd("Browser.setDownloadBehavior",
                            {"behavior": "allow", "downloadPath": str(tmp_path)})  # fmt: skip
    browser.execute_async_script(MOVE_JS, "trail_m", 0.07, "weave_speeds")
    _button(browser, "download").click()  # a real click on the page's button
    path = _wait(lambda: next(iter(tmp_path.glob("*.toml")), None), what="the downloaded file")
    time.sleep(0.5)  # let the browser finish writing
    downloaded = read_vehicle_file(path)
    assert path.name == "benchmark.toml"
    assert downloaded.values == load_vehicle("benchmark").replace(c=0.07).values
    # undo: back to the vehicle as loaded
    _button(browser, "undo").click()
    _wait(lambda: _model(browser, "trail_m", "value") == 0.08, what="undo")
    _wait(lambda: max(_data(browser, "weave_speeds", "speed_mps")) == pytest.approx(
        4.292383, abs=1e-6), what="the benchmark's weave speed again")  # fmt: skip
    assert _severe(browser) == []


def _button(driver, name: str):
    """The <button> of a Bokeh Button (inside its shadow DOM)."""
    return driver.execute_script("""
        const model = Bokeh.documents[0].get_model_by_name(arguments[0]);
        for (const root of Object.values(Bokeh.index)) {
            const view = root.owner.get_one ? root.owner.get_one(model) : root.owner.find_one(model);
            if (view) { return view.shadow_el.querySelector('button'); }
        }
        return null;""", name)

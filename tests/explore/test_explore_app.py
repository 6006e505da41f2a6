"""The explorer's Bokeh document and server, without a browser: callbacks, safety, start-up."""

from __future__ import annotations

import base64
import socket
import sys

import pytest
from bokeh.document import Document

from singletrack import critical_speeds, load_vehicle
from singletrack.errors import ParameterError, UnknownVehicleError
from singletrack.explore import model as m
from singletrack.explore.app import Explorer
from singletrack.explore.server import (
    MissingDependencyError,
    _origins,
    build_server,
    free_port,
    require_bokeh,
)


@pytest.fixture
def explorer() -> Explorer:
    return Explorer(Document(), "benchmark")


def _weave(e: Explorer) -> list[float]:
    return sorted(x for x in e.stab["weave"].data["speed_mps"] if x > 0)


def test_first_page_shows_the_benchmark(explorer):
    assert _weave(explorer) == pytest.approx([4.292382536341], abs=1e-9)  # Meijaard et al. 2007
    assert "weave 4.292 m/s" in explorer.stab["summary"].text
    assert "benchmark" in explorer.title.text
    assert set(explorer.sliders) >= {"trail_m", "head_angle_deg", "wheelbase_m", "rider_x_m",
                                     "rider_height_m", "mB", "IHxz", "g"}  # fmt: skip


def test_slider_move_redraws_and_undo_restores(explorer):
    explorer.sliders["trail_m"].value = 0.1  # as the browser would: the callback queues it
    assert explorer.pending == [("trail_m", 0.1)]
    explorer._apply_pending()
    expected = critical_speeds(load_vehicle("benchmark").replace(c=0.1), (0.0, 10.0)).weave
    assert _weave(explorer) == pytest.approx(list(expected), rel=1e-12)
    explorer._on_download()
    assert "c = 0.1\n" in explorer.toml_source.data["toml"][0]
    explorer._on_undo()
    assert explorer.sliders["trail_m"].value == 0.08
    assert _weave(explorer) == pytest.approx([4.292382536341], abs=1e-9)


def test_buttons_answer_events_sent_through_the_document(explorer):
    """As a browser's click arrives: through the document, which must know the callback."""
    from bokeh.events import ButtonClick

    explorer.sliders["trail_m"].value = 0.1
    explorer._apply_pending()
    explorer.doc.callbacks.trigger_event(ButtonClick(explorer.download))
    assert "c = 0.1\n" in explorer.toml_source.data["toml"][0]
    explorer.doc.callbacks.trigger_event(ButtonClick(explorer.undo))
    assert explorer.design.bicycle["c"] == 0.08


def test_unphysical_slider_value_is_a_message_and_reverts(explorer):
    explorer.sliders["IBxz"].value = 10.0  # no longer a positive definite inertia
    explorer._apply_pending()
    assert "IBxz" in explorer.message.text and "kept the last valid vehicle" in explorer.message.text
    assert explorer.sliders["IBxz"].value == load_vehicle("benchmark")["IBxz"]
    assert explorer.design.bicycle == load_vehicle("benchmark").bicycle


def test_a_vehicle_file_given_at_start(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text(m.design_toml(m.apply_control(m.load_design("rsb1"), "trail_m", 0.03)))
    e = Explorer(Document(), m.load_design(path))
    assert e.select.value == "" and e.design.bicycle["c"] == 0.03
    assert Explorer(Document(), "sharp-limebeer-tourer").select.value == "sharp-limebeer-tourer"


def test_the_page_cannot_name_a_path(explorer, tmp_path):
    explorer.select.value = str(tmp_path / "bike.toml")
    assert "expected one of the built-in vehicles" in explorer.message.text
    assert explorer.design.name == "benchmark"


def test_choosing_a_motorcycle_and_a_steady_kind_vehicle(explorer):
    explorer.select.value = "sharp-limebeer-tourer"
    assert explorer.design.kind == "cornering"
    assert explorer.speed_range.value == 60.0
    assert "upper body" in explorer.sliders["rider_height_m"].title
    explorer.select.value = "mtb-instrumented"
    assert "static wheel loads only" in explorer.message.text
    assert explorer.design.kind == "cornering"  # the motorcycle stays


def test_upload_broken_and_good_files(explorer):
    broken = base64.b64encode(b"[benchmark]\nw = 1.0\n").decode()
    explorer._guard(lambda: explorer.receive_upload("<img src=x onerror=alert(1)>.toml", broken))
    assert "missing field(s)" in explorer.message.text
    assert "<img" not in explorer.message.text and "&lt;img" in explorer.message.text
    text = m.design_toml(m.apply_control(m.load_design("benchmark"), "trail_m", 0.05))
    explorer._guard(lambda: explorer.receive_upload("mine.toml",
                                                    base64.b64encode(text.encode()).decode()))
    explorer._guard(lambda: explorer.receive_upload("x.toml", "not base64!"))
    assert "did not arrive intact" in explorer.message.text
    explorer._guard(lambda: explorer.receive_upload("mine.toml",
                                                    base64.b64encode(text.encode()).decode()))
    assert explorer.message.text == ""
    assert explorer.design.bicycle["c"] == 0.05 and explorer.select.value == ""
    assert explorer.design.bicycle.source == "upload:mine.toml"


def test_steady_drawing_and_its_errors(explorer):
    explorer._draw_steady(m.steady_view(explorer.design, (3.0, 5.0), 2.0, points=5))
    assert explorer.std["torque"].data["label"] == ["3 m/s", "5 m/s"]
    assert len(explorer.std["comps"].data["ys"]) == 9
    explorer.tabs.active = 2
    explorer.turn_speeds.value = "fast"
    assert "turning speeds" in explorer.message.text


def test_hidden_tabs_are_drawn_when_shown(explorer):
    assert explorer.bal["curves"].data["speed_mps"] == []  # not shown yet: not computed
    explorer.sliders["trail_m"].value = 0.1
    explorer._apply_pending()
    explorer.tabs.active = 1
    expected = m.balance_view(m.apply_control(m.load_design("benchmark"), "trail_m", 0.1), 10.0)
    assert list(explorer.bal["curves"].data["rear_full_b_u"]) == list(
        expected.columns["rear_full_b_u"])
    assert "crossover" in explorer.bal["summary"].text


def test_server_binds_loopback_and_fails_early():
    with pytest.raises(UnknownVehicleError):
        build_server("no-such-bike", port=free_port())
    with pytest.raises(ParameterError, match="--port"):
        build_server("benchmark", port=70000)
    port = free_port()
    server = build_server("benchmark", port=port)
    try:
        assert server.address == "127.0.0.1" and server.port == port
        socket.create_connection(("127.0.0.1", port), timeout=5).close()
    finally:
        server.stop()
    assert _origins("127.0.0.1", 8) == ["127.0.0.1:8", "localhost:8"]
    assert _origins("0.0.0.0", 8) == ["0.0.0.0:8"]


def test_missing_bokeh_says_how_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "bokeh", None)
    with pytest.raises(MissingDependencyError, match=r"pip install 'singletrack\[explore\]'"):
        require_bokeh()


def test_command_line_errors_are_one_line(capsys):
    from singletrack.cli import main

    assert main(["explore", "no-such-bike", "--port", "0"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("singletrack: error: vehicle 'no-such-bike'") and err.count("\n") == 1

"""The broken-file corpus (tests/data/bad/<family>/, made by tests/fuzz/corpus.py): every file
gives exit 2, one line on stderr naming the file and the field/key/column or the encoding
problem, no traceback; outputs written before stay intact."""

from __future__ import annotations

import json
import re
import shutil

import pytest

from .conftest import BAD, assert_policy, cli


def _cases(family: str) -> list[tuple[str, str]]:
    expected = json.loads((BAD / family / "EXPECTED.json").read_text(encoding="utf-8"))
    return sorted(expected.items())


#: Cases that are an empty folder (git cannot carry one, so the test makes it).
_EMPTY = {"empty-folder"}


@pytest.mark.parametrize("family", ["vehicle-toml", "benchmark-txt", "cornering-toml", "trial"])
def test_at_least_100_per_family(family):
    cases = _cases(family)
    assert len(cases) >= 100
    for name, _ in cases:
        assert name in _EMPTY or (BAD / family / name).exists(), name


@pytest.mark.parametrize(("name", "expect"), _cases("vehicle-toml"))
def test_vehicle_toml(name, expect):
    code, out, err = cli(["show", BAD / "vehicle-toml" / name])
    assert_policy(code, out, err, 2, expect)
    assert name in err


@pytest.mark.parametrize(("name", "expect"), _cases("benchmark-txt"))
def test_benchmark_txt(name, expect):
    code, out, err = cli(["eig", BAD / "benchmark-txt" / name, "--speeds", "1,2"])
    assert_policy(code, out, err, 2, expect)
    assert name in err


@pytest.mark.parametrize(("name", "expect"), _cases("cornering-toml"))
def test_cornering_toml(name, expect):
    code, out, err = cli(["trim", BAD / "cornering-toml" / name, "--speed", "20", "--radius",
                          "100"])  # fmt: skip
    assert_policy(code, out, err, 2, expect)
    assert name in err


@pytest.mark.parametrize(("name", "expect"), _cases("trial"))
def test_trial(name, expect, tmp_path):
    folder = tmp_path / name
    if name in _EMPTY:  # git keeps no empty folder: made here
        folder.mkdir()
    else:
        shutil.copytree(BAD / "trial" / name, folder)
    out_csv = tmp_path / "blocks.csv"
    out_csv.write_text("previous\n", encoding="utf-8")
    code, out, err = cli(["trials", folder, "--tyre", "idealized", "--out", out_csv])
    assert_policy(code, out, err, 2, expect)
    assert out_csv.read_text(encoding="utf-8") == "previous\n"  # untouched


@pytest.mark.parametrize("verb", [["steady", "--speed", "4", "--radius", "12"],
                                  ["trim", "--speed", "5", "--radius", "20"],
                                  ["map", "--speeds", "5,6", "--lateral-accelerations", "1"],
                                  ["master", "--radii", "30,40"], ["eig"], ["show"],
                                  ["balance"], ["critical-speeds"], ["validation"],
                                  ["assumptions"], ["uprighting"]])  # fmt: skip
@pytest.mark.parametrize("kind", ["latin1", "utf16", "binary"])
def test_bad_encoding_every_vehicle_verb(verb, kind):
    """Issue class 'tracebacks': a latin-1, UTF-16 or binary TOML given to any verb."""
    path = BAD / "vehicle-toml" / f"encoding-{kind}.toml"
    code, out, err = cli([verb[0], path, *verb[1:]])
    assert_policy(code, out, err, 2, r"(?i)UTF-?8|byte-order mark|NUL")


def test_fifo_and_device_refused(tmp_path):
    """Issue class 'hangs': a FIFO or a symlink to /dev/zero is refused without reading."""
    import os

    fifo = tmp_path / "bike.toml"
    os.mkfifo(fifo)
    code, out, err = cli(["show", fifo])
    assert_policy(code, out, err, 2, "FIFO")
    link = tmp_path / "zero.toml"
    link.symlink_to("/dev/zero")
    code, out, err = cli(["steady", link, "--speed", "4", "--radius", "12"])
    assert_policy(code, out, err, 2, "character device")


def test_markup_and_escapes_in_names_printed_as_text(tmp_path):
    """Issue classes 'tracebacks' ([/bold] in a name) and 'escapes' (ANSI/OSC codes)."""
    from singletrack.vehicles import load_vehicle
    from singletrack.vehicles.io import write_toml

    bike = load_vehicle("benchmark")
    import dataclasses

    for name in ("[/bold]", "a\x1b]0;pwned\x07b\x1b[31m"):
        path = tmp_path / "b.toml"
        write_toml(dataclasses.replace(bike, name=name, description=name), path)
        for argv in (["show", path], ["eig", path, "--speeds", "1"],
                     ["critical-speeds", path]):  # fmt: skip
            code, out, err = cli(argv)
            assert_policy(code, out, err, 0)
            assert "\x1b" not in out and "\x07" not in out
        if name == "[/bold]":
            assert "[/bold]" in out


def test_huge_value_refused(tmp_path):
    """Issue class 'silent NaN': mB = 1e308 in a vehicle file."""
    code, out, err = cli(["eig", BAD / "vehicle-toml" / "mB-huge.toml"])
    assert_policy(code, out, err, 2, "mB")


def test_uncertainty_nan_refused():
    """Issue class 'wrong exit': a BicycleParameters value 22.9+/-nan."""
    code, out, err = cli(["show", BAD / "benchmark-txt" / "MbNanUncertaintyBenchmark.txt"])
    assert_policy(code, out, err, 2, "mB")


def test_some_trials_unusable_exit_1(tmp_path):
    """`trials` exits 1 when some trials are unusable (each on stderr), 2 when none is."""
    folder = tmp_path / "t"
    code, out, err = cli(["synth-trials", folder, "--noise", "0"])
    assert_policy(code, out, err, 0)
    shutil.copy(BAD / "trial" / "csv-nan-steer_torque" / "t.csv", folder / "zz.csv")
    meta = (BAD / "trial" / "csv-nan-steer_torque" / "t.toml").read_text(encoding="utf-8")
    # a trial id of its own: the synthetic batch may hold the same one
    meta = re.sub(r'(?m)^id = ".*"$', 'id = "ZZ-unusable"', meta, count=1)
    (folder / "zz.toml").write_text(meta, encoding="utf-8")
    code, out, err = cli(["trials", folder, "--tyre", "idealized", "--json"])
    assert_policy(code, out, err, 1)
    assert "zz.csv" in err and "steer_torque" in err
    assert json.loads(out)["steady_blocks"] > 0


def test_empty_folder_exit_2(tmp_path):
    code, out, err = cli(["trials", tmp_path])
    assert_policy(code, out, err, 2, "no usable trial")




def test_critical_speeds_with_huge_g_refused():
    """Issue class 'tracebacks': `critical-speeds` with g = 1e300 in the vehicle file."""
    code, out, err = cli(["critical-speeds", BAD / "vehicle-toml" / "g-huge.toml"])
    assert_policy(code, out, err, 2, "'benchmark.g'")


def test_trial_subject_with_markup_printed_as_text(tmp_path):
    """Issue class 'tracebacks': a trial subject containing [/bold] is printed as text."""
    folder = tmp_path / "t"
    assert cli(["synth-trials", folder, "--noise", "0"])[0] == 0
    for meta in folder.glob("*.toml"):
        text = meta.read_text(encoding="utf-8").replace('subject = "1"', 'subject = "[/bold]"')
        meta.write_text(text, encoding="utf-8")
    code, out, err = cli(["trials", folder, "--tyre", "idealized"])
    assert_policy(code, out, err, 0)
    assert "[/bold]" in out

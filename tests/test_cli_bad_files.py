"""A corpus of broken vehicle files (tests/data/bad/): each gives exactly one error line from
the CLI, ``singletrack: error: FILE...``, naming the file and the offending field, exit status
2, never a traceback (issue 2 acceptance; GUIDE "Errors")."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

BAD_DIR = Path(__file__).resolve().parent / "data" / "bad"
SINGLETRACK = Path(sys.executable).with_name("singletrack")


def field(name: str) -> str:
    """The message must quote the field, possibly with its TOML table: 'mB', 'benchmark.mB'."""
    return rf"'(?:[A-Za-z_]+\.)?{re.escape(name)}'"


#: file -> regex the error line must match besides the file name (the field where there is one)
EXPECTED = {
    # singletrack TOML
    "negative_mass.toml": field("mB"),
    "zero_wheel_radius.toml": field("rR"),
    "missing_key.toml": field("IFyy"),
    "unknown_key.toml": field("mZ"),
    "lam_too_large.toml": field("lam"),
    "ibxz_not_positive_definite.toml": field("IBxz"),
    "triangle_inequality.toml": field("IByy"),
    "not_a_number.toml": field("IHzz"),
    "boolean_value.toml": field("mF"),
    "nan_value.toml": field("zH"),
    "malformed.toml": r"not valid TOML.*line 21",  # no field: the file does not parse
    "wrong_convention.toml": field("convention"),
    "no_benchmark_table.toml": r"\[benchmark\]",
    "uncertainty_not_number.toml": field("w"),
    # BicycleParameters *Benchmark.txt
    "NegativeWheelbaseBenchmark.txt": field("w"),
    "WheelTriangleBenchmark.txt": field("IRyy"),
    "MalformedLineBenchmark.txt": r"Benchmark\.txt:6: cannot parse",  # no field: line 6
    "DuplicateKeyBenchmark.txt": field("mR"),
    "NanValueBenchmark.txt": field("xH"),
    "NonzeroYBBenchmark.txt": field("yB"),
    "WheelNotAxisymmetricBenchmark.txt": field("IFzz"),
    "BadUncertaintyBenchmark.txt": field("c"),
    "MissingKeyBenchmark.txt": field("IHxz"),
    "UnknownKeyBenchmark.txt": field("mZ"),
    "BadUtf8Benchmark.txt": r"(?i)utf-?8|decod|encoding",  # no field: not text
    # neither format
    "wrong_suffix.json": r"'\.json'",
}


def test_corpus_is_complete():
    """At least 12 broken files, TOML and .txt, every one with an expectation here."""
    files = sorted(p.name for p in BAD_DIR.iterdir())
    assert len(files) >= 12
    assert set(files) == set(EXPECTED)
    assert any(f.endswith(".toml") for f in files) and any(f.endswith(".txt") for f in files)


def _check(code: int, out: str, err: str, name: str) -> None:
    assert "Traceback" not in err and "Traceback" not in out, err[-2000:]
    assert code == 2, (code, err[-2000:])
    lines = err.splitlines()
    assert len(lines) == 1, err
    line = lines[0]
    assert line.startswith("singletrack: error:"), line
    assert name in line, line
    assert re.search(EXPECTED[name], line), (EXPECTED[name], line)


#: Files that break only a routine measurement check (the triangle inequality of principal
#: moments): they compute with one warning line; with --strict they are errors like the rest.
MEASUREMENT = {"triangle_inequality.toml", "WheelTriangleBenchmark.txt"}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_bad_file_in_process(name, run_cli):
    """`singletrack show FILE` via singletrack.cli.main (--strict for measurement checks)."""
    strict = ["--strict"] if name in MEASUREMENT else []
    code, out, err = run_cli(["show", str(BAD_DIR / name), *strict])
    _check(code, out, err, name)


@pytest.mark.parametrize("name", sorted(MEASUREMENT))
def test_measurement_inconsistency_warns_and_computes(name, run_cli):
    """Without --strict: exit 0, the numbers on stdout, one warning line on stderr naming the
    file, the field and the size of the violation."""
    code, out, err = run_cli(["show", str(BAD_DIR / name), "--json"])
    assert code == 0, err
    assert json.loads(out)["parameters"]
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("singletrack: warning:"), err
    assert name in lines[0] and re.search(EXPECTED[name], lines[0]) and " by " in lines[0]


@pytest.mark.parametrize("name", ["negative_mass.toml", "DuplicateKeyBenchmark.txt"])
def test_bad_file_subprocess(name):
    """The installed console script, as a user runs it."""
    assert SINGLETRACK.exists(), SINGLETRACK
    env = {**os.environ, "COLUMNS": "200", "NO_COLOR": "1"}
    proc = subprocess.run(
        [str(SINGLETRACK), "show", str(BAD_DIR / name)],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
        check=False,
    )
    _check(proc.returncode, proc.stdout, proc.stderr, name)
    assert proc.stdout == ""

"""The CLI run in-process for the fuzz suite, and the policy every run must meet
(docs/cli.md, "Exit status and errors")."""

from __future__ import annotations

import contextlib
import io
import os
import re
from collections.abc import Callable
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

#: Examples per fuzz test: quick by default; ``SINGLETRACK_FUZZ_EXAMPLES=1000`` (10 times
#: hypothesis' default of 100) is the acceptance run.
EXAMPLES = int(os.environ.get("SINGLETRACK_FUZZ_EXAMPLES", "12"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, derandomize=False,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])  # fmt: skip

BAD = Path(__file__).resolve().parents[1] / "data" / "bad"


def cli(argv: list[str]) -> tuple[int, str, str]:
    """``singletrack ARGV`` in this process: (exit status, stdout, stderr)."""
    from singletrack.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main([str(a) for a in argv])
    return code, out.getvalue(), err.getvalue()


def assert_policy(code: int, out: str, err: str, expected: int | set[int] | None = None,
                  names: str | None = None) -> None:  # fmt: skip
    """No traceback, never 70, the expected status; exit 2: exactly one line ``singletrack:
    error: ...`` (matching ``names``); every stderr line starts ``singletrack:`` (progress bars
    aside)."""
    assert "Traceback" not in err and "Traceback" not in out, err[-3000:]
    assert code != 70, err
    if expected is not None:
        allowed = {expected} if isinstance(expected, int) else expected
        assert code in allowed, (code, err[-2000:])
    lines = [ln for ln in err.splitlines() if ln.strip()]
    for ln in lines:
        assert ln.startswith("singletrack: ") or ln.startswith("wrote "), ln
        assert "\x1b" not in ln, repr(ln)
    if code == 2:
        errors = [ln for ln in lines if ln.startswith("singletrack: error:")]
        assert len(errors) == 1, err
        if names is not None:
            assert re.search(names, errors[0]) or any(re.search(names, ln) for ln in lines), (
                names, err)
    elif code == 1:
        assert lines, "exit 1 without a reason on stderr"


@pytest.fixture
def run() -> Callable[[list[str]], tuple[int, str, str]]:
    return cli

"""Command-line start-up: ``singletrack --help`` in a fresh process against ``python -c pass``
(the interpreter's own start-up), each the best of several runs."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any

from bench_common import best_time, case

__all__ = ["cases"]

GOAL_SECONDS = 0.5  # beyond the interpreter's start-up


def _command() -> list[str]:
    script = Path(sys.executable).with_name("singletrack")
    if script.exists():
        return [str(script), "--help"]
    return [sys.executable, "-c", "from singletrack.cli import main; main()", "--help"]


def cases(quick: bool = False) -> list[dict[str, Any]]:
    env = dict(os.environ)
    src = str(Path(__file__).resolve().parents[1] / "src")
    env["PYTHONPATH"] = os.pathsep.join([src, env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    repeats = 2 if quick else 5

    def run(cmd: list[str]) -> None:
        subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL)

    t_cli, _ = best_time(lambda: run(_command()), repeats)
    t_py, _ = best_time(lambda: run([sys.executable, "-c", "pass"]), repeats)
    extra = t_cli - t_py
    met = extra < GOAL_SECONDS
    note = f"{extra:.2f} s beyond the interpreter"
    if not met:
        out = subprocess.run([sys.executable, "-X", "importtime", "-c", "import singletrack.cli"],
                             env=env, capture_output=True, text=True)  # fmt: skip
        rows = [ln.split("|") for ln in out.stderr.splitlines() if ln.startswith("import time:")]
        heavy = sorted(((int(r[1]), r[2].strip()) for r in rows[1:] if len(r) == 3
                        and r[1].strip().isdigit()), reverse=True)  # fmt: skip
        top = [name for _, name in heavy if not name.startswith("singletrack")][:3]
        note += (f"; missed: `import singletrack` loads heavy libraries at module top ("
                 f"{', '.join(top)}; -X importtime)")  # fmt: skip
    return [case("CLI start-up, singletrack --help", t_cli, "python -c pass", t_py,
                 f"< {GOAL_SECONDS:g} s beyond the interpreter", met, note)]  # fmt: skip

"""``python -m singletrack.explore [VEHICLE] [--port N] [--host H]``: the ``explore`` verb."""

from __future__ import annotations

import sys

import typer

from singletrack.errors import SingletrackError
from singletrack.explore.commands import register


def main(argv: list[str] | None = None) -> int:
    app = typer.Typer(add_completion=False, pretty_exceptions_enable=False)
    register(app)
    from typer.main import get_command

    try:
        get_command(app).main(args=argv, prog_name="singletrack explore", standalone_mode=False)
    except SingletrackError as exc:
        sys.stderr.write(f"singletrack: error: {exc}\n")
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

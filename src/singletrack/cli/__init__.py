"""The ``singletrack`` command line: thin; parses options, calls the library, prints or writes.

One module per capability adds its verbs (``register(app)``); any
:class:`~singletrack.errors.SingletrackError` becomes one line on stderr and exit status 2.
"""

from __future__ import annotations

import sys

from singletrack.cli._common import app, emit_json, parse_range, save_figure
from singletrack.errors import SingletrackError

__all__ = ["COMMAND_MODULES", "app", "emit_json", "main", "parse_range", "save_figure"]

#: Modules that add their own verbs: each defines ``register(app: typer.Typer) -> None``.
#: Each is a presentation module in this package and reuses :mod:`singletrack.cli._common`.
COMMAND_MODULES: tuple[str, ...] = (
    "singletrack.cli.vehicles",
    "singletrack.cli.linear",
    "singletrack.cli.balance",
    "singletrack.cli.steady",
    "singletrack.cli.trim",
    "singletrack.cli.master",
    "singletrack.cli.trials",
    "singletrack.cli.reproduce",
    "singletrack.cli.sweep",
    "singletrack.cli.report",
)


def _register_commands() -> None:
    import importlib

    for module in COMMAND_MODULES:
        importlib.import_module(module).register(app)


_register_commands()


def main(argv: list[str] | None = None) -> int:
    """Console-script entry point: one clear line and exit status 2 on any known error (bad
    input files and values, and usage errors such as a missing option or a non-number)."""
    import warnings

    from typer.exceptions import TyperException
    from typer.main import get_command

    from singletrack.errors import MeasurementWarning

    args = list(sys.argv[1:] if argv is None else argv)
    if "--strict" in args:  # a global option: allowed after the verb too
        args = ["--strict", *(a for a in args if a != "--strict")]

    def show(message: object, category: type, *_: object, **__: object) -> None:
        if issubclass(category, MeasurementWarning):
            sys.stderr.write(f"singletrack: warning: {message}\n")
        else:
            sys.stderr.write(f"singletrack: warning: {category.__name__}: {message}\n")

    from singletrack.vehicles.library import STRICT

    token = STRICT.set(False)  # --strict (the app's callback) holds for this call only
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default", MeasurementWarning)
            warnings.showwarning = show  # type: ignore[assignment]
            result = get_command(app).main(args=args, prog_name="singletrack",
                                           standalone_mode=False)  # fmt: skip
    except SingletrackError as exc:
        sys.stderr.write(f"singletrack: error: {exc}\n")
        return 2
    except TyperException as exc:  # usage errors: one line instead of typer's boxed message
        message = exc.format_message() if hasattr(exc, "format_message") else str(exc)
        sys.stderr.write(f"singletrack: error: {' '.join(str(message).split())} "
                         "(see singletrack --help)\n")  # fmt: skip
        return 2
    except SystemExit as exc:  # a command's own exit status; return it for in-process use
        if exc.code is None or isinstance(exc.code, int):
            return exc.code or 0
        sys.stderr.write(f"singletrack: {exc.code}\n")
        return 1
    finally:
        STRICT.reset(token)
    return result if isinstance(result, int) else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

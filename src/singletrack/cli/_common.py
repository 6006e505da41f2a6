"""What every CLI verb shares: the app, argument types, ranges, JSON output, figure saving."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Annotated, Any

import numpy as np
import typer
from rich.console import Console

from singletrack.errors import ParameterError

__all__ = ["JsonOpt", "VehicleArg", "app", "complex_text", "console", "emit_json", "parse_range",
           "save_figure"]

app = typer.Typer(
    name="singletrack",
    help="Handling of single-track vehicles: stability, balance, steady turning, steering torque.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
console = Console()


@app.callback()
def _options(
    strict: Annotated[
        bool,
        typer.Option(
            "--strict",
            help="treat measurement inconsistencies of vehicle data (the triangle inequality of "
            "principal moments) as errors (exit 2) instead of warnings; may follow the verb",
        ),
    ] = False,
) -> None:
    """Handling of single-track vehicles: stability, balance, steady turning, steering torque."""
    from singletrack.vehicles.library import STRICT

    STRICT.set(strict)
VehicleArg = Annotated[
    str, typer.Argument(help="built-in name (see `vehicles`) or a .toml / *Benchmark.txt file")
]
JsonOpt = Annotated[bool, typer.Option("--json", help="print the numbers as JSON")]


def parse_range(text: str, what: str = "--speeds") -> np.ndarray:
    """``START:STOP:N`` (N points, both ends included) or a comma list, as an array.

    Examples
    --------
    >>> parse_range("0:10:3")
    array([ 0.,  5., 10.])
    >>> parse_range("1.5,2")
    array([1.5, 2. ])
    """
    try:
        if ":" in text:
            start, stop, n = text.split(":")
            count = int(n)
            if count < 1:
                raise ValueError
            values = np.linspace(float(start), float(stop), count)
        else:
            values = np.array([float(x) for x in text.split(",")])
        if not np.all(np.isfinite(values)):
            raise ValueError
        return values
    except ValueError:
        raise ParameterError(
            f"{what} {text!r}: expected START:STOP:N (N >= 1 points) or a comma-separated list "
            "of finite numbers"
        ) from None


def emit_json(payload: Any) -> None:
    def clean(x: Any) -> Any:
        if isinstance(x, float) and not math.isfinite(x):
            return None
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [clean(v) for v in x]
        if isinstance(x, np.generic):
            return clean(x.item())
        return x

    sys.stdout.write(json.dumps(clean(payload), indent=2) + "\n")


def complex_text(z: complex) -> str:
    return f"{z.real:.4f}{z.imag:+.4f}j" if z.imag else f"{z.real:.4f}"


def save_figure(fig: Any, path: Path) -> None:
    if path.suffix.lower() not in (".svg", ".png", ".pdf"):
        raise ParameterError(f"--plot {path}: expected a .svg, .png or .pdf file name")
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{path.suffix}")
    fig.savefig(tmp, bbox_inches="tight")
    tmp.replace(path)



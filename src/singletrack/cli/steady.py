"""The ``steady`` and ``ratios`` verbs of the command line (seed 000's steady-turn model).

Thin: options are parsed and checked here (degrees at this edge), the numbers come from
:mod:`singletrack.steady.simple` and :mod:`singletrack.steady.ratios`.
"""

# no ``from __future__ import annotations``: typer reads these annotations at run time
import math
from pathlib import Path
from typing import Annotated

import numpy as np
import typer

__all__ = ["register"]

_Vehicle = Annotated[
    str,
    typer.Argument(
        help="a steady built-in (e.g. mtb-instrumented), any benchmark vehicle, or a .toml / "
        "*Benchmark.txt file"
    ),
]
_Json = Annotated[bool, typer.Option("--json", help="print the numbers as JSON")]
_Tyre = Annotated[
    str,
    typer.Option("--tyre", help="no-slip, roland or cain2012-sharp (Cain & Perkins 2012 Table 1)"),
]
_LoadCase = Annotated[
    str | None, typer.Option("--load-case", help="the vehicle's load case (default: its default)")
]


def _angle_rows(result: object) -> list[tuple[str, float, str]]:
    """(key, value, unit) of every number of the result's ``to_dict()`` (unit-named keys)."""
    from singletrack.results import UNIT_SUFFIXES

    units = {suffix: unit.replace("rad", "deg") for unit, suffix in UNIT_SUFFIXES.items() if suffix}
    rows = []
    for key, value in result.to_dict().items():  # type: ignore[attr-defined]
        if isinstance(value, float):
            unit = next((u for s, u in sorted(units.items(), key=lambda x: -len(x[0]))
                         if key.endswith("_" + s)), "")  # fmt: skip
            rows.append((key, value, unit))
    return rows


def steady_command(
    vehicle: _Vehicle,
    speed: Annotated[float, typer.Option("--speed", help="speed u, m/s (> 0)")],
    radius: Annotated[
        float, typer.Option("--radius", help="turn radius R, m (positive: a left turn, ISO)")
    ],
    roll: Annotated[
        float | None,
        typer.Option(
            "--roll", "--roll-deg",
            help="measured bicycle roll, deg, ISO (negative leans left) (comparison mode)"
        ),
    ] = None,
    rider_lean: Annotated[
        float | None,
        typer.Option(
            "--rider-lean",
            "--rider-lean-deg",
            help="rider lean relative to the bicycle, deg, ISO (positive leans right: out of a "
            "left turn) (prediction mode; default 0)",
        ),
    ] = None,
    tyre: _Tyre = "no-slip",
    load_case: _LoadCase = None,
    as_json: _Json = False,
) -> None:
    """Seed 000's steady turn at one operating point: steer angle, slips, steering torque.

    With --roll: comparison mode (measured u, R, roll; rider lean follows). Otherwise prediction
    mode from u, R and --rider-lean (0 if not given). ISO 8855 signs as every verb (a left turn
    has R > 0, roll < 0, steer > 0); roll_into_turn_deg is the turn-relative roll. A steering
    torque of the opposite sign to the lateral acceleration is a counter-steering torque.
    """
    from rich.console import Console
    from rich.table import Table

    from singletrack.cli import emit_json
    from singletrack.errors import ParameterError
    from singletrack.steady.simple import steady_turn, steady_turn_from_roll

    if roll is not None and rider_lean is not None:
        raise ParameterError(
            "--roll and --rider-lean: expected one of them (comparison mode with the measured "
            "roll, or prediction mode with the rider lean), not both"
        )
    if not (math.isfinite(speed) and speed > 0):
        raise ParameterError(f"--speed {speed:g}: expected a speed > 0 m/s")
    if not (math.isfinite(radius) and radius != 0):
        raise ParameterError(f"--radius {radius:g}: expected a finite, non-zero radius in m")
    for name, value in (("--roll", roll), ("--rider-lean", rider_lean)):
        if value is not None and not (math.isfinite(value) and abs(value) < 90):
            raise ParameterError(f"{name} {value:g}: expected an angle in (-90, 90) deg")
    if roll is not None:
        result = steady_turn_from_roll(
            vehicle, speed, radius, math.radians(roll), tyres=tyre, load_case=load_case
        )
    else:
        lean = math.radians(rider_lean or 0.0)
        result = steady_turn(vehicle, speed, radius, lean, tyres=tyre, load_case=load_case)
    # a point without numbers (the model cannot satisfy it) exits 1 after reporting why
    failed = str(result.status) != "ok"
    if as_json:
        emit_json(result.to_dict())
        if failed:
            raise typer.Exit(1)
        return
    console = Console()
    table = Table(
        "quantity",
        "value",
        "unit",
        title=f"steady turn ({result.mode} mode) of {result.vehicle}, load case "
        f"{result.load_case}, {tyre} tyres",
    )
    for key, value, unit in _angle_rows(result):
        table.add_row(key, f"{value:.6g}", unit)
    console.print(table)
    status = str(result.status)
    if status != "ok" or str(result.reason):
        Console(stderr=True, soft_wrap=True).print(f"status: {status}: {result.reason}")
    else:
        console.print("status: ok")
    if failed:
        raise typer.Exit(1)


def ratios_command(
    vehicle: _Vehicle,
    out: Annotated[Path, typer.Option("--out", help="CSV file for the curves")],
    radius: Annotated[
        str, typer.Option("--radius", help="turn radius (or comma list / START:STOP:N), m")
    ] = "12",
    rider_lean_deg: Annotated[
        str, typer.Option("--rider-lean-deg", help="rider leans phi_y, deg, comma list")
    ] = "-3,0,3",
    speeds: Annotated[str, typer.Option("--speeds", help="START:STOP:N or a comma list, m/s")] = (
        "2:8:61"
    ),
    tyre: Annotated[
        str, typer.Option("--tyre", help="comma list of no-slip, roland, cain2012-sharp")
    ] = "no-slip",
    load_case: _LoadCase = None,
    plot: Annotated[
        Path | None, typer.Option("--plot", help="write the figure (SVG/PNG/PDF)")
    ] = None,
    as_json: _Json = False,
) -> None:
    """Seed 000 Figs 13-14 model curves: T/a_n and delta/a_n against speed, to CSV (and plot)."""
    from rich.console import Console

    from singletrack.cli import emit_json, parse_range, save_figure
    from singletrack.errors import ParameterError
    from singletrack.steady.ratios import handling_ratios, write_ratios_csv

    u = parse_range(speeds, "--speeds")
    if not np.all(np.isfinite(u) & (u > 0)):
        raise ParameterError(f"--speeds {speeds!r}: expected speeds > 0 m/s")
    R = parse_range(radius, "--radius")
    if not np.all(np.isfinite(R) & (R != 0)):
        raise ParameterError(f"--radius {radius!r}: expected finite, non-zero radii in m")
    leans = parse_range(rider_lean_deg, "--rider-lean-deg")
    if not np.all(np.abs(leans) < 90):
        raise ParameterError(f"--rider-lean-deg {rider_lean_deg!r}: expected angles in (-90, 90)")
    if out.suffix.lower() != ".csv":
        raise ParameterError(f"--out {out}: expected a .csv file name")
    if plot is not None and plot.suffix.lower() not in (".svg", ".png", ".pdf"):
        raise ParameterError(f"--plot {plot}: expected a .svg, .png or .pdf file name")
    tyres = [t.strip() for t in tyre.split(",") if t.strip()]
    ds = handling_ratios(vehicle, u, R, np.radians(leans), tyres, load_case)
    write_ratios_csv(ds, out)
    if plot is not None:
        from singletrack.report.document import plt
        from singletrack.report.figures.steady import ratios_figure

        fig = ratios_figure(ds, f"{ds.attrs['vehicle']} ({ds.attrs['load_case']})")
        save_figure(fig, plot)
        plt.close(fig)
    if as_json:
        payload = {
            "vehicle": ds.attrs["vehicle"],
            "load_case": ds.attrs["load_case"],
            "out": str(out),
            "dims": ["tyre", "radius", "rider_lean", "speed"],
            "tyre": [str(t) for t in ds["tyre"].values],
            "radius": ds["radius"].values.tolist(),
            "rider_lean_deg": ds["rider_lean_deg"].values.tolist(),
            "speed": ds["speed"].values.tolist(),
        }
        for key in (
            "torque_per_lateral_acceleration",
            "steer_per_lateral_acceleration",
            "steer_torque",
            "steer",
            "lateral_acceleration",
            "roll",
            "front_slip",
            "rear_slip",
        ):
            payload[key] = ds[key].values.tolist()
        payload["status"] = ds["status"].values.tolist()
        emit_json(payload)
        return
    bad = int(np.count_nonzero(ds["status"].values != "ok"))
    Console(stderr=True).print(
        f"wrote {out}"
        + (f" and {plot}" if plot else "")
        + f" ({ds['status'].size} points"
        + (f", {bad} not ok: see the status column)" if bad else ")")
    )


def register(app: typer.Typer) -> None:
    """Add ``steady`` and ``ratios`` to the ``singletrack`` app."""
    app.command("steady")(steady_command)
    app.command("ratios")(ratios_command)

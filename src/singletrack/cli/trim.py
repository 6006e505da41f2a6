"""CLI verbs of seed 003: ``trim`` (one operating point) and ``map`` (a grid)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.console import Console
from rich.table import Table

__all__ = ["register"]


def register(app: typer.Typer) -> None:
    from singletrack.cli import emit_json, parse_range, save_figure
    from singletrack.vehicles import load_cornering_vehicle  # load_vehicle with a tyre name

    console = Console()

    @app.command("trim")
    def trim_cmd(
        vehicle: Annotated[str, typer.Argument(help="cornering built-in, file, or any bicycle")],
        speed: Annotated[float, typer.Option(help="speed V of the reference point, m/s")],
        radius: Annotated[float | None, typer.Option(help="path radius R, m (+ left)")] = None,
        lateral_acceleration: Annotated[float | None, typer.Option(help="a_y, m/s^2")] = None,
        roll: Annotated[float | None, typer.Option(help="roll, deg (ISO: - leans left)")] = None,
        longitudinal_acceleration: Annotated[float, typer.Option(help="a_x, m/s^2")] = 0.0,
        rider_lean: Annotated[float, typer.Option(help="upper-body lean, deg (ISO)")] = 0.0,
        rider_offset: Annotated[
            float | None,
            typer.Option(help="instead of --rider-lean: upper-body sideways offset, m (+ left)"),
        ] = None,
        tyre: Annotated[
            str | None,
            typer.Option(
                help="a tyre name of singletrack.tyres (no-slip, roland, cain2012-sharp, mf-mc, "
                "mf-mc-linearised, sharp-limebeer-2001, ...; default: the vehicle's)"
            ),
        ] = None,
        reference: Annotated[
            str, typer.Option(help="rear-contact or mass-centre")
        ] = "rear-contact",
        as_json: Annotated[bool, typer.Option("--json")] = False,
    ) -> None:
        """Steady-cornering trim at one point, with the steering-torque decomposition."""
        from singletrack.steady.trim import COMPONENTS, trim

        v = load_cornering_vehicle(vehicle, tyre)
        result = trim(
            v,
            speed,
            radius=radius,
            lateral_acceleration=lateral_acceleration,
            roll=None if roll is None else math.radians(roll),
            longitudinal_acceleration=longitudinal_acceleration,
            rider_lean=math.radians(rider_lean),
            rider_offset=rider_offset,
            reference=reference,
        )  # type: ignore[arg-type]
        values = {k: float(np.asarray(x)) for k, x in result.scalars().items()}
        # no numbers (no equilibrium): reported, then exit 1 (beyond friction keeps them: exit 0)
        failed = not bool(result.converged)
        if as_json:
            emit_json(result.to_dict())
            if failed:
                raise typer.Exit(1)
            return
        if str(result.status) != "ok":
            console.print(f"[bold red]{result.status}[/bold red]: {result.reason}")
        table = Table("quantity", "value", title=f"trim of {v.name} ({result.status})")
        for key, unit, f in (("roll", "deg", math.degrees), ("steer", "deg", math.degrees),
                             ("pitch", "deg", math.degrees), ("sideslip", "deg", math.degrees),
                             ("yaw_rate", "rad/s", float), ("lateral_acceleration", "m/s^2", float),
                             ("radius_rear_contact", "m", float), ("radius_mass_centre", "m", float),
                             ("speed_rear_contact", "m/s", float), ("speed_mass_centre", "m/s", float),
                             ("normal_trail", "m", float), ("steer_torque", "N m", float),
                             ("front_alpha", "deg", math.degrees), ("rear_alpha", "deg", math.degrees),
                             ("front_N", "N", float), ("rear_N", "N", float)):  # fmt: skip
            table.add_row(f"{key} ({unit})", f"{f(values[key]):.6g}")
        console.print(table)
        table = Table("component", "moment about steer axis (N m)",
                      title="decomposition (positive steers left); rider torque = -sum")  # fmt: skip
        for k in COMPONENTS:
            table.add_row(k, f"{values['component_' + k]:+.4f}")
        console.print(table)
        if failed:
            raise typer.Exit(1)

    @app.command("map")
    def map_cmd(
        vehicle: Annotated[str, typer.Argument(help="cornering built-in, file, or any bicycle")],
        speeds: Annotated[str, typer.Option(help="START:STOP:N, m/s")] = "5:30:26",
        lateral_accelerations: Annotated[str, typer.Option(help="START:STOP:N, m/s^2")] = "0:6:13",
        longitudinal_acceleration: Annotated[float, typer.Option(help="a_x, m/s^2")] = 0.0,
        tyre: Annotated[str | None, typer.Option(help="tyre law name for both wheels")] = None,
        reference: Annotated[str, typer.Option(help="rear-contact or mass-centre")] = "rear-contact",
        out: Annotated[Path | None, typer.Option(help="write .nc or .csv")] = None,
        plot: Annotated[Path | None, typer.Option(help="directory for contour plots")] = None,
        as_json: Annotated[bool, typer.Option("--json")] = False,
    ) -> None:
        """Trim and decomposition over speed x lateral acceleration (seed 003 Figs 5-14)."""
        from rich.progress import Progress

        from singletrack.report.figures.trim import contour_figure
        from singletrack.steady.maps import trim_map, write_map

        v = load_cornering_vehicle(vehicle, tyre)
        V = parse_range(speeds)
        A = parse_range(lateral_accelerations, "--lateral-accelerations")
        import xarray as xr

        # solved in a few blocks of speeds (each one vectorised call) so the bar moves
        blocks = np.array_split(V, min(len(V), 8))
        with Progress(console=Console(stderr=True)) as bar:
            task = bar.add_task("trim map", total=len(blocks) + 1 + (1 if plot else 0))
            parts = []
            for block in blocks:
                parts.append(trim_map(v, block, A, longitudinal_acceleration,
                                      reference=reference))  # fmt: skip
                bar.advance(task)
            ds = xr.concat(parts, dim="speed", data_vars="all", coords="different",
                           compat="equals", combine_attrs="override") if len(parts) > 1 \
                else parts[0]  # fmt: skip
            if out is not None:
                write_map(ds, out)
            bar.advance(task)
            if plot is not None:
                plot.mkdir(parents=True, exist_ok=True)
                save_figure(contour_figure(ds, "steer_torque"), plot / "steer_torque.svg")
                for k in ds.component.values:
                    save_figure(
                        contour_figure(ds, "components", str(k)), plot / f"component_{k}.svg"
                    )
                save_figure(contour_figure(ds, "normal_trail"), plot / "normal_trail.svg")
                bar.advance(task)
        failed = int((ds.status != 0).sum())
        if as_json:
            emit_json({"vehicle": v.name, "speeds": V.tolist(), "lateral_accelerations": A.tolist(),
                       "steer_torque": ds.steer_torque.values.tolist(),
                       "status": ds.status.values.tolist(), "failed_points": failed,
                       "reasons": [r for r in np.unique(ds.reason.values) if r]})  # fmt: skip
            return
        console.print(f"{v.name}: {ds.sizes['speed']} x {ds.sizes['lateral_acceleration']} points, "
                      f"{failed} not converged" + (f"; wrote {out}" if out else ""))  # fmt: skip
        if failed:
            for r in np.unique(ds.reason.values):
                if r:
                    console.print(f"  {r}")

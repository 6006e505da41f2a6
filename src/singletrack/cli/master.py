"""CLI verb of seed 004: ``singletrack master``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.console import Console
from rich.table import Table

__all__ = ["register"]


def register(app: typer.Typer) -> None:
    from singletrack.cli import emit_json, parse_range, save_figure

    @app.command()
    def master(
        vehicle: Annotated[str, typer.Argument(help="cornering built-in, file, or any bicycle")],
        radii: Annotated[str, typer.Option(help="comma list or START:STOP:N, m")] = "30,40,50,75,100",
        lateral_accelerations: Annotated[
            str, typer.Option(help="V^2/R, START:STOP:N or list, m/s^2")
        ] = "0.5:8:16",
        tyre: Annotated[str | None, typer.Option(help="tyre law name for both wheels")] = None,
        f1: Annotated[float | None, typer.Option(help="f1(0), N m^2 (default: from the trim)")] = None,
        reference: Annotated[str, typer.Option(help="mass-centre or rear-contact")] = "mass-centre",
        out: Annotated[Path | None, typer.Option(help="write .nc or .csv")] = None,
        plot: Annotated[Path | None, typer.Option(help="seed 004 Figs 7-8 (SVG/PNG/PDF)")] = None,
        as_json: Annotated[bool, typer.Option("--json")] = False,
    ) -> None:
        """Seed 004 master curves: T - f1(0)/R and the steer less its kinematic part against
        V^2/R on several radii, with f1(0) and how well the curves collapse."""
        from singletrack.report.figures.master import master_figure
        from singletrack.steady.master import master_curves
        from singletrack.vehicles import load_cornering_vehicle

        v = load_cornering_vehicle(vehicle, tyre)
        R = parse_range(radii, "--radii")
        A = parse_range(lateral_accelerations, "--lateral-accelerations")
        ds = master_curves(v, R, A, f1=f1, reference=reference)
        if out is not None:
            _write(ds, out)
        if plot is not None:
            save_figure(master_figure(ds, f"{v.name}: master curves"), plot)
        failed = int((ds.status != "ok").sum())
        if as_json:
            def clean(x: np.ndarray) -> list:
                return np.where(np.isfinite(x), x, None).tolist()

            emit_json({"vehicle": v.name, "f1_zero": ds.attrs["f1_zero"], "radii": R.tolist(),
                       "lateral_accelerations": A.tolist(),
                       **{k: clean(ds[k].values) for k in
                          ("speed", "steer_torque", "torque_shifted", "steer", "steer_shifted",
                           "torque_spread", "torque_shifted_spread", "steer_spread",
                           "steer_shifted_spread")},
                       "status": ds.status.values.tolist(), "failed_points": failed})  # fmt: skip
            return
        console = Console()
        table = Table("V^2/R (m/s^2)", "T spread (N m)", "shifted", "steer spread (deg)",
                      "shifted", title=f"{v.name}: f1(0) = {ds.attrs['f1_zero']:.4f} N m^2, "
                      f"spread over R = {', '.join(f'{r:g}' for r in R)} m")  # fmt: skip
        for k, a in enumerate(A):
            table.add_row(f"{a:g}", f"{ds.torque_spread.values[k]:.4g}",
                          f"{ds.torque_shifted_spread.values[k]:.4g}",
                          f"{np.degrees(ds.steer_spread.values[k]):.4g}",
                          f"{np.degrees(ds.steer_shifted_spread.values[k]):.4g}")  # fmt: skip
        console.print(table)
        if failed:
            console.print(f"{failed} points did not converge (see the status in --out/--json)")


def _write(ds, path: Path) -> None:
    from singletrack.errors import ParameterError
    from singletrack.steady.maps import write_dataset

    if path.suffix.lower() not in (".nc", ".csv"):
        raise ParameterError(f"--out {path}: expected a .nc or .csv file name")
    write_dataset(ds, path)

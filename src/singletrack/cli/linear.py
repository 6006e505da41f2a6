"""CLI verbs of the linear Carvallo-Whipple model: ``eig``, ``critical-speeds``, ``validation``."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.table import Table

from singletrack.cli._common import (
    JsonOpt,
    VehicleArg,
    complex_text,
    console,
    emit_json,
    parse_range,
    save_figure,
)
from singletrack.errors import ParameterError

__all__ = ["register"]


def register(app: typer.Typer) -> None:
    @app.command()
    def eig(
        vehicle: VehicleArg,
        speeds: Annotated[str, typer.Option(help="START:STOP:N or a comma list, m/s")] = "0:10:101",
        as_json: JsonOpt = False,
        plot: Annotated[Path | None, typer.Option(help="write the eigenvalue plot (SVG/PNG)")] = None,
    ) -> None:
        """Eigenvalues against speed, modes named (negative speeds run the bicycle backwards)."""
        from singletrack.linear import critical_speeds, eigen_sweep
        from singletrack.vehicles import load_vehicle

        bike = load_vehicle(vehicle)
        v = parse_range(speeds)
        sweep = eigen_sweep(bike, v, vectors=False)
        if plot is not None:
            from singletrack.report.document import plt
            from singletrack.report.figures.linear import eigenvalue_figure

            cs = critical_speeds(bike, (float(v.min()), float(v.max()))) if v.max() > v.min() else None
            fig = eigenvalue_figure(sweep, cs)
            save_figure(fig, plot)
            plt.close(fig)
        if as_json:
            emit_json(sweep.to_dict())
            return
        table = Table(
            "v (m/s)", "weave", "capsize", "caster", "stable", title=f"eigenvalues of {bike.name} (1/s)"
        )
        for k, vk in enumerate(v):
            ev = sweep.eigenvalues[k]
            table.add_row(
                f"{vk:.3f}",
                complex_text(ev[0]) + ("" if ev[0].imag else f", {ev[1].real:.4f}"),
                complex_text(ev[2]),
                complex_text(ev[3]),
                "yes" if sweep.stable[k] else "",
            )
        console.print(table)


    @app.command("critical-speeds")
    def critical_speeds_cmd(
        vehicle: VehicleArg,
        speed_range: Annotated[str, typer.Option("--range", help="LOW:HIGH searched, m/s")] = "0:50",
        as_json: JsonOpt = False,
    ) -> None:
        """Weave, capsize and real-pair bifurcation speeds and the self-stable range(s)."""
        from singletrack.linear import critical_speeds
        from singletrack.vehicles import load_vehicle

        try:
            lo, hi = (float(x) for x in speed_range.split(":"))
            if not (math.isfinite(lo) and math.isfinite(hi)):
                raise ValueError
        except ValueError:
            raise ParameterError(f"--range {speed_range!r}: expected LOW:HIGH in m/s") from None
        cs = critical_speeds(load_vehicle(vehicle), (lo, hi))
        if as_json:
            emit_json(cs.to_dict())
            return
        table = Table(
            "quantity", "value", title=f"critical speeds of {cs.vehicle} in [{lo:g}, {hi:g}] m/s"
        )
        table.add_row("weave speed(s)", ", ".join(f"{x:.6f}" for x in cs.weave) or "none")
        table.add_row("capsize speed(s)", ", ".join(f"{x:.6f}" for x in cs.capsize) or "none")
        table.add_row("real-pair bifurcation(s)", ", ".join(f"{x:.6f}" for x in cs.real_pair) or "none")
        table.add_row(
            "self-stable range(s)",
            ", ".join(f"{a:.6f} - {b:.6f}" for a, b in cs.stable_ranges) or "none",
        )
        console.print(table)


    @app.command()
    def validation(
        vehicle: VehicleArg,
        speeds: Annotated[str, typer.Option(help="START:STOP:N or a comma list, m/s")] = "1",
        steering: Annotated[str, typer.Option(help="front or rear (run backwards)")] = "front",
        as_json: JsonOpt = False,
    ) -> None:
        """Seed 001's steer-angle-input validation model: coefficients, zeros and poles."""
        from singletrack.linear import validation_model
        from singletrack.vehicles import load_vehicle

        model = validation_model(load_vehicle(vehicle), parse_range(speeds), steering)  # type: ignore[arg-type]
        out = model.to_dict()
        if as_json:
            emit_json(out)
            return
        table = Table("coefficient", "value", title=f"validation model (S7 Eq. 4), {steering} steering")
        for k in ("I_c1", "mh", "M_delta", "K_0", "C_1", "K_2"):
            table.add_row(k, f"{out[k]:.6g}")
        console.print(table)
        table = Table("v (m/s)", "zeros (1/s)", "unstable pole (1/s)")
        for k, vk in enumerate(np.atleast_1d(model.speeds)):
            z = np.atleast_2d(model.zeros())[k]
            table.add_row(
                f"{vk:.3f}",
                ", ".join(complex_text(x) for x in z),
                f"{np.atleast_1d(model.poles()[..., 0].real)[k]:.4f}",
            )
        console.print(table)



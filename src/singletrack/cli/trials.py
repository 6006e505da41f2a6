"""CLI verbs of the instrumented-bicycle trials: ``trials`` and ``synth-trials``."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

__all__ = ["register"]


def register(app: typer.Typer) -> None:
    from singletrack.cli import emit_json

    @app.command()
    def trials(
        folder: Annotated[Path, typer.Argument(help="folder of NAME.csv|parquet + NAME.toml")],
        tyre: Annotated[
            str, typer.Option(help="comma list of idealized, roland, sharp")
        ] = "idealized,roland,sharp",
        out: Annotated[
            Path | None, typer.Option(help="write the steady blocks with predictions (.csv)")
        ] = None,
        radius: Annotated[
            str, typer.Option(help="radius given to the model: nominal (seed 000) or measured")
        ] = "nominal",
        as_json: Annotated[bool, typer.Option("--json")] = False,
    ) -> None:
        """Seed 000's data reduction and model comparison for a batch of trials: steady
        blocks, rider lean (Table 3), linear fits of steer and torque (Tables 4-5)."""
        from singletrack.errors import ParameterError
        from singletrack.trials.batch import process_folder

        tyres = [t.strip() for t in tyre.split(",") if t.strip()]
        bad = [t for t in tyres if t not in ("idealized", "roland", "sharp")]
        if bad or not tyres:
            raise ParameterError(f"--tyre {tyre!r}: expected a comma list of idealized, roland, sharp")
        if radius not in ("nominal", "measured"):
            raise ParameterError(f"--radius {radius!r}: expected nominal or measured")
        if out is not None and out.suffix.lower() != ".csv":
            raise ParameterError(f"--out {out}: expected a .csv file name")
        res = process_folder(folder, tyres, radius)
        if out is not None and not res.predictions.empty:
            from singletrack.steady.maps import _atomic_csv

            _atomic_csv(res.predictions, out)
        if as_json:
            emit_json({"trials": res.trials, "blocks": len(res.blocks),
                       "steady_blocks": len(res.predictions), "problems": res.problems,
                       "table3": res.table3.to_dict("records"),
                       "roll_fits": res.roll_fits.to_dict("records"),
                       "table4": res.table4.to_dict("records"),
                       "table5": res.table5.to_dict("records")})  # fmt: skip
            return
        console = Console()
        console.print(f"{res.trials} trials, {len(res.blocks)} blocks, "
                      f"{len(res.predictions)} steady")  # fmt: skip
        for p in res.problems:  # plain text: messages contain [tables]
            Console(stderr=True, soft_wrap=True).print(f"problem: {p}", markup=False)
        if res.predictions.empty:
            return
        t3 = Table("subject", "lean", "mean phi_y (deg)", "std (deg)", "blocks",
                   title="Table 3: rider lean phi_y (idealised tyres)")  # fmt: skip
        for r in res.table3.itertuples():
            t3.add_row(str(r.subject), r.lean_condition, f"{r.mean_deg:+.3f}", f"{r.std_deg:.3f}",
                       str(r.blocks))  # fmt: skip
        console.print(t3)
        t4 = Table("tyre", "quantity", "slope", "intercept", "R^2", "n",
                   title="Table 4: measured = slope x predicted + intercept (deg, N m)")  # fmt: skip
        for r in res.roll_fits.itertuples():
            t4.add_row("-", f"roll ({r.trials} trials)", f"{r.slope:.4f} +- {r.slope_ci:.4f}",
                       f"{r.intercept:+.4f} +- {r.intercept_ci:.4f}", f"{r.r2:.4f}", str(r.n))  # fmt: skip
        for r in res.table4.itertuples():
            t4.add_row(r.tyre, r.quantity, f"{r.slope:.4f} +- {r.slope_ci:.4f}",
                       f"{r.intercept:+.4f} +- {r.intercept_ci:.4f}", f"{r.r2:.4f}", str(r.n))  # fmt: skip
        console.print(t4)
        t5 = Table("lean", "slope", "intercept", "R^2", "n",
                   title="Table 5: steering torque by lean condition (idealised tyres)")  # fmt: skip
        for r in res.table5.itertuples():
            t5.add_row(r.lean_condition, f"{r.slope:.4f}", f"{r.intercept:+.4f}", f"{r.r2:.4f}",
                       str(r.n))  # fmt: skip
        console.print(t5)

    @app.command("synth-trials")
    def synth_trials(
        out_dir: Annotated[Path, typer.Argument(help="folder to write the trials into")],
        subject: Annotated[str, typer.Option(help="subject id")] = "1",
        front_load: Annotated[float, typer.Option(help="static front load, N")] = 267.0,
        rear_load: Annotated[float, typer.Option(help="static rear load, N")] = 508.0,
        noise: Annotated[float, typer.Option(help="sensor noise scale (0 = exact)")] = 1.0,
        tyre: Annotated[str, typer.Option(help="tyre law of the 'truth'")] = "roland",
        signal_format: Annotated[str, typer.Option("--format", help="csv or parquet")] = "csv",
    ) -> None:
        """Write seed 000's protocol (6 curves x 3 speeds x 3 leans) as synthetic trials of the
        trial format, generated from the steady-turn model (the seed's data are not public)."""
        from singletrack.errors import ParameterError
        from singletrack.trials.format import write_trial
        from singletrack.trials.synthetic import seed000_protocol, synthetic_trial

        if signal_format not in ("csv", "parquet"):
            raise ParameterError(f"--format {signal_format!r}: expected csv or parquet")
        if not (math.isfinite(noise) and noise >= 0):
            raise ParameterError(f"--noise {noise!r}: expected >= 0")
        protocol = seed000_protocol(subject, (front_load, rear_load))
        for k, (meta, u, lean) in enumerate(protocol):
            signals, _ = synthetic_trial(meta, u, lean, noise=noise, tyres=tyre, seed=k)
            write_trial(out_dir / meta.id, meta, signals, signal_format)
        Console().print(f"wrote {len(protocol)} trials to {out_dir}")

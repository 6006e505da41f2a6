"""CLI verbs of seed 001: ``balance``, ``paths``, ``assumptions`` and ``ride``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.console import Console
from rich.table import Table

from singletrack.errors import ParameterError

__all__ = ["register", "resolve_carriage"]

PAPER_MODELS = ("paper-rsb1", "paper-ezrsb", "paper-front")


def resolve_carriage(vehicle: str):
    """``paper-rsb1``/``paper-ezrsb``/``paper-front`` (seed 001's parameters) or any vehicle."""
    from singletrack.balance.carriage import (
        PAPER_EZRSB,
        PAPER_FRONT,
        PAPER_RSB1,
        PendulumCarriage,
    )
    from singletrack.vehicles import load_vehicle

    paper = {"paper-rsb1": PAPER_RSB1, "paper-ezrsb": PAPER_EZRSB, "paper-front": PAPER_FRONT}
    if vehicle in paper:
        return paper[vehicle], None
    bike = load_vehicle(vehicle)
    return PendulumCarriage.from_benchmark(bike), bike


def _steering(value: str) -> str:
    if value not in ("front", "rear"):
        raise ParameterError(f"--steering {value!r}: expected 'front' or 'rear'")
    return value


def register(app: typer.Typer) -> None:
    from singletrack.cli import emit_json, parse_range, save_figure

    console = Console()

    @app.command()
    def balance(
        vehicle: Annotated[
            str,
            typer.Argument(
                help="built-in, file, or paper-rsb1 / paper-ezrsb / paper-front (seed 001 values)"
            ),
        ],
        speeds: Annotated[str, typer.Option(help="START:STOP:N or list, m/s (>= 0)")] = "0:4:9",
        steering: Annotated[str, typer.Option(help="front or rear")] = "rear",
        as_json: Annotated[bool, typer.Option("--json")] = False,
    ) -> None:
        """Crossover speed, balance authority b_u, z/p, M_s bound and stabilisability per speed
        (simplified pendulum-carriage and, for a vehicle, the full validation model)."""
        from singletrack.balance.controllability import balance_analysis
        from singletrack.linear.validation import validation_model

        steer = _steering(steering)
        v = parse_range(speeds)
        carriage, bike = resolve_carriage(vehicle)
        results = {"simplified": balance_analysis(carriage, v, steer)}
        if bike is not None:
            results["full"] = balance_analysis(validation_model(bike, 0.0, steer), v)  # type: ignore[arg-type]
        if as_json:
            emit_json(
                {
                    "vehicle": vehicle,
                    "steering": steer,
                    "simplified_parameters": {
                        "m": carriage.m,
                        "h": carriage.h,
                        "I_c1": carriage.I_c1,
                        "alpha": carriage.alpha,
                        "beta": carriage.beta,
                        "g": carriage.g,
                    },
                    **{k: r.to_dict() for k, r in results.items()},
                }
            )
            return
        for kind, r in results.items():
            # seed 001: both bikes lose controllability at the crossover speed; the rear-
            # steered one loses the unstable mode there (b_u = 0), the front-steered the stable
            lost = [(x, "unstable" if any(abs(x - c) < 1e-9 for c in r.crossover_speeds)
                     else "stable") for x in r.singular_speeds if x > 0]  # fmt: skip
            cross = ", ".join(f"{x:.4f} m/s ({m} mode lost)" for x, m in lost) or "none"
            table = Table(
                "v (m/s)",
                "b_u",
                "z/p",
                "M_s bound",
                "stabilisable",
                title=f"{vehicle}, {steer} steering, {kind} model: crossover {cross}",
            )
            for k, vk in enumerate(r.speeds):
                zp = r.zero_pole_ratio[k]
                table.add_row(
                    f"{vk:.3f}",
                    f"{r.b_u[k]:+.4f}",
                    f"{zp:.3f}" if np.isfinite(zp) else "-",
                    f"{r.sensitivity_bound[k]:.3g}",
                    "yes" if r.stabilisable[k] else "NO",
                )
            console.print(table)

    @app.command()
    def paths(
        speed: Annotated[float, typer.Option(help="speed of the unsteered wheel, m/s")] = 1.1,
        wheelbase: Annotated[float, typer.Option(help="beta, m")] = 1.09,
        alpha: Annotated[float, typer.Option(help="lean-axis point c from u, m")] = 0.665,
        steering: Annotated[str, typer.Option(help="front, rear or both")] = "both",
        amplitude_deg: Annotated[float, typer.Option(help="logistic amplitude A, deg")] = 30.0,
        rate: Annotated[float, typer.Option(help="logistic rate k, 1/s")] = 8.79,
        times: Annotated[str, typer.Option("--t", help="START:STOP:N, s")] = "-1:1.5:251",
        as_json: Annotated[bool, typer.Option("--json")] = False,
        plot: Annotated[Path | None, typer.Option(help="write Figs 8-10 (SVG/PNG)")] = None,
    ) -> None:
        """Wheel paths and accelerations of the pendulum-carriage for the logistic steer input."""
        from singletrack.balance.carriage import LogisticSteer, carriage_paths
        from singletrack.report.figures.balance import paths_figure

        kinds = ("front", "rear") if steering == "both" else (_steering(steering),)
        steer = LogisticSteer(np.radians(amplitude_deg), rate)
        t = parse_range(times, "--t")
        out = [
            carriage_paths(speed, wheelbase, alpha, k, t, steer, steer.derivative) for k in kinds
        ]  # type: ignore[arg-type]
        if plot is not None:
            save_figure(paths_figure(out), plot)
        if as_json:
            emit_json({p.steering: p.to_dict() for p in out})
            return
        table = Table(
            "steering",
            "heading change (deg)",
            "steered wheel max right swing (m)",
            "final u (m)",
            "final s (m)",
        )
        for p in out:
            table.add_row(
                p.steering,
                f"{np.degrees(p.psi[-1]):.4f}",
                f"{max(0.0, -p.s[:, 1].min()):.4f}",
                f"({p.u[-1, 0]:.3f}, {p.u[-1, 1]:.3f})",
                f"({p.s[-1, 0]:.3f}, {p.s[-1, 1]:.3f})",
            )
        console.print(table)

    @app.command()
    def assumptions(
        vehicle: Annotated[str, typer.Argument(help="built-in or file")] = "rsb1",
        as_json: Annotated[bool, typer.Option("--json")] = False,
    ) -> None:
        """Seed 001 S7 Table 1: validation-model coefficients under assumptions A1-A4."""
        from singletrack.balance.assumptions import assumption_table
        from singletrack.vehicles import load_vehicle

        rows = assumption_table(load_vehicle(vehicle))
        if as_json:
            emit_json(
                [
                    {
                        "row": r.row,
                        "assumptions": list(r.assumptions),
                        "ours": r.ours,
                        "printed_S7_table1": r.printed,
                    }
                    for r in rows
                ]
            )
            return
        table = Table(
            "assumptions",
            "I_c1",
            "mh",
            "M_delta",
            "K_0",
            "C_1",
            "K_2",
            title=f"{vehicle}: ours (S7 Table 1 printed for RSB1)",
        )
        for r in rows:
            table.add_row(r.row, *[f"{r.ours[k]:.4g} ({r.printed[k]:.4g})" for k in r.ours])
        console.print(table)

    @app.command()
    def uprighting(
        vehicle: Annotated[str, typer.Argument(help="built-in or file")] = "rsb1",
        speed: Annotated[float, typer.Option(help="travel speed, m/s")] = 1.1,
        steering: Annotated[str, typer.Option(help="front or rear")] = "rear",
        assumptions_: Annotated[
            str, typer.Option("--assumptions", help="comma list of A1-A4 (S7), or none")
        ] = "none",
        times: Annotated[str, typer.Option(help="START:STOP:N, s")] = "-1:1.5:251",
        as_json: Annotated[bool, typer.Option("--json")] = False,
        plot: Annotated[Path | None, typer.Option(help="the moments against time")] = None,
    ) -> None:
        """S7 Eq. (4): uprighting moment for the logistic steer input (Eq. 14), total and term by
        term (inertial, static, swing, centripetal), for the validation model."""
        from singletrack.balance.assumptions import apply_assumptions, uprighting_moment
        from singletrack.balance.carriage import LogisticSteer
        from singletrack.cli import parse_range
        from singletrack.linear.validation import validation_model
        from singletrack.report.figures.balance import uprighting_figure
        from singletrack.vehicles import load_vehicle

        if not (np.isfinite(speed) and speed >= 0):
            raise ParameterError(f"--speed {speed:g}: expected a travel speed >= 0 m/s")
        chosen = [a.strip() for a in assumptions_.split(",") if a.strip() and a != "none"]
        bike = apply_assumptions(load_vehicle(vehicle), chosen) if chosen else load_vehicle(vehicle)
        model = validation_model(bike, steering=_steering(steering))  # type: ignore[arg-type]
        t = parse_range(times, "--times")
        steer = LogisticSteer()
        terms = uprighting_moment(model, speed, steer(t), steer.derivative(t),
                                  steer.second_derivative(t))  # fmt: skip
        if plot is not None:
            save_figure(uprighting_figure(t, [(f"{vehicle} at {speed} m/s", terms)]), plot)
        peaks = {k: float(v[np.argmax(np.abs(v))]) for k, v in terms.items()}
        if as_json:
            emit_json({"vehicle": vehicle, "speed": speed, "steering": model.steering,
                       "assumptions": chosen, "t": t.tolist(), "steer": steer(t).tolist(),
                       "moments": {k: v.tolist() for k, v in terms.items()},
                       "peak": peaks})  # fmt: skip
            return
        table = Table("term", "largest |moment| (N m)",
                      title=f"{vehicle}, {model.steering} steering, {speed} m/s, assumptions "
                      f"{', '.join(chosen) or 'none'}: S7 Eq. (4) right side")  # fmt: skip
        for k, v in peaks.items():
            table.add_row(k, f"{v:+.4f}")
        console.print(table)

    @app.command()
    def quotes(as_json: Annotated[bool, typer.Option("--json")] = False) -> None:
        """Every number seed 001 quotes about crossover speed, b_u and z/p, against its own
        Eq. (23)-(24), and the speed of largest |b_u| below RSB1's crossover."""
        from singletrack.balance.carriage import PAPER_RSB1
        from singletrack.balance.quotes import (
            seed001_quotes,
            speed_of_largest_authority_below_crossover,
        )

        qs = seed001_quotes()
        v_best = speed_of_largest_authority_below_crossover(PAPER_RSB1)
        if as_json:
            emit_json({"quotes": [{"text": q.text, "printed": q.printed, "computed": q.computed,
                                   "tolerance": q.tolerance, "unit": q.unit,
                                   "follows": q.follows} for q in qs],
                       "rsb1_speed_of_largest_b_u_below_crossover": v_best})  # fmt: skip
            return
        table = Table("quote", "printed", "Eq. (23)-(24)", "follows",
                      title="seed 001's quoted numbers")  # fmt: skip
        for q in qs:
            table.add_row(q.text, f"{q.printed:g}", f"{q.computed:.4g}",
                          "yes" if q.follows else "[bold red]no[/bold red]")  # fmt: skip
        console.print(table)
        console.print(f"RSB1: largest |b_u| below crossover at {v_best:.4f} m/s")

    @app.command("ride")
    def ride_cmd(
        vehicle: Annotated[
            str, typer.Argument(help="paper-rsb1 / paper-ezrsb / built-in")
        ] = "paper-rsb1",
        speed: Annotated[float, typer.Option(help="riding speed, m/s")] = 1.1,
        design_speed: Annotated[
            float | None, typer.Option(help="LQR design speed (default: speed)")
        ] = None,
        steering: Annotated[str, typer.Option(help="front or rear")] = "rear",
        rate_limit: Annotated[float, typer.Option(help="handlebar rate limit, rad/s")] = 3.0,
        lean_deg: Annotated[float, typer.Option(help="initial lean, deg")] = 3.0,
        duration: Annotated[float, typer.Option(help="s")] = 6.0,
        as_json: Annotated[bool, typer.Option("--json")] = False,
        plot: Annotated[Path | None, typer.Option(help="lean and steer against time")] = None,
    ) -> None:
        """Closed-loop ride of the pendulum-carriage with an LQR steer-rate rider."""
        from singletrack.balance.riding import lqr_rider, ride
        from singletrack.report.figures.balance import ride_figure

        steer = _steering(steering)
        carriage, _ = resolve_carriage(vehicle)
        design = speed if design_speed is None else design_speed
        K = lqr_rider(carriage, design, steer)  # type: ignore[arg-type]
        r = ride(
            carriage,
            speed,
            K,
            steer,
            np.radians(lean_deg),
            rate_limit,
            duration,  # type: ignore[arg-type]
            design_speed=design,
        )
        if plot is not None:
            save_figure(ride_figure([(vehicle, r)]), plot)
        if as_json:
            emit_json({"vehicle": vehicle, "gains": K.ravel().tolist(), **r.to_dict()})
            return
        console.print(
            f"{vehicle} at {speed} m/s (designed for {design} m/s), rate limit "
            f"{rate_limit} rad/s: [bold]{r.reason}[/bold]; max |steer| "
            f"{np.degrees(np.abs(r.steer).max()):.1f} deg, max |lean| "
            f"{np.degrees(np.abs(r.lean).max()):.1f} deg"
        )

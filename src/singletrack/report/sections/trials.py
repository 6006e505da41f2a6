"""The report section of seed 000's data reduction and model comparison, on a synthetic batch
(the seed's measured trials are not public): the reduction must recover what generated it."""

from __future__ import annotations

from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from singletrack.report.document import Figure, Section, Table, Text, figure_svg
from singletrack.trials.batch import BatchResult, process_trials
from singletrack.trials.synthetic import seed000_protocol, synthetic_trial

__all__ = ["SUBJECTS", "synthetic_batch", "trials_section"]

#: Seed 000 Table 2's subjects and their static loads (front, rear), N.
SUBJECTS = {"1": (267.0, 508.0), "2": (311.0, 556.0)}


def synthetic_batch(noise: float = 1.0, truth_tyres: str = "roland") -> BatchResult:
    """Both subjects' 54 trials each, generated from the model with ``truth_tyres``."""
    trials = []
    for subject, loads in SUBJECTS.items():
        for k, (meta, u, lean) in enumerate(seed000_protocol(subject, loads)):
            signals, _ = synthetic_trial(meta, u, lean, noise=noise, tyres=truth_tyres,
                                         seed=1000 * int(subject) + k)  # fmt: skip
            trials.append((meta, signals))
    return process_trials(trials)


def _fit_figure(res: BatchResult) -> Any:
    """Seed 000 Figs 11-12: measured against predicted steer and torque (idealised tyres)."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    p = res.predictions
    for lean, marker in (("into", "+"), ("normal", "o"), ("out", "x")):
        sub = p[p.lean_condition == lean]
        axes[0].plot(np.degrees(sub.steer_idealized), np.degrees(sub.steer), marker, ms=3,
                     ls="none", label=f"lean {lean}")  # fmt: skip
        axes[1].plot(sub.steer_torque_idealized, sub.steer_torque, marker, ms=3, ls="none")
    for ax, lab in zip(axes, ("steer angle (deg)", "steering torque (N m)"), strict=True):
        lo, hi = ax.get_xlim()
        ax.plot([lo, hi], [lo, hi], "k-", lw=0.6)
        ax.set_xlabel(f"predicted {lab}")
        ax.set_ylabel(f"measured {lab}")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    return fig


def trials_section() -> Section:
    res = synthetic_batch()
    t3 = [[r.subject, r.lean_condition, f"{r.mean_deg:+.3f}", f"{r.std_deg:.3f}", str(r.blocks)]
          for r in res.table3.itertuples()]  # fmt: skip
    t4 = [["-", f"roll ({r.trials} trials)", f"{r.slope:.4f} +- {r.slope_ci:.4f}",
           f"{r.intercept:+.4f} +- {r.intercept_ci:.4f}", f"{r.r2:.4f}", str(r.n)]
          for r in res.roll_fits.itertuples()]  # fmt: skip
    t4 += [[r.tyre, r.quantity, f"{r.slope:.4f} +- {r.slope_ci:.4f}",
            f"{r.intercept:+.4f} +- {r.intercept_ci:.4f}", f"{r.r2:.4f}", str(r.n)]
           for r in res.table4.itertuples()]  # fmt: skip
    t5 = [[r.lean_condition, f"{r.slope:.4f}", f"{r.intercept:+.4f}", f"{r.r2:.4f}", str(r.n)]
          for r in res.table5.itertuples()]  # fmt: skip
    leans = {"into": -2.4, "normal": -0.3, "out": 2.0}
    items: list[Any] = [
        Text(
            "<p>Seed 000's data reduction (section 2.3: IMU to bicycle frame, speed from the "
            "reed switch, yaw rate and radius, roll from the specific force, sensor-twist "
            "correction of the steer angle, five-second steady blocks) and its model comparison "
            "(section 2.5, Tables 3-5), run on a <b>synthetic</b> batch: both subjects' 54 "
            "trials each (6 curves x 3 speeds x 3 lean conditions) written in the trial format "
            "from the steady-turn model with Roland's tyres, with sensor noise and the encoder's "
            "0.1 deg resolution. The seed's own trials are not public, so this checks the "
            "reduction end to end (it must recover the rider lean used to generate the data: "
            f"{', '.join(f'{k} {v:+g} deg' for k, v in leans.items())}) rather than reproducing "
            f"the seed's statistics. {res.trials} trials, {len(res.blocks)} blocks, "
            f"{len(res.predictions)} steady.</p>"),
        Table(["subject", "lean", "mean phi_y (deg)", "std (deg)", "blocks"], t3,
              "Table 3 analogue: rider lean phi_y = phi - atan(u^2/(g R)) from the measured "
              "roll (Eq. 7; it does not depend on the tyres); the truth is the lean above."),
        Table(["tyre", "quantity", "slope", "intercept", "R^2", "n"], t4,
              "Table 4 analogue: measured = slope x predicted + intercept (deg, N m), 95 % "
              "intervals; the roll rows against the non-leaning rider's atan(u^2/(g R)) (nominal "
              "R, as seed 000). With Roland's tyres (the generating law) the slope is 1."),
        Table(["lean", "slope", "intercept", "R^2", "n"], t5,
              "Table 5 analogue: steering torque by lean condition, idealised tyres."),
        Figure(figure_svg(_fit_figure(res)),
               "Seed 000 Figs 11-12 analogue: measured against predicted steer angle and "
               "steering torque (idealised tyres), by lean condition."),
    ]  # fmt: skip
    return Section("Instrumented-bicycle data reduction and model comparison (seed 000)",
                   "trials-seed000", items, "singletrack.trials")  # fmt: skip

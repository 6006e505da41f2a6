"""The report section of Cain & Perkins' (2012) data reduction and model comparison, on a
synthetic batch (the paper's measured trials are not public): the reduction must recover what
generated it."""

from __future__ import annotations

import functools
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from singletrack.report.document import Figure, Section, Table, Text, figure_svg
from singletrack.reproduce.cain2012 import SUBJECT_LOADS, TABLE3
from singletrack.reproduce.cain2012 import synthetic_batch as _synthetic_batch
from singletrack.trials.batch import BatchResult

__all__ = ["FIGURES", "SUBJECTS", "synthetic_batch", "trials_section"]

#: Cain & Perkins (2012) Table 2's subjects and their static loads (front, rear), N.
SUBJECTS = SUBJECT_LOADS


@functools.cache
def synthetic_batch(noise: float = 1.0, truth_tyres: str = "roland") -> BatchResult:
    """Both subjects' 54 trials each, generated from the model with ``truth_tyres`` and each
    subject's Table 3 mean leans (computed once per process)."""
    return _synthetic_batch(noise, truth_tyres)


def _fit_figure(res: BatchResult) -> Any:
    """Cain & Perkins (2012) Figs 11-12: measured against predicted steer and torque (idealised
    tyres)."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), layout="constrained")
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


def fit_fig() -> Figure:
    return Figure(figure_svg(_fit_figure(synthetic_batch())),
                  "Measured against predicted steer angle and steering torque (idealised tyres), "
                  "by lean condition, for the synthetic batch.", "trials-fit",
                  "the analogue of Cain & Perkins (2012) Figs 11-12")  # fmt: skip


#: Figures that ``singletrack report --figure NAME`` regenerates alone.
FIGURES = {"trials-fit": fit_fig}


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
    leans = "; ".join(f"subject {k}: " + ", ".join(f"{c} {v:+g} deg" for c, v in TABLE3[k].items())
                      for k in SUBJECTS)  # fmt: skip
    items: list[Any] = [
        Text(
            "<p>The data reduction of Cain &amp; Perkins (2012) (section 2.3: IMU to bicycle "
            "frame, speed from the reed switch, yaw rate and radius, roll from the specific "
            "force, sensor-twist correction of the steer angle, five-second steady blocks) and "
            "its model comparison (section 2.5, Tables 3-5), run on a <b>synthetic</b> batch: "
            "both subjects' 54 "
            "trials each (6 curves x 3 speeds x 3 lean conditions) written in the trial format "
            "from the steady-turn model with Roland's tyres, with sensor noise and the encoder's "
            "0.1 deg resolution. The paper's own trials are not public, so this checks the "
            "reduction end to end (it must recover the rider lean used to generate the data, "
            f"each subject's Table 3 mean: {leans}) rather than reproducing the paper's "
            f"statistics. {res.trials} trials, {len(res.blocks)} blocks, "
            f"{len(res.predictions)} steady.</p>"),
        Table(["subject", "lean", "mean phi_y (deg)", "std (deg)", "blocks"], t3,
              "Table 3 analogue: rider lean phi_y = phi - atan(u^2/(g R)) from the measured "
              "roll (Eq. 7; it does not depend on the tyres); the truth is the lean above."),
        Table(["tyre", "quantity", "slope", "intercept", "R^2", "n"], t4,
              "Table 4 analogue: measured = slope x predicted + intercept (deg, N m), 95 % "
              "intervals; the roll rows against the non-leaning rider's atan(u^2/(g R)) (nominal "
              "R, as in the paper). With Roland's tyres (the generating law) the slope is 1."),
        Table(["lean", "slope", "intercept", "R^2", "n"], t5,
              "Table 5 analogue: steering torque by lean condition, idealised tyres."),
        fit_fig(),
    ]  # fmt: skip
    return Section("Instrumented-bicycle data reduction and model comparison",
                   "trials-cain2012", items, "Cain & Perkins (2012); singletrack.trials")  # fmt: skip

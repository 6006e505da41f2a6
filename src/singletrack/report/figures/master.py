"""Karanam & Chatterjee (2011) Figs 7-8: steering torque and steer angle on several radii, raw and collapsed."""

from __future__ import annotations

from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

__all__ = ["master_figure"]


def master_figure(ds: xr.Dataset, title: str = "") -> Any:
    """Two rows (torque, steer in deg) x three panels: against speed, against V^2/R, shifted."""
    fig, axes = plt.subplots(2, 3, figsize=(13, 7), sharey="row", layout="constrained")
    a = ds.lateral_acceleration.values
    rows = (("steer_torque", "torque_shifted", 1.0, "T (N m)", "T - f1(0)/R (N m)"),
            ("steer", "steer_shifted", 180 / np.pi, "steer (deg)",
             "steer - P cos(atan(a/g))/(R cos psi) (deg)"))  # fmt: skip
    for row, (raw, shifted, scale, label, label_shift) in zip(axes, rows, strict=True):
        for k, R in enumerate(ds.radius.values):
            sub = ds.sel(radius=R)
            c = f"C{k}"
            row[0].plot(sub.speed.values, sub[raw].values * scale, color=c, label=f"R = {R:g} m")
            row[1].plot(a, sub[raw].values * scale, color=c)
            row[2].plot(a, sub[shifted].values * scale, color=c)
        row[0].set_ylabel(label)
        row[2].set_title(label_shift, fontsize=9)
        for ax in row:
            ax.grid(alpha=0.3)
            ax.axhline(0, color="k", lw=0.5)
    for ax, xl in zip(axes[1], ("speed (m/s)", "V^2/R (m/s^2)", "V^2/R (m/s^2)"), strict=True):
        ax.set_xlabel(xl)
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(title or f"master curves, f1(0) = {ds.attrs.get('f1_zero', float('nan')):.4g} "
                 "N m^2", fontsize=10)  # fmt: skip
    return fig

"""Contour plots of trim maps, like Cossalter et al.'s (2010) Figs 5-16. Figures only read
datasets."""

from __future__ import annotations

from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.colors import TwoSlopeNorm

__all__ = ["acceleration_index_figure", "contour_figure"]


def contour_figure(ds: xr.Dataset, variable: str, component: str | None = None,
                   title: str = "", scale: float = 1.0, unit: str = "") -> Any:  # fmt: skip
    """Filled contours of ``variable`` over speed (x) and lateral acceleration (y), with every
    other contour line labelled at a readable size."""
    da = ds[variable] if component is None else ds[variable].sel(component=component)
    values = np.where(ds.status.values == 0, da.values, np.nan) * scale
    fig, ax = plt.subplots(figsize=(6.2, 4.4), layout="constrained")
    lo, hi = np.nanmin(values), np.nanmax(values)
    # white at zero when the map changes sign, so aligning and misaligning read at a glance
    norm = TwoSlopeNorm(0.0, lo, hi) if lo < 0 < hi else None
    cs = ax.contourf(ds.speed.values, ds.lateral_acceleration.values, values.T, levels=14,
                     cmap="RdBu_r", norm=norm)  # fmt: skip
    lines = ax.contour(ds.speed.values, ds.lateral_acceleration.values, values.T, levels=14,
                       colors="k", linewidths=0.4)  # fmt: skip
    ax.clabel(lines, lines.levels[::2], fontsize=8, fmt="%.3g", inline_spacing=3)
    fig.colorbar(cs, ax=ax, label=unit or da.attrs.get("units", ""))
    ax.set_xlabel("speed (m/s)")
    ax.set_ylabel("lateral acceleration (m/s^2)")
    ax.set_title(title or (f"{variable} {component}" if component else variable), fontsize=10)
    return fig


def acceleration_index_figure(ds: xr.Dataset, title: str = "") -> Any:
    """Cossalter et al. (2010) Fig 3: T / a_y against speed, one curve per radius."""
    fig, ax = plt.subplots(figsize=(6, 4), layout="constrained")
    for r in ds.radius.values:
        sub = ds.sel(radius=r)
        ok = sub.status.values == 0
        ax.plot(sub.speed.values[ok], sub.acceleration_index.values[ok], label=f"R = {r:g} m")
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("speed (m/s)")
    ax.set_ylabel("acceleration index T / a_y (N m s^2/m)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    ax.set_title(title or "Acceleration index", fontsize=10)
    return fig

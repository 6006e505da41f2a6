"""Figures of the steady-turn handling ratios (seed 000 Figs 13-14). Figures only read results;
angles are shown in degrees (this is an edge)."""

from __future__ import annotations

from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

__all__ = ["ratios_figure"]

_STYLES = ("-", "--", ":", "-.")


def _colours(leans: np.ndarray) -> list[Any]:
    """The seed's grey levels (black phi_y = 0, dark grey < 0, light grey > 0) when there is at
    most one lean of each sign; a colour map otherwise."""
    signs = np.sign(np.round(leans, 12))
    if all(np.count_nonzero(signs == s) <= 1 for s in (-1, 0, 1)):
        return [{-1: "0.45", 0: "black", 1: "0.7"}[int(s)] for s in signs]
    return [plt.get_cmap("viridis")(x) for x in np.linspace(0, 0.9, len(leans))]


def ratios_figure(ds: xr.Dataset, title: str = "") -> Any:
    """Two panels against speed: ``T_delta / a_n`` (seed Fig. 13) and ``delta / a_n`` (Fig. 14),
    one curve per tyre (line style), rider lean (grey level as in the seed: black for
    ``phi_y = 0``, dark grey leaning in, light grey leaning out) and radius. Points whose status
    is not ``ok`` are left out."""
    fig, (ax_t, ax_d) = plt.subplots(1, 2, figsize=(11, 4.2))
    u = ds["speed"].values
    many_radii = ds.sizes["radius"] > 1
    colours = _colours(ds["rider_lean"].values)
    for ti, tyre in enumerate(ds["tyre"].values):
        for ri, radius in enumerate(ds["radius"].values):
            for li, lean in enumerate(ds["rider_lean"].values):
                point = ds.isel(tyre=ti, radius=ri, rider_lean=li)
                ok = point["status"].values == "ok"
                t = np.where(ok, point["torque_per_lateral_acceleration"].values, np.nan)
                d = np.where(ok, np.degrees(point["steer_per_lateral_acceleration"].values), np.nan)
                label = f"{tyre}, phi_y = {np.degrees(lean):+g} deg"
                if many_radii:
                    label += f", R = {radius:g} m"
                style = dict(
                    color=colours[li],
                    ls=_STYLES[ti % len(_STYLES)],
                    lw=1.6 if np.isclose(lean, 0) else 1.2,
                    marker=None if not many_radii else "os^vd"[ri % 5],
                    markevery=max(1, len(u) // 8),
                    ms=3,
                )
                ax_t.plot(u, t, label=label, **style)
                ax_d.plot(u, d, label=label, **style)
    ax_t.axhline(0.0, color="0.6", lw=0.6)
    ax_t.set_xlabel("speed u (m/s)")
    ax_t.set_ylabel("steering torque / lateral acceleration (N m s$^2$/m)")
    ax_t.set_title("T / a_n (seed 000 Fig. 13)")
    ax_d.set_xlabel("speed u (m/s)")
    ax_d.set_ylabel("steer angle / lateral acceleration (deg s$^2$/m)")
    ax_d.set_title("delta / a_n (seed 000 Fig. 14)")
    ax_t.legend(fontsize=7)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig

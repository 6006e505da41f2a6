"""Figures of Coller (2025), balance of front- and rear-steered bicycles. Figures only read
results."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from singletrack.balance.carriage import CarriagePaths, LogisticSteer
from singletrack.balance.riding import RideResult

__all__ = [
    "authority_figure",
    "paths_figure",
    "ride_figure",
    "steer_input_figure",
    "uprighting_figure",
]


def steer_input_figure(steer: LogisticSteer, t: np.ndarray) -> Any:
    """Coller (2025) Fig 7 / S7 Fig 3A: delta, delta' and delta'' of the logistic input."""
    fig, ax = plt.subplots(figsize=(6.5, 3.6), layout="constrained")
    ax.plot(t, np.degrees(steer(t)), label="delta (deg)")
    ax.plot(t, np.degrees(steer.derivative(t)), "--", label="delta' (deg/s)")
    ax.plot(t, np.degrees(steer.second_derivative(t)) / 10, ":", label="delta'' / 10 (deg/s^2)")
    ax.set_xlabel("t (s)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    ax.set_title(
        f"Logistic steer input, A = {np.degrees(steer.amplitude):.0f} deg, "
        f"k = {steer.rate} 1/s, 10-90 % rise {steer.rise_time:.3f} s", fontsize=10
    )
    return fig


def paths_figure(paths: Sequence[CarriagePaths], arrows: bool = True) -> Any:
    """Coller (2025) Figs 8-10: wheel paths and acceleration vectors (centripetal + swing).

    The panels share their scales (equal aspect, same limits) and one legend below them."""
    fig, axes = plt.subplots(1, len(paths), figsize=(5.4 * len(paths), 4.6), squeeze=False,
                             sharex=True, sharey=True, layout="constrained")  # fmt: skip
    for ax, p in zip(axes[0], paths, strict=True):
        ax.plot(p.u[:, 0], p.u[:, 1], color="C0", label="u (unsteered wheel)")
        ax.plot(p.s[:, 0], p.s[:, 1], color="C1", label="s (steered wheel)")
        ax.plot(p.c[:, 0], p.c[:, 1], "--", color="C2", label="c (below mass centre)")
        if arrows:
            # lateral accelerations (carriage axes) at u, s and c: Figs 9A, 9B, 10B and 10D
            idx = np.linspace(0, len(p.t) - 1, 16).astype(int)
            e2 = np.stack([-np.sin(p.psi), np.cos(p.psi)], -1)[idx]
            scale = 0.4
            for where, accel in ((p.u, p.accel_u), (p.s, p.accel_s), (p.c, p.accel_c)):
                for acc, colour in ((accel["centripetal"], "g"), (accel["swing"], "r")):
                    vec = e2 * np.asarray(acc)[idx, None] * scale
                    ax.quiver(where[idx, 0], where[idx, 1], vec[:, 0], vec[:, 1], color=colour,
                              angles="xy", scale_units="xy", scale=1, width=0.003)  # fmt: skip
        for point, colour in ((p.u, "0.4"), (p.s, "0.4")):
            ax.plot(*point[-1], "s", color=colour, ms=5)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("X (m)")
        kind = "front-steered" if p.steering == "front" else "rear-steered"
        ax.set_title(f"{kind}, v = {p.speed} m/s, beta = {p.beta} m, alpha = {p.alpha} m",
                     fontsize=9)  # fmt: skip
        ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("Y (m), left positive")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=3, fontsize=8)
    return fig


def authority_figure(curves: Sequence[tuple[str, np.ndarray, np.ndarray, str]], title: str) -> Any:
    """Coller (2025) Figs 15/17: b_u against speed; ``curves`` are (label, v, b_u, style). The
    vertical range holds every curve (nothing clipped)."""
    fig, ax = plt.subplots(figsize=(6.5, 4), layout="constrained")
    for label, v, b, style in curves:
        ax.plot(v, b, style, label=label)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("speed v (m/s)")
    ax.set_ylabel("balance authority b_u")
    values = np.concatenate([np.asarray(b, float).ravel() for _, _, b, _ in curves])
    values = values[np.isfinite(values)]
    lo, hi = min(-0.15, float(values.min())), max(0.1, float(values.max()))
    pad = 0.05 * (hi - lo)
    ax.set_ylim(lo - pad, hi + pad)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=10)
    return fig


def uprighting_figure(t: np.ndarray, panels: Sequence[tuple[str, dict[str, np.ndarray]]]) -> Any:
    """Coller (2025) S7 Figs 3B, 4A, 4B: uprighting moment (right side of Eq. 4) against time; the layout
    keeps each panel's labels clear of its neighbours."""
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 3.8), squeeze=False,
                             layout="constrained")  # fmt: skip
    for ax, (title, terms) in zip(axes[0], panels, strict=True):
        for name, values in terms.items():
            ax.plot(t, values, lw=2 if "total" in name else 1.2, label=name)
        ax.axhline(0, color="k", lw=0.6)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("moment (N m)")
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    return fig


def ride_figure(rides: Sequence[tuple[str, RideResult]]) -> Any:
    """Closed-loop rides: lean and steer against time."""
    fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True, layout="constrained")
    for k, (label, r) in enumerate(rides):
        status = "upright" if r.upright else r.reason
        axes[0].plot(r.t, np.degrees(r.lean), color=f"C{k}", label=f"{label}: {status}")
        axes[1].plot(r.t, np.degrees(r.steer), color=f"C{k}")
    axes[0].set_ylabel("lean (deg)")
    axes[1].set_ylabel("steer (deg)")
    axes[1].set_xlabel("t (s)")
    axes[0].set_ylim(-50, 50)
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    return fig

"""Figure of the backward-stability search: the largest real part against backward speed."""

from __future__ import annotations

from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

__all__ = ["backward_figure"]


def backward_figure(speeds: np.ndarray, curves: dict[str, np.ndarray], title: str = "") -> Any:
    """max Re(lambda) (1/s) against travel speed backwards (m/s), one line per design."""
    fig, ax = plt.subplots(figsize=(7, 4))
    for k, (label, y) in enumerate(curves.items()):
        ax.plot(speeds, y, color=f"C{k}", label=label)
    ax.axhline(0, color="k", lw=0.7)
    ax.set_xlabel("speed backwards (m/s)")
    ax.set_ylabel("largest real part of the eigenvalues (1/s)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return fig

"""Report section: design-space sweeps, and whether bicycles near the benchmark can be
self-stable ridden backwards."""

from __future__ import annotations

from typing import Any

import numpy as np

from singletrack.report.document import Figure, Section, Table, Text, figure_svg
from singletrack.report.figures.sweep import backward_figure
from singletrack.sweep.search import backward_stability_search, design_eigenvalues

__all__ = ["FIGURES", "sweep_section"]

_LABELS = {"c": "trail c (m)", "head_angle_deg": "head angle (deg)", "w": "wheelbase w (m)",
           "xB": "xB (m)", "zB": "zB (m, down)", "mB": "mB (kg)", "xH": "xH (m)",
           "zH": "zH (m, down)", "mH": "mH (kg)"}  # fmt: skip


def sweep_section(n: int = 16384) -> Section:
    r = backward_stability_search(n=n)
    items: list[Any] = [Text(
        "<p>A sweep classifies whole families of designs at once: the benchmark model's "
        "characteristic quartic (Meijaard et al. 2007, Eq. 5.3) has coefficients that are "
        "polynomials in the speed, so a Routh-Hurwitz test on designs &times; speeds needs no "
        "eigenvalues, and the weave and capsize speeds are roots of quadratics in v&sup2;. "
        "<code>singletrack sweep SPEC.toml --out RESULT.zarr</code> runs such a sweep "
        "in-process or on a Dask cluster (docs/sweep.md).</p>"
        "<p>Worked example: Coller (2025) cites automated searches for bicycles that are "
        "self-stable when ridden backwards (the benchmark run at negative speed, its front "
        f"wheel trailing). We searched a box around the benchmark bicycle with {r.n_designs} "
        f"Sobol designs ({r.n_feasible} physical) at backward speeds up to "
        f"{r.speed_range_mps[1]:g} m/s.</p>")]  # fmt: skip
    items.append(Table(["quantity", "benchmark", "searched from", "to"],
                       [[_LABELS.get(k, k), _bench_value(k), f"{lo:g}", f"{hi:g}"]
                        for k, (lo, hi) in r.box.items()], "The searched box."))  # fmt: skip
    speeds = -np.linspace(0.05, r.speed_range_mps[1], 200)
    curves = {"benchmark": design_eigenvalues("benchmark", {}, speeds).real[:, 0]}
    if r.found:
        items.append(Text(f"<p>{len(r.stable)} designs are self-stable backwards; the first "
                          "are listed with their speed ranges and margins (the largest "
                          "-max Re(&lambda;) in the range).</p>"))  # fmt: skip
        rows = [[*(f"{d[k]:.4g}" for k in r.box), f"{d['backward_stable_min_speed_mps']:.3f}",
                 f"{d['backward_stable_max_speed_mps']:.3f}", f"{d['margin_per_s']:.3f}"]
                for d in r.stable[:10]]  # fmt: skip
        items.append(Table([*(_LABELS.get(k, k) for k in r.box), "from (m/s)", "to (m/s)",
                            "margin (1/s)"], rows, "Self-stable backwards."))  # fmt: skip
        best = {k: r.stable[0][k] for k in r.box}
        curves["first self-stable design"] = design_eigenvalues("benchmark", best, speeds).real[:, 0]
    else:
        c = r.closest[0]
        edges = ", ".join(_LABELS.get(k, k) for k in c["at_box_edge"])
        items.append(Text(
            f"<p><b>None of the {r.n_designs} sampled designs is self-stable backwards at any "
            "speed up to "
            f"{r.speed_range_mps[1]:g} m/s</b> (the backward ranges come from the exact "
            "boundary speeds, not a speed grid). How close the best comes: minimising "
            "min<sub>v</sub> max Re(&lambda;) over the sample and then locally (shrinking Sobol "
            f"boxes) leaves at best {c['min_max_real_eigenvalue_per_s']:.3f} 1/s at "
            f"{c['at_backward_speed_mps']:.2f} m/s backwards (a disturbance still grows by a factor e in "
            f"{1 / c['min_max_real_eigenvalue_per_s']:.2f} s), against "
            f"{r.benchmark_min_max_real_per_s:.3f} 1/s for the benchmark itself."
            + (f" That design lies on the edge of the box in {edges}: "
               "the search is bounded by the box there, not by a minimum inside it, so designs "
               "further out may come closer (or be stable)." if c["at_box_edge"] else
               " It lies inside the box (a local minimum).")
            + " This is a search, not a proof: no sampled or refined design is self-stable "
            "backwards, but the box is continuous.</p>"))  # fmt: skip
        rows = [[*(f"{d[k]:.4g}" for k in r.box), f"{d['min_max_real_eigenvalue_per_s']:.4f}",
                 f"{d['at_backward_speed_mps']:.2f}"] for d in r.closest]  # fmt: skip
        items.append(Table([*(_LABELS.get(k, k) for k in r.box), "min max Re (1/s)",
                            "at speed (m/s)"], rows,
                           "The least unstable designs backwards (positive: unstable)."))  # fmt: skip
        best = {k: c[k] for k in r.box}
        curves["closest design"] = design_eigenvalues("benchmark", best, speeds).real[:, 0]
    items.append(Figure(figure_svg(backward_figure(-speeds, curves)),
                        "Largest real part of the eigenvalues against the speed backwards; "
                        "below zero would be self-stable.", "sweep-backward",
                        "the backward self-stability question Coller (2025) cites"))  # fmt: skip
    return Section("Design-space sweeps: self-stable backwards?", "sweep", items,
                   "singletrack.sweep")


def backward_fig() -> Figure:
    """The section's figure (it needs the whole search)."""
    return next(i for i in sweep_section().items if isinstance(i, Figure))


#: Figures that ``singletrack report --figure NAME`` regenerates alone.
FIGURES = {"sweep-backward": backward_fig}


def _bench_value(key: str) -> str:
    from singletrack.vehicles import load_vehicle

    b = load_vehicle("benchmark")
    if key == "head_angle_deg":
        return f"{90 - np.degrees(b['lam']):g}"
    return f"{b[key]:g}"

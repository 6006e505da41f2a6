"""The report section of the linear benchmark model."""

from __future__ import annotations

import numpy as np

from singletrack.linear.critical import critical_speeds
from singletrack.linear.eigen import eigen_sweep
from singletrack.linear.published import CRITICAL_SPEEDS
from singletrack.report.document import Figure, Section, Table, Text, figure_svg
from singletrack.report.figures.linear import eigenvalue_figure
from singletrack.vehicles import builtin_vehicles, load_vehicle

__all__ = ["FIGURES", "linear_section"]


def eigenvalues_figure() -> Figure:
    """Eigenvalues of the benchmark against speed (Meijaard et al. 2007, Fig. 3)."""
    bench = load_vehicle("benchmark")
    v = np.linspace(0, 10, 501)
    cs = critical_speeds(bench)
    return Figure(
        figure_svg(eigenvalue_figure(eigen_sweep(bench, v, vectors=False), cs, "Benchmark bicycle")),
        "Eigenvalues of the benchmark bicycle against speed: real parts solid, imaginary parts "
        "dashed; the self-stable range "
        f"{cs.stable_ranges[0][0]:.3f}-{cs.stable_ranges[0][1]:.3f} m/s is shaded.",
        "linear-eigenvalues", "Meijaard et al. (2007) Fig. 3",
    )


def backwards_figure() -> Figure:
    """The benchmark run backwards: the spectrum mirrored."""
    bench = load_vehicle("benchmark")
    vb = np.linspace(-10, 0, 501)
    csb = critical_speeds(bench, (-10.0, 0.0))
    return Figure(
        figure_svg(eigenvalue_figure(eigen_sweep(bench, vb, vectors=False), csb,
                                     "Benchmark bicycle run backwards (rear-steered)")),
        "Running backwards mirrors the spectrum, lambda(-v) = -lambda(v): no speed is "
        "self-stable, the starting point of Coller's (2025) rear-steered bicycle.",
        "linear-eigenvalues-backwards", "the backward run of Coller (2025)",
    )  # fmt: skip


#: Figures that ``singletrack report --figure NAME`` regenerates alone.
FIGURES = {"linear-eigenvalues": eigenvalues_figure, "linear-eigenvalues-backwards": backwards_figure}


def linear_section() -> Section:
    """Critical speeds and eigenvalues of the benchmark (Meijaard et al. 2007; the comparison
    with their Table 2 is in the reproduction section), and the measured bicycles'
    self-stable ranges."""
    bench = load_vehicle("benchmark")
    items: list = [
        Text(
            "<p>The linearised Carvallo-Whipple model of Meijaard, Papadopoulos, Ruina &amp; "
            "Schwab (2007), M q'' + v C1 q' + (g K0 + v&sup2; K2) q = f, q = [lean &phi;, "
            "steer &delta;], benchmark axes (z down). Its matrices (Eq. 5.5-5.6), critical "
            "speeds and eigenvalues (Table 2) are compared entry by entry in "
            '<a href="#reproduction-meijaard2007">the reproduction table</a>: all agree to '
            "round-off.</p>"
        )
    ]
    cs = critical_speeds(bench)
    items.append(
        Table(
            ["critical speed", "singletrack (m/s)", "Meijaard et al. (2007) (m/s)", "difference (m/s)"],
            [
                [label, f"{ours:.6f}", f"{CRITICAL_SPEEDS[key]:.6f}", f"{ours - CRITICAL_SPEEDS[key]:.1e}"]
                for label, key, ours in (
                    ("real-pair bifurcation v_d", "real_pair", cs.real_pair[0]),
                    ("weave v_w", "weave", cs.weave[0]),
                    ("capsize v_c", "capsize", cs.capsize[0]),
                )
            ],
            "Critical speeds of the benchmark bicycle (roots of the characteristic polynomial) "
            "against Meijaard et al. (2007) Table 2",
        )
    )
    items.append(eigenvalues_figure())
    items.append(backwards_figure())
    rows = []
    for name in builtin_vehicles("benchmark"):
        bike = load_vehicle(name)
        c = critical_speeds(bike, (0.0, 20.0))
        ranges = ", ".join(f"{lo:.3f}-{hi:.3f}" for lo, hi in c.stable_ranges) or "none"
        rows.append(
            [
                name,
                f"{bike['w']:.3f}",
                f"{bike['c']:.3f}",
                ", ".join(f"{x:.3f}" for x in c.weave) or "-",
                ", ".join(f"{x:.3f}" for x in c.capsize) or "-",
                ranges,
            ]
        )
    items.append(
        Table(
            [
                "vehicle",
                "w (m)",
                "c (m)",
                "weave speeds",
                "capsize speeds",
                "self-stable range(s) in 0-20 m/s",
            ],
            rows,
            "Weave and capsize speeds and self-stable ranges of the built-in and measured "
            "bicycles (BicycleParameters data)",
        )
    )

    return Section(
        "Linear Carvallo-Whipple model",
        "linear",
        items,
        "Meijaard et al. (2007)",
    )

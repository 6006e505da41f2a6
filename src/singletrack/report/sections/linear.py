"""The report section of the linear benchmark model."""

from __future__ import annotations

import numpy as np

from singletrack.linear.critical import critical_speeds
from singletrack.linear.eigen import eigen_sweep
from singletrack.linear.matrices import benchmark_matrices
from singletrack.linear.published import CRITICAL_SPEEDS, EIGENVALUES, MATRICES, SPEEDS
from singletrack.linear.validation import validation_model
from singletrack.report.document import Figure, Section, Table, Text, figure_svg
from singletrack.report.figures.linear import eigenvalue_figure
from singletrack.vehicles.library import builtin_vehicles, load_vehicle

__all__ = ["linear_section"]

#: Seed 001 S7 Table 1, row "None" (no simplifying assumptions), for rsb1.
S7_TABLE1_NONE = {
    "I_c1": 80.82,
    "mh": 80.95,
    "M_delta": 1.384,
    "K_0": 1.564,
    "C_1": 51.48,
    "K_2": 71.68,
}


def linear_section() -> Section:
    """Benchmark matrices, eigenvalues and critical speeds against Meijaard et al. (2007),
    the measured bicycles' self-stable ranges and the rear-steered bikes."""
    bench = load_vehicle("benchmark")
    mats = benchmark_matrices(bench)
    items: list = [
        Text(
            "<p>The linearised Carvallo-Whipple model of Meijaard, Papadopoulos, Ruina &amp; "
            "Schwab (2007), M q'' + v C1 q' + (g K0 + v&sup2; K2) q = f, q = [lean &phi;, "
            "steer &delta;], benchmark axes (z down). Published values are from that paper "
            "(Eq. 5.5-5.6, Table 2).</p>"
        )
    ]
    rows = []
    for name in ("M", "C1", "K0", "K2"):
        ours = getattr(mats, name)
        pub = MATRICES[name]
        for i in range(2):
            for j in range(2):
                err = abs(ours[i, j] - pub[i, j]) / max(abs(pub[i, j]), 1e-300)
                rows.append(
                    [
                        f"{name}[{i + 1},{j + 1}]",
                        f"{ours[i, j]:.14f}",
                        f"{pub[i, j]:.14f}",
                        f"{err:.1e}" if pub[i, j] else "-",
                    ]
                )
    items.append(
        Table(
            ["entry", "singletrack", "published", "relative difference"], rows, "Benchmark matrices"
        )
    )

    cs = critical_speeds(bench)
    items.append(
        Table(
            ["critical speed", "singletrack (m/s)", "published (m/s)", "difference"],
            [
                [
                    "real-pair bifurcation v_d",
                    f"{cs.real_pair[0]:.14f}",
                    f"{CRITICAL_SPEEDS['real_pair']:.14f}",
                    f"{cs.real_pair[0] - CRITICAL_SPEEDS['real_pair']:.1e}",
                ],
                [
                    "weave v_w",
                    f"{cs.weave[0]:.14f}",
                    f"{CRITICAL_SPEEDS['weave']:.14f}",
                    f"{cs.weave[0] - CRITICAL_SPEEDS['weave']:.1e}",
                ],
                [
                    "capsize v_c",
                    f"{cs.capsize[0]:.14f}",
                    f"{CRITICAL_SPEEDS['capsize']:.14f}",
                    f"{cs.capsize[0] - CRITICAL_SPEEDS['capsize']:.1e}",
                ],
            ],
            "Critical speeds of the benchmark bicycle (roots of the characteristic polynomial)",
        )
    )

    table2 = eigen_sweep(bench, SPEEDS, vectors=False).eigenvalues
    err = np.max(np.abs(table2 - EIGENVALUES), axis=-1)
    items.append(
        Table(
            ["v (m/s)", "weave", "capsize", "caster", "max |difference| to Table 2"],
            [
                [f"{v:g}", f"{e[0]:.10f}", f"{e[2].real:.10f}", f"{e[3].real:.10f}", f"{d:.1e}"]
                for v, e, d in zip(SPEEDS, table2, err, strict=True)
            ],
            "Eigenvalues of the benchmark bicycle against Meijaard et al. (2007) Table 2",
        )
    )

    v = np.linspace(0, 10, 501)
    items.append(
        Figure(
            figure_svg(
                eigenvalue_figure(eigen_sweep(bench, v, vectors=False), cs, "Benchmark bicycle")
            ),
            "Eigenvalues of the benchmark bicycle against speed; the self-stable "
            "range is shaded (compare Meijaard et al. 2007, Fig. 3).",
        )
    )
    vb = np.linspace(-10, 0, 501)
    csb = critical_speeds(bench, (-10.0, 0.0))
    items.append(
        Figure(
            figure_svg(
                eigenvalue_figure(
                    eigen_sweep(bench, vb, vectors=False),
                    csb,
                    "Benchmark bicycle run backwards (rear-steered)",
                )
            ),
            "Running backwards mirrors the spectrum: lambda(-v) = -lambda(v); no "
            "speed is self-stable.",
        )
    )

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
            "Built-in and measured bicycles (BicycleParameters data)",
        )
    )

    rsb = validation_model(load_vehicle("rsb1"), steering="rear")
    ours = rsb.to_dict()
    items.append(
        Table(
            ["coefficient", "singletrack rsb1", "seed 001 S7 Table 1 (None)"],
            [[k, f"{ours[k]:.4g}", f"{S7_TABLE1_NONE[k]:.4g}"] for k in S7_TABLE1_NONE],
            "Validation-model coefficients of rsb1 (S7 Eq. 4). M_delta and K_0 differ because S7 "
            "kept the benchmark's steer-assembly terms while changing the trail; see the "
            "reproduction notes.",
        )
    )
    return Section(
        "Linear Carvallo-Whipple model",
        "linear",
        items,
        "Meijaard et al. (2007); seed 001 (validation model, S7)",
    )

"""The report section of seed 001: balance of front- and rear-steered bicycles."""

from __future__ import annotations

import numpy as np

from singletrack.balance.assumptions import (
    assumption_table,
    table_rows_for_report,
    uprighting_moment,
)
from singletrack.balance.carriage import (
    PAPER_EZRSB,
    PAPER_FRONT,
    PAPER_RSB1,
    LogisticSteer,
    PendulumCarriage,
    carriage_paths,
)
from singletrack.balance.controllability import balance_analysis, balance_authority
from singletrack.balance.quotes import seed001_quotes
from singletrack.balance.riding import lqr_rider, ride
from singletrack.linear.validation import validation_model
from singletrack.report.document import Figure, Section, Table, Text, figure_svg
from singletrack.report.figures.balance import (
    authority_figure,
    paths_figure,
    ride_figure,
    steer_input_figure,
    uprighting_figure,
)
from singletrack.vehicles.library import builtin_vehicles, load_vehicle

__all__ = ["balance_section", "strategy_rides"]


def strategy_rides() -> list[tuple[str, object]]:
    """The three closed-loop demonstrations of seed 001's riding strategies (rate limit 3 rad/s,
    initial lean 3 deg): ride fast on EZRSB at 1.5 m/s; the same strategy on RSB1 at 1.5 m/s
    (below its crossover; designed for 2.6 m/s where b_u = 0.06); ride slowly on RSB1 at 1.1 m/s."""
    out = []
    for label, c, design, speed in (
        ("EZRSB, ride fast, 1.5 m/s", PAPER_EZRSB, 1.5, 1.5),
        ("RSB1, ride-fast law (designed for 2.6 m/s) at 1.5 m/s", PAPER_RSB1, 2.6, 1.5),
        ("RSB1, ride slowly / swing-out, 1.1 m/s", PAPER_RSB1, 1.1, 1.1),
    ):
        K = lqr_rider(c, design, "rear")
        out.append((label, ride(c, speed, K, "rear", design_speed=design)))
    return out


def balance_section() -> Section:
    steer = LogisticSteer()
    t = np.linspace(-1.0, 1.5, 501)
    items: list = [
        Text(
            "<p>Seed 001 (Klein's rear-steered bicycle): pendulum-on-carriage models, steer "
            "kinematics, controllability, crossover speed and balance authority b_u (Eq. 24), "
            "recomputed from the seed's own equations and parameters; then the same analysis on "
            "the full steer-angle-input validation model of any bicycle.</p>"
        )
    ]
    items.append(
        Figure(figure_svg(steer_input_figure(steer, t)), "Seed 001 Fig 7: the steer input.")
    )
    paths = [carriage_paths(1.1, 1.09, 0.665, s, t) for s in ("front", "rear")]
    items.append(
        Figure(
            figure_svg(paths_figure(paths)),
            "Seed 001 Figs 8-10: wheel paths at v = 1.1 m/s, beta = 1.09 m, "
            f"alpha = 0.665 m. Heading change {np.degrees(paths[0].psi[-1]):.2f} deg "
            f"(front) and {np.degrees(paths[1].psi[-1]):.2f} deg (rear); the rear-"
            f"steered wheel first swings {-paths[1].s[:, 1].min():.3f} m to the right.",
        )
    )

    quotes = seed001_quotes()
    items.append(
        Table(
            ["seed 001 says", "printed", "Eq. (23)-(24) give", "follows"],
            [
                [q.text, f"{q.printed:g}", f"{q.computed:.4f}", "yes" if q.follows else "NO"]
                for q in quotes
            ],
            "Crossover speed, balance authority and zero/pole ratio: every quoted "
            "number against the seed's own equations (m 94 kg, h 0.861 m, I_c1 80.8 "
            "kg m^2)",
        )
    )

    v = np.linspace(0, 4, 401)
    v_half = PAPER_RSB1.crossover_speed / 2
    fig15 = [
        ("RSB1 (rear, alpha/beta 0.61)", v, balance_authority(PAPER_RSB1, v, "rear"), "-"),
        ("front-steered (alpha/beta 0.34)", v, balance_authority(PAPER_FRONT, v, "front"), "--"),
    ]
    items.append(
        Figure(
            figure_svg(authority_figure(fig15, "Seed 001 Fig 15: balance authority")),
            f"RSB1 crossover v_cr = {PAPER_RSB1.crossover_speed:.3f} m/s; largest |b_u| "
            f"below it {abs(float(balance_authority(PAPER_RSB1, v_half, 'rear'))):.4f} "
            f"at v_cr/2.",
        )
    )
    ez = balance_authority(PAPER_EZRSB, v, "rear")
    fig17 = [*fig15, ("EZRSB (beta 0.62, alpha/beta 0.2)", v, ez, "-.")]
    items.append(
        Figure(
            figure_svg(authority_figure(fig17, "Seed 001 Fig 17: EZRSB, RSB1, front")),
            f"EZRSB crossover {PAPER_EZRSB.crossover_speed:.3f} m/s.",
        )
    )

    rows = []
    for name, c, steering in (
        ("RSB1", PAPER_RSB1, "rear"),
        ("front-steered", PAPER_FRONT, "front"),
        ("EZRSB", PAPER_EZRSB, "rear"),
    ):
        a = balance_analysis(c, [c.crossover_speed], steering)
        modes = ", ".join(f"{z.real:+.4f}" for z in a.uncontrollable_modes[0]) or "none"
        rows.append(
            [
                name,
                steering,
                f"{c.crossover_speed:.4f}",
                ", ".join(f"{x:.4f}" for x in a.singular_speeds),
                modes,
                "yes" if a.stabilisable[0] else "NO",
            ]
        )
    items.append(
        Table(
            [
                "bike",
                "steering",
                "v = alpha sqrt(mgh/I_c1)",
                "controllability singular at",
                "uncontrollable mode(s) there (PBH)",
                "stabilisable there",
            ],
            rows,
            "Controllability and stabilisability (simplified model, Eqs 21-23)",
        )
    )

    # full validation model on every built-in bicycle
    rows = []
    for name in builtin_vehicles("benchmark"):
        bike = load_vehicle(name)
        for steering in ("front", "rear"):
            a = balance_analysis(validation_model(bike, 0.0, steering), [1.0])
            simple = PendulumCarriage.from_benchmark(bike)
            rows.append(
                [
                    name,
                    steering,
                    ", ".join(f"{x:.3f}" for x in a.crossover_speeds) or "-",
                    f"{simple.crossover_speed:.3f}" if steering == "rear" else "-",
                    f"{float(a.b_u[0]):.4f}",
                    f"{float(a.sensitivity_bound[0]):.3g}",
                ]
            )
    items.append(
        Table(
            [
                "vehicle",
                "steering",
                "full-model crossover (b_u = 0) (m/s)",
                "simplified alpha sqrt(mgh/I)",
                "b_u at 1 m/s",
                "M_s bound at 1 m/s",
            ],
            rows,
            "Balance authority of the full validation model (seed 001 Eq. 2) for every "
            "built-in bicycle, forwards and backwards",
        )
    )

    rsb = load_vehicle("rsb1")
    vs = np.linspace(0.05, 6, 300)
    full = balance_analysis(validation_model(rsb, 0.0, "rear"), vs)
    simple = balance_analysis(PAPER_RSB1, vs, "rear")
    fig = authority_figure(
        [
            ("RSB1 simplified (Eq. 24)", vs, simple.b_u, "-"),
            ("rsb1 full validation model", vs, full.b_u, "--"),
        ],
        "Balance authority: simplified vs full model (rsb1)",
    )
    items.append(
        Figure(
            figure_svg(fig),
            "The full-model balance authority reduces to Eq. (24) "
            "under assumptions A1-A4 (tested).",
        )
    )
    import matplotlib.pyplot as plt

    f2, ax = plt.subplots(figsize=(6.5, 4))
    ax.semilogy(vs, simple.sensitivity_bound, label="RSB1 simplified")
    ax.semilogy(vs, full.sensitivity_bound, "--", label="rsb1 full model")
    ax.set_xlabel("speed v (m/s)")
    ax.set_ylabel("lower bound on M_s = (p+z)/|p-z|")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    items.append(
        Figure(
            figure_svg(f2),
            "Best achievable robustness: no stabilising controller "
            "has a sensitivity peak below (p+z)/|p-z| (RHP zero z, RHP pole p).",
        )
    )

    table = assumption_table(rsb)
    items.append(
        Table(
            ["assumptions", "I_c1", "mh", "M_delta", "K_0", "C_1", "K_2"],
            table_rows_for_report(table),
            "S7 Table 1 for rsb1: ours / printed. Rows A2+A3+A4 and All agree to the "
            "printed digits; see the reproduction notes for the others.",
        )
    )
    full_model = table[0].model
    lumped = table[-1].model
    terms_full = uprighting_moment(
        full_model, 1.1, steer(t), steer.derivative(t), steer.second_derivative(t)
    )
    terms_simple = uprighting_moment(
        lumped, 1.1, steer(t), steer.derivative(t), steer.second_derivative(t)
    )
    fig = uprighting_figure(
        t,
        [
            (
                "S7 Fig 3B: simplified (A1-A4)",
                {k: terms_simple[k] for k in ("centripetal", "swing", "total")},
            ),
            (
                "S7 Fig 4A: full vs simplified",
                {"full total": terms_full["total"], "simplified total": terms_simple["total"]},
            ),
            ("S7 Fig 4B: full model term by term", terms_full),
        ],
    )
    items.append(Figure(figure_svg(fig), "Uprighting moment for the logistic input at 1.1 m/s."))

    rides = strategy_rides()
    items.append(
        Figure(
            figure_svg(ride_figure(rides)),
            "Closed-loop rides of the nonlinear pendulum-carriage (LQR steer-rate "
            "rider, handlebar rate limit 3 rad/s, initial lean 3 deg).",
        )
    )
    return Section("Balance of front- and rear-steered bicycles", "balance", items, "seed 001")

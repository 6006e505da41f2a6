"""The report section of Coller (2025): balance of front- and rear-steered bicycles."""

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
from singletrack.balance.quotes import coller2025_quotes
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
from singletrack.vehicles import builtin_vehicles, load_vehicle

__all__ = ["FIGURES", "balance_section", "strategy_rides"]


def strategy_rides() -> list[tuple[str, object]]:
    """The three closed-loop demonstrations of Coller's (2025) riding strategies (rate limit 3 rad/s,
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


def steer_figure() -> Figure:
    steer = LogisticSteer()
    t = np.linspace(-1.0, 1.5, 501)
    return Figure(figure_svg(steer_input_figure(steer, t)),
                  "The logistic steer input, its rate and acceleration.",
                  "balance-steer-input", "Coller (2025) Fig 7 and S7 Fig 3A")  # fmt: skip


def paths_fig() -> Figure:
    t = np.linspace(-1.0, 1.5, 501)
    paths = [carriage_paths(1.1, 1.09, 0.665, s, t) for s in ("front", "rear")]
    return Figure(
        figure_svg(paths_figure(paths)),
        "Wheel paths of u (unsteered wheel), s (steered wheel) and c (below the mass centre) "
        "for the steer input above at v = 1.1 m/s, beta = 1.09 m, alpha = 0.665 m; arrows: "
        "lateral acceleration, centripetal (green) and swing (red), 0.4 m per m/s^2. Heading "
        f"change {np.degrees(paths[0].psi[-1]):.2f} deg (front-steered) and "
        f"{np.degrees(paths[1].psi[-1]):.2f} deg (rear-steered); the rear-steered wheel first "
        f"swings {-paths[1].s[:, 1].min():.3f} m to the right.",
        "balance-wheel-paths", "Coller (2025) Figs 8-10")


def _fig15_curves() -> list:
    v = np.linspace(0, 4, 401)
    return [
        ("RSB1 (rear-steered, alpha/beta 0.61)", v, balance_authority(PAPER_RSB1, v, "rear"), "-"),
        ("front-steered (alpha/beta 0.34)", v, balance_authority(PAPER_FRONT, v, "front"), "--"),
    ]


def authority_fig() -> Figure:
    v_half = PAPER_RSB1.crossover_speed / 2
    return Figure(
        figure_svg(authority_figure(_fig15_curves(), "Balance authority b_u, Eq. (24)")),
        f"Balance authority against speed. RSB1 crossover v_cr = {PAPER_RSB1.crossover_speed:.3f} "
        f"m/s; largest |b_u| below it "
        f"{abs(float(balance_authority(PAPER_RSB1, v_half, 'rear'))):.4f} at v_cr/2.",
        "balance-authority", "Coller (2025) Fig 15")


def authority_ezrsb_fig() -> Figure:
    v = np.linspace(0, 4, 401)
    curves = [*_fig15_curves(), ("EZRSB (beta 0.62 m, alpha/beta 0.2)", v,
                                 balance_authority(PAPER_EZRSB, v, "rear"), "-.")]  # fmt: skip
    return Figure(
        figure_svg(authority_figure(curves, "Balance authority: EZRSB, RSB1 and front-steered")),
        f"The easy rear-steered bicycle EZRSB: crossover {PAPER_EZRSB.crossover_speed:.3f} m/s.",
        "balance-authority-ezrsb", "Coller (2025) Fig 17")


def _full_and_simple():
    rsb = load_vehicle("rsb1")
    vs = np.linspace(0.05, 6, 300)
    full = balance_analysis(validation_model(rsb, 0.0, "rear"), vs)
    simple = balance_analysis(PAPER_RSB1, vs, "rear")
    return vs, full, simple


def authority_full_fig() -> Figure:
    vs, full, simple = _full_and_simple()
    fig = authority_figure([("RSB1 simplified model (Eq. 24)", vs, simple.b_u, "-"),
                            ("rsb1, full validation model", vs, full.b_u, "--")],
                           "Balance authority: simplified against full model (rsb1)")  # fmt: skip
    crossover = full.crossover_speeds[0] if len(full.crossover_speeds) else float("nan")
    return Figure(figure_svg(fig), "The full-model balance authority reduces to Eq. (24) under "
                  "assumptions A1-A4 (tested); with none of them the crossover of rsb1 moves to "
                  f"{crossover:.3f} m/s.", "balance-authority-full-model", "")  # fmt: skip


def robustness_fig() -> Figure:
    import matplotlib.pyplot as plt

    vs, full, simple = _full_and_simple()
    f2, ax = plt.subplots(figsize=(6.5, 4), layout="constrained")
    ax.semilogy(vs, simple.sensitivity_bound, label="RSB1 simplified model")
    ax.semilogy(vs, full.sensitivity_bound, "--", label="rsb1, full model")
    ax.set_xlabel("speed v (m/s)")
    ax.set_ylabel("lower bound on M_s = (p+z)/|p-z|")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    return Figure(figure_svg(f2), "Best achievable robustness: no stabilising controller has a "
                  "sensitivity peak below (p+z)/|p-z| (right-half-plane zero z and pole p).",
                  "balance-robustness", "")  # fmt: skip


def uprighting_fig() -> Figure:
    steer = LogisticSteer()
    t = np.linspace(-1.0, 1.5, 501)
    table = assumption_table(load_vehicle("rsb1"))
    full_model, lumped = table[0].model, table[-1].model
    args = (1.1, steer(t), steer.derivative(t), steer.second_derivative(t))
    terms_full = uprighting_moment(full_model, *args)
    terms_simple = uprighting_moment(lumped, *args)
    fig = uprighting_figure(t, [
        ("simplified (A1-A4): terms", {k: terms_simple[k] for k in ("centripetal", "swing", "total")}),
        ("full against simplified", {"full total": terms_full["total"],
                                     "simplified total": terms_simple["total"]}),
        ("full model, term by term", terms_full),
    ])  # fmt: skip
    return Figure(figure_svg(fig), "Uprighting moment (right side of Coller (2025) S7 Eq. 4) for the logistic "
                  "input at 1.1 m/s, rsb1: the simplified model's terms, the two totals, and the "
                  "full model term by term.", "balance-uprighting",
                  "Coller (2025) S7 Figs 3B, 4A and 4B")  # fmt: skip


def rides_fig() -> Figure:
    return Figure(figure_svg(ride_figure(strategy_rides())),
                  "Closed-loop rides of the nonlinear pendulum-carriage with the paper's two "
                  "strategies (LQR steer-rate rider, handlebar rate limit 3 rad/s, initial lean "
                  "3 deg).", "balance-rides", "the riding strategies of Coller (2025)")  # fmt: skip


#: Figures that ``singletrack report --figure NAME`` regenerates alone.
FIGURES = {"balance-steer-input": steer_figure, "balance-wheel-paths": paths_fig,
           "balance-authority": authority_fig, "balance-authority-ezrsb": authority_ezrsb_fig,
           "balance-authority-full-model": authority_full_fig, "balance-robustness": robustness_fig,
           "balance-uprighting": uprighting_fig, "balance-rides": rides_fig}  # fmt: skip


def balance_section() -> Section:
    """Coller (2025): the simplified models' figures, the quotes, controllability, the full
    validation model of every built-in bicycle, Coller (2025) S7 Table 1 and the rides."""
    items: list = [
        Text(
            "<p>Coller (2025), Klein's rear-steered bicycle: pendulum-on-carriage models, steer "
            "kinematics, controllability, crossover speed and balance authority b_u (Eq. 24), "
            "recomputed from the paper's own equations and parameters; then the same analysis on "
            "the full steer-angle-input validation model of any bicycle.</p>"
        ),
        steer_figure(),
        paths_fig(),
    ]
    quotes = coller2025_quotes()
    items.append(
        Table(
            ["Coller (2025) says", "printed", "Eq. (23)-(24) give", "follows"],
            [
                [q.text, f"{q.printed:g}", f"{q.computed:.4f}", "yes" if q.follows else "NO"]
                for q in quotes
            ],
            "Crossover speed, balance authority and zero/pole ratio: every quoted "
            "number against the paper's own equations (m 94 kg, h 0.861 m, I_c1 80.8 "
            "kg m^2)",
        )
    )
    items += [authority_fig(), authority_ezrsb_fig()]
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
            "Balance authority of the full validation model (Coller (2025) Eq. 2) for every "
            "built-in bicycle, forwards and backwards",
        )
    )

    items += [authority_full_fig(), robustness_fig()]
    table = assumption_table(load_vehicle("rsb1"))
    items.append(
        Table(
            ["assumptions", "I_c1", "mh", "M_delta", "K_0", "C_1", "K_2"],
            table_rows_for_report(table),
            "Coller (2025) S7 Table 1 for rsb1: ours / printed. Rows A2+A3+A4 and All agree to "
            "the printed digits; the others are explained in the reproduction table.",
        )
    )
    items += [uprighting_fig(), rides_fig()]
    return Section("Balance of front- and rear-steered bicycles", "balance", items, "Coller (2025)")

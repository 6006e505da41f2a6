"""The report section of seed 003: steady-cornering trim maps and the steering-torque
decomposition of a motorcycle (Figs 3, 5-16), with the quoted example and the cross-checks."""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import xarray as xr

from singletrack.report.document import Figure, Section, Table, Text, figure_svg
from singletrack.report.figures.trim import acceleration_index_figure, contour_figure
from singletrack.steady.maps import acceleration_index_curves, trim_map
from singletrack.steady.trim import COMPONENTS, trim
from singletrack.vehicles import load_cornering_vehicle

__all__ = [
    "AI_RADII",
    "MAP_LATERAL",
    "MAP_SPEEDS",
    "QUOTED_EXAMPLE",
    "TOURER",
    "quoted_example_rows",
    "trim_section",
]

TOURER = "sharp-limebeer-tourer"
#: Seed 003's map grid: 5-30 m/s by 1, 0-6 m/s^2 by 0.5 (26 x 13).
MAP_SPEEDS = np.linspace(5.0, 30.0, 26)
MAP_LATERAL = np.linspace(0.0, 6.0, 13)
#: Radii of the acceleration-index curves (Fig 3; the seed's radii are not printed).
AI_RADII = (50.0, 100.0, 200.0)
#: Seed 003 sec. IV: touring motorcycle at 20 m/s and 4 m/s^2 (N m, positive misaligning).
QUOTED_EXAMPLE = {"speed": 20.0, "lateral_acceleration": 4.0,
                  "N": 42.3, "F": -51.8, "sum N + F": -9.5}  # fmt: skip
_FIGURES = (  # (component or None for the torque, seed figure, title)
    (None, 5, "rider steering torque"),
    ("N", 6, "normal load N"),
    ("F", 7, "lateral force F"),
    ("S", 8, "longitudinal force S"),
    ("T_y", 9, "rolling torque T_y"),
    ("T_z", 11, "yaw (twisting) torque T_z"),
    ("T_omega", 12, "gyroscopic T_omega"),
    ("W", 13, "front-assembly weight W"),
    ("C", 14, "front-assembly centrifugal C"),
)


def quoted_example_rows() -> list[list[str]]:
    """Our components at the seed's quoted point, for the tourer's own tyres and the MF-MC sets,
    beside the seed's values (whose vehicle differs)."""
    q = QUOTED_EXAMPLE
    rows = [["seed 003 (its touring bike)", "-", f"{q['N']:+.1f}", f"{q['F']:+.1f}", "-",
             f"{q['sum N + F']:+.1f} (rider +9.5)"] + ["-"] * 6]  # fmt: skip
    for label, tyre in (("tourer, own tyres", None), ("tourer, MF-MC sets", "mf-mc")):
        r = trim(load_cornering_vehicle(TOURER, tyre), q["speed"],
                 lateral_acceleration=q["lateral_acceleration"], reference="mass-centre")  # fmt: skip
        c = {k: float(r.components[k]) for k in COMPONENTS}
        rows.append([label, str(r.status), f"{c['N']:+.1f}", f"{c['F']:+.1f}",
                     f"{c['N'] + c['F']:+.1f}", f"{-float(r.steer_torque):+.1f} "
                     f"(rider {float(r.steer_torque):+.1f})"]
                    + [f"{c[k]:+.2f}" for k in ("S", "T_y", "T_z", "W", "C", "T_omega")])  # fmt: skip
    return rows


def independent_checks(base: xr.Dataset) -> list[list[str]]:
    """Rows (check, trim, independent value, difference) recomputed live for the report; the
    tests in tests/steady/ make each of them an assertion."""
    from singletrack.balance.assumptions import apply_assumptions
    from singletrack.linear import benchmark_matrices
    from singletrack.steady.low_speed import karanam_chatterjee_eq13, linear_zero_speed_torque_radius
    from singletrack.vehicles import CorneringVehicle, load_cornering_vehicle, load_vehicle

    rows = []
    bench = load_vehicle("benchmark")
    m = benchmark_matrices(bench)
    for v in (3.0, 9.0):
        K = m.g * m.K0 + v**2 * m.K2
        ratio = -K[0, 0] / K[0, 1]
        r = trim(load_cornering_vehicle("benchmark"), v, roll=np.radians(-0.1))
        ours = float(-r.steer / r.roll)
        rows.append([f"(a) steer/roll at {v:g} m/s, roll 0.1 deg, vs linear (g K0 + v^2 K2) q = 0",
                     f"{ours:.6f}", f"{ratio:.6f}", f"{abs(ours / ratio - 1):.1e} rel"])  # fmt: skip
    a3 = apply_assumptions(bench, ["A3"])
    tr = float(trim(CorneringVehicle.from_benchmark(a3), 0.05, radius=2000.0).steer_torque) * 2000
    lin = linear_zero_speed_torque_radius(a3)
    rows.append(["(b) T R at 0.05 m/s, R = 2000 m (front mass on the steer axis) vs linear",
                 f"{tr:.4f}", f"{lin:.4f}", f"{abs(tr / lin - 1):.1e} rel"])  # fmt: skip
    rows.append(["(b) Karanam & Chatterjee Eq. (13) as printed / lean sign corrected", "-",
                 f"{karanam_chatterjee_eq13(a3, as_printed=True):+.4f} / "
                 f"{karanam_chatterjee_eq13(a3):+.4f}", "printed lean sign wrong"])  # fmt: skip
    tourer = load_cornering_vehicle(TOURER, "mf-mc")
    left = trim(tourer, 20.0, lateral_acceleration=4.0, longitudinal_acceleration=-3.0)
    right = trim(tourer, 20.0, lateral_acceleration=-4.0, longitudinal_acceleration=-3.0)
    rows.append(["(e) mirror: rider torque, left vs right turn (20 m/s, 4 m/s^2, braking 3)",
                 f"{float(left.steer_torque):+.6f}", f"{-float(right.steer_torque):+.6f}",
                 f"{abs(float(left.steer_torque + right.steer_torque)):.1e} N m"])  # fmt: skip
    ok = base.status == 0
    resid = float(abs(base.steer_torque + base.components.sum("component")).where(ok).max())
    rows.append(["components sum to minus the rider torque (whole map)", "-", "-",
                 f"{resid:.1e} N m max"])  # fmt: skip
    return rows


def _delta(a: xr.Dataset, b: xr.Dataset) -> xr.Dataset:
    """a - b for torque and components, on the points where both converged."""
    ok = (a.status == 0) & (b.status == 0)
    out = a.copy()
    out["steer_torque"] = (a.steer_torque - b.steer_torque).where(ok)
    out["components"] = (a.components - b.components).where(ok)
    out["status"] = xr.where(ok, 0, 1).astype(np.int8)
    return out


def _status_line(ds: xr.Dataset) -> str:
    n = int(ds.status.size)
    bad = int((ds.status != 0).sum())
    return f"{n - bad} of {n} points converged" + ("" if bad == 0 else f" ({bad} flagged)")


def trim_section() -> Section:
    """Maps of the torque and its eight components for the Sharp-Limebeer tourer (own tyres and
    MF-MC), the a_x = +-6 m/s^2 changes, acceleration indices and the quoted example."""
    own = load_cornering_vehicle(TOURER, None)
    mfmc = load_cornering_vehicle(TOURER, "mf-mc")
    t0 = time.perf_counter()
    base = trim_map(own, MAP_SPEEDS, MAP_LATERAL, reference="mass-centre")
    elapsed = time.perf_counter() - t0
    base_mf = trim_map(mfmc, MAP_SPEEDS, MAP_LATERAL, reference="mass-centre")
    items: list[Any] = [
        Text(
            "<p>Seed 003's steady-cornering trim, solved directly from the equilibrium of the "
            "whole vehicle and of the front assembly about the steer axis (no time simulation, "
            "no virtual rider): roll, steer, pitch, sideslip, loads, slips, contact points on "
            "the toroidal tyres and the rider's steering torque, split into the eight "
            "components of the seed's Fig. 4. The vehicle is Sharp &amp; Limebeer's (2001) "
            "touring motorcycle, not the seed's (its data are not published), so the numbers "
            "are comparable in sign and size only. Left turns: a component is positive when it "
            "steers into the turn (misaligning); the rider's torque is minus their sum, "
            "positive inward. V and a_y are of the mass centre. The 26 x 13 map with its "
            f"decomposition took {elapsed:.2f} s here ({_status_line(base)}; MF-MC: "
            f"{_status_line(base_mf)}).</p>"
        ),
        Table(
            ["case", "status", "N", "F", "N + F", "sum (rider)", "S", "T_y", "T_z", "W", "C",
             "T_omega"],
            quoted_example_rows(),
            "Seed 003's quoted example, 20 m/s and 4 m/s^2 (N m, positive misaligning). With "
            "the MF-MC sets every component has the seed's sign; the tourer's own (simplified "
            "Magic Formula) tyres have a pneumatic trail that makes T_z aligning.",
        ),
    ]
    items.append(Table(["check", "trim", "independent", "difference"], independent_checks(base),
                       "Cross-checks of the trim against independent results (issue 5 (a), (b), "
                       "(e)); (c), (d), (f) and the load transfer are tested in tests/steady/ "
                       "and described in docs/trim.md."))  # fmt: skip
    for component, fig, title in _FIGURES:
        var = "steer_torque" if component is None else "components"
        items.append(Figure(
            figure_svg(contour_figure(base, var, component, f"Fig {fig}: {title}", unit="N m")),
            f"Seed 003 Fig {fig}: {title}, {TOURER} with its own tyres.",
        ))  # fmt: skip
    items.append(Figure(
        figure_svg(contour_figure(base, "normal_trail", None, "Fig 10: normal trail",
                                  scale=1000.0, unit="mm")),
        "Seed 003 Fig 10: normal trail (front contact point to the steer axis), own tyres.",
    ))  # fmt: skip
    for component, title in ((None, "rider steering torque"), ("T_z", "yaw torque T_z")):
        var = "steer_torque" if component is None else "components"
        items.append(Figure(
            figure_svg(contour_figure(base_mf, var, component, f"MF-MC tyres: {title}",
                                      unit="N m")),
            f"The same map with the MF-MC sets: the twisting torque T_z (misaligning, up to "
            f"{float(base_mf.components.sel(component='T_z').max()):.0f} N m) outweighs the "
            "rest and the rider pushes outward everywhere.",
        ))  # fmt: skip
    braking = trim_map(own, MAP_SPEEDS, MAP_LATERAL, longitudinal_acceleration=-6.0,
                       reference="mass-centre")  # fmt: skip
    d = _delta(braking, base)
    items.append(Figure(
        figure_svg(contour_figure(d, "steer_torque", None,
                                  "Fig 15: a_x = -6 m/s^2, change of rider torque", unit="N m")),
        "Seed 003 Fig 15: change of the rider's torque when braking at 6 m/s^2 (equal slip "
        f"front and rear) ({_status_line(braking)}).",
    ))  # fmt: skip
    items.append(Figure(
        figure_svg(contour_figure(braking, "components", "S",
                                  "Fig 16: S component at a_x = -6 m/s^2", unit="N m")),
        "Seed 003 Fig 16: the longitudinal-force component S when braking at 6 m/s^2: the "
        "front brake force on the crown's arm, the main misaligning effect of braking.",
    ))  # fmt: skip
    for comp in ("F", "N"):
        items.append(Figure(
            figure_svg(contour_figure(d, "components", comp, f"braking: change of {comp}",
                                      unit="N m")),
            f"Change of component {comp} when braking at 6 m/s^2 (no seed figure): F and N "
            "both grow with the load and lateral-force transfer to the front and nearly cancel.",
        ))  # fmt: skip
    accelerating = trim_map(own, MAP_SPEEDS, MAP_LATERAL, longitudinal_acceleration=6.0,
                            reference="mass-centre")  # fmt: skip
    items.append(Figure(
        figure_svg(contour_figure(_delta(accelerating, base), "steer_torque", None,
                                  "a_x = +6 m/s^2: change of rider torque", unit="N m")),
        "Change of the rider's torque when accelerating at 6 m/s^2 on the rear wheel (the seed "
        "has no figure and says the map changes little; for this vehicle and its tyres the "
        f"unloading of the front changes F and N by +-20 N m and the net by several N m; "
        f"{_status_line(accelerating)}).",
    ))  # fmt: skip
    for name in (TOURER, "bikesim-big-sports", "bikesim-touring", "bikesim-cruiser"):
        ai = acceleration_index_curves(load_cornering_vehicle(name, "mf-mc"), AI_RADII, MAP_SPEEDS,
                                       reference="mass-centre")  # fmt: skip
        items.append(Figure(
            figure_svg(acceleration_index_figure(ai, f"Fig 3: acceleration index, {name}")),
            f"Seed 003 Fig 3: T / a_y against speed on R = {', '.join(f'{r:g}' for r in AI_RADII)}"
            f" m, {name} with the MF-MC sets ({_status_line(ai)}; the flagged points need more "
            "grip than the tyres have).",
        ))  # fmt: skip
    return Section("Steady cornering trim and steering-torque decomposition (seed 003)",
                   "trim-seed003", items, "singletrack.steady.trim")  # fmt: skip

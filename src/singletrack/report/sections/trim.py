"""The report sections of Cossalter et al. (2010): steady-cornering trim maps and the
steering-torque decomposition of a motorcycle (Figs 3, 5-16), with the quoted example and the
cross-checks; braking, accelerating and the acceleration index in a second section."""

from __future__ import annotations

import functools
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
    "FIGURES",
    "MAP_LATERAL",
    "MAP_SPEEDS",
    "QUOTED_EXAMPLE",
    "TOURER",
    "longitudinal_section",
    "quoted_example_rows",
    "trim_section",
]

TOURER = "sharp-limebeer-tourer"
#: The map grid of Cossalter et al. (2010): 5-30 m/s by 1, 0-6 m/s^2 by 0.5 (26 x 13).
MAP_SPEEDS = np.linspace(5.0, 30.0, 26)
MAP_LATERAL = np.linspace(0.0, 6.0, 13)
#: Radii of the acceleration-index curves (Fig 3; the paper's radii are not printed).
AI_RADII = (50.0, 100.0, 200.0)
#: Cossalter et al. (2010) sec. IV: touring motorcycle at 20 m/s and 4 m/s^2 (N m, positive misaligning).
QUOTED_EXAMPLE = {"speed": 20.0, "lateral_acceleration": 4.0,
                  "N": 42.3, "F": -51.8, "sum N + F": -9.5}  # fmt: skip
_FIGURES = (  # (component or None for the torque, paper figure, title)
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
    """Our components at the paper's quoted point, for the tourer's own tyres and the MF-MC sets,
    beside the paper's values (whose vehicle differs)."""
    q = QUOTED_EXAMPLE
    rows = [["Cossalter et al. (2010), their touring motorcycle", "-", f"{q['N']:+.1f}", f"{q['F']:+.1f}", "-",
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
    test suite makes each of them an assertion."""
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


@functools.cache
def _map(tyre: str | None, longitudinal_acceleration: float = 0.0) -> tuple[xr.Dataset, float]:
    """The 26 x 13 map of the tourer (computed once per process) and its solve time (s)."""
    t0 = time.perf_counter()
    ds = trim_map(load_cornering_vehicle(TOURER, tyre), MAP_SPEEDS, MAP_LATERAL,
                  longitudinal_acceleration=longitudinal_acceleration, reference="mass-centre")  # fmt: skip
    return ds, time.perf_counter() - t0


def _component_fig(component: str | None, fig: int, title: str) -> Figure:
    base, _ = _map(None)
    var = "steer_torque" if component is None else "components"
    return Figure(
        figure_svg(contour_figure(base, var, component, f"{title}", unit="N m")),
        f"{title[0].upper()}{title[1:]} over speed and lateral acceleration, {TOURER} with its "
        "own tyres (positive misaligning for a component, inward for the rider's torque).",
        f"trim-{component or 'steer-torque'}", f"Cossalter et al. (2010) Fig {fig}")


def _normal_trail_fig() -> Figure:
    base, _ = _map(None)
    return Figure(
        figure_svg(contour_figure(base, "normal_trail", None, "normal trail", scale=1000.0,
                                  unit="mm")),
        "Normal trail (front contact point to the steer axis), own tyres.",
        "trim-normal-trail", "Cossalter et al. (2010) Fig 10")  # fmt: skip


def _mfmc_fig(component: str | None, title: str) -> Figure:
    base_mf, _ = _map("mf-mc")
    var = "steer_torque" if component is None else "components"
    peak = float(base_mf.components.sel(component="T_z").max())
    return Figure(
        figure_svg(contour_figure(base_mf, var, component, f"MF-MC tyres: {title}", unit="N m")),
        f"The same map with the MF-MC sets: the twisting torque T_z (misaligning, up to "
        f"{peak:.0f} N m) outweighs the rest and the rider pushes outward everywhere.",
        f"trim-mfmc-{component or 'steer-torque'}", "")


def _braking_fig(variable: str, component: str | None) -> Figure:
    base, _ = _map(None)
    braking, _ = _map(None, -6.0)
    d = _delta(braking, base)
    if variable == "change" and component is None:
        return Figure(
            figure_svg(contour_figure(d, "steer_torque", None,
                                      "a_x = -6 m/s^2: change of rider torque", unit="N m")),
            "Change of the rider's torque when braking at 6 m/s^2 (equal slip front and rear) "
            f"({_status_line(braking)}).", "trim-braking-steer-torque",
            "Cossalter et al. (2010) Fig 15")  # fmt: skip
    if variable == "value":
        return Figure(
            figure_svg(contour_figure(braking, "components", component,
                                      f"{component} component at a_x = -6 m/s^2", unit="N m")),
            "The longitudinal-force component S when braking at 6 m/s^2: the front brake force "
            "on the crown's arm, the main misaligning effect of braking.", "trim-braking-S",
            "Cossalter et al. (2010) Fig 16")  # fmt: skip
    return Figure(
        figure_svg(contour_figure(d, "components", component, f"braking: change of {component}",
                                  unit="N m")),
        f"Change of component {component} when braking at 6 m/s^2: F and N both grow with the "
        "load and lateral-force transfer to the front and nearly cancel.",
        f"trim-braking-change-{component}", "")  # fmt: skip


def _accelerating_fig() -> Figure:
    base, _ = _map(None)
    accelerating, _ = _map(None, 6.0)
    return Figure(
        figure_svg(contour_figure(_delta(accelerating, base), "steer_torque", None,
                                  "a_x = +6 m/s^2: change of rider torque", unit="N m")),
        "Change of the rider's torque when accelerating at 6 m/s^2 on the rear wheel (the paper "
        "has no figure and says the map changes little; for this vehicle and its tyres the "
        "unloading of the front changes F and N by +-20 N m and the net by several N m; "
        f"{_status_line(accelerating)}).", "trim-accelerating-steer-torque", "")  # fmt: skip


AI_VEHICLES = (TOURER, "bikesim-big-sports", "bikesim-touring", "bikesim-cruiser")


def _acceleration_index_fig(name: str) -> Figure:
    ai = acceleration_index_curves(load_cornering_vehicle(name, "mf-mc"), AI_RADII, MAP_SPEEDS,
                                   reference="mass-centre")  # fmt: skip
    return Figure(
        figure_svg(acceleration_index_figure(ai, f"Acceleration index, {name}")),
        f"T / a_y against speed on R = {', '.join(f'{r:g}' for r in AI_RADII)} m, {name} with "
        f"the MF-MC sets ({_status_line(ai)}; the flagged points need more grip than the tyres "
        "have).", f"trim-acceleration-index-{name}", "Cossalter et al. (2010) Fig 3")


#: Figures that ``singletrack report --figure NAME`` regenerates alone.
FIGURES: dict[str, Any] = {}
for _component, _fig, _title in _FIGURES:
    FIGURES[f"trim-{_component or 'steer-torque'}"] = functools.partial(_component_fig, _component,
                                                                        _fig, _title)
FIGURES["trim-normal-trail"] = _normal_trail_fig
for _component, _title in ((None, "rider steering torque"), ("T_z", "yaw torque T_z")):
    FIGURES[f"trim-mfmc-{_component or 'steer-torque'}"] = functools.partial(_mfmc_fig, _component,
                                                                             _title)
FIGURES["trim-braking-steer-torque"] = functools.partial(_braking_fig, "change", None)
FIGURES["trim-braking-S"] = functools.partial(_braking_fig, "value", "S")
for _component in ("F", "N"):
    FIGURES[f"trim-braking-change-{_component}"] = functools.partial(_braking_fig, "change",
                                                                     _component)
FIGURES["trim-accelerating-steer-torque"] = _accelerating_fig
for _name in AI_VEHICLES:
    FIGURES[f"trim-acceleration-index-{_name}"] = functools.partial(_acceleration_index_fig, _name)


def trim_section() -> Section:
    """Maps of the torque and its eight components for the Sharp-Limebeer tourer (own tyres and
    MF-MC), the quoted example and the cross-checks."""
    base, elapsed = _map(None)
    base_mf, _ = _map("mf-mc")
    items: list[Any] = [
        Text(
            "<p>The steady-cornering trim of Cossalter, Lot, Massaro &amp; Peretto (2010), "
            "solved directly from the equilibrium of the whole vehicle and of the front assembly "
            "about the steer axis (no time simulation, no virtual rider): roll, steer, pitch, "
            "sideslip, loads, slips, contact points on the toroidal tyres and the rider's "
            "steering torque, split into the eight components of the paper's Fig. 4. The "
            "vehicle is Sharp &amp; Limebeer's (2001) touring motorcycle, not the paper's (its "
            "data are not published), so the numbers are comparable in sign and size only. Left "
            "turns: a component is positive when it steers into the turn (misaligning); the "
            "rider's torque is minus their sum, positive inward. V and a_y are of the mass "
            f"centre. The 26 x 13 map with its decomposition took {elapsed:.2f} s here "
            f"({_status_line(base)}; MF-MC: {_status_line(base_mf)}).</p>"
        ),
        Table(
            ["case", "status", "N", "F", "N + F", "sum (rider)", "S", "T_y", "T_z", "W", "C",
             "T_omega"],
            quoted_example_rows(),
            "The quoted example of Cossalter et al. (2010), 20 m/s and 4 m/s^2 (N m, positive "
            "misaligning). With the MF-MC sets every component has the paper's sign; the "
            "tourer's own (simplified Magic Formula) tyres have a pneumatic trail that makes "
            "T_z aligning.",
        ),
        Table(["check", "trim", "independent", "difference"], independent_checks(base),
              "Cross-checks of the trim against independent results: (a) the linear benchmark's "
              "steady relation, (b) its zero-speed limit and Karanam & Chatterjee's (2011) "
              "Eq. (13), (e) mirror symmetry; the other checks (aerodynamics, braking "
              "continuity, load transfer) are in the test suite and the trim tutorial."),
    ]  # fmt: skip
    for component, _, _ in _FIGURES:
        items.append(FIGURES[f"trim-{component or 'steer-torque'}"]())
    items.append(FIGURES["trim-normal-trail"]())
    items += [FIGURES["trim-mfmc-steer-torque"](), FIGURES["trim-mfmc-T_z"]()]
    return Section("Steady cornering trim and steering-torque decomposition",
                   "trim-cossalter2010", items,
                   "Cossalter et al. (2010); singletrack.steady.trim")  # fmt: skip


def longitudinal_section() -> Section:
    """Braking and accelerating maps and the acceleration index of four motorcycles."""
    items: list[Any] = [Text(
        "<p>The same trim with a longitudinal acceleration: braking at 6 m/s^2 with equal slip "
        "front and rear, as Cossalter et al. (2010) do, and accelerating at 6 m/s^2 on the rear "
        "wheel; then the acceleration index T / a_y of four motorcycles on three radii.</p>")]
    for name in ("trim-braking-steer-torque", "trim-braking-S", "trim-braking-change-F",
                 "trim-braking-change-N", "trim-accelerating-steer-torque"):
        items.append(FIGURES[name]())
    for name in AI_VEHICLES:
        items.append(FIGURES[f"trim-acceleration-index-{name}"]())
    return Section("Cornering trim: braking, accelerating and the acceleration index",
                   "trim-longitudinal", items,
                   "Cossalter et al. (2010); singletrack.steady.maps")  # fmt: skip

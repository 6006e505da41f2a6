"""The report section of Karanam & Chatterjee (2011): master steering curves and the constant
f1(0)."""

from __future__ import annotations

import functools
from typing import Any

import numpy as np

from singletrack.report.document import Figure, Section, Table, Text, figure_svg
from singletrack.report.figures.master import master_figure
from singletrack.steady.low_speed import (
    generalised_low_speed_torque_radius,
    karanam_chatterjee_eq13,
    linear_zero_speed_torque_radius,
)
from singletrack.steady.master import f1_zero, master_curves
from singletrack.vehicles import load_cornering_vehicle

__all__ = ["F1_VEHICLES", "FIGURES", "f1_rows", "master_section"]

#: (name, tyre) whose f1(0) the report tabulates (the analogue of Karanam & Chatterjee's Table 3).
F1_VEHICLES = (("benchmark", None), ("rsb1", None), ("sharp-limebeer-tourer", "mf-mc"),
               ("bikesim-big-sports", "mf-mc"), ("bikesim-touring", "mf-mc"),
               ("bikesim-cruiser", "mf-mc"))  # fmt: skip
RADII = (30.0, 40.0, 50.0, 75.0, 100.0)
LATERAL = np.linspace(0.5, 8.0, 16)


def f1_rows() -> list[list[str]]:
    """f1(0) from the trim (the vehicle's tyres; and no-slip knife edges), the linear zero-speed
    relation (knife edges, no-slip: it must equal the second) and Eq. 13 printed, sign-corrected
    and generalised (front mass on the steer axis assumed, no tyre moments)."""
    rows = []
    for name, tyre in F1_VEHICLES:
        v = load_cornering_vehicle(name, tyre)
        knife = load_cornering_vehicle(name, "no-slip").replace(front_crown_radius=0.0,
                                                         rear_crown_radius=0.0)  # fmt: skip
        bike = v.rigid_bicycle()
        rf, rr = v.front_crown_radius, v.rear_crown_radius
        rows.append([name + (f" ({tyre})" if tyre else ""), f"{f1_zero(v):.4f}",
                     f"{f1_zero(knife):.4f}", f"{linear_zero_speed_torque_radius(bike):.4f}",
                     f"{karanam_chatterjee_eq13(bike, rf, rr, as_printed=True):.4f}",
                     f"{karanam_chatterjee_eq13(bike, rf, rr):.4f}",
                     f"{generalised_low_speed_torque_radius(bike, rf, rr):.4f}"])  # fmt: skip
    return rows


def master_fig(name: str, tyre: str | None) -> Figure:
    v = load_cornering_vehicle(name, tyre)
    lateral = LATERAL if tyre else np.linspace(0.25, 4.0, 16)
    ds = master_curves(v, RADII, lateral, reference="mass-centre")
    worst_t = float(np.nanmax(ds.torque_shifted_spread / ds.torque_spread))
    worst_d = float(np.nanmax(ds.steer_shifted_spread / ds.steer_spread))
    label = name + (f" ({tyre} tyres)" if tyre else "")
    return Figure(
        figure_svg(master_figure(ds, f"{label}: f1(0) = {ds.attrs['f1_zero']:.4g} N m^2")),
        f"Master curves for {label}: left, against speed on R = "
        f"{', '.join(f'{r:g}' for r in RADII)} m; centre, against V^2/R; right, shifted. The "
        f"shift leaves at most {100 * worst_t:.1f} % of the torque spread over the radii and "
        f"{100 * worst_d:.1f} % of the steer spread.",
        f"master-{name}", "Karanam & Chatterjee (2011) Figs 7-8")


MASTER_VEHICLES = (("sharp-limebeer-tourer", "mf-mc"), ("benchmark", None))
#: Figures that ``singletrack report --figure NAME`` regenerates alone.
FIGURES = {f"master-{name}": functools.partial(master_fig, name, tyre)
           for name, tyre in MASTER_VEHICLES}  # fmt: skip


def master_section() -> Section:
    items: list[Any] = [Text(
        "<p>Karanam &amp; Chatterjee (2011): on large radii the steering torque is "
        "T &asymp; f0(V&sup2;/R) + f1(0)/R and the steer angle &delta; &asymp; G4(V&sup2;/R) + "
        "P cos(atan(V&sup2;/gR))/(R cos &psi;), so shifting the curves of several radii collapses "
        "them onto one each. f1(0) is the low-speed limit of T R, taken from the full trim; for "
        "a vehicle with its front mass on the steer axis it equals Eq. 13 with the sign of its "
        "lean term corrected (reproduction notes, Karanam &amp; Chatterjee 2011). Left turns, "
        "ISO signs: a negative torque is a push outward.</p>")]  # fmt: skip
    items.append(Table(
        ["vehicle", "f1(0) trim", "trim, no-slip knife edges", "linear zero-speed",
         "Eq. 13 as printed", "Eq. 13 lean sign corrected", "generalised (crowns)"], f1_rows(),
        "f1(0) in N m^2 (the analogue of Karanam & Chatterjee's Table 3 for our vehicles; the "
        "rider's upper body merged into the rear frame for the closed forms). The trim with "
        "no-slip knife edges equals the linear zero-speed relation (an independent check); the "
        "vehicle's own tyres add their crown migration and, for motorcycles, the tyres' camber "
        "twisting torque (several tens of N m^2), which no closed form has. Eq. 13 and its "
        "generalisation also assume the front assembly's mass on the steer axis.",
    ))  # fmt: skip
    for name, _ in MASTER_VEHICLES:
        items.append(FIGURES[f"master-{name}"]())
    return Section("Master steering curves", "master-karanam2011", items,
                   "Karanam & Chatterjee (2011); singletrack.steady.master")  # fmt: skip

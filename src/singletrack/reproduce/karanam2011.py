"""Karanam & Chatterjee (2011): f1(0), the low-speed limit of T R (Eq. 13 and Table 3), and
the collapse of the steering-torque and steer-angle curves of several radii onto master curves
(Figs 7-8), from the full trim (:mod:`singletrack.steady.master`).
"""

from __future__ import annotations

import numpy as np

from singletrack.reproduce.entry import ReproductionEntry

__all__ = ["COLLAPSE_LATERAL", "COLLAPSE_RADII", "TABLE3_F1", "entries"]

PAPER = "karanam2011"
#: Table 3: f1(0) (N m^2) for the nine cases of Table 2 (the paper's motorcycle, not published).
TABLE3_F1 = {1: -35.7776, 2: -35.7776, 3: -35.7776, 4: -35.7776, 5: -35.7776, 6: -37.7837,
             7: -62.2508, 8: -82.1309, 9: -36.480}  # fmt: skip
COLLAPSE_VEHICLE = ("sharp-limebeer-tourer", "mf-mc")
COLLAPSE_RADII = (30.0, 40.0, 50.0, 75.0, 100.0)
COLLAPSE_LATERAL = np.linspace(0.5, 8.0, 16)
#: The largest share of the spread over radii that may remain after the shift for the curves
#: to count as one ("approximate coalescence", Figs 7-8).
COLLAPSE_BOUND_PERCENT = 20.0


def eq13_entry() -> ReproductionEntry:
    """Eq. (13) as printed against the trim, for the benchmark with its front mass on the
    steer axis (the assumption Eq. 13 makes)."""
    from singletrack.balance.assumptions import apply_assumptions
    from singletrack.steady.low_speed import karanam_chatterjee_eq13
    from singletrack.steady.master import f1_zero
    from singletrack.vehicles import CorneringVehicle, load_vehicle

    a3 = apply_assumptions(load_vehicle("benchmark"), ["A3"])
    printed = karanam_chatterjee_eq13(a3, as_printed=True)
    corrected = karanam_chatterjee_eq13(a3)
    ours = f1_zero(CorneringVehicle.from_benchmark(a3))
    return ReproductionEntry(
        PAPER, "f1(0) = T R by Eq. (13) as printed, benchmark bicycle with its front mass on the "
        "steer axis (rider's torque)", "Eq. (13)", printed, ours, "N m^2",
        tolerance=1e-3 * abs(printed),
        note=f"The lean term of Eq. (8) has the wrong sign (the frame leans out of the turn); "
             f"with it reversed Eq. (13) gives {corrected:.3f} N m^2, the trim's value.",
        anchor="karanam2011-eq13")  # fmt: skip


def table3_entries() -> list[ReproductionEntry]:
    """Table 3's values: the paper's motorcycle (its reference [22]) is not published."""
    return [ReproductionEntry(
        PAPER, f"f1(0), Case {case} of Table 2", "Table 3", value, None, "N m^2",
        note="Not computed: the paper's motorcycle and its nine variants are not published.",
        anchor="karanam2011-table3") for case, value in TABLE3_F1.items()]  # fmt: skip


def collapse_entries() -> list[ReproductionEntry]:
    """What remains of the spread over radii after the shift, torque and steer."""
    from singletrack.steady.master import master_curves
    from singletrack.vehicles import load_cornering_vehicle

    name, tyre = COLLAPSE_VEHICLE
    ds = master_curves(load_cornering_vehicle(name, tyre), COLLAPSE_RADII, COLLAPSE_LATERAL,
                       reference="mass-centre")  # fmt: skip
    out = []
    radii = ", ".join(f"{r:g}" for r in COLLAPSE_RADII)
    for what, label, fig in (("torque", "steering torque less f1(0)/R", "Fig. 7"),
                             ("steer", "steer angle less its kinematic part", "Fig. 8 (Eq. 18)")):
        left = float(np.nanmax(ds[f"{what}_shifted_spread"] / ds[f"{what}_spread"]))
        out.append(ReproductionEntry(
            PAPER, f"largest share of the spread over R = {radii} m left after the shift, "
            f"{label}, {name} ({tyre}), V^2/R = 0.5-8 m/s^2", fig,
            "the curves coalesce into one", 100 * left, "%", comparison="at most",
            bound=COLLAPSE_BOUND_PERCENT,
            note=f"The paper's motorcycle is not published; the claim is checked on {name}. "
                 f"'Coalescence' read as at most {COLLAPSE_BOUND_PERCENT:g} % of the spread "
                 "left; what remains grows with slip.", anchor="karanam2011-collapse"))  # fmt: skip
    return out


def entries() -> list[ReproductionEntry]:
    """Eq. (13), Table 3 and the master-curve collapse."""
    return [eq13_entry(), *table3_entries(), *collapse_entries()]

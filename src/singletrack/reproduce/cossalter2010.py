"""Cossalter, Lot, Massaro & Peretto (2010): the quoted example of the steering-torque
decomposition (20 m/s, 4 m/s^2), from the full trim (:func:`singletrack.steady.trim.trim`).

The paper's touring motorcycle and tyres are not published; Sharp & Limebeer's (2001) tourer
with the MF-MC tyre sets stands in, so the numbers are comparable in sign and size only.
"""

from __future__ import annotations

from singletrack.reproduce.entry import ReproductionEntry
from singletrack.steady.trim import trim
from singletrack.vehicles import load_cornering_vehicle

__all__ = ["QUOTED_EXAMPLE", "TOURER", "entries", "quoted_example"]

PAPER = "cossalter2010"
TOURER = "sharp-limebeer-tourer"
#: Section IV: the touring motorcycle at 20 m/s and 4 m/s^2 (N m; components positive
#: misaligning, the rider's torque positive inward).
QUOTED_EXAMPLE = {"speed_mps": 20.0, "lateral_acceleration_mps2": 4.0, "N": 42.3, "F": -51.8,
                  "N + F": -9.5, "rider": 9.5}  # fmt: skip
_NOTE = ("The paper's touring motorcycle is not published; Sharp & Limebeer's (2001) tourer with "
         "MF-MC tyres stands in, so sign and size are compared, not the value.")  # fmt: skip


def quoted_example(tyre: str | None = "mf-mc") -> dict[str, float]:
    """Our N, F, N + F and the rider's torque (N m) at the quoted operating point (left turn,
    ISO signs: a component is positive when misaligning; the rider's torque is minus the sum of
    all eight components)."""
    q = QUOTED_EXAMPLE
    r = trim(load_cornering_vehicle(TOURER, tyre), q["speed_mps"],
             lateral_acceleration=q["lateral_acceleration_mps2"], reference="mass-centre")  # fmt: skip
    n, f = float(r.components["N"]), float(r.components["F"])
    return {"N": n, "F": f, "N + F": n + f, "rider": float(r.steer_torque),
            "T_z": float(r.components["T_z"]), "status": str(r.status)}  # fmt: skip


def entries() -> list[ReproductionEntry]:
    """N, F, their sum and the rider's torque at 20 m/s, 4 m/s^2."""
    ours = quoted_example("mf-mc")
    labels = {"N": "normal-load component N", "F": "lateral-force component F",
              "N + F": "N + F", "rider": "rider's steering torque"}  # fmt: skip
    out = []
    for key, label in labels.items():
        note = _NOTE
        if key == "rider":
            note += (f" Ours has the other sign: the MF-MC tyres' twisting torque T_z "
                     f"({ours['T_z']:+.1f} N m, misaligning) outweighs N + F.")
        out.append(ReproductionEntry(
            PAPER, f"{label}, touring motorcycle, 20 m/s, 4 m/s^2", "Section IV (Figs 6-7)",
            QUOTED_EXAMPLE[key], ours[key], "N m", tolerance=0.05, note=note,
            anchor="cossalter2010-vehicle"))  # fmt: skip
    return out

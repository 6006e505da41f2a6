"""Coller (2025): every number the paper quotes about crossover speed, balance authority and
zero/pole ratios (:func:`singletrack.balance.quotes.coller2025_quotes`), the crossover speeds of
the built-in ``rsb1`` and ``ezrsb`` vehicles, and the coefficients of its Coller (2025) S7 appendix's Table 1
(:func:`singletrack.balance.assumptions.assumption_table`).
"""

from __future__ import annotations

from singletrack.balance.assumptions import assumption_table
from singletrack.balance.carriage import PendulumCarriage
from singletrack.balance.quotes import coller2025_quotes
from singletrack.reproduce.entry import ReproductionEntry
from singletrack.vehicles import load_vehicle

__all__ = ["entries"]

PAPER = "coller2025"

#: Where each quote is printed (matched on the start of its text).
_QUOTE_LOCATIONS = (
    ("RSB1 crossover speed", "Strategy 1: Ride Fast (Eq. 23)"),
    ("EZRSB crossover speed", "Strategy 1: Ride Fast (Eq. 23)"),
    ("EZRSB crossover 'about 80", "Strategy 1: Ride Fast"),
    ("RSB1 largest", "Strategy 2: Ride Slowly"),
    ("... occurring at half", "Strategy 2: Ride Slowly"),
    ("EZRSB b_u at 1.1", "Strategy 1: Ride Fast (S4 Video)"),
    ("EZRSB: 1.1 m/s", "Strategy 1: Ride Fast (S4 Video)"),
    ("EZRSB at 2.1 m/s: z/p", "Strategy 1: Ride Fast (S3 Video)"),
    ("EZRSB at 2.1 m/s: b_u", "Strategy 1: Ride Fast (S3 Video)"),
    ("RSB1 speed for b_u", "Strategy 1: Ride Fast"),
    ("RSB1 speed for z/p", "Strategy 1: Ride Fast"),
    ("RSB1 at 1.6", "Results (S6 Video)"),
    ("RSB1 at 0.7", "Results (S6 Video)"),
)
#: Why a quote does not follow from the paper's own Eq. (23)-(24) (reproduction notes).
_QUOTE_NOTES = (
    ("EZRSB: 1.1 m/s", "1.1 / 0.4: the paper divided by its rounded crossover speed (0.389 m/s)."),
    ("EZRSB at 2.1 m/s: z/p", "2.1 / 0.4: the same rounding of the crossover speed."),
    ("EZRSB at 2.1 m/s: b_u", "Eq. (24) gives 0.295 at 2.1 m/s; 0.41 would need 2.44 m/s, which "
     "rounding does not explain."),
    ("RSB1 speed for z/p", "z/p = v/(alpha p) is exact; 5.8 m/s needs the rounded 2.1 m/s "
     "crossover speed."),
    ("RSB1 at 0.7 m/s: |b_u|", "Eq. (24) gives 0.045 at 0.7 m/s; 0.04 holds at 1.6 m/s, perhaps "
     "carried over."),
)
#: Coller (2025) S7 Table 1 entries that do not follow from the rsb1 parameter set, and why.
_TABLE1_NOTES = {
    ("None", "M_delta"): ("table", "Coller (2025) S7 kept the benchmark's steer-assembly terms "
                                      "(m_A u_A, I_Alx) "
                          "while changing the trail; rsb1's own rigid front assembly gives 1.586."),
    ("None", "K_0"): ("table", "The same: with rsb1's own m_A u_A the coefficient is 1.930."),
    ("A4", "M_delta"): ("a4", "Table 1's A4 row keeps the benchmark's steer-assembly terms; with "
                        "the lumped pendulum as the text defines A4 it equals the A3 & A4 row."),
    ("A4", "K_0"): ("a4", "As for M_delta: under A4 as defined the front assembly is massless."),
    ("A4", "C_1"): ("a4", "Table 1 prints the unlumped C_1; after lumping I_Txz is the point "
                    "mass's m x_T z_T and C_1 = 49.52."),
    ("A3+A4", "C_1"): ("a4", "Table 1 prints the unlumped C_1; after lumping C_1 = 49.52."),
}
_UNITS = {"I_c1": "kg m^2", "mh": "kg m", "M_delta": "kg m^2", "K_0": "kg m", "C_1": "kg m",
          "K_2": "kg"}  # fmt: skip
_ROW_NAMES = {"None": "no assumptions", "A4": "A4 only", "A3+A4": "A3 & A4",
              "A2+A3+A4": "A2, A3 & A4", "All": "all (A1-A4)"}  # fmt: skip


def _half_unit(printed: float) -> float:
    """Half a unit in the last printed digit of ``printed`` (as Table 1 prints it)."""
    text = repr(float(printed))
    if float(printed) == 0.0:
        return 1e-12
    decimals = len(text.split(".")[1]) if "." in text and not text.endswith(".0") else 0
    return 0.5 * 10.0**-decimals


def _lookup(pairs: tuple[tuple[str, str], ...], text: str, default: str) -> str:
    return next((value for start, value in pairs if text.startswith(start)), default)


def quote_entries() -> list[ReproductionEntry]:
    """The crossover, balance-authority and zero/pole quotes against Eq. (23)-(24)."""
    out = []
    for q in coller2025_quotes():
        note = _lookup(_QUOTE_NOTES, q.text, "Follows from Eq. (23)-(24) to the printed digits.")
        out.append(ReproductionEntry(PAPER, q.text, _lookup(_QUOTE_LOCATIONS, q.text, "text"),
                                     q.printed, q.computed, q.unit, tolerance=q.tolerance,
                                     note=note, anchor="coller2025-quotes"))  # fmt: skip
    return out


def vehicle_entries() -> list[ReproductionEntry]:
    """Eq. (23) on the built-in rsb1 and ezrsb vehicles (benchmark heights and inertias)."""
    out = []
    for name, printed, where in (("rsb1", 2.1, "Strategy 1: Ride Fast"),
                                 ("ezrsb", 0.4, "Fig 16 / Strategy 1")):  # fmt: skip
        carriage = PendulumCarriage.from_benchmark(load_vehicle(name))
        out.append(ReproductionEntry(
            PAPER, f"crossover speed alpha sqrt(m g h / I_c1) of the built-in {name}", where,
            printed, carriage.crossover_speed, "m/s", tolerance=0.05,
            note=f"The paper says 'approximately {printed} m/s'; {name}'s heights and inertias are "
                 "the benchmark's (assumed).",
            anchor="coller2025-ezrsb"))  # fmt: skip
    return out


def table1_entries() -> list[ReproductionEntry]:
    """Coller (2025) S7 Table 1: the rear-steered validation model's coefficients of rsb1 under A1-A4."""
    out = []
    for row in assumption_table(load_vehicle("rsb1")):
        for key, printed in row.printed.items():
            anchor, note = _TABLE1_NOTES.get((row.row, key), ("table", ""))
            out.append(ReproductionEntry(
                PAPER, f"Coller (2025) S7 Eq. (4) coefficient {key} of rsb1, {_ROW_NAMES[row.row]}",
                f"Coller (2025) S7 Table 1, row {_ROW_NAMES[row.row]}", printed, row.ours[key], _UNITS[key],
                tolerance=_half_unit(printed),
                note=note or "Reproduced to the printed digits.",
                anchor=f"coller2025-{anchor}"))  # fmt: skip
    return out


def entries() -> list[ReproductionEntry]:
    """Quotes, vehicle crossover speeds and Coller (2025) S7 Table 1."""
    return quote_entries() + vehicle_entries() + table1_entries()

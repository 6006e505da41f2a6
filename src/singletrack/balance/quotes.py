"""Every number Coller (2025) quotes about crossover speed, balance authority and z/p, recomputed
from its own Eq. (23)-(24) with its own parameters (Fig 15 caption: m = 94 kg, h = 0.861 m,
g = 9.81, I_c1 = 80.8 kg m^2; RSB1 beta 1.09 m, alpha/beta 0.61; EZRSB beta 0.62 m,
alpha/beta 0.2)."""

from __future__ import annotations

import dataclasses

from scipy.optimize import brentq

from singletrack.balance.carriage import PAPER_EZRSB, PAPER_RSB1, PendulumCarriage
from singletrack.balance.controllability import balance_authority

__all__ = ["Quote", "coller2025_quotes", "speed_of_largest_authority_below_crossover"]


@dataclasses.dataclass(frozen=True)
class Quote:
    """A quoted number, what Eq. (23)-(24) give, and whether the quote follows (to its digits)."""

    text: str
    printed: float
    computed: float
    tolerance: float  # half a unit in the quote's last printed digit, or the text's "about"
    unit: str = ""

    @property
    def follows(self) -> bool:
        return abs(self.computed - self.printed) <= self.tolerance + 1e-12


def _b(c: PendulumCarriage, v: float) -> float:
    return float(balance_authority(c, v, "rear"))


def coller2025_quotes() -> list[Quote]:
    """The quotes, in the order the paper gives them."""
    r, e = PAPER_RSB1, PAPER_EZRSB
    vr, ve = r.crossover_speed, e.crossover_speed
    v_b006 = brentq(lambda v: _b(r, v) - 0.06, vr, 10 * vr)
    return [
        Quote("RSB1 crossover speed 'approximately 2.1 m/s'", 2.1, vr, 0.05, "m/s"),
        Quote("EZRSB crossover speed 'approximately 0.4 m/s'", 0.4, ve, 0.05, "m/s"),
        Quote("EZRSB crossover 'about 80 % lower' than RSB1's", 0.80, 1 - ve / vr, 0.05),
        Quote(
            "RSB1 largest |b_u| below crossover 'estimated to be 0.05'",
            0.05,
            abs(_b(r, vr / 2)),
            0.005,
        ),
        Quote(
            "... occurring at half the crossover speed, p/z = 2",
            2.0,
            r.pole * r.alpha / (vr / 2),
            0.05,
        ),
        Quote("EZRSB b_u at 1.1 m/s 'approximately 0.06'", 0.06, _b(e, 1.1), 0.005),
        # the paper divides by its rounded 0.4 m/s: 1.1 / 0.4 = 2.75
        Quote(
            "EZRSB: 1.1 m/s 'about 2.75 times larger than the crossover speed'",
            2.75,
            1.1 / ve,
            0.05,
        ),
        # the S3 video paragraph: 2.1 / 0.4 = 5.25 with the rounded crossover speed
        Quote("EZRSB at 2.1 m/s: z/p = 5.25", 5.25, 2.1 / ve, 0.005),
        Quote("EZRSB at 2.1 m/s: b_u 'about 0.41'", 0.41, _b(e, 2.1), 0.005),
        Quote("RSB1 speed for b_u = 0.06: 2.6 m/s", 2.6, v_b006, 0.05, "m/s"),
        # z/p = v / v_cr for the simplified rear model; the paper used v_cr = 2.1: 5.775
        Quote("RSB1 speed for z/p = 2.75: 5.8 m/s", 5.8, 2.75 * vr, 0.05, "m/s"),
        Quote("RSB1 at 1.6 m/s: |b_u| = 0.04", 0.04, abs(_b(r, 1.6)), 0.005),
        Quote("RSB1 at 1.6 m/s: p/z = 1.3", 1.3, r.pole * r.alpha / 1.6, 0.05),
        Quote("RSB1 at 0.7 m/s: |b_u| = 0.04", 0.04, abs(_b(r, 0.7)), 0.005),
        Quote("RSB1 at 0.7 m/s: p/z = 3.0", 3.0, r.pole * r.alpha / 0.7, 0.05),
    ]


def speed_of_largest_authority_below_crossover(c: PendulumCarriage) -> float:
    """argmax |b_u| on (0, v_cr): b_u = (v^2 - v v_cr)/(2 g beta) is extremal at v_cr / 2."""
    return c.crossover_speed / 2

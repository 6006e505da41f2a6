"""Rear-steered bicycles built from the benchmark, as Coller (2025) (S7 appendix) describes them.

Coller (2025) (Klein's rear-steered bike I, S7 Table 1) takes the benchmark bicycle of Meijaard et
al. (2007) and changes three numbers: wheelbase beta = 1.09 m, total mass centre alpha = 0.61 beta
ahead of the *unsteered* wheel's contact point, and trail d = 0.025 m. Running the benchmark
backwards makes its front (steered) wheel trail behind, so the benchmark's rear wheel is the
unsteered one and alpha is the benchmark's ``xT``.

The paper does not say where the bodies go. Our choices, each preserving what Coller (2025) S7 keeps fixed:

1. ``w`` and ``c`` take the new wheelbase and trail; ``c`` is the benchmark's horizontal trail
   (Coller (2025) S7's caster ratio mu = (d/beta) cos(lambda) is the benchmark's mu = c cos(lam)/w).
2. The front frame H (fork, handlebar) moves forward with the front wheel (``xH += dw``): the
   steer assembly keeps its shape and its place relative to the front wheel; only the steer
   axis moves relative to it (a new fork offset makes the new trail).
3. The rear frame B (with the rider) moves horizontally so that ``xT = alpha``. Its height and
   inertia are unchanged, so the pendulum coefficients (I_c1 = ITxx and m h = -mT zT) are
   exactly the benchmark's, as Table 1 says.
4. alpha is 0.61 beta rounded to the millimetre, 0.665 m: Table 1's rows A2+A3+A4 and All
   (C_1 = 50.19 and 49.39) follow from their own closed forms only with alpha = 0.665 m, not
   with 0.61 x 1.09 = 0.6649 m (50.18 and 49.38).

With these choices I_c1, m h, C_1 and K_2 of Table 1's "None" row are reproduced to the printed
digits (80.82, 80.95, 51.48, 71.68). M_delta and K_0 are not (1.586 and 1.930 against 1.384 and
1.564): Coller (2025) S7 kept the benchmark's steer-assembly terms (m_A u_A, I_lambda_x) unchanged although the
trail moved, which no rigid front assembly with the benchmark's fork and wheel can do; see
docs/reproduction-notes.md and ``tests/vehicles/test_rear_steered.py``.
"""

from __future__ import annotations

import dataclasses

from singletrack.vehicles.derived import derived_quantities
from singletrack.vehicles.parameters import BenchmarkParameters

__all__ = ["EZRSB", "RSB1", "RearSteeredSpec", "rear_steered_from_benchmark"]


@dataclasses.dataclass(frozen=True)
class RearSteeredSpec:
    """What Coller (2025) gives of a rear-steered bicycle."""

    name: str
    description: str
    wheelbase: float  # beta, m
    mass_centre: float  # alpha, m ahead of the unsteered wheel's contact (benchmark xT)
    trail: float  # benchmark c, m


RSB1 = RearSteeredSpec(
    "rsb1",
    "Klein's Rear-Steered Bike I as Coller (2025) S7 Table 1 builds it from the benchmark "
    "(beta 1.09 m, alpha 0.61 beta = 0.665 m, trail 0.025 m); ride it at negative speed",
    1.09,
    0.665,
    0.025,
)
EZRSB = RearSteeredSpec(
    "ezrsb",
    "The 'easy' rear-steered bike of Coller (2025) Fig 16 (beta 0.62 m, alpha 0.2 beta), built from "
    "the benchmark like rsb1, trail 0.025 m assumed; ride it at negative speed",
    0.62,
    0.124,
    0.025,
)


def rear_steered_from_benchmark(
    benchmark: BenchmarkParameters, spec: RearSteeredSpec = RSB1
) -> BenchmarkParameters:
    """Build a rear-steered bicycle from a benchmark parameter set (see module docstring).

    Examples
    --------
    >>> from singletrack.vehicles import load_vehicle
    >>> from singletrack.vehicles.derived import derived_quantities
    >>> rsb = rear_steered_from_benchmark(load_vehicle("benchmark"), RSB1)
    >>> d = derived_quantities(rsb)
    >>> round(float(d["xT"]), 12), round(float(d["ITxx"]), 5)
    (0.665, 80.81722)
    """
    p = benchmark.as_dict()
    dw = spec.wheelbase - p["w"]
    q = dict(p, w=spec.wheelbase, c=spec.trail, xH=p["xH"] + dw)
    mT = float(derived_quantities(p)["mT"])
    q["xB"] = (
        mT * spec.mass_centre - q["xH"] * q["mH"] - q["w"] * q["mF"]
    ) / q["mB"]
    # round the moved coordinates to 1e-15 m so that the library files read cleanly
    q["xH"], q["xB"] = round(q["xH"], 15), round(q["xB"], 15)
    return BenchmarkParameters(
        values=q,
        name=spec.name,
        description=spec.description,
        source=f"built from {benchmark.name} by singletrack.vehicles.rear_steered",
        notes=(
            f"Coller (2025) S7: wheelbase {spec.wheelbase} m, mass centre {spec.mass_centre} m ahead "
            f"of the unsteered (benchmark rear) wheel, trail {spec.trail} m. Front frame moved "
            "with the front wheel; trail changed by the fork offset; rear frame moved to place "
            "the mass centre. Regenerate with singletrack.vehicles.rear_steered."
        ),
    )

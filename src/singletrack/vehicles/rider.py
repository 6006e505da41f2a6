"""Adding a rigid rider to a bicycle's rear frame (parallel-axis theorem).

BicycleParameters keeps riders apart from bicycles: ``<Rider><Bicycle>Benchmark.txt`` holds the
rider's mass, mass centre and inertia (about the rider's own mass centre, benchmark axes) when
seated on that bicycle. The combined rear frame is the sum of the two bodies.
"""

from __future__ import annotations

from collections.abc import Mapping

from singletrack.errors import ParameterError
from singletrack.vehicles.parameters import BenchmarkParameters

__all__ = ["add_rider"]


def add_rider(
    bicycle: BenchmarkParameters,
    rider: Mapping[str, float],
    name: str | None = None,
    description: str = "",
) -> BenchmarkParameters:
    """The bicycle with ``rider`` (fields mB, xB, yB, zB, IBxx, IBxz, IByy, IBzz) rigidly added
    to its rear frame B.

    Examples
    --------
    >>> from singletrack.vehicles import load_vehicle
    >>> bike = load_vehicle("browser")
    >>> rider = {"mB": 70.0, "xB": 0.3, "yB": 0.0, "zB": -1.1, "IBxx": 7.0, "IBxz": -1.5,
    ...          "IByy": 7.5, "IBzz": 2.0}
    >>> round(add_rider(bike, rider)["mB"] - bike["mB"], 12)
    70.0
    """
    # measured riders carry round-off lateral offsets (2.8e-8 m for JasonBalanceassistv1);
    # a lateral offset has no place in the symmetric benchmark model, so anything above 1 um fails
    if abs(rider.get("yB", 0.0)) > 1e-6:
        raise ParameterError(f"rider yB = {rider['yB']:g} m: expected 0 (laterally symmetric)")
    p = bicycle.as_dict()
    m1, m2 = p["mB"], rider["mB"]
    m = m1 + m2
    x = (m1 * p["xB"] + m2 * rider["xB"]) / m
    z = (m1 * p["zB"] + m2 * rider["zB"]) / m
    d1x, d1z, d2x, d2z = p["xB"] - x, p["zB"] - z, rider["xB"] - x, rider["zB"] - z
    p.update(
        mB=m,
        xB=x,
        zB=z,
        IBxx=p["IBxx"] + rider["IBxx"] + m1 * d1z**2 + m2 * d2z**2,
        IByy=p["IByy"] + rider["IByy"] + m1 * (d1x**2 + d1z**2) + m2 * (d2x**2 + d2z**2),
        IBzz=p["IBzz"] + rider["IBzz"] + m1 * d1x**2 + m2 * d2x**2,
        IBxz=p["IBxz"] + rider["IBxz"] - m1 * d1x * d1z - m2 * d2x * d2z,
    )
    kwargs = {"values": p, "name": name or f"{bicycle.name}-rider",
              "description": description or f"{bicycle.name} with a rigid rider",
              "source": f"{bicycle.source} + rider"}  # fmt: skip
    return BenchmarkParameters(**kwargs, waived=bicycle.waived)

"""The design space of a sweep: which quantities vary, and how each changes the 25 parameters.

A design is the base vehicle's benchmark parameters (Meijaard et al. 2007, Table 1; z down
inside) with some quantities set. A quantity is either one of the 25 benchmark parameters (SI
units, ``lam`` in rad) or one of these derived quantities, applied in this order:

``head_angle_deg`` / ``steer_axis_tilt_deg``
    Set ``lam = 90 deg - head angle`` (or the tilt). Held fixed: the trail ``c``, the wheelbase,
    every mass-centre position and inertia in the rear-frame axes; the steer axis turns about
    its intersection with the ground.
``fork_offset_m``
    The fork offset (rake) ``l``: ``c = (rF sin(lam) - l) / cos(lam)`` with the design's
    ``lam`` and ``rF``. Held fixed: the front frame's mass centre and inertia.
``mechanical_trail_m``
    The normal trail ``c cos(lam)``: sets ``c``; held fixed as for ``c``.
``rider_dx_m``, ``rider_dz_m``
    Move the rider, a point mass ``rider_mass_kg`` taken at the rear frame's mass centre of the
    base vehicle, by dx forward and dz **up** (ISO 8855). The rear frame B keeps its mass; its
    mass centre moves by ``rider_mass_kg * d / mB`` and its inertia about the new centre grows
    by the reduced-mass term ``mu [[dz^2, -dx dz], [-dx dz, dx^2]]`` (xz block, benchmark sign of
    ``IBxz``; ``IByy`` by ``mu (dx^2 + dz^2)``), ``mu = m_r (mB - m_r) / mB``. The rest of the
    rear frame is held fixed.
``mass_centre_x_m``, ``mass_centre_height_m``
    The whole vehicle's mass-centre position (x forward of the rear contact, height above the
    ground): reached by moving the rear frame's mass centre only (``xB``, ``zB``), with every mass,
    every inertia about its own centre and the other bodies held fixed.

A design that is not physical after the change (a mass centre below the ground, a tilt beyond
90 deg, an inertia that breaks the triangle inequality, ...) gets status ``"infeasible"`` and the
reason, never an exception for the sweep.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from singletrack.errors import ParameterError
from singletrack.vehicles.parameters import (
    BENCHMARK_PARAMETER_NAMES,
    PARAMETER_UNITS,
    BenchmarkParameters,
    validate_parameters,
)

__all__ = [
    "DERIVED_QUANTITIES",
    "DesignSpace",
    "affected_parameters",
    "apply_quantities",
    "check_quantity_names",
    "design_space",
    "physical_designs",
    "quantity_units",
]

#: Derived quantities and their units (module docstring for what each holds fixed).
DERIVED_QUANTITIES: dict[str, str] = {
    "head_angle_deg": "deg",
    "steer_axis_tilt_deg": "deg",
    "fork_offset_m": "m",
    "mechanical_trail_m": "m",
    "rider_dx_m": "m",
    "rider_dz_m": "m",
    "mass_centre_x_m": "m",
    "mass_centre_height_m": "m",
}

_EXCLUSIVE = (
    ("lam", "head_angle_deg", "steer_axis_tilt_deg"),
    ("c", "fork_offset_m", "mechanical_trail_m"),
    ("xB", "mass_centre_x_m"),
    ("zB", "mass_centre_height_m"),
    ("rider_dx_m", "mass_centre_x_m"),
    ("rider_dz_m", "mass_centre_height_m"),
)


def quantity_units(name: str) -> str:
    """The unit of a benchmark parameter or derived quantity."""
    return PARAMETER_UNITS.get(name) or DERIVED_QUANTITIES[name]


_AFFECTS = {
    "head_angle_deg": ("lam",),
    "steer_axis_tilt_deg": ("lam",),
    "fork_offset_m": ("c",),
    "mechanical_trail_m": ("c",),
    "rider_dx_m": ("xB", "zB", "IBxx", "IByy", "IBzz", "IBxz"),
    "rider_dz_m": ("xB", "zB", "IBxx", "IByy", "IBzz", "IBxz"),
    "mass_centre_x_m": ("xB",),
    "mass_centre_height_m": ("zB",),
}


def affected_parameters(names: list[str]) -> list[str]:
    """The benchmark parameters that the quantities ``names`` change (in Table 1 order)."""
    hit = set()
    for name in names:
        hit.update(_AFFECTS.get(name, (name,)))
    return [k for k in BENCHMARK_PARAMETER_NAMES if k in hit]


def check_quantity_names(names: list[str], source: str) -> None:
    """Raise ``ParameterError`` for an unknown quantity or two that set the same parameter."""
    known = (*BENCHMARK_PARAMETER_NAMES, *DERIVED_QUANTITIES)
    for name in names:
        if name not in known:
            raise ParameterError(
                f"{source}: {name}: unknown quantity: expected a benchmark parameter "
                f"({', '.join(BENCHMARK_PARAMETER_NAMES)}) or a derived quantity "
                f"({', '.join(DERIVED_QUANTITIES)})"
            )
    for group in _EXCLUSIVE:
        both = [n for n in group if n in names]
        if len(both) > 1:
            raise ParameterError(
                f"{source}: {both[1]}: sets the same parameter as {both[0]}: expected only one "
                f"of {', '.join(group)}"
            )


@dataclasses.dataclass(frozen=True)
class DesignSpace:
    """The designs of a sweep, flattened: ``values[q]`` has one entry per design.

    ``dims``/``shape`` give the Dataset's design dimensions (one per grid quantity, then
    ``design`` for a sample); ``coords`` their coordinates (a sample's quantities are
    coordinates along ``design``).
    """

    dims: tuple[str, ...]
    shape: tuple[int, ...]
    coords: dict[str, tuple[tuple[str, ...], np.ndarray]]
    values: dict[str, np.ndarray]

    @property
    def size(self) -> int:
        return int(np.prod(self.shape, dtype=np.int64))


def design_space(spec: Any) -> DesignSpace:
    """Full factorial of the spec's ``[grid]`` crossed with its ``[sample]`` (if any).

    Examples
    --------
    >>> from singletrack.sweep.spec import spec_from_dict
    >>> s = spec_from_dict({"vehicle": "benchmark", "analysis": "linear", "speeds": [5.0],
    ...                     "grid": {"c": [0.06, 0.08], "w": [1.0, 1.1, 1.2]}})
    >>> d = design_space(s)
    >>> d.dims, d.shape, d.values["w"].tolist()
    (('c', 'w'), (2, 3), [1.0, 1.1, 1.2, 1.0, 1.1, 1.2])
    """
    axes: list[np.ndarray] = list(spec.grid.values())
    dims = list(spec.grid)
    coords: dict[str, tuple[tuple[str, ...], np.ndarray]] = {k: ((k,), v) for k, v in spec.grid.items()}
    sample = None
    if spec.sample is not None:
        sample = _sample(spec.sample)
        dims.append("design")
        axes.append(np.arange(spec.sample.n))
        coords["design"] = (("design",), np.arange(spec.sample.n))
        for k, col in sample.items():
            coords[k] = (("design",), col)
    shape = tuple(len(a) for a in axes)
    mesh = np.meshgrid(*axes, indexing="ij")
    values = {k: m.ravel() for k, m in zip(spec.grid, mesh, strict=False)}
    if sample is not None:
        idx = mesh[-1].ravel().astype(int)
        for k, col in sample.items():
            values[k] = col[idx]
    return DesignSpace(dims=tuple(dims), shape=shape, coords=coords, values=values)


def _sample(s: Any) -> dict[str, np.ndarray]:
    from scipy.stats import qmc

    names = list(s.ranges)
    d = len(names)
    if s.method == "uniform":
        unit = np.random.default_rng(s.seed).random((s.n, d))
    else:
        engine = {
            "sobol": lambda: qmc.Sobol(d, scramble=True, rng=s.seed),
            "halton": lambda: qmc.Halton(d, scramble=True, rng=s.seed),
            "lhs": lambda: qmc.LatinHypercube(d, rng=s.seed),
        }[s.method]()
        if s.method == "sobol" and s.n & (s.n - 1) == 0:
            unit = engine.random_base2(int(np.log2(s.n)))
        else:
            import warnings

            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # Sobol balance needs n = 2^m; any n works
                unit = engine.random(s.n)
    lo = np.array([s.ranges[k][0] for k in names])
    hi = np.array([s.ranges[k][1] for k in names])
    x = qmc.scale(unit, lo, hi)
    return {k: x[:, i].copy() for i, k in enumerate(names)}


def apply_quantities(
    base: BenchmarkParameters, values: dict[str, np.ndarray], rider_mass_kg: float | None = None
) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """The 25 parameters (arrays over designs) after setting ``values`` (module docstring).

    Returns the parameters and a reason per design ("" where the derived step itself found
    nothing wrong; the full physical check is :func:`physical_designs`).

    Examples
    --------
    >>> from singletrack.vehicles import load_vehicle
    >>> p, why = apply_quantities(load_vehicle("benchmark"), {"head_angle_deg": np.array([72.0])})
    >>> round(float(np.degrees(p["lam"][0])), 12), why.tolist()
    (18.0, [''])
    """
    n = len(next(iter(values.values()))) if values else 1
    p = {k: np.full(n, base[k], float) for k in BENCHMARK_PARAMETER_NAMES}
    reason = np.full(n, "", dtype=object)
    for k, v in values.items():
        if k in p:
            p[k] = np.asarray(v, float).copy()
    with np.errstate(all="ignore"):
        if "head_angle_deg" in values:
            p["lam"] = np.radians(90.0 - np.asarray(values["head_angle_deg"], float))
        if "steer_axis_tilt_deg" in values:
            p["lam"] = np.radians(np.asarray(values["steer_axis_tilt_deg"], float))
        if "fork_offset_m" in values:
            lam = p["lam"]
            p["c"] = (p["rF"] * np.sin(lam) - values["fork_offset_m"]) / np.cos(lam)
        if "mechanical_trail_m" in values:
            p["c"] = np.asarray(values["mechanical_trail_m"], float) / np.cos(p["lam"])
        if "rider_dx_m" in values or "rider_dz_m" in values:
            mr = float(rider_mass_kg or 0.0)
            dx = np.asarray(values.get("rider_dx_m", 0.0), float)
            dz = -np.asarray(values.get("rider_dz_m", 0.0), float)  # ISO up -> benchmark down
            mB = p["mB"]
            heavy = ~(mr < mB)
            reason[heavy & (reason == "")] = (
                f"rider_mass_kg = {mr:g} is not less than the rear frame's mass mB"
            )
            mu = mr * (mB - mr) / mB
            p["xB"] = p["xB"] + mr * dx / mB
            p["zB"] = p["zB"] + mr * dz / mB
            p["IBxx"] = p["IBxx"] + mu * dz**2
            p["IBzz"] = p["IBzz"] + mu * dx**2
            p["IByy"] = p["IByy"] + mu * (dx**2 + dz**2)
            p["IBxz"] = p["IBxz"] - mu * dx * dz
        if "mass_centre_x_m" in values or "mass_centre_height_m" in values:
            mT = p["mR"] + p["mB"] + p["mH"] + p["mF"]
            if "mass_centre_x_m" in values:
                xT = np.asarray(values["mass_centre_x_m"], float)
                p["xB"] = (xT * mT - p["xH"] * p["mH"] - p["w"] * p["mF"]) / p["mB"]
            if "mass_centre_height_m" in values:
                zT = -np.asarray(values["mass_centre_height_m"], float)
                p["zB"] = (zT * mT + p["rR"] * p["mR"] - p["zH"] * p["mH"] + p["rF"] * p["mF"]) / p[
                    "mB"
                ]
        moved = any(k in values for k in ("rider_dz_m", "mass_centre_height_m", "zB"))
        if moved:
            below = ~(p["zB"] < 0)
            reason[below & (reason == "")] = [
                f"the rear frame's mass centre is not above the ground (zB = {z:.4g} m, z down)"
                for z in p["zB"][below & (reason == "")]
            ]
    return p, reason


def physical_designs(
    params: dict[str, np.ndarray], waived: tuple[str, ...] = (), source: str = "design"
) -> tuple[np.ndarray, np.ndarray]:
    """``(ok, reason)`` per design by the vehicle checks of
    :func:`~singletrack.vehicles.parameters.validate_parameters`.

    The common checks (finite values, positive masses and radii, the steer-axis tilt, each
    body's inertia positive definite and within the triangle inequality) are first applied
    element-wise with one reason per rule; the library's own ``validate_parameters`` then checks
    the rest as whole arrays and, where it still fails, the designs are bisected so that each
    one it rejects gets its own message.

    Examples
    --------
    >>> from singletrack.vehicles import load_vehicle
    >>> p = {k: np.full(3, v) for k, v in load_vehicle("benchmark").values.items()}
    >>> p["mB"][1] = -1.0
    >>> ok, why = physical_designs(p)
    >>> ok.tolist(), str(why[1])
    ([True, False, True], 'mB = -1 kg: expected a positive value')
    """
    arrays = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, float)) for v in params.values()))
    params = dict(zip(params, arrays, strict=True))
    n = len(arrays[0])
    reason = _element_rules(params, waived)
    ok = reason == ""

    def check(idx: np.ndarray) -> None:
        if idx.size == 0:
            return
        try:
            validate_parameters({k: v[idx] for k, v in params.items()}, source, waived)
        except ParameterError as exc:
            if idx.size == 1:
                ok[idx[0]] = False
                # the message's "at index (0,)" refers to the one-design array: drop it
                reason[idx[0]] = str(exc).replace(" at index (0,)", "")
                return
            half = idx.size // 2
            check(idx[:half])
            check(idx[half:])

    check(np.nonzero(ok)[0])
    return ok, reason[:n]


def _element_rules(p: dict[str, np.ndarray], waived: tuple[str, ...]) -> np.ndarray:
    """The common rules of ``validate_parameters``, element-wise, first failure's reason."""
    n = len(p["w"])
    reason = np.full(n, "", dtype=object)

    def rule(bad: np.ndarray, key: str, text: str) -> None:
        new = bad & (reason == "")
        if new.any():
            unit = PARAMETER_UNITS.get(key, "")
            reason[new] = [f"{key} = {x:.6g} {unit}: {text}" for x in p[key][new]]

    for key in BENCHMARK_PARAMETER_NAMES:
        rule(~np.isfinite(p[key]), key, "expected a finite number")
    if "point_bodies" in waived:
        return reason  # the special point-mass sets: leave every other rule to validate
    for key in ("w", "g", "rR", "rF", "mR", "mB", "mH", "mF"):
        rule(~(p[key] > 0), key, "expected a positive value")
    rule(~(np.abs(p["lam"]) < np.pi / 2), "lam", "expected a steer axis tilt in (-pi/2, pi/2)")
    triangle = "triangle_inequality" not in waived
    for ixx, iyy in (("IRxx", "IRyy"), ("IFxx", "IFyy")):
        rule(~(p[ixx] > 0), ixx, "expected a positive wheel moment of inertia")
        rule(~(p[iyy] > 0), iyy, "expected a positive wheel moment of inertia")
        if triangle:
            rule(~(p[iyy] <= 2 * p[ixx] * (1 + 1e-9)), iyy,
                 f"expected {iyy} <= 2*{ixx} (triangle inequality of an axisymmetric wheel)")
    for b in ("B", "H"):
        Ixx, Iyy, Izz, Ixz = (p[f"I{b}{a}"] for a in ("xx", "yy", "zz", "xz"))
        for a, val in (("xx", Ixx), ("yy", Iyy), ("zz", Izz)):
            rule(~(val > 0), f"I{b}{a}", "expected a positive moment of inertia")
        rule(~(Ixx * Izz - Ixz**2 > 0), f"I{b}xz",
             f"expected |I{b}xz| < sqrt(I{b}xx*I{b}zz) (positive definite inertia)")
        if triangle:
            mean = 0.5 * (Ixx + Izz)
            rad = np.sqrt(0.25 * (Ixx - Izz) ** 2 + Ixz**2)
            I1, I3 = mean + rad, mean - rad
            tol = 1e-9 * (I1 + Iyy)
            rule(~((Iyy <= I1 + I3 + tol) & (Iyy + I3 + tol >= I1)), f"I{b}yy",
                 "expected principal moments that obey the triangle inequality")
    return reason

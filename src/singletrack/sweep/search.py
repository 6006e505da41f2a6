"""Worked example: are there bicycles near the benchmark that are self-stable ridden backwards?

Coller (2025) cites automated searches for such designs. Here the question is asked of a box
around the benchmark bicycle of Meijaard et al. (2007): a quasi-random (Sobol) sample of designs
is classified by Routh-Hurwitz at every backward speed (``speed_mps < 0``, the benchmark run in
reverse, so the front wheel trails), and the exact self-stable backward ranges come from the
closed-form boundary speeds. If some designs are stable, their ranges and margins (the largest
value of ``-max Re(lambda)`` inside the range) are reported; if none is, the designs that come
closest are found by minimising ``f(design) = min over backward speeds of max Re(lambda)``:
first over the sample (eigenvalues only for the sample's best, ranked by their Routh-Hurwitz
count), then by a bounded local search (scipy's Powell) from the best few. ``f < 0`` would be a
self-stable design; ``f > 0`` is how fast the least unstable backward motion still grows.

Because lambda(-v) = -lambda(v) for this model, a design is self-stable backwards at speed v
exactly when all four eigenvalues at +v have positive real parts.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from singletrack.linear.matrices import benchmark_matrices
from singletrack.linear.quartic import quartic_roots
from singletrack.linear.routh_hurwitz import quartic_coefficients
from singletrack.sweep.designs import apply_quantities, physical_designs
from singletrack.vehicles.parameters import BenchmarkParameters

__all__ = ["DEFAULT_BOX", "BackwardSearch", "backward_stability_search", "design_eigenvalues"]

#: The searched neighbourhood of the benchmark (Meijaard et al. 2007 values in brackets):
#: trail c (0.08 m), head angle (72 deg), wheelbase w (1.02 m), rear frame B's mass centre
#: xB (0.3 m), zB (-0.9 m) and mass mB (85 kg), front frame H's xH (0.9 m), zH (-0.7 m), mH (4 kg).
DEFAULT_BOX: dict[str, tuple[float, float]] = {
    "c": (-0.1, 0.2),
    "head_angle_deg": (60.0, 110.0),
    "w": (0.7, 1.5),
    "xB": (0.1, 0.6),
    "zB": (-1.2, -0.6),
    "mB": (40.0, 120.0),
    "xH": (0.7, 1.1),
    "zH": (-1.0, -0.4),
    "mH": (1.0, 10.0),
}


@dataclasses.dataclass(frozen=True)
class BackwardSearch:
    """The outcome of :func:`backward_stability_search` (speeds in m/s as travel speeds
    backwards, rates in 1/s)."""

    vehicle: str
    box: dict[str, tuple[float, float]]
    speed_range_mps: tuple[float, float]
    n_designs: int
    n_feasible: int
    stable: list[dict[str, Any]]
    closest: list[dict[str, Any]]
    benchmark_min_max_real_per_s: float

    @property
    def found(self) -> bool:
        return bool(self.stable)

    def to_dict(self) -> dict[str, Any]:
        return {
            "vehicle": self.vehicle,
            "box": {k: list(v) for k, v in self.box.items()},
            "backward_speed_range_mps": list(self.speed_range_mps),
            "designs": self.n_designs,
            "designs_feasible": self.n_feasible,
            "designs_self_stable_backward": len(self.stable),
            "stable": self.stable,
            "closest": self.closest,
            "benchmark_min_max_real_eigenvalue_per_s": self.benchmark_min_max_real_per_s,
        }


def design_eigenvalues(vehicle: str | BenchmarkParameters, design: dict[str, float],
                      speeds: Any) -> np.ndarray:
    """Eigenvalues (1/s, shape ``speeds + (4,)``, largest real part first) of one design: the
    base vehicle with ``design``'s quantities set (as in a sweep).

    Examples
    --------
    >>> lam = design_eigenvalues("benchmark", {}, [5.0])  # Meijaard et al. (2007), Table 2
    >>> round(float(lam[0, 0].real), 6)
    -0.322866
    """
    from singletrack.vehicles import load_vehicle

    base = load_vehicle(vehicle) if isinstance(vehicle, str) else vehicle
    values = {k: np.array([float(v)]) for k, v in design.items()} or {"w": np.array([base["w"]])}
    p, why = apply_quantities(base, values)
    if why[0]:
        from singletrack.errors import ParameterError

        raise ParameterError(f"design {design}: {why[0]}")
    q = quartic_coefficients(benchmark_matrices(base, **{k: v for k, v in p.items()}))
    lam = quartic_roots(*q.at(np.asarray(speeds, float)))[0]
    order = np.lexsort((-lam.imag, -lam.real), axis=-1)
    return np.take_along_axis(lam, order, -1)


def _max_real(base: BenchmarkParameters, values: dict[str, np.ndarray],
              speeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """max Re(lambda) on designs x speeds (NaN for infeasible designs) and feasibility."""
    p, why = apply_quantities(base, values)
    ok, _ = physical_designs({k: np.where(why == "", v, base[k]) for k, v in p.items()},
                             base.waived)  # fmt: skip
    ok &= why == ""
    out = np.full((ok.size, speeds.size), np.nan)
    if ok.any():
        rows = {k: v[ok] for k, v in p.items()}
        q = quartic_coefficients(benchmark_matrices(base, **rows))
        out[ok] = quartic_roots(*q.at(speeds)).real.max(-1)
    return out, ok


def backward_stability_search(
    vehicle: str = "benchmark",
    box: dict[str, tuple[float, float]] | None = None,
    n: int = 16384,
    seed: int = 1,
    max_speed_mps: float = 10.0,
    n_speeds: int = 201,
    refine: int = 5,
    workers: int | None = None,
) -> BackwardSearch:
    """Search the box for designs self-stable at backward speeds up to ``max_speed_mps``.

    Examples
    --------
    >>> r = backward_stability_search(n=256, n_speeds=41, refine=0)
    >>> r.found, r.n_designs, r.closest[0]["min_max_real_eigenvalue_per_s"] > 0
    (False, 256, True)
    """
    from singletrack.sweep.run import _base_vehicle, run_sweep
    from singletrack.sweep.spec import spec_from_dict

    box = dict(DEFAULT_BOX if box is None else box)
    speeds = np.linspace(-max_speed_mps, 0.0, n_speeds)[:-1]  # v = 0 is never stable
    spec = spec_from_dict({
        "vehicle": vehicle, "analysis": "linear", "speeds": speeds.tolist(),
        "sample": {"method": "sobol", "n": n, "seed": seed,
                   "ranges": {k: list(v) for k, v in box.items()}},
    }, "backward search")  # fmt: skip
    ds = run_sweep(spec, workers=workers).dataset
    base = _base_vehicle(spec)
    feasible = ds["status"].values == "ok"
    cols = {k: ds[k].values for k in box}
    ext = ds["backward_stable_extent_mps"].values
    stable = []
    for i in np.nonzero(ext > 0)[0][:20]:
        lo = float(ds["backward_stable_min_speed_mps"].values[i])
        hi = float(ds["backward_stable_max_speed_mps"].values[i])
        v = -np.linspace(lo, hi, 101)[1:-1]
        mr, _ = _max_real(base, {k: np.array([c[i]]) for k, c in cols.items()}, v)
        stable.append({**{k: float(c[i]) for k, c in cols.items()},
                       "backward_stable_min_speed_mps": lo, "backward_stable_max_speed_mps": hi,
                       "margin_per_s": float(-np.nanmin(mr))})  # fmt: skip
    # closest: rank by the fewest unstable eigenvalues, then by eigenvalues on the best few
    counts = ds["unstable_count"].values
    fewest = np.where(counts >= 0, counts, 9).min(-1)
    fewest = np.where(feasible, fewest, 9)
    # rank every feasible design by f on every 4th speed (eigenvalues: the quartic's roots);
    # the local search uses the same coarse speeds, the results all of them
    coarse = speeds[::4]
    order = np.nonzero(fewest < 9)[0]
    f = np.concatenate([np.nanmin(_max_real(base, {k: c[order[i:i + 8192]] for k, c in cols.items()},
                                            coarse)[0], -1) for i in range(0, order.size, 8192)])
    rank = order[np.argsort(f)]
    lo = np.array([box[k][0] for k in box])
    width = np.array([box[k][1] - box[k][0] for k in box])
    starts: list[np.ndarray] = []
    for i in rank:  # the best few, at least 10 % of the box apart (normalised distance)
        z = (np.array([cols[k][i] for k in box]) - lo) / width
        if all(np.linalg.norm(z - s0) > 0.1 * np.sqrt(len(box)) for s0 in starts):
            starts.append(z)
        if len(starts) >= max(refine, 1):
            break
    closest = []
    for j, z in enumerate(starts):
        start = {k: float(lo[m] + width[m] * z[m]) for m, k in enumerate(box)}
        x = _zoom(base, box, start, coarse, seed + j) if refine else start
        d = _evaluate(base, x, speeds)
        d["at_box_edge"] = [k for m, k in enumerate(box)
                            if min(x[k] - box[k][0], box[k][1] - x[k]) <= 0.01 * width[m]]
        closest.append(d)
    closest.sort(key=lambda d: d["min_max_real_eigenvalue_per_s"])
    bench, _ = _max_real(base, {k: np.array([base[k]]) for k in ("w",)}, speeds)
    return BackwardSearch(vehicle=base.name, box=box, speed_range_mps=(0.0, max_speed_mps),
                          n_designs=n, n_feasible=int(feasible.sum()), stable=stable,
                          closest=closest,
                          benchmark_min_max_real_per_s=float(np.nanmin(bench)))  # fmt: skip


def _evaluate(base: BenchmarkParameters, x: dict[str, float], speeds: np.ndarray) -> dict[str, Any]:
    mr, _ = _max_real(base, {k: np.array([v]) for k, v in x.items()}, speeds)
    j = int(np.nanargmin(mr[0]))
    return {**x, "min_max_real_eigenvalue_per_s": float(mr[0, j]),
            "at_backward_speed_mps": float(-speeds[j])}  # fmt: skip


def _zoom(base: BenchmarkParameters, box: dict[str, tuple[float, float]], x0: dict[str, float],
          speeds: np.ndarray, seed: int, rounds: int = 12, n: int = 256,
          shrink: float = 0.7) -> dict[str, float]:
    """Local refinement by shrinking boxes: each round samples ``n`` designs (Sobol) in a box
    around the best so far, ``shrink`` times as wide as the last (clipped to the search box),
    and keeps the best. Vectorised over each round's designs."""
    from scipy.stats import qmc

    keys = list(box)
    lo = np.array([box[k][0] for k in keys])
    hi = np.array([box[k][1] for k in keys])
    best = np.array([x0[k] for k in keys])
    fbest = float(np.nanmin(_max_real(base, {k: np.array([best[i]]) for i, k in enumerate(keys)},
                                      speeds)[0]))  # fmt: skip
    half = 0.25 * (hi - lo)
    for r in range(rounds):
        a, b = np.maximum(lo, best - half), np.minimum(hi, best + half)
        z = qmc.Sobol(len(keys), scramble=True, rng=seed * 100 + r).random_base2(int(np.log2(n)))
        x = a + (b - a) * z
        mr, _ = _max_real(base, {k: x[:, i] for i, k in enumerate(keys)}, speeds)
        f = np.nanmin(mr, -1)
        if np.isfinite(f).any() and np.nanmin(f) < fbest:
            j = int(np.nanargmin(f))
            best, fbest = x[j], float(f[j])
        half = shrink * half
    return {k: float(best[i]) for i, k in enumerate(keys)}

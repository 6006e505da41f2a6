"""Eigenvalue sweeps of the benchmark bicycle: singletrack against BicycleParameters.

The named baseline is ``bicycleparameters.models.Meijaard2007Model.calc_eigen`` (BicycleParameters
1.5), run in the same process on the same points. Its fastest correct usage is taken:

* speeds: one call ``calc_eigen(v=speeds)``. The canonical matrices are built once; the method
  then loops over the speeds in Python (``ab_matrix`` and ``np.linalg.eig`` per speed).
* parameter variants: one call per variant, ``calc_eigen(v=speeds, **scalar_overrides)``. The
  alternative of one call with every override and ``v`` flattened to equal-length arrays (the only
  way it accepts arrays of parameters and speeds together) rebuilds the canonical matrices at
  every point and is slower; ``alternative_baseline_per_variant`` measures it.

``calc_eigen`` always computes eigenvectors too (it has no eigenvalues-only path), so for the
eigenvalues-only cases the baseline does more work than singletrack; the numbers say so.

Accuracy is the largest ``|difference|`` between the eigenvalues of the two, each point's four
sorted (``np.sort`` on complex: real part, then imaginary part), over all compared points. For the
speed sweep both are also compared with an extended-precision reference: the roots of
``det(M s^2 + v C1 s + g K0 + v^2 K2)`` built in ``np.longdouble`` from singletrack's float64
matrices and Newton-polished there (where ``np.longdouble`` is wider than float64). The
baseline's error against it includes the rounding of its own matrix construction.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from bicycleparameters.models import Meijaard2007Model
from bicycleparameters.parameter_sets import Meijaard2007ParameterSet

import singletrack as st
from singletrack.linear import benchmark_matrices, eigen_from_matrices, state_space
from singletrack.linear.statespace import expand

__all__ = [
    "VARIED_PARAMETERS",
    "CaseResult",
    "alternative_baseline_per_variant",
    "baseline_model",
    "case_speed_sweep",
    "case_variant_grid",
    "parameter_variants",
]

#: parameters perturbed (independently, uniformly by +-5 %) in the variant case
VARIED_PARAMETERS = (
    "w", "c", "lam", "rR", "mR", "xB", "zB", "mB", "IBxx", "IBzz", "xH", "zH", "mH", "IHzz",
    "rF", "mF",
)  # fmt: skip


@dataclasses.dataclass
class CaseResult:
    """One benchmark case: timings (seconds) and accuracy."""

    case: str
    points: int
    ours: float
    baseline: float
    max_abs_diff: float
    compared_points: int
    baseline_note: str = ""
    extras: dict[str, Any] = dataclasses.field(default_factory=dict)

    @property
    def ratio(self) -> float:
        return self.baseline / self.ours


def best_time(f: Callable[[], Any], repeats: int) -> tuple[float, Any]:
    """Best wall time of ``repeats`` calls of ``f`` (``time.perf_counter``) and the last result."""
    best = np.inf
    out = None
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


def baseline_model(vehicle: st.BenchmarkParameters) -> Meijaard2007Model:
    """BicycleParameters' Meijaard (2007) model of the same 25 parameters (plus ``v``)."""
    par = {k: float(x) for k, x in vehicle.values.items()}
    par["v"] = 0.0
    return Meijaard2007Model(Meijaard2007ParameterSet(par, True))


def sorted_eigenvalues(lam: np.ndarray) -> np.ndarray:
    return np.sort(np.asarray(lam, complex), axis=-1)


def max_abs_sorted_diff(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(sorted_eigenvalues(a) - sorted_eigenvalues(b)).max())


def parameter_variants(vehicle: st.BenchmarkParameters, n: int, seed: int = 2007) -> dict:
    """``n`` random variants: each of :data:`VARIED_PARAMETERS` scaled by U(0.95, 1.05)."""
    rng = np.random.default_rng(seed)
    return {k: float(vehicle.values[k]) * rng.uniform(0.95, 1.05, n) for k in VARIED_PARAMETERS}


def extended_reference(mats, speeds: np.ndarray, start: np.ndarray) -> np.ndarray | None:
    """Roots of the characteristic quartic in ``np.longdouble``, Newton-polished from ``start``.

    None where ``np.longdouble`` is no wider than float64 (then there is no reference).
    """
    if np.finfo(np.longdouble).eps >= np.finfo(float).eps:
        return None
    L = np.longdouble
    m = expand(mats, np.ndim(speeds))
    v = np.asarray(speeds, L)[..., None, None]
    M = m.M.astype(L)
    C = v * m.C1.astype(L)
    K = m.g.astype(L)[..., None, None] * m.K0.astype(L) + v * v * m.K2.astype(L)

    def e(X, i, j):
        return X[..., i, j]

    def mixed(X, Y):
        return (
            e(X, 0, 0) * e(Y, 1, 1)
            + e(X, 1, 1) * e(Y, 0, 0)
            - e(X, 0, 1) * e(Y, 1, 0)
            - e(X, 1, 0) * e(Y, 0, 1)
        )

    def det(X):
        return e(X, 0, 0) * e(X, 1, 1) - e(X, 0, 1) * e(X, 1, 0)

    coef = [det(M), mixed(M, C), mixed(M, K) + det(C), mixed(C, K), det(K)]
    coef = [np.broadcast_to(c, start.shape[:-1])[..., None] for c in coef]
    x = start.astype(np.clongdouble)
    for _ in range(4):
        p = (((coef[0] * x + coef[1]) * x + coef[2]) * x + coef[3]) * x + coef[4]
        dp = ((4 * coef[0] * x + 3 * coef[1]) * x + 2 * coef[2]) * x + coef[3]
        with np.errstate(divide="ignore", invalid="ignore"):
            step = p / dp
        x = np.where(np.isfinite(step), x - step, x)
    return x.astype(complex)


def _vector_checks(mats, speeds, ours, base_vals, base_vecs) -> dict[str, float]:
    """Eigenvector residuals ``max |A x - lambda x| / |A|_F`` and agreement up to phase."""
    A, _ = state_space(mats, speeds)
    norm_a = np.linalg.norm(A, axis=(-2, -1))[..., None]
    out = {}
    for name, lam, vec in (
        ("ours", ours.eigenvalues, ours.eigenvectors),
        ("baseline", base_vals, base_vecs),
    ):
        res = np.linalg.norm(A @ vec - vec * lam[..., None, :], axis=-2)
        out[f"residual_{name}"] = float((res / norm_a).max())
    # pair the vectors through the sorted eigenvalues; compare after aligning the phase
    ia = np.argsort(ours.eigenvalues, axis=-1)
    ib = np.argsort(np.asarray(base_vals, complex), axis=-1)
    va = np.take_along_axis(ours.eigenvectors, ia[..., None, :], -1)
    vb = np.take_along_axis(np.asarray(base_vecs, complex), ib[..., None, :], -1)
    c = np.einsum("...ik,...ik->...k", va.conj(), vb)
    vb = vb * (np.conj(c) / np.abs(c))[..., None, :]
    out["vector_diff"] = float(np.linalg.norm(va - vb, axis=-2).max())
    return out


def case_speed_sweep(
    vehicle: st.BenchmarkParameters,
    n_speeds: int = 10_000,
    repeats: int = 7,
    baseline_repeats: int = 3,
) -> list[CaseResult]:
    """Case 1: the benchmark bicycle at ``n_speeds`` speeds in [-10, 10] m/s; two results,
    eigenvalues only (1a) and with eigenvectors (1b).

    The baseline call is the same for both (it always computes eigenvectors), so it is timed once.
    """
    speeds = np.linspace(-10.0, 10.0, n_speeds)
    model = baseline_model(vehicle)
    # The baseline loops over speeds, so its time is additive over blocks of speeds: take the best
    # of the repeats per block of 1,000 speeds and add up (on a shared machine this is fairer to
    # a slow baseline than the best of a few whole runs).
    blocks = np.array_split(speeds, max(1, n_speeds // 1000))
    t_base, bl, bv = 0.0, [], []
    for block in blocks:
        t, (vals, vecs) = best_time(lambda block=block: model.calc_eigen(v=block), baseline_repeats)
        t_base += t
        bl.append(vals)
        bv.append(vecs)
    bl, bv = np.concatenate(bl), np.concatenate(bv)
    mats = benchmark_matrices(vehicle)
    results = []
    for vectors in (False, True):
        t_ours, ours = best_time(
            lambda vectors=vectors: st.eigen_sweep(vehicle, speeds, vectors=vectors), repeats
        )
        t_lapack, _ = best_time(
            lambda vectors=vectors: eigen_from_matrices(
                benchmark_matrices(vehicle), speeds, vectors=vectors, method="lapack"
            ),
            repeats,
        )
        extras: dict[str, Any] = {"ours_lapack_path": t_lapack}
        ref = extended_reference(mats, speeds, ours.eigenvalues)
        if ref is not None:
            extras["ref_err_ours"] = max_abs_sorted_diff(ours.eigenvalues, ref)
            extras["ref_err_baseline"] = max_abs_sorted_diff(bl, ref)
        if vectors:
            extras.update(_vector_checks(mats, speeds, ours, bl, bv))
        what = "eigenvalues + eigenvectors" if vectors else "eigenvalues only"
        results.append(
            CaseResult(
                case=f"benchmark, {n_speeds:,} speeds in [-10, 10] m/s, {what}",
                points=n_speeds,
                ours=t_ours,
                baseline=t_base,
                max_abs_diff=max_abs_sorted_diff(ours.eigenvalues, bl),
                compared_points=n_speeds,
                baseline_note=f"calc_eigen(v=speeds); per block of 1,000 speeds best of "
                f"{baseline_repeats}, summed" + ("" if vectors else "; computes eigenvectors too"),
                extras=extras,
            )
        )
    return results


def case_variant_grid(
    vehicle: st.BenchmarkParameters,
    n_speeds: int = 1_000,
    n_variants: int = 1_000,
    baseline_variants: int | None = 50,
    repeats: int = 3,
    baseline_repeats: int = 2,
) -> CaseResult:
    """Case 2: ``n_speeds`` speeds x ``n_variants`` random parameter variants, eigenvalues only.

    The baseline runs on the first ``baseline_variants`` variants (all of them if None) and its
    time is extrapolated linearly in the number of variants (each variant is one independent
    call of the same cost: the same speeds, the same code path).
    """
    speeds = np.linspace(-10.0, 10.0, n_speeds)
    var = parameter_variants(vehicle, n_variants)
    t_ours, ours = best_time(lambda: st.eigen_sweep(vehicle, speeds, vectors=False, **var), repeats)
    t_lapack, _ = best_time(
        lambda: eigen_from_matrices(
            benchmark_matrices(vehicle, **var), speeds, vectors=False, method="lapack"
        ),
        1,
    )
    n_base = n_variants if baseline_variants is None else min(baseline_variants, n_variants)
    model = baseline_model(vehicle)
    base = np.empty((n_base, n_speeds, 4), complex)
    t_base_subset = 0.0
    for i in range(n_base):  # the baseline takes one variant per call
        scalars = {k: float(x[i]) for k, x in var.items()}
        t, (vals, _) = best_time(
            lambda scalars=scalars: model.calc_eigen(v=speeds, **scalars), baseline_repeats
        )
        t_base_subset += t
        base[i] = vals
    t_base = t_base_subset * n_variants / n_base
    how = f"one calc_eigen(v=speeds, **scalars) per variant, best of {baseline_repeats}, summed"
    if n_base < n_variants:
        note = (
            f"EXTRAPOLATED x{n_variants / n_base:g} from {n_base} of {n_variants} variants "
            f"({t_base_subset:.2f} s measured); {how}"
        )
    else:
        note = f"all variants measured; {how}"
    note += "; computes eigenvectors too"
    return CaseResult(
        case=f"{n_speeds:,} speeds x {n_variants:,} variants ({len(var)} parameters +-5 %), "
        "eigenvalues only",
        points=n_speeds * n_variants,
        ours=t_ours,
        baseline=t_base,
        max_abs_diff=max_abs_sorted_diff(ours.eigenvalues[:n_base], base),
        compared_points=n_base * n_speeds,
        baseline_note=note,
        extras={"ours_lapack_path": t_lapack},
    )


def alternative_baseline_per_variant(
    vehicle: st.BenchmarkParameters, n_speeds: int = 1_000, n_variants: int = 3
) -> float:
    """Seconds per variant of the baseline called once with all overrides and ``v`` flattened
    to equal-length arrays (``n_speeds * n_variants`` points), for comparison with the per-variant
    usage above."""
    speeds = np.linspace(-10.0, 10.0, n_speeds)
    var = parameter_variants(vehicle, n_variants)
    flat = {k: np.repeat(x, n_speeds) for k, x in var.items()}
    model = baseline_model(vehicle)
    t, _ = best_time(lambda: model.calc_eigen(v=np.tile(speeds, n_variants), **flat), 1)
    return t / n_variants


#: goals (issue: eigenvalues at least 200x BicycleParameters on 10,000 speeds)
GOAL_EIGENVALUES = 200.0
GOAL_OTHER = 20.0
ACCURACY = 1e-11  # largest acceptable |difference| of sorted eigenvalues


def cases(quick: bool = False) -> list[dict[str, Any]]:
    """The table's rows: 10,000 speeds eigenvalues only and with eigenvectors, and the
    variant grid (1,000 speeds x 1,000 variants; baseline timed on 20 variants, scaled)."""
    import bicycleparameters

    from bench_common import case

    bike = st.load_vehicle("benchmark")
    n1, n2s, n2v, nb = (10_000, 1_000, 1_000, 20) if not quick else (2_000, 200, 100, 5)
    base = f"bicycleparameters {bicycleparameters.__version__} Meijaard2007Model.calc_eigen"
    out = []
    for r, goal in zip(case_speed_sweep(bike, n1, repeats=15, baseline_repeats=3),
                       (GOAL_EIGENVALUES, GOAL_OTHER), strict=True):  # fmt: skip
        accurate = r.max_abs_diff <= ACCURACY
        note = (f"max |d lambda| {r.max_abs_diff:.1e} (sorted); {r.baseline_note}; "
                f"singletrack's LAPACK path {r.extras['ours_lapack_path'] * 1e3:.1f} ms")  # fmt: skip
        if "ref_err_ours" in r.extras:
            note += (f"; error against long double: singletrack {r.extras['ref_err_ours']:.1e}, "
                     f"baseline {r.extras['ref_err_baseline']:.1e}")  # fmt: skip
        if r.ratio < goal:
            note += ("; missed: the time is about 200 whole-array numpy operations on 10,000 "
                     "elements (quartic, mode naming), at the machine's memory bandwidth; the "
                     "ratio varies with the load of this shared 2-core machine")  # fmt: skip
        out.append(case(r.case, r.ours, base, r.baseline, f">= {goal:g}x, |d lambda| <= "
                        f"{ACCURACY:g}", r.ratio >= goal and accurate, note))  # fmt: skip
    r = case_variant_grid(bike, n2s, n2v, baseline_variants=nb, baseline_repeats=1)
    out.append(case(r.case, r.ours, base, r.baseline, f">= {GOAL_OTHER:g}x",
                    r.ratio >= GOAL_OTHER and r.max_abs_diff <= 1e-10,
                    f"max |d lambda| {r.max_abs_diff:.1e}; {r.baseline_note}"))  # fmt: skip
    return out

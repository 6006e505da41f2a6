"""Random valid designs around the benchmark bicycle (Meijaard et al. 2007, Table 1)."""

from __future__ import annotations

import numpy as np

from singletrack import load_vehicle
from singletrack.sweep.designs import physical_designs
from singletrack.vehicles.parameters import BENCHMARK_PARAMETER_NAMES

# each body's inertias share one factor (so the tensor stays physical); the rest vary alone
GROUPS = {
    "IR": ("IRxx", "IRyy"),
    "IF": ("IFxx", "IFyy"),
    "IB": ("IBxx", "IByy", "IBzz", "IBxz"),
    "IH": ("IHxx", "IHyy", "IHzz", "IHxz"),
}


def random_designs(n: int, seed: int, spread: float = 0.3) -> dict[str, np.ndarray]:
    """Each parameter (g fixed; each body's inertia tensor as one) scaled by an independent
    factor in [1 - spread, 1 + spread]; non-physical draws are dropped."""
    base = load_vehicle("benchmark")
    rng = np.random.default_rng(seed)
    factor = {g: rng.uniform(1 - spread, 1 + spread, n) for g in GROUPS}
    p = {}
    for k in BENCHMARK_PARAMETER_NAMES:
        group = next((g for g, ks in GROUPS.items() if k in ks), None)
        if k == "g":
            f = np.ones(n)
        elif group:
            f = factor[group]
        else:
            f = rng.uniform(1 - spread, 1 + spread, n)
        p[k] = base[k] * f
    ok, _ = physical_designs(p)
    return {k: v[ok] for k, v in p.items()}

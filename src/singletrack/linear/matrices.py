"""The linearised Carvallo-Whipple equations of Meijaard et al. (2007), Eq. (5.3)-(5.4).

    M q'' + v C1 q' + (g K0 + v^2 K2) q = f,   q = [phi, delta],   f = [T_phi, T_delta]

phi is the rear-frame roll (lean) angle, delta the steer angle, v the forward speed of the rear
contact point, T_phi an applied roll torque and T_delta the rider's steer torque. Axes are those
of the benchmark (x forward, y right, z down): positive phi leans to the right, positive delta
steers right. A negative v runs the bicycle backwards, which makes it rear-steered.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from singletrack.vehicles.derived import derived_quantities
from singletrack.vehicles.parameters import BenchmarkParameters

__all__ = ["BenchmarkMatrices", "benchmark_matrices"]


@dataclasses.dataclass(frozen=True)
class BenchmarkMatrices:
    """M, C1, K0, K2 (each shape ``(..., 2, 2)``) and g (shape ``(...)``) of a bicycle or a stack
    of bicycles (one per parameter-override combination)."""

    M: np.ndarray
    C1: np.ndarray
    K0: np.ndarray
    K2: np.ndarray
    g: np.ndarray

    @property
    def shape(self) -> tuple[int, ...]:
        """The parameter-stack shape (``()`` for one bicycle)."""
        return self.M.shape[:-2]

    def dynamic_stiffness(self, speeds: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M, v C1, g K0 + v^2 K2) broadcast against ``speeds`` (speed axes last-but-two).

        The result's leading shape is ``broadcast(self.shape, shape(speeds))``.
        """
        v = np.asarray(speeds, float)[..., None, None]
        g = self.g[..., None, None]
        M = np.broadcast_to(self.M, np.broadcast_shapes(self.M.shape, v.shape))
        return M, v * self.C1, g * self.K0 + v**2 * self.K2


def benchmark_matrices(vehicle: BenchmarkParameters, **overrides: Any) -> BenchmarkMatrices:
    """Build M, C1, K0, K2 from the 25 parameters (Meijaard et al. 2007, Appendix A).

    Any parameter may be overridden by an array; all arrays broadcast together and the result
    is a stack of matrices of that shape.

    Examples
    --------
    >>> from singletrack.vehicles import load_vehicle
    >>> m = benchmark_matrices(load_vehicle("benchmark"))
    >>> m.M.round(8)
    array([[80.81722   ,  2.31941332],
           [ 2.31941332,  0.29784188]])
    >>> benchmark_matrices(load_vehicle("benchmark"), w=[1.0, 1.1]).shape
    (2,)
    """
    if not isinstance(vehicle, BenchmarkParameters):
        from singletrack.vehicles.library import as_benchmark

        vehicle = as_benchmark(vehicle, "the linear model")
    p = vehicle.with_overrides(**overrides)
    d = derived_quantities(p)
    lam, w, g = p["lam"], p["w"], p["g"]
    sl, cl = np.sin(lam), np.cos(lam)
    mu, ST, SF, SA = d["mu"], d["ST"], d["SF"], d["SA"]
    mT, zT, ITxz, ITzz = d["mT"], d["zT"], d["ITxz"], d["ITzz"]
    zero = np.zeros_like(w)

    M = _stack(
        d["ITxx"],
        d["IAlx"] + mu * ITxz,
        d["IAlx"] + mu * ITxz,
        d["IAll"] + 2 * mu * d["IAlz"] + mu**2 * ITzz,
    )
    K0 = _stack(mT * zT, -SA, -SA, -SA * sl)
    K2 = _stack(zero, (ST - mT * zT) / w * cl, zero, (SA + SF * sl) / w * cl)
    C1 = _stack(
        zero,
        mu * ST + SF * cl + ITxz / w * cl - mu * mT * zT,
        -(mu * ST + SF * cl),
        d["IAlz"] / w * cl + mu * (SA + ITzz / w * cl),
    )
    return BenchmarkMatrices(M=M, C1=C1, K0=K0, K2=K2, g=np.asarray(g, float))


def _stack(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> np.ndarray:
    return np.stack([np.stack([a, b], -1), np.stack([c, d], -1)], -2)

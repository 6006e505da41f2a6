"""Routh-Hurwitz classification of the benchmark model against eigenvalues.

Reference: the eigenvalues of the state matrix A(v) (numpy/LAPACK), an independent computation
of the same model (Meijaard et al. 2007, Eq. 5.3). Tolerance: the two must agree on the number
of eigenvalues with a positive real part at every point except where an eigenvalue's real part is
within 1e-9 of the largest eigenvalue modulus from the imaginary axis (there rounding may decide
either way; no such point occurs in these sets, which the tests also report). The 10^6-design
run is in benchmarks/bench_sweep.py.
"""

from __future__ import annotations

import numpy as np
import pytest

from singletrack import benchmark_matrices, critical_speeds, load_vehicle
from singletrack.linear import characteristic_coefficients
from singletrack.linear.matrices import BenchmarkMatrices
from singletrack.linear.routh_hurwitz import (
    boundary_speeds,
    hurwitz_stable,
    quartic_coefficients,
    routh_unstable_count,
    unstable_counts,
)
from singletrack.linear.statespace import state_space

from .helpers import random_designs

TOL = 1e-9


def _matrices(p):
    return benchmark_matrices(load_vehicle("benchmark"), **p)


def _one(m: BenchmarkMatrices, i: int) -> BenchmarkMatrices:
    return BenchmarkMatrices(M=m.M[i], C1=m.C1[i], K0=m.K0[i], K2=m.K2[i], g=m.g[i])


def _eig_counts(m, v):
    A, _ = state_space(m, v)
    lam = np.linalg.eigvals(A)
    scale = np.abs(lam).max(-1)
    ambiguous = (np.abs(lam.real) <= TOL * scale[..., None]).any(-1)
    return (lam.real > 0).sum(-1), ambiguous


def test_coefficients_match_polynomial_product():
    """The nine constants reproduce critical.characteristic_coefficients (a 2-D polynomial
    product of the matrix entries), at several speeds, for 20 random designs."""
    p = random_designs(40, seed=3)
    m = _matrices(p)
    q = quartic_coefficients(m)
    v = np.array([-7.0, -1.0, 0.5, 3.0, 12.0])
    got = np.stack(q.at(v)[::-1], -1)  # a0..a4
    for i in range(20):
        polys = characteristic_coefficients(_one(m, i))
        want = np.stack([np.broadcast_to(P(v), v.shape) for P in polys], -1)
        np.testing.assert_allclose(got[i], want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


def test_counts_agree_with_eigenvalues_on_random_designs():
    p = random_designs(4000, seed=1)
    n = p["w"].size
    assert n > 2500
    v = np.linspace(-15.0, 15.0, 61)
    m = _matrices(p)
    counts = unstable_counts(quartic_coefficients(m), v)
    ref, ambiguous = _eig_counts(m, v)
    bad = (counts != ref) & ~ambiguous
    assert bad.sum() == 0, f"{bad.sum()} disagreements of {counts.size}"
    assert ambiguous.sum() <= 61 * n // 1000  # only v = 0 style points, if any
    # every class occurs, so the comparison is not trivial
    assert set(np.unique(counts[~ambiguous]).tolist()) >= {0, 1, 2, 3, 4}
    # the Lienard-Chipart test is the count's zero
    a = quartic_coefficients(m).at(v)
    np.testing.assert_array_equal(hurwitz_stable(*a), counts == 0)
    np.testing.assert_array_equal(routh_unstable_count(*a), counts)


def _coeffs_elementwise(q, v):
    """(a4..a0) with one speed per design."""
    e = [np.asarray(x, float) for x in (q.e4, q.e3, q.e20, q.e22, q.e11, q.e13, q.e00, q.e02,
                                        q.e04)]
    e4, e3, e20, e22, e11, e13, e00, e02, e04 = e
    u = v * v
    return e4, e3 * v, e20 + e22 * u, (e11 + e13 * u) * v, e00 + (e02 + e04 * u) * u


def _state_matrix(m, v):
    """A(v) of each design at its own speed (Meijaard et al. 2007, Eq. 5.3 in first order)."""
    vv = v[:, None, None]
    K = m.g[:, None, None] * m.K0 + vv**2 * m.K2
    Minv = np.linalg.inv(m.M)
    A = np.zeros((v.size, 4, 4))
    A[:, :2, 2:] = np.eye(2)
    A[:, 2:, :2] = -Minv @ K
    A[:, 2:, 2:] = -Minv @ (vv * m.C1)
    return A


def test_counts_agree_next_to_the_boundaries():
    """Speeds a relative 1e-7 either side of every weave and capsize speed, forward and
    backward: the count changes by 2 across a Hopf speed and by 1 across a capsize speed, and
    matches the eigenvalues there."""
    p = random_designs(600, seed=2)
    m = _matrices(p)
    q = quartic_coefficients(m)
    cap, hopf, _ = boundary_speeds(q)
    checked = 0
    for speeds, jump in ((cap, 1), (hopf, 2)):
        for k in range(speeds.shape[1]):
            idx = np.nonzero(np.isfinite(speeds[:, k]) & (speeds[:, k] > 0.05))[0]
            if idx.size == 0:
                continue
            ms = _matrices({kk: vv[idx] for kk, vv in p.items()})
            qs = quartic_coefficients(ms)
            for sign in (1.0, -1.0):
                got, ref = [], []
                for f in (1 - 1e-7, 1 + 1e-7):
                    v = sign * f * speeds[idx, k]
                    got.append(routh_unstable_count(*_coeffs_elementwise(qs, v)))
                    ref.append((np.linalg.eigvals(_state_matrix(ms, v)).real > 0).sum(-1))
                got, ref = np.stack(got, -1), np.stack(ref, -1)
                np.testing.assert_array_equal(got, ref)
                assert np.all(np.abs(got[:, 0] - got[:, 1]) == jump)
                checked += idx.size
    assert checked > 1000


def test_boundary_speeds_match_critical_speeds():
    """Closed-form (in v^2) boundaries vs critical_speeds' polynomial roots, 30 designs."""
    p = random_designs(60, seed=4)
    m = _matrices(p)
    cap, hopf, freq = boundary_speeds(quartic_coefficients(m))
    for i in range(30):
        cs = critical_speeds(_one(m, i), (0.0, 50.0))
        want_w = np.array(cs.weave)
        got_w = hopf[i][np.isfinite(hopf[i]) & (hopf[i] <= 50)]
        np.testing.assert_allclose(got_w, want_w, rtol=1e-9)
        np.testing.assert_allclose(freq[i][: got_w.size], cs.weave_frequency, rtol=1e-8)
        got_c = cap[i][np.isfinite(cap[i]) & (cap[i] <= 50)]
        np.testing.assert_allclose(got_c, np.array(cs.capsize), rtol=1e-9)


def test_benchmark_published_speeds():
    """Meijaard et al. (2007), Sec. 7 / Table 2: weave 4.292382 m/s, capsize 6.024262 m/s."""
    cap, hopf, _ = boundary_speeds(quartic_coefficients(_matrices({})))
    assert abs(hopf[0] - 4.292382) < 1e-6
    assert abs(cap[0] - 6.024262) < 1e-6


@pytest.mark.parametrize("seed", [5, 6])
def test_speed_reversal_symmetry(seed):
    """lambda(-v) = -lambda(v) (Meijaard et al. 2007): count(-v) = 4 - count(v)."""
    p = random_designs(300, seed=seed)
    q = quartic_coefficients(_matrices(p))
    v = np.linspace(0.1, 20.0, 50)
    np.testing.assert_array_equal(unstable_counts(q, -v), 4 - unstable_counts(q, v))


def test_zero_speed_uses_the_roots():
    """At v = 0 (a3 = a1 = 0) the benchmark's eigenvalues are +-3.13, +-5.53 (real): 2 unstable."""
    q = quartic_coefficients(_matrices({}))
    assert unstable_counts(q, [0.0]).tolist() == [2]

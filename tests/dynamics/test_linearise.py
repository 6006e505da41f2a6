"""(a) The nonlinear no-slip model, linearised about upright straight running, against the
linear benchmark model of Meijaard et al. (2007): M, C1, K0, K2 (Eq. 5.5-5.6) and Table 2's
eigenvalues; and (d) steady turns against the independent steady-cornering trim."""

from __future__ import annotations

import numpy as np
import pytest

from singletrack.dynamics import benchmark_matrices_nonlinear, steady_turn, whipple_model
from singletrack.dynamics.linearise import linearise, reduced_derivative, straight_running
from singletrack.dynamics.stability import stability_map
from singletrack.linear import benchmark_matrices
from singletrack.linear.published import EIGENVALUES, MATRICES, SPEEDS
from singletrack.vehicles import builtin_vehicles, load_vehicle

# every measured or constructed bicycle with rolling wheels; the two-mass-skate (tms) has
# wheels of zero radius and no mass, which the nonlinear rolling model cannot take
BICYCLES = [n for n in builtin_vehicles("benchmark") if n != "tms"]


def _rel(ours, ref):
    return np.max(np.abs(ours - ref)) / np.max(np.abs(ref))


@pytest.mark.parametrize("name", ["M", "C1", "K0", "K2"])
def test_benchmark_matrices_published(name):
    """Meijaard et al. (2007) Eq. (5.5)-(5.6) from the nonlinear equations, to 1e-8 relative
    (entry by entry, structural zeros to 1e-12 of the matrix's size)."""
    ours = benchmark_matrices_nonlinear(whipple_model("benchmark"))[name]
    ref = MATRICES[name]
    nz = ref != 0
    assert np.max(np.abs(ours[nz] - ref[nz]) / np.abs(ref[nz])) < 1e-8
    assert np.all(np.abs(ours[~nz]) < 1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("bike", BICYCLES)
def test_every_bicycle_matrices(bike):
    """Every built-in bicycle: the nonlinear model's linearisation equals the Appendix A
    formulas of Meijaard et al. (2007) (singletrack.linear) to 1e-8 relative."""
    p = load_vehicle(bike)
    ours = benchmark_matrices_nonlinear(whipple_model(p))
    ref = benchmark_matrices(p)
    for name in ("M", "C1", "K0", "K2"):
        assert _rel(ours[name], getattr(ref, name)) < 1e-8, name


def test_table2_eigenvalues():
    """Meijaard et al. (2007) Table 2: the four eigenvalues at 0..10 m/s to 1e-8 (relative to
    each eigenvalue's modulus), named weave, weave, capsize, castor."""
    m = stability_map("benchmark", SPEEDS)
    ev = m.eigenvalues[0]
    assert np.all(m.status == "ok")
    err = np.abs(ev - EIGENVALUES) / np.abs(EIGENVALUES)
    assert err.max() < 1e-8
    assert m.jacobian_error.max() < 1e-9


def test_reversed_speed_symmetry():
    """lambda(-v) = -lambda(v) for the Whipple model (time reversal of a conservative,
    reversible system): the nonlinear linearisation at -v against +v."""
    model = whipple_model("benchmark")
    v = np.array([2.0, 5.0, 8.0])
    A1, _, _ = linearise(model, straight_running(model, v).z, np.zeros(3))
    A2, _, _ = linearise(model, straight_running(model, -v).z, np.zeros(3))
    l1 = np.sort_complex(np.linalg.eigvals(A1[:, :4, :4]))
    l2 = np.sort_complex(-np.linalg.eigvals(A2[:, :4, :4]))
    assert np.max(np.abs(l1 - l2)) < 1e-9


def test_crown_radius_linearisation_changes_only_k():
    """Toroidal tyres: upright, a crown radius leaves the mass matrix unchanged (the bodies'
    configuration is the same) and changes the stiffness (the contact moves across the crown
    with roll); with rho -> 0 it returns to the knife edge continuously."""
    bike = load_vehicle("benchmark")
    knife = benchmark_matrices_nonlinear(whipple_model(bike))
    torus = benchmark_matrices_nonlinear(whipple_model(bike, rhoR=0.03, rhoF=0.03))
    tiny = benchmark_matrices_nonlinear(whipple_model(bike, rhoR=1e-9, rhoF=1e-9))
    assert _rel(torus["M"], knife["M"]) < 1e-13
    assert _rel(torus["K0"], knife["K0"]) > 1e-3
    assert _rel(tiny["K0"], knife["K0"]) < 1e-7


def test_vectorised_over_parameters():
    """Array overrides broadcast: a stack of wheelbases gives the stack of linear matrices."""
    bike = load_vehicle("benchmark")
    w = np.array([0.9, 1.02, 1.2])
    ours = benchmark_matrices_nonlinear(whipple_model(bike, w=w))
    ref = benchmark_matrices(bike, w=w)
    assert ours["K2"].shape == (3, 2, 2)
    for name in ("M", "C1", "K0", "K2"):
        assert _rel(ours[name], getattr(ref, name)) < 1e-8


@pytest.mark.parametrize("vehicle", ["benchmark", "sharp-limebeer-tourer"])
def test_trim_points_are_equilibria(vehicle):
    """(d) The steady-cornering trim (singletrack.steady.trim: whole-vehicle force and moment
    balance in a rotating frame, an independent formulation) with no-slip tyres and no aero
    gives states whose accelerations in these equations of motion vanish to round-off, and the
    steady turn solved here has the trim's steer, pitch and steer torque."""
    from singletrack.steady.trim import trim
    from singletrack.tyres.contact import NoSlipContact
    from singletrack.vehicles.cornering import load_cornering_vehicle

    veh = load_cornering_vehicle(vehicle).replace(
        rear_tyre=NoSlipContact(), front_tyre=NoSlipContact(), aero=None
    )
    r = trim(veh, [4.0, 6.0, 20.0], roll=np.radians([-10.0, -30.0, 25.0]))
    assert np.all(r.status == "converged")
    model = whipple_model(veh)
    # the trim's state, converted from ISO: roll keeps its sign, steer flips
    eq = steady_turn(model, r.speed_rear_contact, r.roll)
    z = eq.z.copy()
    z[..., 1] = -r.steer
    f = reduced_derivative(model, z, np.stack([-r.steer_torque, 0 * r.roll, 0 * r.roll], -1))
    scale = np.abs(z[..., 4]) ** 2 + 1
    assert np.max(np.abs(f[..., 2:]) / scale[..., None]) < 1e-10
    assert np.max(np.abs(-z[..., 1] - r.steer)) < 1e-10
    assert np.max(np.abs(eq.z[..., 1] + r.steer)) < 1e-9
    assert np.max(np.abs(-eq.torques[..., 0] - r.steer_torque) / (1 + np.abs(r.steer_torque))) < 1e-9
    assert np.max(np.abs(-eq.pitch - r.pitch)) < 1e-10
    assert np.max(np.abs(eq.torques[..., 1])) < 1e-9  # no drive torque holds a no-slip turn


def test_hands_free_turns_leave_straight_running_at_the_capsize_speed():
    """(g, in part) Basu-Mandal, Chatterjee & Papadopoulos (2007): the hands-free circular
    motions of the benchmark start 'from capsize bifurcation off straight-line motion'. The
    hands-free steady turn's speed tends to Meijaard et al. (2007) Table 2's capsize speed
    6.02426201538837 m/s as the roll goes to zero, quadratically in the roll (the family is
    symmetric in the turn's direction); near the bifurcation the turn is unstable (its
    capsize-like eigenvalue is small and positive) and the branch bends to lower speeds."""
    from singletrack.dynamics.linearise import hands_free_speed
    from singletrack.linear.published import CRITICAL_SPEEDS

    model = whipple_model("benchmark")
    vc = CRITICAL_SPEEDS["capsize"]
    errors = []
    for deg in (2.0, 1.0, 0.5):
        v = hands_free_speed(model, np.radians(-deg), 5.0, 7.0)
        errors.append(v - vc)
        right = hands_free_speed(model, np.radians(deg), 5.0, 7.0)
        assert abs(right - v) < 1e-9  # mirror symmetry
    errors = np.array(errors)
    assert np.all(errors < 0)
    assert abs(errors[-1]) < 3e-4
    assert np.allclose(errors[:-1] / errors[1:], 4.0, rtol=0.01)
    m = stability_map(model, [hands_free_speed(model, np.radians(-1.0), 5.0, 7.0)], np.radians([-1.0]))
    assert abs(m.steer_torque[0, 0]) < 1e-12
    assert 0 < m.eigenvalues[0, 0, 2].real < 1e-3

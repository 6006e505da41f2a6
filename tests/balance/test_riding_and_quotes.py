"""Closed-loop riding strategies and Coller's (2025) quoted numbers."""

import numpy as np
import pytest

from singletrack.balance.carriage import PAPER_EZRSB, PAPER_RSB1
from singletrack.balance.controllability import transformed_state_space
from singletrack.balance.quotes import coller2025_quotes
from singletrack.balance.riding import lqr_rider, ride
from singletrack.errors import ParameterError


def test_lqr_gains_stabilise_the_linear_model_at_design_speed():
    for c, v in ((PAPER_EZRSB, 1.5), (PAPER_RSB1, 1.1), (PAPER_RSB1, 3.5)):
        K = lqr_rider(c, v, "rear")
        A, B = transformed_state_space(c, v, "rear")
        assert np.linalg.eigvals(A - B @ K).real.max() < 0


def test_ride_fast_works_on_ezrsb_and_fails_on_rsb1():
    # Coller (2025): "Ride fast" works for EZRSB (crossover 0.39 m/s) ...
    ez = ride(PAPER_EZRSB, 1.5, lqr_rider(PAPER_EZRSB, 1.5, "rear"), "rear")
    assert ez.upright
    # ... but RSB1 cannot be pushed beyond its 2.08 m/s crossover: the same strategy (designed
    # for 2.6 m/s, where b_u = 0.06 as for EZRSB at 1.1 m/s) ridden at 1.5 m/s falls
    rsb = ride(PAPER_RSB1, 1.5, lqr_rider(PAPER_RSB1, 2.6, "rear"), "rear")
    assert not rsb.upright and rsb.reason.startswith("fell")


def test_ride_slowly_exploiting_swing_out_holds_rsb1_near_1_1():
    K = lqr_rider(PAPER_RSB1, 1.1, "rear")
    r = ride(PAPER_RSB1, 1.1, K, "rear", initial_lean=np.radians(3))
    assert r.upright
    # leaning right (theta > 0), the rider first steers left (delta > 0): away from the lean
    first = np.argmax(np.abs(r.steer) > np.radians(1))
    assert r.steer[first] > 0
    assert np.abs(r.steer_rate).max() <= 3.0 + 1e-12  # the handlebar-rate limit holds


def test_ride_validates_its_inputs():
    with pytest.raises(ParameterError):
        ride(PAPER_RSB1, -1.0, np.zeros(3), "rear")


def test_quotes_that_follow_and_those_that_do_not():
    # Coller's (2025) numbers against its own Eq. (23)-(24): all follow but three, which the
    # reproduction notes explain (the paper divided by rounded crossover speeds; and 0.045
    # printed as 0.04)
    failing = {q.text for q in coller2025_quotes() if not q.follows}
    assert failing == {
        "EZRSB: 1.1 m/s 'about 2.75 times larger than the crossover speed'",
        "EZRSB at 2.1 m/s: z/p = 5.25",
        "EZRSB at 2.1 m/s: b_u 'about 0.41'",
        "RSB1 speed for z/p = 2.75: 5.8 m/s",
        "RSB1 at 0.7 m/s: |b_u| = 0.04",
    }
    by_text = {q.text: q for q in coller2025_quotes()}
    assert by_text["RSB1 speed for z/p = 2.75: 5.8 m/s"].computed == pytest.approx(
        2.75 * 2.0843, abs=1e-3
    )
    assert pytest.approx(2.75) == 1.1 / 0.4  # the paper's arithmetic with the rounded 0.4 m/s
    assert pytest.approx(5.25) == 2.1 / 0.4
    # Eq. (24) for the rear-steered carriage typed out: b_u = (v^2 - v v_cr) / (2 g beta), with
    # EZRSB's v_cr = 0.2 * 0.62 * sqrt(94 * 9.81 * 0.861 / 80.8); 0.41 would need v = 2.44 m/s
    v_cr = 0.2 * 0.62 * np.sqrt(94 * 9.81 * 0.861 / 80.8)
    b = by_text["EZRSB at 2.1 m/s: b_u 'about 0.41'"].computed
    assert b == pytest.approx((2.1**2 - 2.1 * v_cr) / (2 * 9.81 * 0.62), rel=1e-12)
    assert b == pytest.approx(0.2954, abs=5e-4)

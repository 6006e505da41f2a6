"""The committed generated code is what the sympy derivation produces (slow: the derivation and
common-subexpression elimination take minutes)."""

from __future__ import annotations

import pytest


@pytest.mark.slow
def test_generated_code_is_current():
    pytest.importorskip("sympy", reason="sympy (the dev/test extra) regenerates the code")
    from singletrack.dynamics.derive import GENERATED_PATH, generated_source

    assert generated_source() == GENERATED_PATH.read_text(encoding="utf-8")


def test_generated_rear_vertical_constraint_is_identically_zero():
    """The rear contact's vertical no-slip condition holds identically with the coordinates
    chosen (the rear contact point is a coordinate): the derivation's symbolic check."""
    import numpy as np

    from singletrack.dynamics import whipple_model

    k = whipple_model("benchmark", rhoR=0.02).kinematics(np.array([[0.3, 0.01, -0.4], [1.0, 0.2, 1.1]]))
    assert np.all(k["rear_contact_z_check"] == 0.0)

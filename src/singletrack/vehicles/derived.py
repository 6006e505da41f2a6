"""Derived quantities of a benchmark parameter set (Meijaard et al. 2007, Appendix A).

Everything here is vectorised: pass the dict of (possibly array) parameters returned by
:meth:`BenchmarkParameters.with_overrides` and every quantity broadcasts. Axes as in
:mod:`singletrack.vehicles.parameters` (z down).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["derived_quantities"]


def derived_quantities(p: Mapping[str, Any] | Any) -> dict[str, np.ndarray]:
    """Total and steer-assembly properties of Meijaard et al. (2007), Eqs (A1)-(A23).

    Parameters
    ----------
    p : BenchmarkParameters or mapping of parameter name to float or array

    Returns
    -------
    dict
        ``mT, xT, zT, ITxx, ITxz, ITzz`` (whole bicycle about the rear contact point),
        ``mA, xA, zA, IAxx, IAxz, IAzz, uA, IAll, IAlx, IAlz`` (front assembly H+F and its
        steer-axis properties), ``mu`` (= c cos(lam)/w), ``SR, SF, ST, SA`` (gyrostatic and
        static coefficients), plus ``head_angle`` (pi/2 - lam, rad), ``mechanical_trail``
        (c cos(lam), m) and ``h`` (= -zT, total mass-centre height, m).

    Examples
    --------
    >>> from singletrack.vehicles import load_vehicle
    >>> d = derived_quantities(load_vehicle("benchmark"))
    >>> round(float(d["mT"]), 6), round(float(d["zT"] * d["mT"]), 6)
    (94.0, -80.95)
    """
    if hasattr(p, "values") and not isinstance(p, Mapping):
        p = p.values
    q = {k: np.asarray(v, float) for k, v in p.items()}
    w, c, lam = q["w"], q["c"], q["lam"]
    rR, mR, rF, mF = q["rR"], q["mR"], q["rF"], q["mF"]
    xB, zB, mB, xH, zH, mH = q["xB"], q["zB"], q["mB"], q["xH"], q["zH"], q["mH"]
    sl, cl = np.sin(lam), np.cos(lam)

    mT = mR + mB + mH + mF
    xT = (xB * mB + xH * mH + w * mF) / mT
    zT = (-rR * mR + zB * mB + zH * mH - rF * mF) / mT
    ITxx = (
        q["IRxx"]
        + q["IBxx"]
        + q["IHxx"]
        + q["IFxx"]
        + mR * rR**2
        + mB * zB**2
        + mH * zH**2
        + mF * rF**2
    )
    ITxz = q["IBxz"] + q["IHxz"] - mB * xB * zB - mH * xH * zH + mF * w * rF
    IRzz, IFzz = q["IRxx"], q["IFxx"]
    ITzz = IRzz + q["IBzz"] + q["IHzz"] + IFzz + mB * xB**2 + mH * xH**2 + mF * w**2

    mA = mH + mF
    # a massless front assembly (Coller (2025) A4) has no mass centre: put it on the steer axis at
    # the ground, so that u_A = 0 and its static and inertial terms vanish
    massless = mA == 0
    safe_mA = np.where(massless, 1.0, mA)
    xA = np.where(massless, w + c, (xH * mH + w * mF) / safe_mA)
    zA = np.where(massless, 0.0, (zH * mH - rF * mF) / safe_mA)
    IAxx = q["IHxx"] + q["IFxx"] + mH * (zH - zA) ** 2 + mF * (rF + zA) ** 2
    IAxz = q["IHxz"] - mH * (xH - xA) * (zH - zA) + mF * (w - xA) * (rF + zA)
    IAzz = q["IHzz"] + IFzz + mH * (xH - xA) ** 2 + mF * (w - xA) ** 2
    uA = (xA - w - c) * cl - zA * sl
    IAll = mA * uA**2 + IAxx * sl**2 + 2 * IAxz * sl * cl + IAzz * cl**2
    IAlx = -mA * uA * zA + IAxx * sl + IAxz * cl
    IAlz = mA * uA * xA + IAxz * sl + IAzz * cl
    mu = c / w * cl
    # a wheel without spin inertia has no gyroscopic term even at zero radius (two-mass-skate)
    SR = np.where(q["IRyy"] == 0, 0.0, q["IRyy"] / np.where(rR == 0, 1.0, rR))
    SF = np.where(q["IFyy"] == 0, 0.0, q["IFyy"] / np.where(rF == 0, 1.0, rF))
    ST = SR + SF
    SA = mA * uA + mu * mT * xT
    return {
        "mT": mT,
        "xT": xT,
        "zT": zT,
        "h": -zT,
        "ITxx": ITxx,
        "ITxz": ITxz,
        "ITzz": ITzz,
        "mA": mA,
        "xA": xA,
        "zA": zA,
        "IAxx": IAxx,
        "IAxz": IAxz,
        "IAzz": IAzz,
        "uA": uA,
        "IAll": IAll,
        "IAlx": IAlx,
        "IAlz": IAlz,
        "mu": mu,
        "SR": SR,
        "SF": SF,
        "ST": ST,
        "SA": SA,
        "head_angle": np.pi / 2 - lam,
        "mechanical_trail": c * cl,
    }

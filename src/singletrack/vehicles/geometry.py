"""Front-end geometry of a single-track vehicle: head angle, trail, fork offset, steer kinematics.

All functions are vectorised (NumPy broadcasting), take SI lengths and angles in radians, and
name the one convention they use:

* ``steer_axis_tilt`` (epsilon, the benchmark's ``lam``): the steer axis's angle from the
  vertical, positive with the top of the axis tilted rearwards. The **head angle** is its
  complement, measured from the ground: ``head_angle = pi/2 - steer_axis_tilt``. (Cain & Perkins (2012),
  below its Eq. 16, prints "pi minus the head angle"; it is pi/2 minus the head angle.)
* ``fork_offset`` (rake, Cain & Perkins's (2012) ``l_R``): the perpendicular distance from the front axle to
  the steer axis, positive with the axle ahead of the axis.
* ``trail`` (Cain & Perkins's (2012) ``t``, the benchmark's ``c``): the ground distance from the front contact
  point forward to where the steer axis meets the ground, positive with the contact behind.
* ``mechanical_trail`` (Cain & Perkins's (2012) ``t_c``, "normal trail"): the perpendicular distance from the
  front contact point to the steer axis, ``t_c = t cos(epsilon)`` (Cain & Perkins (2012) Eq. 16).

Derivation of the trail (Cain & Perkins (2012) Fig. 9; Eq. 15 is garbled in the paper's text). Put the front
contact point at the origin, x forward, z up, a knife-edge wheel of radius ``r_f`` upright and
unsteered, so the axle is at ``(0, r_f)``. The steer axis runs up and back along
``(-sin eps, cos eps)``; its forward normal is ``n = (cos eps, sin eps)``, and it passes through
the axle moved back by the offset, ``(0, r_f) - l_R n``. It meets the ground after the distance
``s = (r_f - l_R sin eps)/cos eps`` downwards, at ``x = -l_R cos eps + s sin eps``, so::

    t   = (r_f sin(eps) - l_R) / cos(eps)        (trail)
    l_R = r_f sin(eps) - t cos(eps)              (fork offset from trail)
    t_c = t cos(eps) = r_f sin(eps) - l_R        (mechanical trail)

Cain & Perkins (2012) prints Eq. 15 as ``t = (r_f cos(pi - eps) - l_R)/sin(pi - eps)``, which is negative for
any real bicycle; with the head angle ``pi/2 - eps`` in place of ``pi - eps`` it is the form above.

Steer kinematics (Cain & Perkins (2012) Eqs 9 and 14). A rear frame rolled by ``phi`` and a front frame steered
by ``delta`` about the tilted axis, with pitch neglected (Cain & Perkins's (2012) assumption) and knife-edge
wheels. Rotating the front wheel's spin axis gives, **exactly** for that geometry::

    sin(gamma_f) = cos(delta) sin(phi) + sin(delta) sin(eps) cos(phi)           (front camber)
    tan(delta')  = sin(delta) cos(eps) / (cos(delta) cos(phi) - sin(delta) sin(eps) sin(phi))

(``delta'`` the ground steer angle: the angle, in the ground plane, between the front wheel's
heading and the rear frame's). With ``sin(delta) ~ delta``, ``cos(delta) ~ 1`` and
``tan(delta') ~ delta'`` these become the paper's Eqs 9 and 14, the **small-angle** forms::

    gamma_f = arcsin(sin(phi) + delta cos(phi) sin(eps))                       (Eq. 9)
    delta'  = delta cos(eps) / (cos(phi) - delta sin(phi) sin(eps))            (Eq. 14)

Signs: roll, steer, camber and ground steer are all positive toward the same side (the centre of
the turn, in Cain & Perkins's (2012) turn-relative convention).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from singletrack.errors import ParameterError

__all__ = [
    "fork_offset_from_trail",
    "front_camber",
    "front_camber_sine",
    "ground_steer_angle",
    "ground_steer_denominator",
    "head_angle_from_steer_axis_tilt",
    "mechanical_trail",
    "steer_axis_tilt_from_head_angle",
    "steer_from_ground_steer",
    "trail_from_fork_offset",
    "trail_from_mechanical_trail",
]


def _arr(x: Any, name: str) -> np.ndarray:
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} = {x!r}: expected a number or an array of numbers") from None
    return a


def _tilt(eps: Any) -> np.ndarray:
    e = _arr(eps, "steer_axis_tilt")
    bad = ~(np.abs(e) < np.pi / 2)
    if np.any(bad):
        shown = float(np.broadcast_to(e, bad.shape)[bad].flat[0])
        raise ParameterError(
            f"steer_axis_tilt = {shown:.6g} rad: expected a tilt in (-pi/2, pi/2) rad"
        )
    return e


def steer_axis_tilt_from_head_angle(head_angle: Any) -> np.ndarray:
    """Steer-axis tilt from the vertical, ``pi/2 - head_angle`` (both in radians).

    Examples
    --------
    >>> import numpy as np
    >>> round(float(np.degrees(steer_axis_tilt_from_head_angle(np.radians(72.0)))), 12)
    18.0
    """
    return np.pi / 2 - _arr(head_angle, "head_angle")


def head_angle_from_steer_axis_tilt(steer_axis_tilt: Any) -> np.ndarray:
    """Head angle from the ground, ``pi/2 - steer_axis_tilt`` (radians).

    Examples
    --------
    >>> import numpy as np
    >>> round(float(np.degrees(head_angle_from_steer_axis_tilt(np.pi / 10))), 12)
    72.0
    """
    return np.pi / 2 - _arr(steer_axis_tilt, "steer_axis_tilt")


def trail_from_fork_offset(wheel_radius: Any, steer_axis_tilt: Any, fork_offset: Any) -> np.ndarray:
    """Trail ``t = (r_f sin(eps) - l_R) / cos(eps)`` (Cain & Perkins (2012) Eq. 15, derived; see module).

    Parameters
    ----------
    wheel_radius : array_like
        Front wheel radius ``r_f``, m.
    steer_axis_tilt : array_like
        ``eps``, rad, in (-pi/2, pi/2).
    fork_offset : array_like
        Fork offset (rake) ``l_R``, m, positive with the axle ahead of the steer axis.

    Returns
    -------
    numpy.ndarray
        Trail, m, positive with the contact point behind the steer axis's ground point.

    Examples
    --------
    A 45-degree axis through the axle of a 1 m wheel meets the ground 1 m ahead of the contact:

    >>> import numpy as np
    >>> float(np.round(trail_from_fork_offset(1.0, np.pi / 4, 0.0), 12))
    1.0
    >>> float(np.round(trail_from_fork_offset(0.3302, np.radians(18), 0.046876), 6))
    0.058
    """
    eps = _tilt(steer_axis_tilt)
    r = _arr(wheel_radius, "wheel_radius")
    offset = _arr(fork_offset, "fork_offset")
    return (r * np.sin(eps) - offset) / np.cos(eps)


def fork_offset_from_trail(wheel_radius: Any, steer_axis_tilt: Any, trail: Any) -> np.ndarray:
    """Fork offset (rake) ``l_R = r_f sin(eps) - t cos(eps)``, the inverse of
    :func:`trail_from_fork_offset`.

    Examples
    --------
    Cain & Perkins's (2012) mountain bike (head angle 72 deg, trail 58 mm, 26 in wheels):

    >>> import numpy as np
    >>> round(float(fork_offset_from_trail(0.3302, np.radians(18.0), 0.058)), 6)
    0.046876
    """
    eps = _tilt(steer_axis_tilt)
    r = _arr(wheel_radius, "wheel_radius")
    t = _arr(trail, "trail")
    return r * np.sin(eps) - t * np.cos(eps)


def mechanical_trail(trail: Any, steer_axis_tilt: Any) -> np.ndarray:
    """Mechanical (normal) trail ``t_c = t cos(eps)`` (Cain & Perkins (2012) Eq. 16).

    Examples
    --------
    >>> import numpy as np
    >>> round(float(mechanical_trail(0.058, np.radians(18.0))), 6)
    0.055161
    """
    return _arr(trail, "trail") * np.cos(_tilt(steer_axis_tilt))


def trail_from_mechanical_trail(mechanical_trail: Any, steer_axis_tilt: Any) -> np.ndarray:
    """Trail ``t = t_c / cos(eps)``, the inverse of :func:`mechanical_trail`.

    Examples
    --------
    >>> import numpy as np
    >>> round(float(trail_from_mechanical_trail(0.08 * np.cos(np.pi / 10), np.pi / 10)), 12)
    0.08
    """
    return _arr(mechanical_trail, "mechanical_trail") / np.cos(_tilt(steer_axis_tilt))


def front_camber_sine(steer: Any, roll: Any, steer_axis_tilt: Any, exact: bool = False) -> np.ndarray:
    """``sin(gamma_f)`` of :func:`front_camber`, unchecked (a model flags ``|sin| > 1`` per point).

    Examples
    --------
    >>> round(float(front_camber_sine(0.0, 0.5, 0.3)), 12) == round(float(np.sin(0.5)), 12)
    True
    """
    d, p = _arr(steer, "steer"), _arr(roll, "roll")
    eps = _tilt(steer_axis_tilt)
    if exact:
        return np.cos(d) * np.sin(p) + np.sin(d) * np.sin(eps) * np.cos(p)
    return np.sin(p) + d * np.cos(p) * np.sin(eps)


def front_camber(steer: Any, roll: Any, steer_axis_tilt: Any, exact: bool = False) -> np.ndarray:
    """Front-wheel camber angle ``gamma_f`` (Cain & Perkins (2012) Eq. 9, or its exact form).

    ``exact=False``: ``arcsin(sin(phi) + delta cos(phi) sin(eps))`` (Eq. 9, small steer);
    ``exact=True``: ``arcsin(cos(delta) sin(phi) + sin(delta) sin(eps) cos(phi))``.

    Raises
    ------
    ParameterError
        Where the sine of the camber would exceed 1 in magnitude (no such wheel attitude); the
        steady model checks this itself and reports a per-point status instead.

    Examples
    --------
    >>> import numpy as np
    >>> eps = np.radians(18.0)
    >>> float(np.degrees(front_camber(0.0, np.radians(20.0), eps)))  # unsteered: camber = roll
    20.0
    >>> g = front_camber(np.radians([5.0, 10.0]), np.radians(20.0), eps, exact=True)
    >>> np.round(np.degrees(g), 4)
    array([21.4708, 22.7834])
    """
    s = front_camber_sine(steer, roll, steer_axis_tilt, exact)
    bad = ~(np.abs(s) <= 1)
    if np.any(bad):
        idx = tuple(int(i) for i in np.argwhere(bad)[0]) if bad.ndim else ()
        raise ParameterError(
            f"front camber at index {idx}: sin(gamma_f) = {float(s[idx]):.6g}: expected |sin| <= 1 "
            "(steer and roll give no real wheel attitude)"
        )
    return np.arcsin(s)


def ground_steer_denominator(steer: Any, roll: Any, steer_axis_tilt: Any) -> np.ndarray:
    """``cos(phi) - delta sin(phi) sin(eps)``, the denominator of Eq. 14 (it must stay positive).

    Examples
    --------
    >>> float(ground_steer_denominator(0.1, 0.0, 0.3))
    1.0
    """
    d, p = _arr(steer, "steer"), _arr(roll, "roll")
    return np.cos(p) - d * np.sin(p) * np.sin(_tilt(steer_axis_tilt))


def ground_steer_angle(
    steer: Any, roll: Any, steer_axis_tilt: Any, exact: bool = False
) -> np.ndarray:
    """Ground (kinematic) steer angle ``delta'`` (Cain & Perkins (2012) Eq. 14, or its exact form).

    ``exact=False``: ``delta cos(eps) / (cos(phi) - delta sin(phi) sin(eps))`` (Eq. 14);
    ``exact=True``: ``arctan2(sin(delta) cos(eps), cos(delta) cos(phi) - sin(delta) sin(eps)
    sin(phi))``, the angle in the ground plane between the front wheel's heading and the rear
    frame's, pitch neglected.

    Examples
    --------
    >>> import numpy as np
    >>> eps = np.radians(18.0)
    >>> round(float(np.degrees(ground_steer_angle(np.radians(5.0), 0.0, eps))), 6)
    4.755283
    >>> small = ground_steer_angle(np.radians(5.0), np.radians(25.0), eps)
    >>> exact = ground_steer_angle(np.radians(5.0), np.radians(25.0), eps, exact=True)
    >>> round(float(np.degrees(small)), 4), round(float(np.degrees(exact)), 4)
    (5.3137, 5.3121)
    """
    d, p = _arr(steer, "steer"), _arr(roll, "roll")
    eps = _tilt(steer_axis_tilt)
    if exact:
        return np.arctan2(
            np.sin(d) * np.cos(eps), np.cos(d) * np.cos(p) - np.sin(d) * np.sin(eps) * np.sin(p)
        )
    return d * np.cos(eps) / ground_steer_denominator(d, p, eps)


def steer_from_ground_steer(
    ground_steer: Any, roll: Any, steer_axis_tilt: Any, exact: bool = False
) -> np.ndarray:
    """Steer angle from the ground steer angle: the inverse of :func:`ground_steer_angle`.

    Eq. 14 solved for ``delta``: ``delta' cos(phi) / (cos(eps) + delta' sin(phi) sin(eps))``;
    the exact form is the same with ``tan`` of both angles:
    ``tan(delta) = tan(delta') cos(phi) / (cos(eps) + tan(delta') sin(eps) sin(phi))``.

    Examples
    --------
    >>> import numpy as np
    >>> eps, phi = np.radians(18.0), np.radians(25.0)
    >>> d = np.radians([1.0, 5.0, 9.0])
    >>> for exact in (False, True):
    ...     back = steer_from_ground_steer(ground_steer_angle(d, phi, eps, exact), phi, eps, exact)
    ...     print(np.allclose(back, d, rtol=0, atol=1e-15))
    True
    True
    """
    dp, p = _arr(ground_steer, "ground_steer"), _arr(roll, "roll")
    eps = _tilt(steer_axis_tilt)
    if exact:
        return np.arctan2(
            np.sin(dp) * np.cos(p), np.cos(dp) * np.cos(eps) + np.sin(dp) * np.sin(eps) * np.sin(p)
        )
    return dp * np.cos(p) / (np.cos(eps) + dp * np.sin(p) * np.sin(eps))

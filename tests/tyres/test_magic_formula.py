"""MF-MC (Evangelou 2004 sets, Pacejka 2006 sec. 11.5) and Sharp & Limebeer (2001) contact laws.

Sources, as in singletrack.tyres.magic_formula: [P] Pacejka, *Tire and Vehicle Dynamics*, 2nd
ed. (2006), sec. 11.5 (MF-MC) and sec. 4.3.2 (MF 5.2, whose combined-slip and aligning-moment
forms MF-MC keeps); [E] Evangelou, PhD thesis, Imperial College (2004), ch. 9 and app. C
(coefficients tests/data/reference/tyres/mf-mc-evangelou-2004.toml); [SEL] Sharp, Evangelou &
Limebeer, Multibody Syst. Dyn. 12 (2004) 251-283; [SL] Sharp & Limebeer, Multibody Syst. Dyn. 6
(2001) 123-142, tyre table of tests/data/reference/motorcycles/sharp-limebeer-2001-tourer.toml; [C]
singletrack.tyres.contact's axes and signs. The hand-evaluated values are computed here with
``math`` from the shared data files, following the equations printed in the module docstring.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from singletrack.errors import ParameterError
from singletrack.tyres.contact import ContactTyre
from singletrack.tyres.magic_formula import (
    MF_MC_COEFFICIENTS,
    MagicFormulaMC,
    SharpLimebeerContact,
    cornering_stiffness,
    lateral_force,
    load_mf_mc_sets,
    mf_mc,
    sharp_limebeer,
)
from singletrack.tyres.registry import TYRES, contact_tyre

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

SHARED = Path(__file__).resolve().parents[2] / "tests" / "data" / "reference"


def _shared_sets() -> dict[str, dict[str, float]]:
    """The shared MF-MC file as complete per-wheel tables (rear: front's longitudinal
    coefficients except pdx1, pdx2, as the file's comment says)."""
    raw = tomllib.loads((SHARED / "tyres" / "mf-mc-evangelou-2004.toml").read_text())
    front, rear, comb = raw["front_120_70_ZR17"], raw["rear_180_55_ZR17"], raw["combined_slip"]
    longit = ("pcx1", "pex1", "pex2", "pex3", "pex4", "pkx1", "pkx2", "pkx3")
    return {
        "front": {**front, **comb},
        "rear": {**{k: front[k] for k in longit}, **rear, **comb},
    }


SETS = _shared_sets()
TOURER = tomllib.loads((SHARED / "motorcycles" / "sharp-limebeer-2001-tourer.toml").read_text())


def _mf(b: float, e: float, x: float) -> float:
    return b * x - e * (b * x - math.atan(b * x))


def _sgn(x: float) -> float:
    return (x > 0) - (x < 0)


def mfmc_by_hand(p: dict[str, float], kappa: float, alpha: float, gamma: float, fz: float,
                 qsy1: float = 0.01) -> tuple[float, float, float, float]:  # fmt: skip
    """MF-MC at one point, term by term as printed in the module docstring ([P] 11.5, [E] app.
    C, [SEL] appendix), with R = the crown radius in Dt and Dr."""
    fz0, r, r0 = p["fzo"], p["crown_radius"], p["radius"]
    dfz = (fz - fz0) / fz0
    a, k, g = math.tan(alpha), kappa, gamma
    # longitudinal
    cx = p["pcx1"]
    dx = (p["pdx1"] + p["pdx2"] * dfz) * fz
    kxk = fz * (p["pkx1"] + p["pkx2"] * dfz) * math.exp(p["pkx3"] * dfz)
    bx = kxk / (cx * dx)
    ex = min((p["pex1"] + p["pex2"] * dfz + p["pex3"] * dfz**2) * (1 - p["pex4"] * _sgn(k)), 1)
    fx0 = dx * math.sin(cx * math.atan(_mf(bx, ex, k)))

    # lateral
    def kya_of(gg: float) -> float:
        return (p["pky1"] * fz0 * math.sin(p["pky2"] * math.atan(
            fz / ((p["pky3"] + p["pky4"] * gg**2) * fz0))) / (1 + p["pky5"] * gg**2))  # fmt: skip

    cy, dy = p["pcy1"], p["pdy1"] * fz
    by = kya_of(g) / (cy * dy)
    ey = min(p["pey1"] + p["pey2"] * g**2 + p["pey4"] * g * _sgn(a), 1)
    kyg = (p["pky6"] + p["pky7"] * dfz) * fz
    cg = p["pcy2"]
    bg = kyg / (cg * dy)
    fy0 = dy * math.sin(cy * math.atan(_mf(by, ey, a)) + cg * math.atan(_mf(bg, p["pey5"], g)))
    kya0 = kya_of(0.0)
    fy00 = dy * math.sin(cy * math.atan(_mf(kya0 / (cy * dy), p["pey1"], a)))
    # combined
    bxa = p["rbx1"] * math.cos(math.atan(p["rbx2"] * k))
    gxa = max(math.cos(p["rcx1"] * math.atan(bxa * a)), 0)
    byk = p["rby1"] * math.cos(math.atan(p["rby2"] * (abs(a) - p["rby3"])))
    gyk = max(math.cos(p["rcy1"] * math.atan(byk * k)), 0)
    # aligning
    bt = (p["qbz1"] + p["qbz2"] * dfz) * (1 + p["qbz5"] * abs(g) + p["qbz6"] * g**2)
    ct = p["qcz1"]
    dt = (
        fz * (r / fz0) * (p["qdz1"] + p["qdz2"] * dfz) * (1 + p["qdz3"] * abs(g) + p["qdz4"] * g**2)
    )
    et = (p["qez1"] + p["qez2"] * dfz + p["qez3"] * dfz**2) * (
        1 + p["qez5"] * g * (2 / math.pi) * math.atan(bt * ct * a)
    )
    keq = (kxk / kya0) * k
    a_t = math.hypot(a, keq)
    t = dt * math.cos(ct * math.atan(_mf(bt, min(et, 1), a_t))) * math.cos(alpha)
    a_r = math.hypot(a + (p["qhz3"] + p["qhz4"] * dfz) * g, keq)
    br = p["qbz9"] + p["qbz10"] * by * cy
    dr = fz * r * ((p["qdz8"] + p["qdz9"] * dfz) * g
                   + (p["qdz10"] + p["qdz11"] * dfz) * g * abs(g)) * math.cos(alpha)  # fmt: skip
    mz = -t * gyk * fy00 + dr * math.cos(math.atan(br * a_r))
    return gxa * fx0, gyk * fy0, mz, qsy1 * r0 * fz


LAWS = {"front": mf_mc("front"), "rear": mf_mc("rear")}


def test_packaged_sets_are_the_shared_file() -> None:
    """[E] Tables 9.1-9.3 as transcribed in tests/data/reference/tyres: the packaged copy is the same."""
    packaged = load_mf_mc_sets()
    for wheel, name in (("front", "front_120_70_ZR17"), ("rear", "rear_180_55_ZR17")):
        for key in MF_MC_COEFFICIENTS:
            assert packaged[name][key] == SETS[wheel][key], (wheel, key)
        law = LAWS[wheel]
        assert (law.nominal_load, law.unloaded_radius, law.crown_radius) == (
            SETS[wheel]["fzo"], SETS[wheel]["radius"], SETS[wheel]["crown_radius"])  # fmt: skip
    assert LAWS["rear"].coefficients["pdx1"] == 1.3548  # the rear's own pdx1 ([E] Table 9.1)


@pytest.mark.parametrize(
    ("wheel", "point"),
    [
        ("front", (-0.04, 0.06, 0.35, 1400.0)),  # braking, sliding right, leaning left
        ("rear", (0.03, -0.04, -0.5, 1900.0)),  # driving, sliding left, leaning right
        ("front", (0.0, 0.1, 0.0, 900.0)),  # pure slip
        ("rear", (-0.1, 0.0, 0.7, 1600.0)),  # camber and braking, no slip
    ],
)
def test_mf_mc_hand_evaluated(wheel: str, point: tuple[float, float, float, float]) -> None:
    """[P] 11.5 / [E] app. C equations evaluated with math at one point: Fx, Fy, Mz, My."""
    kappa, alpha, gamma, fz = point
    want = mfmc_by_hand(SETS[wheel], kappa, alpha, gamma, fz)
    got = LAWS[wheel].contact_forces(kappa, alpha, gamma, fz, 20.0)
    for name, w, g in zip(("Fx", "Fy", "Mz", "My"), want, (got.Fx, got.Fy, got.Mz, got.My),
                          strict=True):  # fmt: skip
        assert float(g) == pytest.approx(w, rel=1e-12, abs=1e-9), name


def test_mf_mc_pinned_values() -> None:
    """Our numbers at the nominal loads, pinned (computed by the hand evaluation above; [E]
    gives no tabulated forces): front K_ya = 18 358.7 N/rad (16.69 / rad of load), rear
    21 486.6 N/rad (13.43 / rad); zero-slip trails 11.88 mm and 23.70 mm (R = crown radius)."""
    assert float(LAWS["front"].cornering_stiffness(1100.0)) == pytest.approx(18358.69, abs=0.01)
    assert float(LAWS["rear"].cornering_stiffness(1600.0)) == pytest.approx(21486.60, abs=0.01)
    assert float(LAWS["front"].pneumatic_trail(1100.0)) == pytest.approx(0.0118776, rel=1e-9)
    assert float(LAWS["rear"].pneumatic_trail(1600.0)) == pytest.approx(0.0236979, rel=1e-9)


angles = st.floats(-0.6, 0.6, allow_nan=False)
cambers = st.floats(-0.9, 0.9, allow_nan=False)
slips = st.floats(-0.5, 0.5, allow_nan=False)
loads = st.floats(100.0, 4000.0, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(kappa=slips, alpha=angles, gamma=cambers, fz=loads, wheel=st.sampled_from(["front", "rear"]))
def test_odd_symmetry(kappa: float, alpha: float, gamma: float, fz: float, wheel: str) -> None:
    """A left-right mirror ([C]; issue 5 acceptance (e)): Fy and Mz odd in (alpha, gamma), Fx and
    My even, for both MF-MC wheels (with rby3 symmetrised) and both Sharp-Limebeer tyres."""
    for law in (LAWS[wheel], sharp_limebeer(wheel)):
        p = law.contact_forces(kappa, alpha, gamma, fz, 20.0)
        m = law.contact_forces(kappa, -alpha, -gamma, fz, 20.0)
        scale = fz
        assert float(m.Fy) == pytest.approx(-float(p.Fy), rel=1e-12, abs=1e-12 * scale)
        assert float(m.Mz) == pytest.approx(-float(p.Mz), rel=1e-12, abs=1e-12 * scale)
        assert float(m.Fx) == pytest.approx(float(p.Fx), rel=1e-12, abs=1e-12 * scale)
        assert float(m.My) == float(p.My)


@settings(max_examples=100, deadline=None)
@given(kappa=slips, alpha=angles, gamma=cambers, fz=loads)
def test_zero_forces_without_slip(kappa: float, alpha: float, gamma: float, fz: float) -> None:
    """[P] 11.5 as fitted ([E]): the sets have no shift terms (no SHx, SVx, SHy, SVy), so
    Fy = Mz = 0 at alpha = gamma = 0 for any kappa and Fx = 0 at kappa = 0 for any alpha, gamma.
    The only shift, qhz3/qhz4, moves the twisting torque's slip by a camber-proportional amount
    and vanishes with camber."""
    for law in LAWS.values():
        upright = law.contact_forces(kappa, 0.0, 0.0, fz, 20.0)
        assert float(upright.Fy) == 0.0 and float(upright.Mz) == 0.0
        assert float(law.contact_forces(0.0, alpha, gamma, fz, 20.0).Fx) == 0.0


@pytest.mark.parametrize("wheel", ["front", "rear"])
@pytest.mark.parametrize("fz", [500.0, 1100.0, 1600.0, 2500.0])
def test_small_slip_stiffnesses(wheel: str, fz: float) -> None:
    """dFy/dalpha, dFy/dgamma and dFx/dkappa at zero slip equal [P] 11.5's K_ya =
    pky1 Fz0 sin(pky2 atan(Fz/(pky3 Fz0))), K_yg = (pky6 + pky7 dfz) Fz and
    K_xk = Fz (pkx1 + pkx2 dfz) exp(pkx3 dfz), evaluated here from the coefficients."""
    p, law = SETS[wheel], LAWS[wheel]
    fz0 = p["fzo"]
    dfz = (fz - fz0) / fz0
    kya = p["pky1"] * fz0 * math.sin(p["pky2"] * math.atan(fz / (p["pky3"] * fz0)))
    kyg = (p["pky6"] + p["pky7"] * dfz) * fz
    kxk = fz * (p["pkx1"] + p["pkx2"] * dfz) * math.exp(p["pkx3"] * dfz)
    h = 1e-6
    assert float(cornering_stiffness(law, fz)) == pytest.approx(kya, rel=1e-6)
    assert float(law.cornering_stiffness(fz)) == pytest.approx(kya, rel=1e-12)
    dfy_dg = law.lateral_force(0.0, [-h, h], fz)
    assert float(np.diff(dfy_dg)[0] / (2 * h)) == pytest.approx(kyg, rel=1e-6)
    assert float(law.camber_stiffness(fz)) == pytest.approx(kyg, rel=1e-12)
    fx = law.contact_forces([-h, h], 0.0, 0.0, fz, 20.0).Fx
    assert float(np.diff(fx)[0] / (2 * h)) == pytest.approx(kxk, rel=1e-6)
    assert float(law.longitudinal_stiffness(fz)) == pytest.approx(kxk, rel=1e-12)


@pytest.mark.parametrize("wheel", ["front", "rear"])
def test_peak_lateral_force_coefficient(wheel: str) -> None:
    """[P] 11.5: Fy0 = Dy sin(...) with Dy = pdy1 Fz (pdy1 = 1.3, [E] Table 9.2). Pure slip
    (gamma = 0) tends to pdy1 sin(pcy1 pi/2) at large slip, from below; slip and camber together
    reach the full pdy1 (the sine's argument passes pi/2) and never exceed it."""
    p, law = SETS[wheel], LAWS[wheel]
    fz = p["fzo"]
    alpha = np.linspace(0.0, 1.4, 2801)
    mu = law.lateral_force(alpha, 0.0, fz) / fz
    limit = p["pdy1"] * math.sin(p["pcy1"] * math.pi / 2)
    assert mu.max() <= limit and mu.max() == pytest.approx(limit, rel=2e-3)
    assert 0.95 * p["pdy1"] < limit < p["pdy1"]
    a, g = np.meshgrid(np.linspace(0.0, 0.6, 301), np.linspace(0.0, 1.0, 201))
    both = law.lateral_force(a, g, fz) / fz
    assert both.max() <= p["pdy1"] * (1 + 1e-12)
    assert both.max() == pytest.approx(p["pdy1"], rel=1e-4)


@pytest.mark.parametrize("wheel", ["front", "rear"])
def test_camber_thrust_toward_the_lean(wheel: str) -> None:
    """[C]: positive camber (top to the left) pushes left, growing with camber up to 45 deg at
    every load ([SEL] Fig. 8 shows the fits to 45 deg). Camber-only thrust at 45 deg and the nominal
    load is pinned at our values (0.8251 and 0.5969 of the load, front and rear: no published
    number to compare with)."""
    law = LAWS[wheel]
    g = np.radians(np.linspace(1.0, 45.0, 45))
    for fz in (600.0, 1100.0, 2000.0):
        fy = law.lateral_force(0.0, g, fz)
        assert np.all(fy > 0) and np.all(np.diff(fy) > 0)
    assert float(
        law.lateral_force(0.0, math.radians(45.0), law.nominal_load)
    ) / law.nominal_load == pytest.approx({"front": 0.8251, "rear": 0.5969}[wheel], abs=1e-4)


@pytest.mark.parametrize("wheel", ["front", "rear"])
def test_combined_slip_weighting(wheel: str) -> None:
    """[E] sec. 9.3.6, [P] 4.3.2 (MF 5.2 cosine weighting, Gyk and Gxa): braking or driving
    reduces the side force (G_yk < 1), side slip reduces the longitudinal force (G_xa < 1), and
    neither reverses a force within the fits' range."""
    law = LAWS[wheel]
    fz = law.nominal_load
    for alpha, gamma in ((0.03, 0.0), (0.08, 0.4), (0.01, 0.7)):
        free = float(law.lateral_force(alpha, gamma, fz))
        for kappa in (-0.2, -0.05, 0.05, 0.2):
            loaded = float(law.lateral_force(alpha, gamma, fz, kappa))
            assert 0 < loaded < free
    for kappa in (-0.1, -0.03, 0.03, 0.1):
        straight = float(law.contact_forces(kappa, 0.0, 0.0, fz, 20.0).Fx)
        for alpha in (0.02, 0.1, 0.3):
            sliding = float(law.contact_forces(kappa, alpha, 0.3, fz, 20.0).Fx)
            assert 0 < sliding / straight < 1


@pytest.mark.parametrize("wheel", ["front", "rear"])
def test_aligning_moment(wheel: str) -> None:
    """[P] 11.5: Mz = -t Fy + Mzr. Upright, small slips align (Mz < 0 for alpha > 0, [C]); the
    trail t = Dt cos(Ct atan(...)) with Ct = qcz1 > 1 changes sign at large slip (front near
    24 deg, rear near 14 deg), and so does Mz. The twisting torque Mzr (qdz8-11, [E] Table 9.3)
    is positive (toward the lean) for positive camber."""
    law = LAWS[wheel]
    fz = law.nominal_load
    mz = law.contact_forces(0.0, np.radians([0.5, 2.0, 5.0]), 0.0, fz, 20.0).Mz
    assert np.all(mz < 0)
    assert float(law.contact_forces(0.0, math.radians(35.0), 0.0, fz, 20.0).Mz) > 0
    for f in (0.6 * fz, fz, 1.8 * fz):
        twist = law.contact_forces(0.0, 0.0, np.radians(np.linspace(2.0, 50.0, 25)), f, 20.0).Mz
        assert np.all(twist > 0)


def test_rolling_resistance() -> None:
    """My = qsy1 R0 Fz ([P] 4.3.2's leading term; the sets have none, default qsy1 = 0.01);
    positive, opposing forward rolling ([C]); configurable."""
    for wheel, law in LAWS.items():
        for fz in (300.0, 1500.0):
            my = float(law.contact_forces(0.02, 0.05, 0.3, fz, 20.0).My)
            assert my == pytest.approx(0.01 * SETS[wheel]["radius"] * fz, rel=1e-15)
    assert float(mf_mc("rear", rolling_resistance=0.02).contact_forces(0, 0, 0, 1000, 1).My) == \
        pytest.approx(0.02 * 0.315 * 1000.0)  # fmt: skip


def test_unloaded_wheel_and_broadcasting() -> None:
    """An unloaded wheel gives nothing; inputs broadcast ([C] protocol)."""
    law = LAWS["front"]
    f = law.contact_forces(np.zeros((3, 1)), np.linspace(-0.1, 0.1, 4), 0.2, [[0.0], [-5.0],
                           [800.0]], 10.0)  # fmt: skip
    assert f.Fy.shape == (3, 4)
    for x in (f.Fx, f.Fy, f.Mz, f.My):
        assert np.all(x[:2] == 0.0) and np.all(np.isfinite(x))
    assert np.all(f.My[2] > 0)


# --- Sharp & Limebeer (2001) ---------------------------------------------------------------

SL = {w: {k: v[w[0]] for k, v in TOURER["tyres"].items()} for w in ("front", "rear")}
SL_LOAD = {"front": TOURER["suspension"]["front_static_load"],
           "rear": TOURER["suspension"]["rear_static_load"]}  # fmt: skip
SL_RADIUS = {"front": TOURER["front_wheel_radius"], "rear": TOURER["rear_wheel_radius"]}


@pytest.mark.parametrize("wheel", ["front", "rear"])
@pytest.mark.parametrize("load_ratio", [0.5, 1.0, 1.7])
def test_sharp_limebeer_small_slip_values(wheel: str, load_ratio: float) -> None:
    """[SL] tyre table: at zero slip and camber dFy/dalpha = C_Fa, dFy/dgamma = C_Fg,
    -dMz/dalpha / dFy/dalpha = t_p (pneumatic trail) and dMz/dgamma = C_Mg at the static load
    (1250 N, 1792 N), all in proportion to the load (the load-normalised form Fy = Fz [...])."""
    law, c = sharp_limebeer(wheel), SL[wheel]
    fz = load_ratio * SL_LOAD[wheel]
    h = 1e-7
    fa = law.contact_forces(0.0, [-h, h], 0.0, fz, 20.0)
    fg = law.contact_forces(0.0, 0.0, [-h, h], fz, 20.0)
    dfy_da = float(np.diff(fa.Fy)[0]) / (2 * h)
    assert dfy_da == pytest.approx(c["C_Fa"] * load_ratio, rel=1e-9)
    assert float(np.diff(fg.Fy)[0]) / (2 * h) == pytest.approx(c["C_Fg"] * load_ratio, rel=1e-6)
    assert -float(np.diff(fa.Mz)[0]) / (2 * h) / dfy_da == pytest.approx(c["t_p"], rel=1e-9)
    assert float(np.diff(fg.Mz)[0]) / (2 * h) == pytest.approx(c["C_Mg"] * load_ratio, rel=1e-9)
    assert float(law.cornering_stiffness(fz)) == pytest.approx(c["C_Fa"] * load_ratio)
    assert float(law.camber_stiffness(fz)) == pytest.approx(c["C_Fg"] * load_ratio)


@pytest.mark.parametrize("wheel", ["front", "rear"])
def test_sharp_limebeer_hand_evaluated(wheel: str) -> None:
    """The reconstructed [SL] law of the module docstring, by hand at one point."""
    c, fz0, r = SL[wheel], SL_LOAD[wheel], SL_RADIUS[wheel]
    kappa, alpha, gamma, fz = -0.02, 0.07, 0.45, 1.2 * fz0
    w = fz / fz0
    s_a = (1 + abs(c["q_aa"] * alpha) ** c["n_a"]) ** (-1 / c["n_a"])
    s_g = (1 + abs(c["q_gg"] * gamma) ** c["n_g"]) ** (-1 / c["n_g"])
    fy_a = w * c["C_Fa"] * alpha * s_a / (1 + c["p_ag"] * gamma**2)
    fy_g = w * c["C_Fg"] * gamma * s_g / (1 + c["p_gg"] * gamma**2)
    mz = -c["t_p"] * s_a * fy_a + w * c["C_Mg"] * gamma
    got = sharp_limebeer(wheel).contact_forces(kappa, alpha, gamma, fz, 20.0)
    assert float(got.Fy) == pytest.approx(fy_a + fy_g, rel=1e-13)
    assert float(got.Mz) == pytest.approx(mz, rel=1e-13)
    assert float(got.Fx) == pytest.approx(15.0 * fz * kappa, rel=1e-13)  # DEFAULT stiffness
    assert float(got.My) == pytest.approx(0.01 * r * fz, rel=1e-13)


def test_sharp_limebeer_saturation_and_linear_option() -> None:
    """The reconstruction saturates (slip force toward C_Fa / q_aa per static load) and
    ``saturate=False`` leaves the linear law of [SL]'s small-slip values."""
    law = sharp_limebeer("rear")
    fz = SL_LOAD["rear"]
    big = float(law.lateral_force(1.0, 0.0, fz))
    assert big < SL["rear"]["C_Fa"] / SL["rear"]["q_aa"] and big > 0.9 * 2.58e4 / 10.1
    linear = sharp_limebeer("rear", saturate=False)
    assert float(linear.lateral_force(0.1, 0.0, fz)) == pytest.approx(2.58e3)
    assert float(linear.contact_forces(0, 0.1, 0, fz, 1).Mz) == pytest.approx(-0.03 * 2.58e3)


# --- registry and validation -----------------------------------------------------------------


def test_named_laws() -> None:
    """The named laws in the one registry, each a ContactTyre, with the right set."""
    for name in ("mf-mc", "mf-mc-front-120-70", "mf-mc-rear-180-55", "sharp-limebeer-2001"):
        assert name in TYRES
    assert contact_tyre("mf-mc", "front").name == "mf-mc-front-120-70"
    assert contact_tyre("MF-MC", "rear").name == "mf-mc-rear-180-55"
    assert contact_tyre("mf-mc-front-120-70", "rear").crown_radius == 0.06
    assert contact_tyre("mf-mc-rear-180-55", "front").nominal_load == 1600.0
    assert contact_tyre("sharp-limebeer-2001", "front").C_Fa == 1.85e4
    assert contact_tyre("sharp-limebeer-2001", "rear").n_a == 1.9
    for name in ("mf-mc", "sharp-limebeer-2001"):
        law = contact_tyre(name, "front")
        assert isinstance(law, ContactTyre) and law.no_slip is False
    assert float(lateral_force("mf-mc", 0.0, 0.2, 1000.0)) > 0
    with pytest.raises(ParameterError, match="expected 'front' or 'rear'"):
        contact_tyre("mf-mc", "middle")


def test_validation_names_the_field() -> None:
    """Bad coefficient sets raise ParameterError naming the field ([GUIDE] errors)."""
    good = dict(LAWS["front"].coefficients)
    args = {"unloaded_radius": 0.3, "crown_radius": 0.06, "nominal_load": 1100.0}
    with pytest.raises(ParameterError, match="missing \\['pcx1'\\]"):
        MagicFormulaMC({k: v for k, v in good.items() if k != "pcx1"}, **args)
    with pytest.raises(ParameterError, match="unknown \\['pdy9'\\]"):
        MagicFormulaMC({**good, "pdy9": 1.0}, **args)
    with pytest.raises(ParameterError, match=r"pdy1 = -1\.0"):
        MagicFormulaMC({**good, "pdy1": -1.0}, **args)
    with pytest.raises(ParameterError, match="nominal_load"):
        MagicFormulaMC(good, unloaded_radius=0.3, crown_radius=0.06, nominal_load=0.0)
    with pytest.raises(ParameterError, match=r"n_a = 0\.0"):
        sharp_limebeer("front", n_a=0.0)
    with pytest.raises(ParameterError, match="C_Fa"):
        SharpLimebeerContact(**{**{k: 1.0 for k in ("C_Fg", "C_Mg", "t_p", "p_ag", "p_gg",
                             "q_aa", "q_gg", "n_a", "n_g", "reference_load", "wheel_radius")},
                             "C_Fa": float("nan")})  # fmt: skip


def test_linearised_set_matches_the_law_at_small_slip():
    # --tyre linear: MF-MC linearised at its nominal load; at small slip and camber both laws
    # give the same forces (to second order), and the aligning moment through the trail
    from singletrack.tyres.magic_formula import mf_mc, mf_mc_linearised

    for wheel in ("front", "rear"):
        law, lin = mf_mc(wheel), mf_mc_linearised(wheel)
        fz = law.nominal_load
        for a, g in ((1e-4, 0.0), (0.0, 1e-4), (5e-5, -5e-5)):
            exact = law.contact_forces(0.0, a, g, fz, 20.0)
            approx = lin.contact_forces(0.0, a, g, fz, 20.0)
            assert float(approx.Fy) == pytest.approx(float(exact.Fy), rel=2e-3, abs=1e-6)
        exact = law.contact_forces(0.0, 1e-4, 0.0, fz, 20.0)
        approx = lin.contact_forces(0.0, 1e-4, 0.0, fz, 20.0)
        assert float(approx.Mz) == pytest.approx(float(exact.Mz), rel=2e-2)


def test_issue_names_for_the_laws():
    from singletrack.tyres.registry import ALIASES, TYRES, canonical_name, contact_tyre

    # one unique canonical name per law and data set; former names resolve to exactly one
    assert {"no-slip", "mf-mc-linearised", "mf-mc", "sharp-limebeer-2001", "cain2012-sharp"} <= set(TYRES)
    assert not set(ALIASES) & set(TYRES)
    assert {canonical_name(a) for a in ("linear", "magic-formula", "sharp-limebeer", "sharp")} == {
        "mf-mc-linearised", "mf-mc", "sharp-limebeer-2001", "cain2012-sharp"}
    assert type(contact_tyre("magic-formula", "front")) is type(contact_tyre("mf-mc", "front"))


def test_relaxation_lengths_where_the_data_give_them():
    """Sharp & Limebeer (2001): 0.25 m for both tyres; MF-MC (Evangelou 2004):
    sigma = K_ya0 (c0 + c1 V + c2 V^2); no-slip 0; Cain & Perkins (2012) sets: not given."""
    from singletrack.tyres.magic_formula import load_mf_mc_sets, mf_mc, sharp_limebeer

    assert float(sharp_limebeer("rear").relaxation_length(1500.0, 20.0)) == 0.25
    c0, c1, c2 = load_mf_mc_sets()["front_120_70_ZR17"]["relaxation"]
    law = mf_mc("front")
    expected = float(law.cornering_stiffness(1100.0)) * (c0 + c1 * 30.0 + c2 * 900.0)
    assert float(law.relaxation_length(1100.0, 30.0)) == pytest.approx(expected, rel=1e-12)
    assert float(contact_tyre("no-slip", "front").relaxation_length(1000.0, 10.0)) == 0.0
    assert np.isnan(contact_tyre("roland", "front").relaxation_length(1000.0, 10.0))

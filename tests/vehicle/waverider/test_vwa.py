"""Starkey-Lewis variable-wedge-angle waverider (reconstruction of the reference note, section 1).

The oracles are exact identities of the reconstructed model (reference note
``waverider_and_mixing.md`` section 1.3-1.4, tagged [D] there) checked against independent
evaluations written here: 2-D quadrature of the thickness, a brentq shock-angle solve and
scipy quadrature in eta. No published Starkey-Lewis number is asserted: the primary paper was
not available.
"""

import math
import time
from functools import lru_cache

import numpy as np
import pytest
from scipy.integrate import dblquad, quad
from scipy.optimize import brentq, minimize_scalar

from astpe_mdao.errors import GeometryError, ShockDetachedError
from astpe_mdao.gasdynamics import oblique_shock, prandtl_meyer, prandtl_meyer_inverse
from astpe_mdao.vehicle.waverider import (
    VWAParams,
    vwa_aero,
    vwa_halfspan,
    vwa_le_x,
    vwa_local_wedge_angle,
    vwa_lower_depth,
    vwa_params,
    vwa_properties,
    vwa_surface_grid,
    vwa_thickness,
    vwa_upper_depth,
)
from astpe_mdao.vehicle.waverider.vwa import _surface_cp, _weak_shock_beta

G = 1.4
DEG = np.pi / 180.0


# --- independent reference physics (scipy root finding, written from NACA Report 1135) ---------


def _theta_of_beta(mach, beta):
    """theta-beta-M relation, NACA Report 1135 eq. 138."""
    return np.arctan(
        2.0 / np.tan(beta) * (mach**2 * np.sin(beta) ** 2 - 1.0)
        / (mach**2 * (G + np.cos(2.0 * beta)) + 2.0)
    )


@lru_cache(maxsize=64)
def _beta_at_max_deflection(mach):
    mu = np.arcsin(1.0 / mach)
    r = minimize_scalar(
        lambda b: -_theta_of_beta(mach, b), bounds=(mu, 0.5 * np.pi), method="bounded",
        options={"xatol": 1e-13},
    )
    return r.x


def _beta_ref(mach, theta):
    """Weak-shock angle by brentq between the Mach angle and the maximum-deflection angle."""
    mu = np.arcsin(1.0 / mach)
    if theta == 0.0:
        return mu
    return brentq(
        lambda b: _theta_of_beta(mach, b) - theta, mu, _beta_at_max_deflection(mach),
        xtol=1e-15, rtol=4 * np.finfo(float).eps,
    )


def _nu_ref(mach):
    """Prandtl-Meyer function, NACA Report 1135 eq. 171."""
    k = (G + 1.0) / (G - 1.0)
    return np.sqrt(k) * np.arctan(np.sqrt((mach**2 - 1.0) / k)) - np.arctan(np.sqrt(mach**2 - 1.0))


def _cp_ref(mach, deflection):
    """Planar surface Cp: exact oblique shock or Prandtl-Meyer expansion from the freestream."""
    if deflection >= 0.0:
        b = _beta_ref(mach, deflection)
        p_ratio = 1.0 + 2.0 * G / (G + 1.0) * (mach**2 * np.sin(b) ** 2 - 1.0)
    else:
        nu2 = _nu_ref(mach) - deflection
        m2 = brentq(lambda mm: _nu_ref(mm) - nu2, mach, 1e3, xtol=1e-14, rtol=1e-15)
        t = lambda mm: 1.0 + 0.5 * (G - 1.0) * mm**2  # noqa: E731
        p_ratio = (t(mach) / t(m2)) ** (G / (G - 1.0))
    return 2.0 * (p_ratio - 1.0) / (G * mach**2)


def _aero_ref(L, W, Wi, n, m, theta, delta, mach, alpha):
    """Independent strip-theory CL, CD: note section 1.4 with scipy quad over eta."""
    tt, td = np.tan(theta), np.tan(delta)

    def tan_l(e):
        return tt + (n - m) / m * (tt - td) * e ** (1.0 / m)

    def cp_l(e):
        return _cp_ref(mach, np.arctan(tan_l(e)) + alpha)

    opts = {"epsabs": 1e-15, "epsrel": 1e-12, "limit": 200}
    i_cp = quad(cp_l, 0.0, 1.0, **opts)[0]
    i_cpt = quad(lambda e: cp_l(e) * tan_l(e), 0.0, 1.0, **opts)[0]
    s_in, s_out = Wi * L, (W - Wi) * L / (n + 1.0)
    cp_in, cp_up = _cp_ref(mach, theta + alpha), _cp_ref(mach, -alpha)
    cn = (s_in * cp_in + s_out * i_cp) / (s_in + s_out) - cp_up
    ca = (s_in * cp_in * tt + s_out * i_cpt) / (s_in + s_out)
    return cn * np.cos(alpha) - ca * np.sin(alpha), cn * np.sin(alpha) + ca * np.cos(alpha)


# --- identities of the reconstruction ----------------------------------------------------------


@pytest.mark.parametrize("n", [0.3, 0.5, 0.75, 1.0, 1.6])
@pytest.mark.parametrize(
    ("span", "inner", "mach", "theta_deg"),
    [(0.5, 0.0, 8.0, 6.0), (1.2, 0.3, 6.0, 4.0), (0.3, 0.1, 12.0, 9.0)],
)
def test_constant_wedge_lift_to_drag_is_cot_theta(n, span, inner, mach, theta_deg):
    """m = n, delta = beta: every strip is the theta wedge, so (L/D)_inv = cot(theta) (note 1.4)."""
    th = theta_deg * DEG
    p = vwa_params(2.0, span, inner, n, n, th, design_mach=mach)
    a = vwa_aero(p, mach, 0.0)
    assert a.L_over_D == pytest.approx(1.0 / np.tan(th), rel=1e-10)
    # ... and CL is the wedge Cp itself (the eta average of a constant).
    assert a.CL == pytest.approx(_cp_ref(mach, th), rel=1e-10)


def _thickness_ref(p, x, y):
    """Thickness in physical coordinates, written from the note's definitions (scalar math):
    lower h = x tan(theta) - (tan(theta) - tan(delta)) x ((y - W_i/2)/(A x^n))^(1/m), upper
    x_LE tan(delta) with x_LE = ((y - W_i/2)/A)^(1/n); x tan(theta) on the inner strip."""
    tt, td = math.tan(p.theta), math.tan(p.le_angle)
    yo = y - 0.5 * p.inner_span
    if yo <= 0.0:
        return x * tt
    A = 0.5 * (p.span - p.inner_span) / p.length**p.n
    lower = x * tt - (tt - td) * x * (yo / (A * x**p.n)) ** (1.0 / p.m)
    return lower - (yo / A) ** (1.0 / p.n) * td


def _numerical_properties(p):
    """Planform area, volume and base area by adaptive 2-D quadrature in physical (x, y)."""
    L, wi2 = p.length, 0.5 * p.inner_span
    A = 0.5 * (p.span - p.inner_span) / L**p.n
    opts = {"epsabs": 1e-14, "epsrel": 1e-11}
    area = 2.0 * quad(lambda x: wi2 + A * x**p.n, 0.0, L, **opts)[0]

    def t(y, x):
        return _thickness_ref(p, x, y)

    vol_out = dblquad(t, 0.0, L, lambda x: wi2, lambda x: wi2 + A * x**p.n, **opts)[0]
    vol_in = dblquad(t, 0.0, L, 0.0, wi2, **opts)[0] if wi2 > 0 else 0.0
    base = quad(lambda y: t(y, L), wi2, wi2 + A * L**p.n, **opts)[0]
    if wi2 > 0:
        base += quad(lambda y: t(y, L), 0.0, wi2, **opts)[0]
    # the module's thickness is the same function
    xs, ys = _planform_points(p, 7)
    ref = [_thickness_ref(p, a, b) for a, b in zip(xs, ys, strict=True)]
    np.testing.assert_allclose(vwa_thickness(p, xs, ys), ref, rtol=1e-13, atol=1e-16)
    return area, 2.0 * (vol_out + vol_in), 2.0 * base


@pytest.mark.parametrize(
    ("L", "W", "Wi", "n", "m", "theta_deg", "delta_deg"),
    [
        (1.0, 0.5, 0.0, 0.5, 0.5, 6.0, 11.7),
        (1.0, 0.5, 0.0, 0.5, 0.7, 6.0, 11.7),
        (2.0, 1.0, 0.25, 0.7, 0.4, 5.0, 8.0),
        (1.5, 0.8, 0.2, 1.0, 1.8, 7.0, 4.0),
    ],
)
def test_closed_form_properties_match_quadrature(L, W, Wi, n, m, theta_deg, delta_deg):
    """Note section 1.4 closed forms (+ inner strip) against dblquad of the thickness."""
    p = vwa_params(L, W, Wi, n, m, theta_deg * DEG, le_angle=delta_deg * DEG)
    pr = vwa_properties(p)
    area, vol, base = _numerical_properties(p)
    assert pr.planform_area == pytest.approx(area, rel=1e-10)
    assert pr.volume == pytest.approx(vol, rel=1e-8)
    assert pr.base_area == pytest.approx(base, rel=1e-8)
    assert pr.tau == pytest.approx(vol ** (2.0 / 3.0) / area, rel=1e-8)


def test_note_mach8_table():
    """Note section 1.4 table (M 8, theta 6 deg, n 0.5, L 1, W 0.5, W_i 0, delta = beta).

    These are [D] values *derived in the note from this same reconstruction* (exact weak oblique
    shock at the local theta_l), not Starkey and Lewis's published numbers; compared to the
    printed digits.
    """
    table = {
        # m: (theta_l at LE deg, CL, CD_inv, L/D, V, tau)
        0.4: (4.548, 0.03861, 0.003806, 10.144, 0.013040, 0.1662),
        0.5: (6.000, 0.04266, 0.004483, 9.514, 0.014014, 0.1744),
        0.7: (7.650, 0.05005, 0.005911, 8.468, 0.015618, 0.1874),
        1.0: (8.879, 0.05912, 0.007871, 7.510, 0.017422, 0.2016),
    }
    for m, (th_le, cl, cd, ld, vol, tau) in table.items():
        p = vwa_params(1.0, 0.5, 0.0, 0.5, m, 6.0 * DEG, design_mach=8.0)
        assert np.degrees(p.le_angle) == pytest.approx(11.7138, abs=5e-5)
        a, pr = vwa_aero(p, 8.0, 0.0), vwa_properties(p)
        assert np.degrees(vwa_local_wedge_angle(p, 1.0)) == pytest.approx(th_le, abs=5e-4)
        assert a.CL == pytest.approx(cl, abs=5e-6)
        assert a.CD == pytest.approx(cd, abs=5e-7)
        assert a.L_over_D == pytest.approx(ld, abs=5e-4)
        assert pr.volume == pytest.approx(vol, abs=5e-7)
        assert pr.tau == pytest.approx(tau, abs=5e-5)
        assert pr.planform_area == pytest.approx(1.0 / 3.0, rel=1e-14)
    assert vwa_aero(vwa_params(1, 0.5, 0, 0.5, 0.5, 6 * DEG, design_mach=8), 8, 0).cp_inner == (
        pytest.approx(0.042655, abs=5e-7)
    )


def _planform_points(p, n=9):
    """Points (x, y) inside the planform, including the centreline and the leading edge."""
    xs, ys = [], []
    for x in np.linspace(0.05, 1.0, n) * p.length:
        b = vwa_halfspan(p, x)
        for f in np.linspace(0.0, 1.0, n):
            xs.append(x)
            ys.append(f * b)
    return np.array(xs), np.array(ys)


@pytest.mark.parametrize(("n", "inner"), [(0.5, 0.0), (0.8, 0.15), (1.3, 0.05)])
def test_m_equal_n_is_the_planar_caret(n, inner):
    """m = n: h = LE height + (x - x_LE) tan(theta), the planar-shock waverider (note 1.3)."""
    th, de = 5.0 * DEG, 10.0 * DEG
    p = vwa_params(1.0, 0.6, inner, n, n, th, le_angle=de)
    x, y = _planform_points(p)
    x_le = vwa_le_x(p, y)
    assert np.all(x_le <= x * (1 + 1e-12))
    h = vwa_lower_depth(p, x, y)
    np.testing.assert_allclose(h, x_le * np.tan(de) + (x - x_le) * np.tan(th), rtol=0, atol=1e-15)
    np.testing.assert_allclose(vwa_upper_depth(p, x, y), x_le * np.tan(de), rtol=0, atol=1e-15)
    np.testing.assert_allclose(vwa_local_wedge_angle(p, np.linspace(0, 1, 7)), th, rtol=1e-14)
    # and the lower surface is symmetric in y
    np.testing.assert_array_equal(vwa_lower_depth(p, x, -y), h)


def test_inner_strip_and_continuity_at_its_edge():
    """W_i > 0: the outer formulas use y - W_i/2, so h is continuous at y = W_i/2 (no MATLAB
    discontinuity) and equals x tan(theta) on the strip."""
    p = vwa_params(1.0, 0.5, 0.1, 0.5, 0.7, 6 * DEG, design_mach=8.0)
    x = np.linspace(0.1, 1.0, 5)
    eps = 1e-9
    h_in = vwa_lower_depth(p, x, 0.05 - eps)
    h_out = vwa_lower_depth(p, x, 0.05 + eps)
    np.testing.assert_allclose(h_in, x * np.tan(6 * DEG), rtol=1e-15)
    np.testing.assert_allclose(h_out, h_in, atol=1e-6)
    np.testing.assert_array_equal(vwa_upper_depth(p, x, 0.02), 0.0)
    np.testing.assert_array_equal(vwa_le_x(p, [0.0, 0.05]), 0.0)
    assert vwa_le_x(p, 0.25) == pytest.approx(1.0, rel=1e-14)


@pytest.mark.parametrize(("n", "m", "inner"), [(0.5, 0.4, 0.0), (0.5, 1.0, 0.1), (1.0, 0.6, 0.2)])
def test_zero_thickness_on_the_leading_edge_and_positive_inside(n, m, inner):
    p = vwa_params(1.0, 0.5, inner, n, m, 6 * DEG, design_mach=8.0)
    x = np.linspace(0.0, 1.0, 11)
    b = vwa_halfspan(p, x)
    np.testing.assert_allclose(vwa_thickness(p, x, b), 0.0, atol=1e-16)
    # the leading edge on the planform edge: x_LE(b(x)) = x
    np.testing.assert_allclose(vwa_le_x(p, b[1:]), x[1:], rtol=1e-13)
    xi, yi = _planform_points(p, 15)
    inside = yi < vwa_halfspan(p, xi) * (1 - 1e-9)
    assert np.all(vwa_thickness(p, xi[inside], yi[inside]) > 0.0)


def test_negative_thickness_raises_geometry_error_and_the_criterion_is_sharp():
    """m < n: thickness >= 0 everywhere iff tan(theta) >= tan(delta)(1 - m/n) (derived in the
    module); brute-force sampling of the thickness formula on both sides of the bound."""
    n, th, de = 0.5, 6 * DEG, 11.7138 * DEG
    m_crit = n * (1.0 - np.tan(th) / np.tan(de))
    with pytest.raises(GeometryError, match="negative thickness"):
        vwa_params(1.0, 0.5, 0.0, n, m_crit * 0.98, th, le_angle=de)
    vwa_params(1.0, 0.5, 0.0, n, m_crit * 1.02, th, le_angle=de)
    eta = 1.0 - np.logspace(-8, 0, 4001)[::-1][:-1]
    eta = np.concatenate([np.linspace(0, 1, 2001), eta])
    for fac, sign in [(0.98, -1), (1.02, 1)]:
        # VWAParams built directly: bypasses the check, evaluates the raw formula.
        q = VWAParams(1.0, 0.5, 0.0, n, m_crit * fac, th, de)
        t = vwa_thickness(q, 1.0, eta * vwa_halfspan(q, 1.0))
        assert (t.min() < -1e-12) if sign < 0 else (t.min() >= -1e-17)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"length": 0.0}, "length"),
        ({"span": -1.0}, "span"),
        ({"inner_span": 0.5}, "inner_span"),
        ({"inner_span": -0.1}, "inner_span"),
        ({"n": 0.0}, "n"),
        ({"n": 2.5}, "n"),
        ({"m": -0.5}, "m"),
        ({"theta": 0.0}, "theta"),
        ({"theta": 50 * DEG}, "theta"),
        ({"le_angle": 95 * DEG, "design_mach": None}, "le_angle"),
        ({"design_mach": 0.9}, "design_mach"),
        ({"length": np.nan}, "length"),
    ],
)
def test_out_of_bounds_arguments_raise_value_error(kwargs, name):
    args = {"length": 1.0, "span": 0.5, "inner_span": 0.0, "n": 0.5, "m": 0.7,
            "theta": 6 * DEG, "design_mach": 8.0}
    args.update(kwargs)
    if args.get("le_angle") is not None:
        args.pop("design_mach")
    args = {k: v for k, v in args.items() if v is not None}
    with pytest.raises(ValueError, match=rf"\b{name} = .*allowed range"):
        vwa_params(**args)


def test_other_invalid_inputs():
    p = vwa_params(1.0, 0.5, 0.0, 0.5, 0.7, 6 * DEG, design_mach=8.0)
    with pytest.raises(ValueError, match="exactly one"):
        vwa_params(1.0, 0.5, 0.0, 0.5, 0.7, 6 * DEG)
    with pytest.raises(ValueError, match="exactly one"):
        vwa_params(1.0, 0.5, 0.0, 0.5, 0.7, 6 * DEG, design_mach=8.0, le_angle=0.2)
    with pytest.raises(ValueError, match="outside the planform"):
        vwa_lower_depth(p, 0.5, 0.2)
    with pytest.raises(ValueError, match="outside the vehicle"):
        vwa_thickness(p, 1.1, 0.0)
    with pytest.raises(ValueError, match="outside the span"):
        vwa_le_x(p, 0.3)
    with pytest.raises(ValueError, match="eta"):
        vwa_local_wedge_angle(p, 1.5)
    with pytest.raises(ValueError, match="Mach"):
        vwa_aero(p, 1.0, 0.0)
    with pytest.raises(ShockDetachedError):
        vwa_params(1.0, 0.5, 0.0, 0.5, 0.7, 40 * DEG, design_mach=3.0)


def test_shock_detachment_raises():
    p = vwa_params(1.0, 0.5, 0.0, 0.5, 0.7, 20 * DEG, design_mach=6.0)
    with pytest.raises(ShockDetachedError, match="lower surface|inner"):
        vwa_aero(p, 3.0, 15 * DEG)
    q = vwa_params(1.0, 0.5, 0.0, 0.5, 0.7, 5 * DEG, design_mach=6.0)
    with pytest.raises(ShockDetachedError, match="upper surface"):
        vwa_aero(q, 1.5, -15 * DEG)


def test_leading_edge_shock_offset_sign():
    """On design the centreline shock passes exactly through the leading edge (offset 0).

    Physical argument for the sign: at fixed deflection the weak-shock angle beta(M, theta)
    falls as M rises (toward the Newtonian (g+1)/2 theta) and rises as M falls (toward
    detachment). Below the design Mach number the shock is therefore steeper than the LE line,
    passes below the leading edge and high-pressure flow spills round it: offset > 0. Above it
    the shock is flatter, lies above the LE line, and the leading edge sits inside the shock
    layer: offset < 0. In body axes the shock of a wedge at angle of attack alpha lies at
    beta(M, theta + alpha) - alpha, so that is what is compared with delta.
    """
    th = 6 * DEG
    p = vwa_params(1.0, 0.5, 0.05, 0.5, 0.7, th, design_mach=8.0)
    assert vwa_aero(p, 8.0, 0.0).le_shock_offset == pytest.approx(0.0, abs=1e-12)
    mach = np.array([4.0, 6.0, 7.9, 8.1, 10.0, 12.0])
    off = vwa_aero(p, mach, 0.0).le_shock_offset
    assert np.all(off[:3] > 0) and np.all(off[3:] < 0)
    assert np.all(np.diff(off) < 0)
    for mm, a in [(6.0, 3 * DEG), (10.0, -1.5 * DEG), (8.0, 8 * DEG)]:
        ref = _beta_ref(mm, th + a) - a - p.le_angle
        assert vwa_aero(p, mm, a).le_shock_offset == pytest.approx(ref, abs=1e-12)


# --- off design --------------------------------------------------------------------------------

OFF = {"L": 1.0, "W": 0.5, "Wi": 0.08, "n": 0.5, "m": 0.7, "theta": 6 * DEG}


def test_off_design_matches_independent_strip_evaluation_and_is_physical():
    """Mach 4-12, alpha -2..8 deg: CL rises monotonically with alpha at each Mach; CL, CD agree
    with a per-strip brentq/quad evaluation of the same model (which exercises the upper-surface
    Prandtl-Meyer branch for alpha > 0 and its oblique-shock branch for alpha < 0)."""
    p = vwa_params(OFF["L"], OFF["W"], OFF["Wi"], OFF["n"], OFF["m"], OFF["theta"],
                   design_mach=8.0)
    alphas = np.radians([-2.0, 0.0, 2.0, 4.0, 6.0, 8.0])
    for mach in [4.0, 6.0, 8.0, 10.0, 12.0]:
        a = vwa_aero(p, mach, alphas)
        assert np.all(np.diff(a.CL) > 0.0)
        assert np.all(a.CD > 0.0)
        assert np.all(a.cp_upper[alphas > 0] < 0.0) and np.all(a.cp_upper[0] > 0.0)
        # L/D peaks at a small positive alpha and falls toward high alpha (drag ~ alpha^2 rise).
        assert a.L_over_D[-1] < a.L_over_D.max()
        assert 3.0 < a.L_over_D.max() < 12.0
        for k, al in enumerate(alphas):
            cl, cd = _aero_ref(OFF["L"], OFF["W"], OFF["Wi"], OFF["n"], OFF["m"], OFF["theta"],
                               float(p.le_angle), mach, al)
            assert a.CL[k] == pytest.approx(cl, rel=1e-9)
            assert a.CD[k] == pytest.approx(cd, rel=1e-9)
    # CL falls with Mach at fixed alpha (weaker shocks, Cp ~ 1/M^2 at fixed M*theta trends)
    cls = [vwa_aero(p, mm, 2 * DEG).CL for mm in (4.0, 6.0, 8.0, 12.0)]
    assert np.all(np.diff(cls) < 0)


def test_lower_surface_expansion_branch():
    """theta + alpha < 0: the whole lower surface expands (Prandtl-Meyer from the freestream)."""
    p = vwa_params(1.0, 0.5, 0.1, 0.5, 0.5, 3 * DEG, design_mach=8.0)
    mach, al = 6.0, -5 * DEG
    a = vwa_aero(p, mach, al)
    assert np.all(a.cp_lower < 0) and a.cp_inner < 0 and np.all(a.cp_upper > 0)
    cl, cd = _aero_ref(1.0, 0.5, 0.1, 0.5, 0.5, 3 * DEG, float(p.le_angle), mach, al)
    assert a.CL == pytest.approx(cl, rel=1e-9)
    assert a.CD == pytest.approx(cd, rel=1e-9)
    assert a.CL < 0


def test_lean_shock_and_expansion_agree_with_gasdynamics():
    """The module's vectorised shock/PM path agrees with astpe_mdao.gasdynamics to 1e-12,
    real and complex parts."""
    mach = np.array([1.5, 3.0, 4.0, 8.0, 12.0, 20.0])[:, None]
    th = np.radians([0.0, 0.5, 3.0, 6.0, 9.0, 11.0])[None, :]
    cp, beta = _surface_cp(mach, th, 1.4, "test")
    s = oblique_shock(mach, th)
    np.testing.assert_allclose(beta, s.beta, rtol=1e-12, atol=0)
    np.testing.assert_allclose(cp, 2 * (s.p_ratio - 1) / (1.4 * mach**2), rtol=1e-12, atol=1e-15)
    h = 1e-30
    bc = _weak_shock_beta(mach + 0j, th + 1j * h, 1.4)
    sc = oblique_shock(mach + 0j, th + 1j * h)
    np.testing.assert_allclose(bc.imag, sc.beta.imag, rtol=1e-12, atol=1e-12 * h)
    # expansions
    cp_e, _ = _surface_cp(mach, -th[:, 1:], 1.4, "test")
    nu2 = prandtl_meyer(mach) + th[:, 1:]
    m2 = prandtl_meyer_inverse(nu2)
    t = lambda mm: 1 + 0.2 * mm**2  # noqa: E731
    np.testing.assert_allclose(
        cp_e, 2 * ((t(mach) / t(m2)) ** 3.5 - 1) / (1.4 * mach**2), rtol=1e-12, atol=1e-15
    )
    for mm, d in [(2.0, 0.1), (8.0, -0.05)]:
        assert _surface_cp(mm, d, 1.4, "t")[0] == pytest.approx(_cp_ref(mm, d), rel=1e-11)


# --- complex step ------------------------------------------------------------------------------

NAMES = ["length", "span", "inner_span", "n", "m", "theta", "le_angle", "mach", "alpha"]


def _outputs(v):
    p = vwa_params(*v[:6], le_angle=v[6])
    a = vwa_aero(p, v[7], v[8])
    return np.array([a.CL, a.CD, vwa_properties(p).volume])


@pytest.mark.parametrize(
    "base",
    [
        [1.2, 0.55, 0.1, 0.6, 0.8, 6 * DEG, 11.0 * DEG, 7.0, 2.0 * DEG],
        [1.0, 0.5, 0.05, 0.5, 0.4, 6 * DEG, 11.7 * DEG, 9.0, -1.0 * DEG],
        [1.0, 0.5, 0.0, 0.5, 0.5, 6 * DEG, 11.7 * DEG, 8.0, 0.0],
    ],
)
def test_complex_step_matches_central_differences(base):
    """d(CL, CD, V)/d(each of the 7 geometric variables, mach, alpha)."""
    base = np.array(base, dtype=float)
    for i, name in enumerate(NAMES):
        if name == "inner_span" and base[i] == 0.0:
            continue  # one-sided variable at its bound
        vc = base.astype(complex)
        vc[i] += 1e-30j
        cs = np.imag(_outputs(vc)) / 1e-30
        h = 1e-6 * max(abs(base[i]), 0.05)
        vp, vm = base.copy(), base.copy()
        vp[i] += h
        vm[i] -= h
        fd = (_outputs(vp) - _outputs(vm)) / (2 * h)
        np.testing.assert_allclose(cs, fd, rtol=1e-6, atol=1e-9, err_msg=name)


def test_geometry_functions_are_complex_safe():
    p = vwa_params(1.0, 0.5, 0.1, 0.5, 0.7, 6 * DEG, design_mach=8.0)
    x, y = 0.6, np.array([0.0, 0.03, 0.1, 0.15])
    for f in (vwa_lower_depth, vwa_upper_depth, vwa_thickness):
        for arg in (0, 1):
            h = 1e-30
            xc, yc = (x + 1j * h, y + 0j) if arg == 0 else (x + 0j, y + 1j * h)
            cs = np.imag(f(p, xc, yc)) / h
            d = 1e-7
            xp, yp = (x + d, y) if arg == 0 else (x, y + d)
            xm, ym = (x - d, y) if arg == 0 else (x, y - d)
            fd = (f(p, xp, yp) - f(p, xm, ym)) / (2 * d)
            if arg == 1:  # the crease at y = W_i/2 and |y| at 0 are kinks: skip those points
                cs, fd = cs[[2, 3]], fd[[2, 3]]
            np.testing.assert_allclose(cs, fd, rtol=1e-6, atol=1e-10)


def test_surface_grid():
    p = vwa_params(1.0, 0.5, 0.1, 0.5, 0.7, 6 * DEG, design_mach=8.0)
    X, Y, Zl, Zu = vwa_surface_grid(p, 6, 20)
    assert X.shape == Y.shape == Zl.shape == Zu.shape == (6, 20)
    assert np.any(np.isclose(Y[-1], 0.05, rtol=0, atol=1e-15))  # crease is a grid line
    np.testing.assert_allclose(Y[:, -1], vwa_halfspan(p, X[:, -1]), rtol=1e-14)
    np.testing.assert_allclose(Zl[:, -1], Zu[:, -1], atol=1e-16)
    np.testing.assert_allclose(Zl, -vwa_lower_depth(p, X, Y), atol=1e-15)
    np.testing.assert_allclose(Zu, -vwa_upper_depth(p, X, Y), atol=1e-15)
    assert np.all(np.diff(Y, axis=1) >= 0) and np.all(Zl <= Zu)
    X0, Y0, _, _ = vwa_surface_grid(vwa_params(1, 0.5, 0, 0.5, 0.5, 0.1, le_angle=0.2), 3, 4)
    np.testing.assert_allclose(Y0[-1], [0, 0.25 / 3, 0.5 / 3, 0.25])


def test_aero_call_time():
    """One vwa_aero call stays in the low milliseconds (real and complex), loose bound."""
    p = vwa_params(1.0, 0.5, 0.08, 0.5, 0.7, 6 * DEG, design_mach=8.0)
    for mach in (7.0, 7.0 + 1e-30j):
        vwa_aero(p, mach, 0.03)
        t0 = time.perf_counter()
        for _ in range(20):
            vwa_aero(p, mach, 0.03)
        assert (time.perf_counter() - t0) / 20 < 0.02

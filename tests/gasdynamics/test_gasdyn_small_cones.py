"""Small-angle cones in ``taylor_maccoll``: the small-cone shooting path and the slender branch.

Reference: an independent Taylor-Maccoll solution written here (Taylor and Maccoll 1933;
Anderson, *Modern Compressible Flow*, 3rd ed., eqs. 10.15-10.16): scipy ``solve_ivp`` (DOP853,
rtol 1e-12) from the conical shock with a terminal event at V_theta' = 0, and ``brentq`` on
u = (beta - mu)^(1/4); the post-shock state from the normal-shock relations (NACA 1135 eqs.
93-99, 138) with M^2 sin^2(beta) - 1 = M^2 sin(beta - mu) sin(beta + mu) free of cancellation.
The reference is reliable only while beta - mu >~ 1e-11 rad (beta - mu ~ theta_c^4; below that
the rounding of the near-sonic post-shock cross-flow dominates), so the slender branch is
compared with it at the smallest such angles and otherwise checked for its limits.
Slender-body theory: Cp = theta^2 (2 ln(2 / (B theta)) - 1) (Liepmann and Roshko, *Elements of
Gasdynamics*, 1957), documented error ~7 (M theta)^2 of p - 1 (cones.py).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from astpe_mdao.gasdynamics.cones import _SLENDER_K, _SMALL_CONE, taylor_maccoll

H = 1e-30


def _ref_cone(mach, cone, gamma=1.4):
    """(beta, p_c / p_inf) by solve_ivp + brentq (see the module docstring)."""
    mu = np.arcsin(1.0 / mach)
    gm1, gp1 = gamma - 1.0, gamma + 1.0

    def shock(d):
        beta = mu + d
        eps = mach**2 * np.sin(d) * np.sin(2.0 * mu + d)
        m1 = 1.0 + eps
        rho = gp1 * m1 / (gm1 * m1 + 2.0)
        p2 = 1.0 + 2.0 * gamma / gp1 * eps
        mn2 = np.sqrt((gm1 * m1 + 2.0) / (2.0 * gamma * m1 - gm1))
        tan_d = 2.0 / np.tan(beta) * eps / (mach**2 * (gamma + np.cos(2.0 * beta)) + 2.0)
        ang = beta - np.arctan(tan_d)
        v = (2.0 / (gm1 * (mn2 / np.sin(ang)) ** 2) + 1.0) ** -0.5
        return beta, [v * np.cos(ang), -v * np.sin(ang)], rho ** (gamma / gm1) * p2 ** (-1 / gm1)

    def rhs(th, y):
        vr, vt = y
        a = 0.5 * gm1 * (1.0 - vr**2 - vt**2)
        return [vt, (vt**2 * vr - a * (2.0 * vr + vt / np.tan(th))) / (a - vt**2)]

    def surface(th, y):
        return y[1]

    surface.terminal = True

    def solve(u):
        beta, y0, p0r = shock(u**4)
        sol = solve_ivp(
            rhs, (beta, 0.05 * cone), y0, method="DOP853", rtol=1e-12, atol=1e-16,
            events=surface,
        )
        if sol.t_events[0].size == 0:
            return 0.0, None, p0r
        return sol.t_events[0][0], sol.y_events[0][0], p0r

    u0 = (2.5 * mach**4 * cone**4 / np.sqrt(mach**2 - 1.0)) ** 0.25  # rough start only
    lo, hi = 0.5 * u0, 1.5 * u0
    while solve(hi)[0] < cone:
        hi *= 1.5
    while solve(lo)[0] > cone:
        lo *= 0.5
    u = brentq(lambda x: solve(x)[0] - cone, lo, hi, xtol=1e-17, rtol=1e-15)
    _, y, p0r = solve(u)
    v2 = y[0] ** 2 + y[1] ** 2
    t = (1.0 + 0.5 * gm1 * mach**2) * (1.0 - v2)  # T_c / T_inf = (T0/T)(M) (1 - V'^2)
    return mu + u**4, p0r * t ** (gamma / gm1)


def _check_exact(cases):
    mach, cone = np.array(cases).T
    ours = taylor_maccoll(mach, cone)
    ref = np.array([_ref_cone(m, c) for m, c in cases])
    np.testing.assert_allclose(ours.shock_angle, ref[:, 0], rtol=0, atol=1e-9)
    # Measured (RK4 grid of cones._surface): 1.1e-6 of p - 1 (3e-10 of p) next to the slender
    # threshold at Mach 30, ~1e-7 at Mach <= 5, ~3e-8 from M theta ~ 0.03 on.
    np.testing.assert_allclose(ours.p_surface_ratio - 1.0, ref[:, 1] - 1.0, rtol=2e-6)


def test_small_cones_vs_reference():
    """Cones where the fast path used to fail (M 5 theta 3e-3: 20 % p error; M 30 theta 1e-3)."""
    _check_exact([(5.0, 3e-3), (30.0, 1e-3), (10.0, 1.2 * _SLENDER_K / 10.0)])


@pytest.mark.slow
def test_small_cones_vs_reference_grid():
    cases = [
        (m, c)
        for m in (1.5, 2.0, 3.0, 5.0, 10.0, 20.0, 30.0)
        for c in (1.05 * _SLENDER_K / m, 2e-3, 7e-3, 0.0135, 0.02, 0.0299)
        if m * c >= _SLENDER_K
    ]
    _check_exact(cases)


def test_slender_branch_vs_reference():
    """Slender theory next to its threshold, within its documented error 7 (M theta)^2 of p - 1."""
    cases = [(1.5, 0.99 * _SLENDER_K / 1.5), (30.0, 1e-4)]
    mach, cone = np.array(cases).T
    ours = taylor_maccoll(mach, cone)
    ref = np.array([_ref_cone(m, c) for m, c in cases])
    err = (ours.p_surface_ratio - ref[:, 1]) / (ref[:, 1] - 1.0)
    assert np.all(np.abs(err) < 8.0 * (mach * cone) ** 2)
    assert np.all(np.abs(err) > 3.0 * (mach * cone) ** 2)  # the error is real: branch is used
    np.testing.assert_allclose(ours.shock_angle, ref[:, 0], rtol=0, atol=5e-9)  # beta - mu
    np.testing.assert_allclose(ours.p0_ratio, 1.0, rtol=0, atol=1e-14)


def test_tiny_cones_slender_limit():
    """theta_c down to 1e-5: Mach cone, p - 1 from Cp = theta^2 (2 ln(2/(B theta)) - 1)."""
    mach = np.repeat([1.5, 3.0, 10.0, 30.0], 3)
    cone = np.tile([1e-5, 3e-5, 1e-4], 4)
    cone = np.where(mach * cone < _SLENDER_K, cone, 1e-5)
    r = taylor_maccoll(mach, cone)
    b = np.sqrt(mach**2 - 1.0)
    cp = (r.p_surface_ratio - 1.0) / (0.7 * mach**2)
    np.testing.assert_allclose(cp, cone**2 * (2.0 * np.log(2.0 / (b * cone)) - 1.0), rtol=1e-6)
    np.testing.assert_allclose(r.shock_angle, np.arcsin(1.0 / mach), rtol=0, atol=1e-15)
    # Isentropic surface state: T = p^((g-1)/g), rho = p^(1/g).
    np.testing.assert_allclose(r.T_surface_ratio, r.p_surface_ratio ** (0.4 / 1.4), rtol=1e-14)
    np.testing.assert_allclose(r.rho_surface_ratio, r.p_surface_ratio ** (1 / 1.4), rtol=1e-14)
    assert np.all(r.mach_surface < mach)


def test_no_failures_and_monotone_in_angle():
    """1e-5 <= theta_c <= 2e-2, Mach 1.5-30: no ConvergenceError, p rises monotonically."""
    mach = np.array([1.5, 2.5, 5.0, 12.0, 30.0])
    cone = np.exp(np.linspace(np.log(1e-5), np.log(2e-2), 16))
    mm, cc = np.meshgrid(mach, cone, indexing="ij")
    r = taylor_maccoll(mm, cc)
    assert np.all(np.isfinite(r.p_surface_ratio))
    assert np.all(np.diff(r.p_surface_ratio, axis=1) > 0.0)
    assert np.all(np.diff(r.shock_angle, axis=1) >= 0.0)
    assert np.all(r.p_surface_ratio - 1.0 < 2.0 * 0.7 * mm**2 * cc**2 * np.log(2.0 / cc))


@pytest.mark.parametrize("mach", [1.5, 2.0, 10.0, 30.0])
def test_continuity_at_branch_boundaries(mach):
    """p across M theta = _SLENDER_K (slender error) and theta = _SMALL_CONE (solver noise)."""
    k = 1e-9
    c1 = _SLENDER_K / mach
    r = taylor_maccoll(mach, [c1 * (1 - k), c1 * (1 + k), _SMALL_CONE * (1 - k), _SMALL_CONE])
    pm1 = r.p_surface_ratio - 1.0
    assert abs(pm1[1] / pm1[0] - 1.0) < 7.5 * (mach * c1) ** 2  # 2.7e-4
    assert abs(pm1[3] / pm1[2] - 1.0) < 1e-7
    assert abs(r.shock_angle[1] - r.shock_angle[0]) < 5e-9
    assert abs(r.shock_angle[3] - r.shock_angle[2]) < 1e-9


def _points():
    mach = np.repeat([1.5, 2.0, 10.0, 30.0], 4)
    f = np.tile([0.98, 1.02, 1.0, 1.0], 4)
    cone = np.where(f != 1.0, f * _SLENDER_K / mach, np.tile([0, 0, 0.995, 1.005], 4) * 0.03)
    # Central differences of p are noisy next to the slender threshold (shooting noise ~1e-7 of
    # p - 1, beta - mu ~ 1e-10 rad), so larger relative steps there.
    near = (f == 1.02)
    return mach, cone, np.where(near, 1e-3, 1e-5), np.where(near, 3e-4, 3e-6)


@pytest.mark.parametrize("wrt", ["mach", "cone"])
def test_complex_step_both_sides_of_boundaries(wrt):
    mach, cone, rel, tol = _points()
    if wrt == "mach":
        rc = taylor_maccoll(mach + 1j * H, cone)
        h = rel * mach
        rp, rm = taylor_maccoll(mach + h, cone), taylor_maccoll(mach - h, cone)
    else:
        rc = taylor_maccoll(mach, cone + 1j * H)
        h = rel * cone
        rp, rm = taylor_maccoll(mach, cone + h), taylor_maccoll(mach, cone - h)
    for name in ("p_surface_ratio", "T_surface_ratio", "mach_surface", "shock_angle"):
        d_cs = np.imag(getattr(rc, name)) / H
        d_fd = (getattr(rp, name) - getattr(rm, name)) / (2.0 * h)
        scale, t = np.abs(d_fd), tol
        if name == "shock_angle" and wrt == "cone":
            # d beta / d theta ~ 4 (beta - mu) / theta is tiny (0 on the slender side); the
            # complex step does not see the beta-dependence of the real RK4 grid, which shows
            # as ~5e-6 of it (measured) on the small-cone side.
            scale, t = scale + 1e-6, np.maximum(3.0 * tol, 1e-5)
        assert np.all(np.abs(d_cs - d_fd) <= t * scale + 1e-12), (name, d_cs, d_fd)


def test_zero_angle_is_freestream():
    mach = np.array([1.5, 5.0, 30.0])
    r = taylor_maccoll(mach + 1j * H, 0.0)
    # Rounding of the Mach-cone shock relations at M sin(asin(1/M)) = 1 (pre-existing path).
    np.testing.assert_allclose(r.p_surface_ratio.real, 1.0, rtol=0, atol=1e-13)
    np.testing.assert_allclose(r.T_surface_ratio.real, 1.0, rtol=0, atol=1e-13)
    np.testing.assert_allclose(r.mach_surface.real, mach, rtol=1e-14)
    np.testing.assert_allclose(r.shock_angle.real, np.arcsin(1.0 / mach), rtol=1e-15)
    np.testing.assert_allclose(np.imag(r.p_surface_ratio) / H, 0.0, atol=1e-12)
    np.testing.assert_allclose(np.imag(r.mach_surface) / H, 1.0, rtol=1e-12)

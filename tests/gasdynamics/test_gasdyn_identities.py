"""Identities between the gas-dynamics functions (exact relations, tight tolerances)."""

import numpy as np
import pytest

from astpe_mdao.gasdynamics import (
    area_ratio,
    beta_max_deflection,
    isentropic,
    mach_angle,
    mach_from_area_ratio,
    max_cone_angle,
    max_deflection,
    normal_shock,
    nu_max,
    oblique_shock,
    oblique_shock_from_beta,
    prandtl_meyer,
    prandtl_meyer_inverse,
    taylor_maccoll,
    theta_from_beta,
)

MACHS = np.array([1.2, 2.0, 3.0, 5.0, 8.0, 10.0, 20.0])


def test_cone_shock_jump_equals_wedge_jump():
    """A conical shock is locally an oblique shock (Taylor & Maccoll 1933; Anderson MCF 10.4).

    The pressure jump just behind the cone's shock equals the wedge's jump at the same wave angle:
    p_shock_ratio == oblique_shock(M, theta_from_beta(M, shock_angle)).p_ratio.
    """
    mach = np.repeat([2.0, 5.0, 8.0, 10.0], 3)
    cone = np.radians(np.tile([5.0, 12.0, 20.0], 4))
    r = taylor_maccoll(mach, cone)
    wedge = oblique_shock(mach, theta_from_beta(mach, r.shock_angle))
    np.testing.assert_allclose(wedge.beta, r.shock_angle, rtol=1e-13)
    np.testing.assert_allclose(r.p_shock_ratio, wedge.p_ratio, rtol=1e-12)
    np.testing.assert_allclose(r.mach_shock, wedge.mach2, rtol=1e-12)
    # The cone is weaker than the wedge of the same angle (3-D relieving effect).
    assert np.all(r.shock_angle < oblique_shock(mach, cone).beta)
    assert np.all(r.p_surface_ratio > r.p_shock_ratio)  # isentropic compression to the surface


def test_cone_surface_consistency():
    """Surface ratios are consistent: p = rho T and p0 from isentropic (NACA 1135 eqs. 43-45)."""
    mach, cone = np.array([3.0, 6.0]), np.radians([12.0, 20.0])
    r = taylor_maccoll(mach, cone)
    np.testing.assert_allclose(r.p_surface_ratio, r.rho_surface_ratio * r.T_surface_ratio)
    p0_inf = isentropic(mach).p0_p
    p0_c = isentropic(r.mach_surface).p0_p * r.p_surface_ratio
    np.testing.assert_allclose(p0_c / p0_inf, r.p0_ratio, rtol=1e-13)


def test_zero_deflection_is_mach_wave():
    """theta = 0 gives the Mach wave beta = asin(1/M) and unit jumps (NACA 1135 eq. 52)."""
    s = oblique_shock(MACHS, 0.0)
    np.testing.assert_allclose(s.beta, np.arcsin(1.0 / MACHS), rtol=1e-15)
    np.testing.assert_allclose(s.beta, mach_angle(MACHS), rtol=1e-15)
    for ratio in (s.p_ratio, s.T_ratio, s.rho_ratio, s.p0_ratio):
        np.testing.assert_allclose(ratio, 1.0, atol=1e-13)
    np.testing.assert_allclose(s.mach2, MACHS, rtol=1e-13)
    tiny = oblique_shock(MACHS, 1e-9)
    np.testing.assert_allclose(tiny.beta, mach_angle(MACHS), atol=1e-8)
    cone0 = taylor_maccoll(MACHS, 0.0)
    np.testing.assert_allclose(cone0.shock_angle, mach_angle(MACHS), rtol=1e-15)
    np.testing.assert_allclose(cone0.p_surface_ratio, 1.0, atol=1e-13)
    np.testing.assert_allclose(cone0.mach_surface, MACHS, rtol=1e-13)


def test_normal_shock_is_oblique_at_90_deg():
    """beta = 90 deg gives zero deflection and the normal-shock jumps (NACA 1135 eqs. 93-99)."""
    n = normal_shock(MACHS)
    s = oblique_shock_from_beta(MACHS, np.pi / 2)
    np.testing.assert_allclose(s.theta, 0.0, atol=1e-15)
    for a, b in [
        (s.mach2, n.mach2),
        (s.p_ratio, n.p_ratio),
        (s.T_ratio, n.T_ratio),
        (s.rho_ratio, n.rho_ratio),
        (s.p0_ratio, n.p0_ratio),
    ]:
        np.testing.assert_allclose(a, b, rtol=1e-14)
    strong0 = oblique_shock(MACHS, 0.0, strong=True)
    np.testing.assert_allclose(strong0.beta, np.pi / 2, rtol=1e-15)
    np.testing.assert_allclose(strong0.p_ratio, n.p_ratio, rtol=1e-14)


def test_normal_shock_textbook():
    """Normal shock at M = 2 (NACA 1135 table): M2 = 0.57735, p2/p1 = 4.5, p02/p01 = 0.72087."""
    n = normal_shock(2.0)
    assert n.mach2 == pytest.approx(np.sqrt(1.0 / 3.0), rel=1e-14)
    assert n.p_ratio == pytest.approx(4.5, rel=1e-15)
    assert n.rho_ratio == pytest.approx(8.0 / 3.0, rel=1e-15)
    assert n.p0_ratio == pytest.approx(0.72087, abs=5e-6)


def test_strong_branch():
    """Strong and weak roots of eq. 150 straddle beta_max and both satisfy eq. 138 (NACA 1135)."""
    mach = np.repeat(MACHS, 4)
    theta = np.tile([0.1, 0.5, 0.9, 0.99], len(MACHS)) * max_deflection(mach)
    weak = oblique_shock(mach, theta)
    strong = oblique_shock(mach, theta, strong=True)
    bmax = beta_max_deflection(mach)
    assert np.all(weak.beta < bmax) and np.all(strong.beta > bmax)
    np.testing.assert_allclose(theta_from_beta(mach, weak.beta), theta, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(theta_from_beta(mach, strong.beta), theta, rtol=1e-12, atol=1e-15)
    assert np.all(strong.mach2 < 1.0)
    assert np.all(strong.p_ratio > weak.p_ratio) and np.all(strong.p0_ratio < weak.p0_ratio)


def test_theta_beta_round_trip():
    """oblique_shock(M, theta_from_beta(M, beta)).beta == beta on the weak branch (eq. 138)."""
    mach = np.repeat(MACHS, 5)
    mu, bmax = mach_angle(mach), beta_max_deflection(mach)
    beta = mu + np.tile([0.01, 0.2, 0.5, 0.8, 0.97], len(MACHS)) * (bmax - mu)
    theta = theta_from_beta(mach, beta)
    np.testing.assert_allclose(oblique_shock(mach, theta).beta, beta, rtol=1e-12)


def test_area_ratio_round_trip_both_branches():
    """mach_from_area_ratio inverts area_ratio on both branches (NACA 1135 eq. 80)."""
    sup = np.array([1.0, 1.001, 1.5, 2.0, 3.0, 5.0, 10.0, 25.0])
    sub = np.array([1.0, 0.999, 0.8, 0.5, 0.2, 0.05, 0.01])
    np.testing.assert_allclose(mach_from_area_ratio(area_ratio(sup)), sup, rtol=1e-12)
    np.testing.assert_allclose(
        mach_from_area_ratio(area_ratio(sub), supersonic=False), sub, rtol=1e-12
    )
    for gamma in (1.1, 1.3, 5.0 / 3.0):
        np.testing.assert_allclose(
            mach_from_area_ratio(area_ratio(sup, gamma), gamma), sup, rtol=1e-11
        )


def test_prandtl_meyer_round_trip():
    """prandtl_meyer_inverse inverts prandtl_meyer (NACA 1135 eq. 171), several gammas."""
    mach = np.array([1.0, 1.0001, 1.1, 1.5, 2.0, 3.0, 5.0, 10.0, 30.0])
    for gamma in (1.4, 1.2, 5.0 / 3.0):
        nu = prandtl_meyer(mach, gamma)
        np.testing.assert_allclose(prandtl_meyer_inverse(nu, gamma), mach, rtol=1e-11)
    assert nu_max(1.4) == pytest.approx(np.radians(130.45408), abs=1e-7)


def test_max_cone_angle_bounds_solution():
    """Cones just below max_cone_angle are attached and cones exceed wedges' detachment angle.

    The maximum cone angle exceeds the wedge detachment angle (Anderson MCF fig. 10.5).
    """
    mach = np.array([2.0, 3.0, 8.0])
    cmax = max_cone_angle(mach)
    assert np.all(cmax > max_deflection(mach))
    r = taylor_maccoll(mach, 0.995 * cmax)
    assert np.all(np.isfinite(r.shock_angle))
    # NACA 1135 chart 5: maximum cone half-angle ~ 40.7 deg at M = 2, ~ 57.8 deg as M -> inf.
    assert np.degrees(cmax[0]) == pytest.approx(40.7, abs=0.1)
    assert np.degrees(max_cone_angle(50.0)) == pytest.approx(57.7, abs=0.3)


def test_broadcasting_shapes():
    """Mach, angle and gamma broadcast like numpy arrays; scalars give scalars."""
    mach = np.array([[2.0], [3.0]])
    theta = np.radians([5.0, 10.0, 15.0])
    s = oblique_shock(mach, theta, np.array([1.4, 1.3, 1.2]))
    assert s.beta.shape == (2, 3)
    assert np.ndim(oblique_shock(2.0, 0.1).beta) == 0
    assert taylor_maccoll(mach, theta).shock_angle.shape == (2, 3)
    assert np.ndim(taylor_maccoll(3.0, 0.2).shock_angle) == 0

"""Mach 5-20 cross-checks against independent scipy solutions (scipy is used in tests only).

Oblique shock: the closed-form cubic solution (NACA 1135 eq. 150) vs scipy ``brentq`` on the
theta-beta-M relation (NACA 1135 eq. 138). Cones: our vectorised RK4 shooting vs scipy
``solve_ivp`` (DOP853, rtol 1e-12) on the Taylor-Maccoll equation (Anderson MCF eq. 10.15),
with the post-shock state from the Rankine-Hugoniot relations, and ``brentq`` on the shock angle.
"""

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from astpe_mdao.gasdynamics import (
    beta_max_deflection,
    mach_angle,
    max_deflection,
    oblique_shock,
    taylor_maccoll,
)


def _theta_beta_m(beta, mach, gamma):
    """theta(beta) written out independently from NACA 1135 eq. 138."""
    m2s2 = (mach * np.sin(beta)) ** 2
    return np.arctan(
        2.0 / np.tan(beta) * (m2s2 - 1.0) / (mach**2 * (gamma + np.cos(2.0 * beta)) + 2.0)
    )


def _ref_beta(mach, theta, gamma, strong=False):
    mu, bmax = np.arcsin(1.0 / mach), beta_max_deflection(mach, gamma)
    lo, hi = (bmax, np.pi / 2) if strong else (mu, bmax)
    return brentq(lambda b: _theta_beta_m(b, mach, gamma) - theta, lo, hi, xtol=1e-15, rtol=1e-15)


def _ref_cone(mach, cone, gamma=1.4):
    """Shock angle and surface Mach by solve_ivp + brentq (Anderson MCF section 10.4)."""

    def post_shock(beta):
        mn1 = mach * np.sin(beta)
        mn2 = np.sqrt((1.0 + 0.5 * (gamma - 1.0) * mn1**2) / (gamma * mn1**2 - 0.5 * (gamma - 1.0)))
        delta = _theta_beta_m(beta, mach, gamma)
        m2 = mn2 / np.sin(beta - delta)
        v = (2.0 / ((gamma - 1.0) * m2**2) + 1.0) ** -0.5
        return [v * np.cos(beta - delta), -v * np.sin(beta - delta)]

    def rhs(theta, y):
        vr, vt = y
        a = 0.5 * (gamma - 1.0) * (1.0 - vr**2 - vt**2)
        return [vt, (vt**2 * vr - a * (2.0 * vr + vt / np.tan(theta))) / (a - vt**2)]

    def resid(beta):
        sol = solve_ivp(
            rhs, (beta, cone), post_shock(beta), method="DOP853", rtol=1e-12, atol=1e-14
        )
        return sol.y[1, -1], sol.y[0, -1]

    # Bracket: above the Mach angle, below the wedge shock of the same angle.
    upper = oblique_shock(mach, cone, gamma).beta
    beta = brentq(lambda b: resid(b)[0], np.arcsin(1.0 / mach) + 1e-8, upper, xtol=1e-14)
    v = resid(beta)[1]
    return beta, np.sqrt(2.0 * v**2 / ((gamma - 1.0) * (1.0 - v**2)))


def test_oblique_vs_brentq_mach_5_to_20():
    """Closed-form weak and strong oblique shocks vs scipy brentq on eq. 138 (NACA 1135)."""
    rng = np.random.default_rng(20)
    mach = rng.uniform(5.0, 20.0, 60)
    gamma = rng.uniform(1.15, 1.67, 60)
    theta = rng.uniform(0.0, 0.995, 60) * max_deflection(mach, gamma)
    weak = oblique_shock(mach, theta, gamma).beta
    strong = oblique_shock(mach, theta, gamma, strong=True).beta
    ref_w = np.array([_ref_beta(*a) for a in zip(mach, theta, gamma, strict=True)])
    ref_s = np.array([_ref_beta(*a, strong=True) for a in zip(mach, theta, gamma, strict=True)])
    np.testing.assert_allclose(weak, ref_w, atol=1e-11, rtol=0)
    np.testing.assert_allclose(strong, ref_s, atol=1e-11, rtol=0)


def test_taylor_maccoll_vs_solve_ivp_mach_5_to_20():
    """Vectorised RK4 Taylor-Maccoll vs solve_ivp + brentq (Taylor & Maccoll 1933), to 1e-9."""
    mach = np.array([5.0, 5.0, 8.0, 10.0, 12.0, 15.0, 20.0, 20.0])
    cone = np.radians([3.0, 30.0, 10.0, 20.0, 7.0, 35.0, 2.0, 15.0])
    ours = taylor_maccoll(mach, cone)
    ref = np.array([_ref_cone(m, c) for m, c in zip(mach, cone, strict=True)])
    np.testing.assert_allclose(ours.shock_angle, ref[:, 0], atol=1e-9, rtol=0)
    np.testing.assert_allclose(ours.mach_surface, ref[:, 1], rtol=1e-8)
    assert np.all(ours.shock_angle > mach_angle(mach))

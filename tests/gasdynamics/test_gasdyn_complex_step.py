"""Complex-step derivatives (DESIGN.md section 4) vs central differences of the real functions.

Complex step: Squire & Trapp, SIAM Review 40(1) 1998; Martins, Sturdza & Alonso, ACM TOMS 29(3)
2003. Every public function is differentiated in each sensible argument; the iterative solvers are
also checked against the implicit-function theorem to show their complex parts are converged.
"""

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
    oblique_shock,
    prandtl_meyer,
    prandtl_meyer_inverse,
    taylor_maccoll,
    theta_from_beta,
)
from astpe_mdao.gasdynamics import cones as _cones

H = 1e-30


def cs(fun, x):
    return np.imag(fun(x + 1j * H)) / H


def fd(fun, x, rel=1e-5):
    h = rel * max(abs(x), 1e-3)
    return (fun(x + h) - fun(x - h)) / (2.0 * h)


def agree(fun, x, rtol=1e-6, atol=1e-9, rel=1e-5):
    d_cs, d_fd = cs(fun, x), fd(fun, x, rel)
    assert np.isfinite(d_cs)
    assert d_cs == pytest.approx(d_fd, rel=rtol, abs=atol), (d_cs, d_fd)


@pytest.mark.parametrize("attr", ["T0_T", "p0_p", "rho0_rho", "A_Astar"])
def test_isentropic_cs(attr):
    """isentropic(): d/dM and d/dgamma (NACA 1135 eqs. 43-45, 80)."""
    agree(lambda m: getattr(isentropic(m), attr), 2.7)
    agree(lambda g: getattr(isentropic(2.7, g), attr), 1.3)
    agree(lambda m: area_ratio(m), 0.4)


@pytest.mark.parametrize("supersonic,ar", [(True, 2.5), (True, 40.0), (False, 2.5), (False, 1.02)])
def test_mach_from_area_ratio_cs_converged(supersonic, ar):
    """Newton in complex arithmetic converges the complex part: dM/d(A/A*) = 1 / (dA/A*/dM)."""
    m = mach_from_area_ratio(ar, supersonic=supersonic)
    d = cs(lambda a: mach_from_area_ratio(a, supersonic=supersonic), ar)
    assert d == pytest.approx(1.0 / cs(area_ratio, m), rel=1e-13)
    agree(lambda a: mach_from_area_ratio(a, supersonic=supersonic), ar)
    agree(lambda g: mach_from_area_ratio(ar, g, supersonic=supersonic), 1.3)


@pytest.mark.parametrize("attr", ["mach2", "p_ratio", "T_ratio", "rho_ratio", "p0_ratio"])
def test_normal_shock_cs(attr):
    """normal_shock(): d/dM and d/dgamma (NACA 1135 eqs. 93-99)."""
    agree(lambda m: getattr(normal_shock(m), attr), 3.3)
    agree(lambda g: getattr(normal_shock(3.3, g), attr), 1.25)


@pytest.mark.parametrize("strong", [False, True])
@pytest.mark.parametrize(
    "attr", ["beta", "mach2", "p_ratio", "T_ratio", "rho_ratio", "p0_ratio", "mach_n1"]
)
@pytest.mark.parametrize("mach,theta", [(2.0, 0.2), (7.0, 0.35), (15.0, 0.05)])
def test_oblique_shock_cs(mach, theta, attr, strong):
    """oblique_shock(): d/dM, d/dtheta, d/dgamma, weak and strong (NACA 1135 eqs. 138, 150)."""
    agree(lambda m: getattr(oblique_shock(m, theta, strong=strong), attr), mach)
    agree(lambda t: getattr(oblique_shock(mach, t, strong=strong), attr), theta)
    agree(lambda g: getattr(oblique_shock(mach, theta, g, strong=strong), attr), 1.3)


def test_oblique_shock_cs_at_zero_deflection():
    """At theta = 0, d beta / d theta = 1 / (d theta / d beta at the Mach angle) (eq. 138)."""
    for mach in (1.5, 3.0, 10.0):
        mu = mach_angle(mach)
        dbeta = cs(lambda t, m=mach: oblique_shock(m, t).beta, 0.0)
        assert dbeta == pytest.approx(
            1.0 / cs(lambda b, m=mach: theta_from_beta(m, b), mu), rel=1e-12
        )
        assert cs(lambda m: oblique_shock(m, 0.0).beta, mach) == pytest.approx(
            cs(mach_angle, mach), rel=1e-12
        )


def test_oblique_shock_cs_implicit_function():
    """Polished beta satisfies eq. 138 in complex arithmetic: d beta/dM = -(dth/dM)/(dth/db)."""
    mach, theta = 6.0, 0.3
    beta = oblique_shock(mach, theta).beta
    dth_dm = cs(lambda m: theta_from_beta(m, beta), mach)
    dth_db = cs(lambda b: theta_from_beta(mach, b), beta)
    assert cs(lambda m: oblique_shock(m, theta).beta, mach) == pytest.approx(
        -dth_dm / dth_db, rel=1e-13
    )


def test_shock_angle_functions_cs():
    """theta_from_beta, max_deflection, beta_max_deflection, mach_angle (NACA 1135 138, 168)."""
    agree(lambda m: theta_from_beta(m, 0.5), 4.0)
    agree(lambda b: theta_from_beta(4.0, b), 0.5)
    agree(lambda g: theta_from_beta(4.0, 0.5, g), 1.3)
    for mach in (1.5, 4.0, 12.0):
        agree(max_deflection, mach)
        agree(beta_max_deflection, mach)
        agree(mach_angle, mach)
        agree(lambda g, m=mach: max_deflection(m, g), 1.3)


def test_prandtl_meyer_cs_converged():
    """prandtl_meyer and its Newton inverse; the inverse's complex part is converged exactly."""
    for mach in (1.05, 2.0, 6.0):
        agree(prandtl_meyer, mach)
        agree(lambda g, m=mach: prandtl_meyer(m, g), 1.3)
    for nu in (0.01, 0.4, 1.5):
        m = prandtl_meyer_inverse(nu)
        assert cs(prandtl_meyer_inverse, nu) == pytest.approx(1.0 / cs(prandtl_meyer, m), rel=1e-13)
        agree(prandtl_meyer_inverse, nu)
        agree(lambda g, n=nu: prandtl_meyer_inverse(n, g), 1.3)


CONE_ATTRS = [
    "shock_angle",
    "mach_surface",
    "p_surface_ratio",
    "p_shock_ratio",
    "T_surface_ratio",
    "rho_surface_ratio",
]


@pytest.mark.parametrize("mach,cone", [(2.5, 0.2), (8.0, 0.08), (12.0, 0.5)])
def test_taylor_maccoll_cs(mach, cone):
    """taylor_maccoll(): d/dM, d/dcone, d/dgamma of every output (Taylor & Maccoll 1933).

    One vectorised complex call perturbs M, cone and gamma in separate elements; one vectorised
    real call evaluates all six central-difference points.
    """
    x0 = np.array([mach, cone, 1.35])
    eye = np.eye(3)
    args_c = x0[:, None] + 1j * H * eye  # column j perturbs argument j
    rc = taylor_maccoll(*args_c)
    h = 1e-6 * x0
    args_fd = np.concatenate([x0[:, None] + h * eye, x0[:, None] - h * eye], axis=1)
    r = taylor_maccoll(*args_fd)
    for attr in CONE_ATTRS:
        d_cs = np.imag(getattr(rc, attr)) / H
        v = getattr(r, attr)
        d_fd = (v[:3] - v[3:]) / (2.0 * h)
        np.testing.assert_allclose(d_cs, d_fd, rtol=2e-6, atol=1e-9, err_msg=attr)


def test_taylor_maccoll_cs_converged_vectorised():
    """Complex Newton converges the imaginary part of beta: implicit-function theorem on R(beta).

    d beta / dM = -(dR/dM) / (dR/dbeta) with both partials by complex step of the shooting
    residual at the converged (real) beta, for several cones in one vectorised call.
    """
    mach = np.array([2.0, 5.0, 10.0, 20.0])
    cone = np.radians([10.0, 25.0, 5.0, 30.0])
    gamma = np.full(4, 1.4)
    beta = taylor_maccoll(mach, cone).shock_angle
    dbeta = np.imag(taylor_maccoll(mach + 1j * H, cone).shock_angle) / H
    dr_dm = np.imag(_cones._residual(mach + 1j * H, beta, cone, gamma)) / H
    dr_db = np.imag(_cones._residual(mach, beta + 1j * H, cone, gamma)) / H
    np.testing.assert_allclose(dbeta, -dr_dm / dr_db, rtol=1e-9)


def test_max_cone_angle_cs():
    """max_cone_angle(): d/dM and d/dgamma via the envelope theorem (Taylor & Maccoll 1933)."""
    mach, gamma, h = 3.0, 1.3, 1e-4
    d_cs = (
        np.imag(max_cone_angle(mach + 1j * H * np.array([1, 0]), gamma + 1j * H * np.array([0, 1])))
        / H
    )
    v = max_cone_angle(
        np.array([mach + h, mach - h, mach, mach]), np.array([gamma, gamma, gamma + h, gamma - h])
    )
    d_fd = np.array([v[0] - v[1], v[2] - v[3]]) / (2.0 * h)
    np.testing.assert_allclose(d_cs, d_fd, rtol=1e-5)

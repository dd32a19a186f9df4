"""Tests of gasdynamics.cones.cone_field (Taylor-Maccoll field between shock and cone)."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from astpe_mdao.gasdynamics.cones import cone_field, taylor_maccoll
from astpe_mdao.gasdynamics.shocks import oblique_shock_from_beta

# (Mach, shock angle [deg]) on the weak branch of the cone solution.
CASES = [(8.0, 12.0), (3.0, 30.0), (1.5, 50.0), (20.0, 8.0), (5.0, 25.0)]


def _v_prime(m, g=1.4):
    """V / V_max (Anderson, Modern Compressible Flow, 3rd ed., eq. 10.16)."""
    return (2.0 / ((g - 1.0) * m * m) + 1.0) ** -0.5


@pytest.mark.parametrize(("mach", "beta_deg"), CASES)
def test_surface_matches_taylor_maccoll(mach, beta_deg):
    f = cone_field(mach, np.radians(beta_deg))
    tm = taylor_maccoll(mach, f.cone_angle)
    assert tm.shock_angle == pytest.approx(np.radians(beta_deg), abs=1e-9)
    assert f.mach[-1] == pytest.approx(tm.mach_surface, rel=1e-9)
    assert f.p_ratio[-1] == pytest.approx(tm.p_surface_ratio, rel=1e-9)
    assert f.T_ratio[-1] == pytest.approx(tm.T_surface_ratio, rel=1e-9)
    assert f.rho_ratio[-1] == pytest.approx(tm.rho_surface_ratio, rel=1e-9)
    assert f.p0_ratio == pytest.approx(tm.p0_ratio, rel=1e-12)


@pytest.mark.parametrize(("mach", "beta_deg"), CASES)
def test_grid_and_v_theta_zero_at_cone(mach, beta_deg):
    f = cone_field(mach, np.radians(beta_deg), n=120)
    assert f.theta.shape == f.v_r.shape == f.p_ratio.shape == (120,)
    assert f.theta[0] == f.shock_angle == np.radians(beta_deg)
    assert f.theta[-1] == f.cone_angle
    assert np.all(np.diff(f.theta) < 0.0)
    assert abs(f.v_theta[-1]) < 1e-13
    assert np.all(f.v_theta[:-1] < 0.0)
    # compression along the cone field: pressure rises from the shock to the surface
    assert np.all(np.diff(f.p_ratio) > 0.0)


@pytest.mark.parametrize(("mach", "beta_deg"), CASES)
def test_shock_values_are_oblique_shock_jump(mach, beta_deg):
    """Just behind the shock: tangential velocity conserved, normal mass flux conserved
    (NACA 1135 eqs. 127-132 with the normal Mach number M sin(beta))."""
    beta = np.radians(beta_deg)
    f = cone_field(mach, beta)
    sh = oblique_shock_from_beta(mach, beta)
    v1 = _v_prime(mach)
    assert f.v_r[0] == pytest.approx(v1 * np.cos(beta), rel=1e-13)
    assert -f.v_theta[0] == pytest.approx(v1 * np.sin(beta) / sh.rho_ratio, rel=1e-12)
    assert f.p_ratio[0] == pytest.approx(sh.p_ratio, rel=1e-12)
    assert f.T_ratio[0] == pytest.approx(sh.T_ratio, rel=1e-12)
    assert f.rho_ratio[0] == pytest.approx(sh.rho_ratio, rel=1e-12)
    assert f.mach[0] == pytest.approx(sh.mach2, rel=1e-12)


@pytest.mark.parametrize(("mach", "beta_deg"), CASES)
def test_isentropic_between_shock_and_cone(mach, beta_deg):
    g = 1.4
    f = cone_field(mach, np.radians(beta_deg))
    # total pressure over freestream total pressure from the local p, M (NACA 1135 eq. 44)
    p0 = f.p_ratio * (1 + 0.5 * (g - 1) * f.mach**2) ** (g / (g - 1))
    p0 /= (1 + 0.5 * (g - 1) * mach**2) ** (g / (g - 1))
    np.testing.assert_allclose(p0, f.p0_ratio, rtol=1e-10)
    # p / rho^gamma constant (isentropic) and ideal gas p = rho T
    s = f.p_ratio / f.rho_ratio**g
    np.testing.assert_allclose(s, s[0], rtol=1e-10)
    np.testing.assert_allclose(f.p_ratio, f.rho_ratio * f.T_ratio, rtol=1e-13)


@pytest.mark.parametrize(("mach", "beta_deg"), CASES[:3])
def test_field_against_solve_ivp(mach, beta_deg):
    """Independent integration of the Taylor-Maccoll ODE (Anderson MCF eq. 10.15) by scipy."""
    g = 1.4
    f = cone_field(mach, np.radians(beta_deg))

    def rhs(th, y):
        vr, vt = y
        a = 0.5 * (g - 1) * (1 - vr * vr - vt * vt)
        return [vt, (vt * vt * vr - a * (2 * vr + vt / np.tan(th))) / (a - vt * vt)]

    sol = solve_ivp(
        rhs, (f.theta[0], f.theta[-1]), [f.v_r[0], f.v_theta[0]], method="DOP853",
        rtol=1e-13, atol=1e-15, t_eval=f.theta,
    )
    np.testing.assert_allclose(sol.y[0], f.v_r, atol=1e-11)
    np.testing.assert_allclose(sol.y[1], f.v_theta, atol=1e-11)


def test_resolution_independent_cone_angle():
    a = cone_field(8.0, np.radians(12.0), n=2)
    b = cone_field(8.0, np.radians(12.0), n=400)
    assert a.cone_angle == pytest.approx(b.cone_angle, abs=1e-12)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"mach": 1.0, "shock_angle": 1.0},
        {"mach": 8.0, "shock_angle": 0.1},  # below the Mach angle
        {"mach": 8.0, "shock_angle": np.pi / 2},
        {"mach": 8.0, "shock_angle": 0.2, "n": 1},
        {"mach": 8.0, "shock_angle": 0.2, "n": 2.5},
        {"mach": 8.0 + 1e-30j, "shock_angle": 0.2},  # real-valued by design
        {"mach": np.array([8.0, 9.0]), "shock_angle": 0.2},
        {"mach": 8.0, "shock_angle": 0.2, "gamma": 1.0},
    ],
)
def test_bad_arguments(kwargs):
    with pytest.raises(ValueError):
        cone_field(**kwargs)


def test_taylor_maccoll_complex_step_unaffected():
    """cone_field is real-only; taylor_maccoll (same module) still carries complex steps."""
    h = 1e-30
    c = 0.15
    d_cs = taylor_maccoll(8.0, c + 1j * h).shock_angle.imag / h
    d_fd = (taylor_maccoll(8.0, c + 1e-6).shock_angle - taylor_maccoll(8.0, c - 1e-6).shock_angle)
    assert d_cs == pytest.approx(d_fd / 2e-6, rel=1e-6)

"""Eckert reference-temperature skin friction and heating (astpe_mdao/vehicle/viscous.py).

Reference formulas: ../shared/reference/atmosphere_thermal_structure.md, rows "Eckert
reference temperature" and "flat plate with reference properties"; Sutherland constants of the
US Standard Atmosphere 1976 (eq. 51; its table value mu(288.15 K) = 1.7894e-5 Pa s).
"""

import numpy as np
import pytest

from astpe_mdao.vehicle import viscous as vc

H = 1e-30
R = 8314.32 / 28.9644  # US76 R*/M0 = 287.053072 J/(kg K), the value of constants.R_AIR
# Hand-computed point: p_e = 1000 Pa, T_e = 220 K, M_e = 6, T_w = 1000 K, x = 1 m.
P_E, T_E, M_E, T_W, X = 1000.0, 220.0, 6.0, 1000.0, 1.0


def test_sutherland_us76_sea_level():
    np.testing.assert_allclose(vc.sutherland_viscosity(288.15), 1.7894e-5, rtol=1e-4)


def test_reference_temperature_forms():
    # T* = 220 (1 + 0.032 * 36 + 0.58 (1000/220 - 1)) = 473.44 + 452.4 = 925.84 K
    assert vc.reference_temperature(T_E, M_E, T_W) == pytest.approx(925.84, rel=1e-14)
    # Recovery form: 0.28 T_e + 0.5 T_w + 0.22 T_r, T_r = T_e (1 + sqrt(0.72) 0.2 M^2)
    t_r = T_E * (1.0 + np.sqrt(0.72) * 0.2 * 36.0)
    assert vc.reference_temperature(T_E, M_E, T_W, form="recovery") == pytest.approx(
        0.28 * T_E + 0.5 * T_W + 0.22 * t_r, rel=1e-14
    )
    # The two forms coincide without compressibility and wall heating, and agree to ~15 % over
    # M_e <= 10, 0.5 <= T_w/T_e <= 10 (the 0.032 vs 0.22 r (g-1)/2 = 0.037 coefficient).
    assert vc.reference_temperature(300.0, 0.0, 300.0, form="recovery") == pytest.approx(300.0)
    assert vc.reference_temperature(300.0, 0.0, 300.0) == pytest.approx(300.0)
    m, tw = np.meshgrid(np.linspace(0.0, 10.0, 11), np.linspace(0.5, 10.0, 11))
    a = vc.reference_temperature(1.0, m, tw)
    b = vc.reference_temperature(1.0, m, tw, form="recovery")
    assert np.max(np.abs(a / b - 1.0)) < 0.15
    with pytest.raises(ValueError):
        vc.reference_temperature(1.0, 1.0, 1.0, form="other")


def test_hand_computed_laminar_and_turbulent_point():
    # rho* = 1000 / (287.053072 * 925.84) = 3.76272e-3 kg/m^3
    # mu* = 1.458e-6 * 925.84^1.5 / (925.84 + 110.4) = 3.96370e-5 Pa s
    # u_e = 6 sqrt(1.4 * 287.053072 * 220) = 1784.05 m/s
    # Re*_x = rho* u_e x / mu* = 1.69359e5
    # laminar:   cf* = 0.664 / sqrt(Re*) = 1.61348e-3, St* = 0.332 Re*^-1/2 0.72^-2/3 = 1.00426e-3
    # turbulent: cf* = 0.0592 Re*^-0.2 = 5.32795e-3, St* = 0.0296 Re*^-0.2 0.72^-2/3 = 3.31621e-3
    lam = vc.eckert(P_E, T_E, M_E, X, T_W, transition_re_theta_over_me=1e9)
    tur = vc.eckert(P_E, T_E, M_E, X, T_W)
    assert not lam.turbulent and tur.turbulent
    assert lam.rho_ref == pytest.approx(3.76272e-3, rel=1e-5)
    assert lam.mu_ref == pytest.approx(3.96370e-5, rel=1e-5)
    assert lam.u_e == pytest.approx(1784.05, rel=1e-5)
    assert lam.Re_x == pytest.approx(1.69359e5, rel=1e-5)
    assert lam.cf == pytest.approx(1.61348e-3, rel=1e-5)
    assert lam.St == pytest.approx(1.00426e-3, rel=1e-5)
    assert tur.cf == pytest.approx(5.32795e-3, rel=1e-5)
    assert tur.St == pytest.approx(3.31621e-3, rel=1e-5)
    # tau = 0.5 rho* u^2 cf*; q = rho* u c_p St* (T_aw - T_w), c_p = 3.5 R
    cp = 3.5 * R
    for res in (lam, tur):
        assert res.tau_w == pytest.approx(0.5 * res.rho_ref * res.u_e**2 * res.cf, rel=1e-14)
        assert res.q_w == pytest.approx(
            res.rho_ref * res.u_e * cp * res.St * (res.T_aw - T_W), rel=1e-14
        )
    assert lam.tau_w == pytest.approx(9.6616, rel=1e-4)
    assert lam.q_w == pytest.approx(3820.47, rel=1e-5)


def test_recovery_temperature():
    lam = vc.eckert(P_E, T_E, M_E, X, T_W, transition_re_theta_over_me=1e9)
    tur = vc.eckert(P_E, T_E, M_E, X, T_W)
    # T_aw = T_e (1 + r (g-1)/2 M^2), r = Pr^1/2 (laminar), Pr^1/3 (turbulent)
    assert lam.T_aw == pytest.approx(220.0 * (1.0 + 0.72**0.5 * 0.2 * 36.0), rel=1e-14)
    assert tur.T_aw == pytest.approx(220.0 * (1.0 + 0.72 ** (1.0 / 3.0) * 0.2 * 36.0), rel=1e-14)
    assert lam.T_aw == pytest.approx(1564.07, rel=1e-5)
    # A wall above the recovery temperature is cooled by the flow (q_w < 0).
    assert vc.eckert(P_E, T_E, M_E, X, 2000.0).q_w < 0.0


def test_transition_location():
    x_tr = vc.eckert(P_E, T_E, M_E, X, T_W).x_transition
    # Re_theta / M_e at x_tr equals the criterion (Re_theta ~ sqrt(x) at fixed edge state)
    at = vc.eckert(P_E, T_E, M_E, x_tr, T_W)
    assert at.Re_theta / M_E == pytest.approx(250.0, rel=1e-12)
    assert at.x_transition == pytest.approx(x_tr, rel=1e-12)
    res = vc.eckert(P_E, T_E, M_E, np.array([0.99, 1.01]) * x_tr, T_W)
    np.testing.assert_array_equal(res.turbulent, [False, True])
    # user-settable criterion: 4x the criterion moves transition 16x downstream
    x4 = vc.eckert(P_E, T_E, M_E, X, T_W, transition_re_theta_over_me=1000.0).x_transition
    assert x4 == pytest.approx(16.0 * x_tr, rel=1e-12)


def test_panel_friction_matches_pointwise_integral():
    x_tr = vc.eckert(P_E, T_E, M_E, 0.5, T_W).x_transition
    x0, x1 = 0.5 * x_tr, 2.0 * x_tr
    pf = vc.panel_friction(x0, x1, P_E, T_E, M_E, T_W)
    assert pf.laminar_fraction == pytest.approx((x_tr - x0) / (x1 - x0), rel=1e-12)
    # Midpoint rule on a fine grid of the pointwise values (same edge state everywhere).
    n = 20000
    xs = x0 + (np.arange(n) + 0.5) * (x1 - x0) / n
    loc = vc.eckert(P_E, T_E, M_E, xs, T_W)
    np.testing.assert_allclose(pf.shear, np.sum(loc.tau_w) * (x1 - x0) / n, rtol=1e-4)
    np.testing.assert_allclose(pf.heat, np.sum(loc.q_w) * (x1 - x0) / n, rtol=1e-4)


def test_panel_shear_continuous_across_transition():
    x0, x1 = 0.1, 0.3
    # Edge pressure that puts transition exactly at each panel end: Re_theta ~ p^(1/2) at fixed
    # T, so x_tr ~ 1/p; find p with x_tr = x_end and step across it.
    base = vc.eckert(P_E, T_E, M_E, 1.0, T_W).x_transition
    for x_end in (x0, x1):
        p_star = P_E * base / x_end
        lo = vc.panel_friction(x0, x1, p_star * (1 - 1e-9), T_E, M_E, T_W)
        hi = vc.panel_friction(x0, x1, p_star * (1 + 1e-9), T_E, M_E, T_W)
        assert abs(hi.shear / lo.shear - 1.0) < 1e-8
        assert abs(hi.heat / lo.heat - 1.0) < 1e-8
    # versus the pointwise switch at the panel midpoint, which jumps by a factor ~2
    mid = 0.5 * (x0 + x1)
    p_mid = P_E * base / mid
    a = vc.eckert(P_E * 0 + p_mid * (1 - 1e-9), T_E, M_E, mid, T_W)
    b = vc.eckert(P_E * 0 + p_mid * (1 + 1e-9), T_E, M_E, mid, T_W)
    assert a.turbulent != b.turbulent and b.tau_w / a.tau_w > 1.5
    fr = [vc.panel_friction(x0, x1, p, T_E, M_E, T_W).laminar_fraction
          for p in (0.5 * P_E * base / x1, P_E * base / mid, 2.0 * P_E * base / x0)]
    np.testing.assert_allclose(fr, [1.0, 0.5, 0.0])


@pytest.mark.parametrize("x", [0.05, 1.0])  # laminar and turbulent
def test_eckert_complex_step_matches_central_differences(x):
    args = np.array([P_E, T_E, M_E, x, T_W])
    for k in range(5):
        def f(v, k=k):
            a = [complex(t) if np.iscomplexobj(v) else t for t in args]
            a[k] = v
            r = vc.eckert(*a)
            return np.array([r.tau_w, r.q_w, r.T_ref, r.Re_theta, r.T_aw])

        h = 1e-6 * args[k]
        d_cs = np.imag(f(args[k] + 1j * H)) / H
        d_fd = (f(args[k] + h) - f(args[k] - h)) / (2 * h)
        np.testing.assert_allclose(d_cs, d_fd, rtol=1e-6, atol=1e-12, err_msg=f"arg {k}")


@pytest.mark.parametrize("p", [0.5 * P_E, 3.0 * P_E])  # transition inside / laminar panel
def test_panel_friction_complex_step(p):
    args = np.array([0.1, 0.3, p, T_E, M_E, T_W])
    for k in range(6):
        def f(v, k=k):
            a = [complex(t) if np.iscomplexobj(v) else t for t in args]
            a[k] = v
            r = vc.panel_friction(*a)
            return np.array([r.shear, r.heat, r.laminar_fraction])

        h = 1e-6 * args[k]
        d_cs = np.imag(f(args[k] + 1j * H)) / H
        d_fd = (f(args[k] + h) - f(args[k] - h)) / (2 * h)
        np.testing.assert_allclose(d_cs, d_fd, rtol=1e-6, atol=1e-9, err_msg=f"arg {k}")


def test_vectorised_and_invalid():
    res = vc.eckert(np.full((2, 3), P_E), T_E, M_E, np.linspace(0.1, 1.0, 3), T_W)
    assert res.cf.shape == (2, 3)
    with pytest.raises(ValueError):
        vc.eckert(P_E, T_E, M_E, 0.0, T_W)
    with pytest.raises(ValueError):
        vc.panel_friction(0.3, 0.1, P_E, T_E, M_E, T_W)

"""Tabulated Taylor-Maccoll interpolant (astpe_mdao/gasdynamics/cone_table.py).

References: the exact solver ``taylor_maccoll`` (Taylor & Maccoll 1933; Anderson MCF sec. 10.4)
where it is reliable (cone angles >= 0.01 rad: below ~5e-3 rad it can converge to wrong roots,
e.g. 20 % pressure error at M = 5, theta_c = 3e-3), the generator's own bracketed shooting
``cone_table._solve_nodes`` at small angles, and slender-body theory
Cp = theta^2 (2 ln(2 / (beta theta)) - 1) (linearised slender-body theory) for the
zero-angle limit.
"""

import numpy as np
import pytest

from astpe_mdao.errors import ShockDetachedError
from astpe_mdao.gasdynamics import cone_table as ct
from astpe_mdao.gasdynamics.cones import max_cone_angle, taylor_maccoll

H = 1e-30


def _random_points(n, seed, s_lo=0.0):
    rng = np.random.default_rng(seed)
    mach = np.exp(rng.uniform(np.log(ct.MACH_MIN), np.log(ct.MACH_MAX), n))
    s = rng.uniform(s_lo, ct.S_MAX, n)
    return mach, s * ct._theta_max_kernel(ct._table(), mach)


def test_data_file_small():
    assert ct.DATA_FILE.stat().st_size < 500e3


def test_random_points_against_taylor_maccoll():
    mach, theta = _random_points(200, seed=7)
    keep = theta >= 0.01  # where the exact solver is cheap (module docstring)
    mach, theta = mach[keep], theta[keep]
    assert mach.size > 150
    tab = ct.cone_surface(mach, theta)
    ref = taylor_maccoll(mach, theta)
    assert np.max(np.abs(tab.p_ratio / ref.p_surface_ratio - 1.0)) < 1e-6
    assert np.max(np.abs(tab.T_ratio / ref.T_surface_ratio - 1.0)) < 1e-6
    assert np.max(np.abs(tab.mach / ref.mach_surface - 1.0)) < 1e-6
    assert np.max(np.abs(tab.shock_angle - ref.shock_angle)) < 1e-6


def test_small_angles_against_generator_solver():
    rng = np.random.default_rng(3)
    mach = np.exp(rng.uniform(np.log(ct.MACH_MIN), np.log(ct.MACH_MAX), 12))
    theta = np.exp(rng.uniform(np.log(2e-3), np.log(1e-2), 12))
    tab = ct.cone_surface(mach, theta)
    _, p, t, mc = ct._solve_nodes(mach, theta)
    assert np.max(np.abs(tab.p_ratio / p - 1.0)) < 1e-6
    assert np.max(np.abs(tab.T_ratio / t - 1.0)) < 1e-6
    assert np.max(np.abs(tab.mach / mc - 1.0)) < 1e-6


def test_theta_max_interpolant():
    mach = np.array([1.07, 1.5, 2.7, 6.3, 17.0, 29.0])
    tab = ct._theta_max_kernel(ct._table(), mach)
    assert np.max(np.abs(tab / max_cone_angle(mach) - 1.0)) < 1e-6


def test_zero_angle_limit():
    mach = np.array([1.05, 1.3, 3.0, 10.0, 30.0])
    tab = ct.cone_surface(mach, 0.0 * mach)
    np.testing.assert_array_equal(tab.p_ratio, 1.0)
    np.testing.assert_array_equal(tab.T_ratio, 1.0)
    np.testing.assert_allclose(tab.mach, mach, rtol=1e-15)
    np.testing.assert_allclose(tab.shock_angle, np.arcsin(1.0 / mach), rtol=1e-15)
    # Slender-body limit: p - 1 = (g/2) M^2 theta^2 (2 ln(2/(beta theta)) - 1) at M theta << 1.
    m = np.array([1.5, 3.0, 8.0])
    th = 3e-4 / m
    cp = th**2 * (2.0 * np.log(2.0 / (np.sqrt(m * m - 1.0) * th)) - 1.0)
    p = ct.cone_surface(m, th).p_ratio
    np.testing.assert_allclose(p - 1.0, 0.7 * m * m * cp, rtol=2e-3)
    # Pressure rises ~ theta^2 (times a log): the slope at zero vanishes.
    dp = np.imag(ct.cone_surface(m, 1e-6 + 1j * H).p_ratio) / H
    assert np.all(np.abs(dp) < 1e-2)
    d0 = np.imag(ct.cone_surface(m, 0.0 + 1j * H).p_ratio) / H
    np.testing.assert_array_equal(d0, 0.0)


def test_complex_step_matches_central_differences_of_interpolant():
    mach, theta = _random_points(20, seed=11, s_lo=0.02)
    h = 1e-6
    for arg in ("mach", "theta"):
        if arg == "mach":
            cs = ct.cone_surface(mach + 1j * H, theta)
            up, dn = ct.cone_surface(mach * (1 + h), theta), ct.cone_surface(mach * (1 - h), theta)
            step = 2 * h * mach
        else:
            cs = ct.cone_surface(mach, theta + 1j * H)
            up, dn = ct.cone_surface(mach, theta * (1 + h)), ct.cone_surface(mach, theta * (1 - h))
            step = 2 * h * theta
        for name in ("p_ratio", "T_ratio", "mach", "shock_angle"):
            d_cs = np.imag(getattr(cs, name)) / H
            d_fd = (getattr(up, name) - getattr(dn, name)) / step
            np.testing.assert_allclose(d_cs, d_fd, rtol=1e-6, atol=1e-8, err_msg=f"{name}/{arg}")


def test_table_derivative_close_to_exact_solver_derivative():
    mach, theta = np.array([2.0, 6.0]), np.array([0.2, 0.5])
    d_tab = np.imag(ct.cone_surface(mach, theta + 1j * H).p_ratio) / H
    d_ref = np.imag(taylor_maccoll(mach, theta + 1j * H).p_surface_ratio) / H
    np.testing.assert_allclose(d_tab, d_ref, rtol=1e-4)


def test_out_of_domain_falls_back_to_exact_solver():
    mach = np.array([2.0, 35.0, 1.04])
    theta = np.array([0.97 * ct._theta_max_kernel(ct._table(), 2.0), 0.3, 0.05])
    assert not ct.in_table(mach, theta).any()
    tab = ct.cone_surface(mach, theta)
    ref = taylor_maccoll(mach, theta)
    np.testing.assert_allclose(tab.p_ratio, ref.p_surface_ratio, rtol=1e-14)
    np.testing.assert_allclose(tab.mach, ref.mach_surface, rtol=1e-14)
    # Complex input through the fallback.
    cs = ct.cone_surface(mach[:1], theta[:1] + 1j * H)
    d_ref = np.imag(taylor_maccoll(mach[:1], theta[:1] + 1j * H).p_surface_ratio) / H
    np.testing.assert_allclose(np.imag(cs.p_ratio) / H, d_ref, rtol=1e-12)


def test_detached_cone_raises():
    with pytest.raises(ShockDetachedError):
        ct.cone_surface(3.0, 1.02 * ct._theta_max_kernel(ct._table(), 3.0))


def test_invalid_arguments():
    with pytest.raises(ValueError):
        ct.cone_surface(0.9, 0.1)
    with pytest.raises(ValueError):
        ct.cone_surface(2.0, -0.1)


def test_gamma_other_than_table_uses_exact_solver():
    tab = ct.cone_surface(3.0, 0.2, gamma=1.3)
    ref = taylor_maccoll(3.0, 0.2, 1.3)
    np.testing.assert_allclose(tab.p_ratio, ref.p_surface_ratio, rtol=1e-14)


@pytest.mark.slow
def test_generator_rebuilds_a_consistent_table(tmp_path):
    path = ct.build(n_x=12, n_psi=17, path=tmp_path / "t.npz")
    small = ct._Table(path)
    big = ct._table()
    assert small.coef.shape == (11, 16, 4, 4, 4)
    ref = np.load(ct.DATA_FILE)
    np.testing.assert_allclose(np.load(path)["log_theta_max"][[0, -1]],
                               ref["log_theta_max"][[0, -1]], rtol=1e-12)
    assert big.coef.shape[0] == ct.N_X - 1
    ct._TABLE = None

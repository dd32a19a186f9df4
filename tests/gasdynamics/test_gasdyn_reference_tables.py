"""Validation against the tables of ../shared/reference/gasdynamics.md (gamma = 1.4).

The tables are NACA Report 1135 (Ames Research Staff, 1953) oblique-shock / Prandtl-Meyer values
and Taylor-Maccoll (1933) sharp-cone values, rounded to 4 decimals (5 significant digits for the
inverse Prandtl-Meyer and A/A* entries), so the tolerances are half a unit in the last digit
plus a little: 1e-4 deg (angles are rounded to 1e-4 deg: we allow 0.6e-4) and 5e-5 absolute.
"""

import numpy as np
import pytest

from astpe_mdao.gasdynamics import (
    area_ratio,
    beta_max_deflection,
    isentropic,
    mach_from_area_ratio,
    max_deflection,
    oblique_shock,
    oblique_shock_from_beta,
    prandtl_meyer,
    prandtl_meyer_inverse,
    taylor_maccoll,
)

ANG = 0.6e-4  # deg: table angles are rounded to 1e-4 deg
VAL = 0.6e-4  # table ratios are rounded to 1e-4

# M, theta (deg), beta weak (deg), p2/p1, M2, p02/p01  (reference file, "Oblique shock")
OBLIQUE = [
    (2, 5, 34.3016, 1.3154, 1.8213, 0.9979),
    (2, 10, 39.3139, 1.7066, 1.6405, 0.9846),
    (2, 15, 45.3436, 2.1947, 1.4457, 0.9524),
    (2, 20, 53.4229, 2.8429, 1.2102, 0.8929),
    (3, 5, 23.1333, 1.4540, 2.7497, 0.9947),
    (3, 10, 27.3827, 2.0545, 2.5050, 0.9631),
    (3, 15, 32.2404, 2.8216, 2.2549, 0.8950),
    (3, 20, 37.7636, 3.7713, 1.9941, 0.7960),
    (3, 25, 44.1359, 4.9250, 1.7173, 0.6793),
    (3, 30, 52.0138, 6.3559, 1.4059, 0.5553),
]

# M, theta_max (deg), beta at theta_max (deg), M2 at theta_max  (reference file, "Detachment")
DETACH = [
    (1.5, 12.1127, 66.5889, 0.9213),
    (2, 22.9735, 64.6690, 0.9243),
    (2.5, 29.7974, 64.7822, 0.9402),
    (3, 34.0734, 65.2408, 0.9540),
]

# M, theta_c (deg), beta (deg), M_c, p_c/p_inf, Cp_c  (reference file, "Taylor-Maccoll")
CONES = [
    (2, 5, 30.0946, 1.9415, 1.0951, 0.03396),
    (2, 10, 31.2061, 1.8340, 1.2925, 0.10447),
    (2, 15, 33.9147, 1.7069, 1.5663, 0.20225),
    (2, 20, 37.7959, 1.5677, 1.9115, 0.32555),
    (2, 25, 42.5321, 1.4175, 2.3253, 0.47332),
    (2, 30, 48.0791, 1.2536, 2.8064, 0.64513),
    (2, 35, 54.7477, 1.0680, 3.3641, 0.84433),
    (2, 40, 64.8676, 0.8093, 4.1089, 1.11031),
    (3, 5, 19.7155, 2.8914, 1.1780, 0.02825),
    (3, 10, 21.7147, 2.7101, 1.5511, 0.08748),
    (3, 15, 25.2589, 2.5067, 2.0906, 0.17311),
    (3, 20, 29.6146, 2.2900, 2.7909, 0.28427),
    (3, 25, 34.4902, 2.0636, 3.6406, 0.41914),
    (3, 30, 39.7841, 1.8310, 4.6228, 0.57504),
    (3, 35, 45.5031, 1.5938, 5.7188, 0.74902),
    (3, 40, 51.7864, 1.3496, 6.9154, 0.93896),
]


@pytest.mark.parametrize("row", OBLIQUE, ids=lambda r: f"M{r[0]}-th{r[1]}")
def test_oblique_weak_table(row):
    """Weak oblique shock vs the NACA 1135 table rows of the reference file."""
    mach, theta, beta, p, m2, p0 = row
    s = oblique_shock(mach, np.radians(theta))
    assert np.degrees(s.beta) == pytest.approx(beta, abs=ANG)
    assert s.p_ratio == pytest.approx(p, abs=VAL)
    assert s.mach2 == pytest.approx(m2, abs=VAL)
    assert s.p0_ratio == pytest.approx(p0, abs=VAL)


def test_oblique_table_vectorised():
    """The whole NACA 1135 oblique table in one vectorised call (reference file)."""
    tab = np.array(OBLIQUE, dtype=float)
    s = oblique_shock(tab[:, 0], np.radians(tab[:, 1]))
    np.testing.assert_allclose(np.degrees(s.beta), tab[:, 2], atol=ANG, rtol=0)
    np.testing.assert_allclose(s.p_ratio, tab[:, 3], atol=VAL, rtol=0)
    np.testing.assert_allclose(s.mach2, tab[:, 4], atol=VAL, rtol=0)
    np.testing.assert_allclose(s.p0_ratio, tab[:, 5], atol=VAL, rtol=0)


@pytest.mark.parametrize("row", DETACH, ids=lambda r: f"M{r[0]}")
def test_detachment_table(row):
    """Detachment angle, wave angle and M2 at detachment (NACA 1135 eq. 168; reference file)."""
    mach, th_max, b_max, m2 = row
    assert np.degrees(max_deflection(mach)) == pytest.approx(th_max, abs=ANG)
    assert np.degrees(beta_max_deflection(mach)) == pytest.approx(b_max, abs=ANG)
    s = oblique_shock_from_beta(mach, beta_max_deflection(mach))
    assert s.mach2 == pytest.approx(m2, abs=VAL)
    # The solver at theta_max itself returns the double root.
    s2 = oblique_shock(mach, max_deflection(mach))
    assert np.degrees(s2.beta) == pytest.approx(b_max, abs=1e-3)


@pytest.mark.parametrize("mach,nu", [(1.5, 11.9052), (2.0, 26.3798), (3.0, 49.7573)])
def test_prandtl_meyer_table(mach, nu):
    """Prandtl-Meyer function, NACA 1135 eq. 171 table values (reference file)."""
    assert np.degrees(prandtl_meyer(mach)) == pytest.approx(nu, abs=ANG)


@pytest.mark.parametrize("nu,mach", [(10.0, 1.43497), (20.0, 1.77498), (30.0, 2.13391)])
def test_prandtl_meyer_inverse_table(nu, mach):
    """Inverse Prandtl-Meyer values of the reference file (5 decimals)."""
    assert prandtl_meyer_inverse(np.radians(nu)) == pytest.approx(mach, abs=6e-6)


@pytest.mark.parametrize("mach,ar", [(2.0, 1.68750), (3.0, 4.23457)])
def test_area_ratio_table(mach, ar):
    """Isentropic A/A* of the reference file (NACA 1135 eq. 80), both directions."""
    assert area_ratio(mach) == pytest.approx(ar, abs=6e-6)
    assert isentropic(mach).A_Astar == pytest.approx(ar, abs=6e-6)
    assert mach_from_area_ratio(ar) == pytest.approx(mach, abs=2e-5)


def test_isentropic_textbook_values():
    """NACA 1135 isentropic table at M = 2: T0/T = 1.8, p0/p = 7.8244, rho0/rho = 4.3469."""
    r = isentropic(2.0)
    assert r.T0_T == pytest.approx(1.8, rel=1e-15)
    assert r.p0_p == pytest.approx(7.8244, abs=1e-4)
    assert r.rho0_rho == pytest.approx(4.3469, abs=1e-4)


def test_taylor_maccoll_table():
    """All sharp-cone rows of the Taylor-Maccoll table (reference file), one vectorised call."""
    tab = np.array(CONES, dtype=float)
    mach = tab[:, 0]
    r = taylor_maccoll(mach, np.radians(tab[:, 1]))
    np.testing.assert_allclose(np.degrees(r.shock_angle), tab[:, 2], atol=ANG, rtol=0)
    np.testing.assert_allclose(r.mach_surface, tab[:, 3], atol=VAL, rtol=0)
    np.testing.assert_allclose(r.p_surface_ratio, tab[:, 4], atol=VAL, rtol=0)
    cp = (r.p_surface_ratio - 1.0) / (0.7 * mach**2)
    np.testing.assert_allclose(cp, tab[:, 5], atol=6e-6, rtol=0)

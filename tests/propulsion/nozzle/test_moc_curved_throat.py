"""Minimum-length planar nozzle with a circular-arc throat (``throat_radius``), design mode.

References: the isentropic area ratio A/A*(M_e) (Anderson 2003 eq. 5.20) that the design must reach
as n grows; the arc x = r sin(psi), y = h* + r (1 - cos psi) tangent to the throat; the maximum wall
angle nu(M_e)/2 while no reflected C+ reaches the arc, (nu(M_e) + K+_w)/2 otherwise (K- = nu(M_e)
on the last expansion C-, Anderson 2003 sec. 11.7); the sharp-throat limit r -> 0; mass and axial
momentum conservation on the control volume throat / wall / exit line.
"""

import numpy as np
import pytest

from astpe_mdao.gasdynamics.expansion import prandtl_meyer
from astpe_mdao.gasdynamics.isentropic_flow import area_ratio
from astpe_mdao.propulsion.nozzle import line_fluxes, minimum_length_nozzle, truncate_nozzle

H = 1e-30


def ar_error(mach, n, radius):
    noz = minimum_length_nozzle(mach, 1.4, n, throat_radius=radius)
    return noz.area_ratio / area_ratio(mach, 1.4) - 1.0


@pytest.mark.parametrize("mach", [2.0, 3.0, 5.0])
@pytest.mark.parametrize("radius", [0.5, 1.0, 2.0])
def test_exit_area_ratio_converges_to_isentropic(mach, radius):
    # Measured at n = 50: |error| 2.6e-5 .. 2.9e-3 (largest at M 5, r = 2 h*); n = 100: <= 1.5e-3.
    errs = [abs(ar_error(mach, n, radius)) for n in (50, 100)]
    assert errs[0] < 5e-3
    assert errs[1] < 2e-3


@pytest.mark.parametrize(("mach", "radius"), [(5.0, 2.0), (3.0, 5.0), (2.0, 0.5)])
def test_exit_area_ratio_error_is_first_order(mach, radius):
    # Error ~ C r / n (C grows with M_e): halving the spacing halves it (measured 1.7 - 2.8).
    ratio = ar_error(mach, 50, radius) / ar_error(mach, 100, radius)
    assert 1.6 < ratio < 3.0


@pytest.mark.parametrize("mach", [2.0, 3.0])
def test_exit_area_ratio_large_radius(mach):
    # r = 5 h*: reflected C+ reach the arc; |error| 1.1e-3 (M 2) and 4.3e-3 (M 3) at n = 50.
    assert abs(ar_error(mach, 50, 5.0)) < 5e-3
    assert abs(ar_error(mach, 100, 5.0)) < 0.7 * abs(ar_error(mach, 50, 5.0))


@pytest.mark.parametrize("mach", [2.0, 3.0, 5.0])
@pytest.mark.parametrize("radius", [0.5, 1.0])
def test_arc_is_tangent_to_the_throat_and_ends_at_half_the_prandtl_meyer_angle(mach, radius):
    noz = minimum_length_nozzle(mach, 1.4, 40, throat_height=0.5, throat_radius=radius)
    r, h, k = radius * 0.5, 0.5, noz.n_arc
    theta_max = 0.5 * prandtl_meyer(mach, 1.4)
    assert noz.x_wall[0] == 0.0 and noz.y_wall[0] == h
    assert noz.theta_wall[0] == 0.0 and noz.mach_wall[0] == 1.0  # sonic, tangent to the throat
    xa, ya = noz.x_wall[:k], noz.y_wall[:k]
    np.testing.assert_allclose(np.hypot(xa, h + r - ya), r, rtol=1e-13)  # on the circle
    psi = np.arctan2(xa, h + r - ya)
    np.testing.assert_allclose(psi, noz.theta_wall[:k], rtol=1e-12, atol=1e-15)  # tangent flow
    assert np.all(np.diff(psi) > 0.0)
    assert noz.corner_angle == pytest.approx(theta_max, rel=1e-13)
    assert noz.theta_wall[k - 1] == pytest.approx(theta_max, rel=1e-13)
    # Arc length r theta_max (the chords fall short by r dpsi^3 / 24 each).
    chords = np.sum(np.hypot(np.diff(xa), np.diff(ya)))
    assert chords == pytest.approx(r * theta_max, rel=1e-4)
    assert chords < r * theta_max
    # Then the straightening wall turns back to axial, and the exit is uniform at M_e.
    assert np.all(np.diff(noz.theta_wall[k - 1:]) < 0.0) and noz.theta_wall[-1] == 0.0
    assert np.all(np.diff(noz.x_wall) > 0.0) and np.all(np.diff(noz.y_wall) > 0.0)
    np.testing.assert_allclose(noz.mach_exit_line, mach, rtol=1e-12)
    assert len(noz.x_wall) == 2 * 40 + 1


def test_reflected_waves_reaching_the_arc_lower_the_maximum_wall_angle():
    """At r = 5 h* the C+ reflected from the symmetry line meet the arc: K+ < 0 at its end, so
    the wall angle there, (nu(M_e) + K+)/2, stays below nu(M_e)/2 for a uniform exit at M_e."""
    for mach in (2.0, 3.0, 5.0):
        noz = minimum_length_nozzle(mach, 1.4, 50, throat_radius=5.0)
        nu_e = prandtl_meyer(mach, 1.4)
        k = noz.n_arc - 1
        theta_a, nu_a = noz.theta_wall[k], prandtl_meyer(noz.mach_wall[k], 1.4)
        assert theta_a == noz.corner_angle < 0.5 * nu_e
        assert theta_a + nu_a == pytest.approx(nu_e, rel=1e-12)  # K- = nu(M_e) on the last C-
        assert theta_a - nu_a < -1e-3  # K+ of the reflected waves
        assert noz.mach_wall[-1] == pytest.approx(mach, rel=1e-12) and noz.theta_wall[-1] == 0
        assert np.all(np.diff(noz.x_wall) > 0.0) and np.all(np.diff(noz.y_wall) > 0.0)
        assert np.all(np.diff(noz.theta_wall[: k + 1]) > 0.0)
        assert abs(noz.area_ratio / area_ratio(mach, 1.4) - 1.0) < 1.1e-2


@pytest.mark.parametrize("mach", [2.0, 3.0, 5.0])
def test_small_radius_tends_to_the_sharp_throat_and_curved_is_longer(mach):
    sharp = minimum_length_nozzle(mach, 1.4, 30)
    d_ar, d_len = [], []
    for radius in (1e-1, 1e-2, 1e-3):
        noz = minimum_length_nozzle(mach, 1.4, 30, throat_radius=radius)
        d_ar.append(abs(noz.area_ratio / sharp.area_ratio - 1.0))
        d_len.append(noz.length / sharp.length - 1.0)
    assert d_ar[2] < 1e-5 and d_len[2] < 1e-4
    assert d_ar[2] < 0.2 * d_ar[0] and d_len[2] < 0.2 * d_len[0]
    # Minimum-length property: every rounded throat is longer than the sharp one, more so for a
    # larger radius (measured at M 3: +2.0 %, +4.1 %, +8.1 %, +19 % for r = 0.5, 1, 2, 5 h*).
    lengths = [minimum_length_nozzle(mach, 1.4, 30, throat_radius=r).length
               for r in (1e-3, 0.5, 1.0, 2.0, 5.0)]
    assert sharp.length < lengths[0] and np.all(np.diff(lengths) > 0.0)


def test_none_radius_is_the_sharp_throat():
    a = minimum_length_nozzle(3.0, 1.4, 20)
    b = minimum_length_nozzle(3.0, 1.4, 20, throat_radius=None)
    np.testing.assert_array_equal(a.x_wall, b.x_wall)
    np.testing.assert_array_equal(a.p_wall, b.p_wall)
    assert a.throat_radius is None and a.n_arc == 1
    assert a.area_ratio == b.area_ratio


@pytest.mark.parametrize("mach", [2.0, 3.0, 5.0])
@pytest.mark.parametrize("radius", [0.5, 5.0])
def test_mass_and_momentum_balance_shrink_with_n(mach, radius):
    errs = {}
    for n in (25, 50, 100):
        noz = minimum_length_nozzle(mach, 1.4, n, throat_radius=radius)
        errs[n] = (abs(noz.mass_balance_error), abs(noz.momentum_balance_error))
    assert errs[100][0] < 6e-3 and errs[100][1] < 3e-3
    assert errs[100][0] < 0.6 * errs[25][0] and errs[100][1] < 0.6 * errs[25][1]


def test_mass_flow_across_c_plus_characteristics():
    noz = minimum_length_nozzle(3.0, 1.4, 40, throat_radius=1.0)
    m, k = noz.mesh, noz.n_arc
    for j in (1, 10, 25, 40):  # every C+ of this net ends on the straightening wall
        sel = m.j == j
        x = np.append(m.x[sel], noz.x_wall[k - 1 + j])
        y = np.append(m.y[sel], noz.y_wall[k - 1 + j])
        th = np.append(m.theta[sel], noz.theta_wall[k - 1 + j])
        ma = np.append(m.mach[sel], noz.mach_wall[k - 1 + j])
        mass, _ = line_fluxes(x, y, th, ma, 1.4)
        assert abs(mass / noz.mass_throat - 1.0) < 3e-3, j


@pytest.mark.parametrize("cut", [{"length": 0.2}, {"length": 1.5}, {"length": 6.0},
                                 {"area_ratio": 2.5}])
def test_truncated_curved_nozzle(cut):
    full = minimum_length_nozzle(3.0, 1.4, 40, throat_radius=2.0)
    tr = truncate_nozzle(full, **cut)
    k = len(tr.x_wall) - 1
    np.testing.assert_array_equal(tr.x_wall[:k], full.x_wall[:k])
    np.testing.assert_array_equal(tr.p_wall[:k], full.p_wall[:k])
    assert full.x_wall[k - 1] < tr.length <= full.x_wall[k]
    assert tr.y_exit[0] == 0.0 and tr.y_exit[-1] == pytest.approx(tr.y_wall[-1], rel=1e-13)
    assert abs(tr.mass_balance_error) < 3e-3
    assert abs(tr.momentum_balance_error) < 2e-3
    assert tr.wall_axial_force < full.wall_axial_force


@pytest.mark.parametrize("radius", [1.0, 5.0])
def test_complex_step_matches_central_differences(radius):
    def run(mach, r):
        return minimum_length_nozzle(mach, 1.4, 20, throat_radius=r)

    for k, base, d in ((0, 3.0, 1e-6), (1, radius, 1e-6)):
        args_c = [3.0, radius]
        args_c[k] = base + 1j * H
        noz = run(*args_c)
        args_p, args_m = [3.0, radius], [3.0, radius]
        args_p[k] += d
        args_m[k] -= d
        fp, fm = run(*args_p), run(*args_m)
        for name in ("area_ratio", "length"):
            cs = np.imag(getattr(noz, name)) / H
            fd = (getattr(fp, name) - getattr(fm, name)) / (2 * d)
            assert cs == pytest.approx(fd, rel=1e-6), (k, name)
            assert abs(cs) > 1e-3


def test_complex_step_through_truncation():
    def thrust(r):
        return truncate_nozzle(minimum_length_nozzle(3.0, 1.4, 20, throat_radius=r),
                               length=0.8).thrust_exit

    cs = np.imag(thrust(1.5 + 1j * H)) / H
    fd = (thrust(1.5 + 1e-6) - thrust(1.5 - 1e-6)) / 2e-6
    assert cs == pytest.approx(fd, rel=1e-6, abs=1e-9)


@pytest.mark.parametrize("bad", [0.0, -1.0, np.inf, np.nan, -np.inf, np.array([1.0, 2.0])])
def test_bad_throat_radius(bad):
    with pytest.raises(ValueError, match="throat_radius"):
        minimum_length_nozzle(3.0, 1.4, 10, throat_radius=bad)


def test_bad_throat_radius_message():
    with pytest.raises(ValueError, match=r"throat_radius must be a finite number > 0 .*got 0\.0"):
        minimum_length_nozzle(3.0, throat_radius=0.0)

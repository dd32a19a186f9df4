"""Planar method of characteristics nozzle (AIAA 2010-1122 sec. II "Nozzle", Fig. 12).

References: the isentropic area ratio A/A*(M_e) (Anderson 2003 eq. 5.20, NACA 1135 eq. 80) that
the minimum-length nozzle must reach as n grows; nu(M_e)/2 corner angle (Anderson 2003 sec. 11.7);
the K-/K+ invariants along the characteristics (sec. 11.4); mass and axial momentum conservation
on the control volume throat / wall / exit line; the flow upstream of a truncation is unchanged.
"""


import numpy as np
import pytest

from astpe_mdao.gasdynamics.expansion import prandtl_meyer, prandtl_meyer_inverse
from astpe_mdao.gasdynamics.isentropic_flow import area_ratio, isentropic
from astpe_mdao.propulsion.nozzle import (
    line_fluxes,
    minimum_length_nozzle,
    truncate_nozzle,
    wall_nozzle_flow,
)

H = 1e-30


def ar_error(mach, gamma, n):
    return minimum_length_nozzle(mach, gamma, n).area_ratio / area_ratio(mach, gamma) - 1.0


@pytest.mark.parametrize("gamma", [1.4, 1.25])
@pytest.mark.parametrize("mach", [2.0, 3.0, 5.0])
def test_exit_area_ratio_converges_to_isentropic(mach, gamma):
    errs = [abs(ar_error(mach, gamma, n)) for n in (25, 50, 100)]
    assert errs[1] < 5e-3
    assert errs[2] < 1e-3
    assert errs[2] < errs[0]


def test_exit_area_ratio_error_is_first_order_for_fine_nets():
    # Error ~ C / n: doubling n from 100 to 200 roughly halves it (measured ratio 2.4 - 2.5).
    for mach in (2.0, 3.0):
        ratio = ar_error(mach, 1.4, 100) / ar_error(mach, 1.4, 200)
        assert 1.8 < ratio < 3.2


@pytest.mark.parametrize("mach", [1.5, 2.4, 5.0])
def test_corner_angle_is_half_the_prandtl_meyer_angle_and_wall_ends_straight(mach):
    r = minimum_length_nozzle(mach, 1.4, 20)
    assert r.corner_angle == 0.5 * prandtl_meyer(mach, 1.4)
    assert r.theta_wall[0] == r.corner_angle
    assert r.theta_wall[-1] == 0.0
    assert np.all(np.diff(r.theta_wall) < 0.0)  # monotone turning back to axial
    assert np.all(np.diff(r.x_wall) > 0.0) and np.all(np.diff(r.y_wall) > 0.0)
    assert r.x_wall[0] == 0.0 and r.y_wall[0] == 1.0


def test_mesh_invariants_symmetry_line_and_exit_characteristic():
    r = minimum_length_nozzle(3.0, 1.4, 15, throat_height=0.3)
    m = r.mesh
    assert len(m.x) == 15 * 16 // 2
    for i in range(1, 16):  # K- constant along each C-, K+ along each C+ (Anderson sec. 11.4)
        np.testing.assert_allclose(m.k_minus[m.i == i], m.k_minus[m.i == i][0], atol=1e-15)
        np.testing.assert_allclose(m.k_plus[m.j == i], m.k_plus[m.j == i][0], atol=1e-15)
    on_axis = m.i == m.j
    assert np.all(m.y[on_axis] == 0.0) and np.all(m.theta[on_axis] == 0.0)
    assert np.all(np.diff(m.x[on_axis]) > 0.0) and np.all(m.y[~on_axis] > 0.0)
    np.testing.assert_allclose(prandtl_meyer(m.mach, 1.4), m.nu, rtol=1e-12)
    np.testing.assert_allclose(1.0 / isentropic(m.mach, 1.4).p0_p, m.p_p0, rtol=1e-14)
    np.testing.assert_allclose(1.0 / isentropic(m.mach, 1.4).T0_T, m.T_T0, rtol=1e-14)
    # The last C+ (uniform exit characteristic) and the exit line are at M_e, theta = 0.
    np.testing.assert_allclose(m.mach[m.j == 15], 3.0, rtol=1e-12)
    np.testing.assert_allclose(r.mach_exit_line, 3.0, rtol=1e-12)
    np.testing.assert_allclose(r.mach_wall[-1], 3.0, rtol=1e-12)
    assert np.all(r.theta_exit == 0.0)
    # Points scale with the throat height; the area ratio does not.
    r1 = minimum_length_nozzle(3.0, 1.4, 15)
    np.testing.assert_allclose(r.x_wall, 0.3 * r1.x_wall, rtol=1e-13)
    np.testing.assert_allclose(r.area_ratio, r1.area_ratio, rtol=1e-13)


@pytest.mark.parametrize("mach", [2.0, 3.0, 5.0])
def test_mass_and_momentum_balance_shrink_with_n(mach):
    errs = {}
    for n in (25, 50, 100):
        r = minimum_length_nozzle(mach, 1.4, n)
        errs[n] = (abs(r.mass_balance_error), abs(r.momentum_balance_error))
    assert errs[100][0] < 5e-4 and errs[100][1] < 3e-4
    assert errs[50][0] < 1e-3 and errs[50][1] < 5e-4
    assert errs[100][0] < errs[25][0] and errs[100][1] < errs[25][1]


def test_mass_flow_across_every_c_plus_characteristic():
    n = 40
    r = minimum_length_nozzle(3.0, 1.4, n)
    m = r.mesh
    for j in (1, 10, 25, 40):
        sel = m.j == j
        x = np.append(m.x[sel], r.x_wall[j])
        y = np.append(m.y[sel], r.y_wall[j])
        th = np.append(m.theta[sel], r.theta_wall[j])
        ma = np.append(m.mach[sel], r.mach_wall[j])
        mass, _ = line_fluxes(x, y, th, ma, 1.4)
        assert abs(mass / r.mass_throat - 1.0) < 2e-3, j


def test_uniform_exit_of_the_designed_contour_in_analysis_mode():
    """The designed wall, analysed as a given wall, gives M_e at the exit, error shrinking."""
    d = minimum_length_nozzle(3.0, 1.4, 60)
    errs = []
    for n in (10, 20, 40):
        a = wall_nozzle_flow((d.x_wall, d.y_wall), d.length, 1.4, n)
        errs.append(abs(a.mach_wall[-1] / 3.0 - 1.0))
        p_design = np.interp(a.x_wall, d.x_wall, d.p_wall)
        assert np.max(np.abs(a.p_wall[1:] / p_design[1:] - 1.0)) < 2e-2
        assert abs(a.wall_axial_force / d.wall_axial_force - 1.0) < 1e-2
    assert errs[-1] < 1e-4 and errs[-1] < errs[0]


def test_analysis_straight_ramp():
    tw = np.radians(15.0)

    def ramp(x):
        return 1.0 + np.tan(tw) * x, np.tan(tw) + 0.0 * x

    a = wall_nozzle_flow(ramp, 20.0, 1.4, 20)
    # Downstream of the corner fan the wall flow is at nu = theta_w (Prandtl-Meyer).
    assert a.mach_wall[0] == pytest.approx(prandtl_meyer_inverse(tw, 1.4), rel=1e-12)
    np.testing.assert_allclose(a.theta_wall, tw, rtol=1e-12)
    assert np.all(np.diff(a.mach_wall) > 0.0)
    np.testing.assert_allclose(a.y_wall, ramp(a.x_wall)[0], rtol=1e-12)
    assert a.x_wall[-1] == 20.0
    # Stagnation-normalised wall force: int p dy is positive and below p* (y_end - h*).
    assert 0.0 < a.wall_axial_force < (1.0 / isentropic(1.0).p0_p) * (a.y_wall[-1] - 1.0)


def test_analysis_rejects_bad_walls():
    with pytest.raises(ValueError, match="y\\(0\\) must equal throat_height"):
        wall_nozzle_flow(lambda x: (1.1 + 0.1 * x, 0.1 + 0 * x), 5.0)
    with pytest.raises(ValueError, match="slope"):
        wall_nozzle_flow(lambda x: (1.0 + 0 * x, 0 * x), 5.0)
    with pytest.raises(ValueError, match="x_end"):
        wall_nozzle_flow(lambda x: (1.0 + 0.1 * x, 0.1 + 0 * x), -1.0)
    with pytest.raises(ValueError, match="mach_throat"):
        wall_nozzle_flow(lambda x: (1.0 + 0.1 * x, 0.1 + 0 * x), 5.0, mach_throat=0.8)


@pytest.mark.parametrize("cut", [{"length": 0.05}, {"length": 3.0}, {"length": 12.0},
                                 {"area_ratio": 2.0}, {"area_ratio": 4.0}])
def test_truncated_nozzle(cut):
    full = minimum_length_nozzle(3.0, 1.4, 50)
    tr = truncate_nozzle(full, **cut)
    assert tr.truncated
    k = len(tr.x_wall) - 1
    # Unchanged upstream of the cut.
    np.testing.assert_array_equal(tr.x_wall[:k], full.x_wall[:k])
    np.testing.assert_array_equal(tr.p_wall[:k], full.p_wall[:k])
    assert full.x_wall[k - 1] < tr.length <= full.x_wall[k]
    if "area_ratio" in cut:
        assert tr.area_ratio == pytest.approx(cut["area_ratio"], rel=1e-13)
    else:
        assert tr.length == cut["length"]
    assert tr.y_exit[0] == 0.0 and tr.y_exit[-1] == pytest.approx(tr.y_wall[-1], rel=1e-13)
    assert np.all(np.diff(tr.y_exit) >= 0.0)
    assert np.ptp(tr.mach_exit_line) > 1e-3  # no longer uniform
    assert abs(tr.mass_balance_error) < 2e-3
    assert abs(tr.momentum_balance_error) < 1.5e-3
    assert tr.wall_axial_force < full.wall_axial_force


def test_truncation_at_the_full_length_returns_the_nozzle():
    full = minimum_length_nozzle(2.0, 1.4, 10)
    assert truncate_nozzle(full, length=full.length) is full
    assert truncate_nozzle(full, area_ratio=full.area_ratio) is full


def test_truncated_balance_shrinks_with_n():
    e = [abs(truncate_nozzle(minimum_length_nozzle(3.0, 1.4, n), length=5.0).mass_balance_error)
         for n in (12, 50)]
    assert e[1] < 0.5 * e[0]


@pytest.mark.parametrize("mach", [2.0, 3.0, 5.0])
def test_complex_step_area_ratio_derivative(mach):
    exact = np.imag(area_ratio(mach + 1j * H, 1.4)) / H
    rel = []
    for n in (25, 100):
        cs = np.imag(minimum_length_nozzle(mach + 1j * H, 1.4, n).area_ratio) / H
        rel.append(abs(cs / exact - 1.0))
    assert rel[1] < 1e-3 and rel[1] < rel[0]
    # Against central differences of the same function at fixed n.
    n, dm = 30, 1e-5
    cs = np.imag(minimum_length_nozzle(mach + 1j * H, 1.4, n).area_ratio) / H
    fd = (minimum_length_nozzle(mach + dm, 1.4, n).area_ratio
          - minimum_length_nozzle(mach - dm, 1.4, n).area_ratio) / (2 * dm)
    assert cs == pytest.approx(fd, rel=1e-8)


def test_complex_step_gamma_throat_height_and_truncation():
    def thrust(g, h, length):
        full = minimum_length_nozzle(3.0, g, 20, throat_height=h)
        return truncate_nozzle(full, length=length).thrust_exit

    base = (1.3, 0.5, 4.0)
    for k, d in ((0, 1e-6), (1, 1e-6), (2, 1e-5)):
        arg_c, arg_p, arg_m = list(base), list(base), list(base)
        arg_c[k] = base[k] + 1j * H
        arg_p[k] += d
        arg_m[k] -= d
        cs = np.imag(thrust(*arg_c)) / H
        fd = (thrust(*arg_p) - thrust(*arg_m)) / (2 * d)
        assert cs == pytest.approx(fd, rel=1e-6, abs=1e-9), k
    ar = truncate_nozzle(minimum_length_nozzle(3.0, 1.4, 20), area_ratio=2.5 + 1j * H).area_ratio
    assert np.imag(ar) / H == pytest.approx(1.0, rel=1e-12)


def test_bad_input():
    with pytest.raises(ValueError, match="mach_exit must be > 1.*1.0"):
        minimum_length_nozzle(1.0)
    with pytest.raises(ValueError, match="n must be an integer >= 2, got 1"):
        minimum_length_nozzle(2.0, n=1)
    with pytest.raises(ValueError, match="n must be"):
        minimum_length_nozzle(2.0, n=10.0)
    with pytest.raises(ValueError, match="gamma must be > 1"):
        minimum_length_nozzle(2.0, gamma=1.0)
    with pytest.raises(ValueError, match="throat_height must be > 0"):
        minimum_length_nozzle(2.0, throat_height=0.0)
    with pytest.raises(ValueError, match="first_angle"):
        minimum_length_nozzle(2.0, first_angle=0.5)
    full = minimum_length_nozzle(2.0, 1.4, 10)
    with pytest.raises(ValueError, match="length must lie in .*got 100"):
        truncate_nozzle(full, length=100.0)
    with pytest.raises(ValueError, match="length must lie in"):
        truncate_nozzle(full, length=0.0)
    with pytest.raises(ValueError, match="area_ratio must lie in .*got 1.0"):
        truncate_nozzle(full, area_ratio=1.0)
    with pytest.raises(ValueError, match="area_ratio must lie in"):
        truncate_nozzle(full, area_ratio=2.0)
    with pytest.raises(ValueError, match="exactly one"):
        truncate_nozzle(full)
    with pytest.raises(ValueError, match="full nozzle"):
        truncate_nozzle(truncate_nozzle(full, length=1.0), length=0.5)


def test_analysis_complex_step_ramp_angle_and_gamma():
    def force(tan_w, g):
        return wall_nozzle_flow(lambda x: (1.0 + tan_w * x, tan_w + 0.0 * x), 8.0, g, 12)

    for k, base, d in ((0, 0.25, 1e-6), (1, 1.3, 1e-6)):
        args = [0.25, 1.3]
        args[k] = base + 1j * H
        r = force(*args)
        cs = np.imag(r.wall_axial_force) / H
        args[k] = base + d
        fp = force(*args).wall_axial_force
        args[k] = base - d
        fm = force(*args).wall_axial_force
        assert cs == pytest.approx((fp - fm) / (2 * d), rel=1e-6), k


def test_a_wall_turning_the_flow_subsonic_is_a_named_analysis_error():
    """A 69 deg compression of a Mach 1.5 flow cannot stay supersonic: NozzleFlowError (an
    om.AnalysisError, so a driver penalises the point), not a NaN or a ValueError."""
    import openmdao.api as om

    from astpe_mdao.errors import NozzleFlowError
    from astpe_mdao.propulsion.nozzle import piecewise_linear_wall, wall_nozzle_flow

    w = piecewise_linear_wall(np.array([0.0, 1.0, 1.5]),
                              np.array([1.0, 1.0 + np.tan(0.05),
                                        1.0 + np.tan(0.05) - 0.5 * np.tan(1.2)]))
    with pytest.raises(NozzleFlowError, match="compression to subsonic") as err:
        wall_nozzle_flow(w, 1.4, 1.4, n=10, throat_height=1.0, mach_throat=1.5)
    assert isinstance(err.value, om.AnalysisError)

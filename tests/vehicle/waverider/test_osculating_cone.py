"""Tests of the osculating-cone waverider (Sobieczky, Dougherty & Jones 1990)."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from astpe_mdao.errors import GeometryError
from astpe_mdao.gasdynamics.shocks import oblique_shock_from_beta, theta_from_beta
from astpe_mdao.vehicle.waverider.osculating_cone import osculating_cone_waverider

M, BETA, L, B = 8.0, np.radians(12.0), 1.0, 0.5
G = 1.4


@pytest.fixture(scope="module")
def general():
    """Flat centre + circular arc (the default planform, n = 0.5)."""
    return osculating_cone_waverider(M, BETA, L, B, 0.2, 0.6)


@pytest.fixture(scope="module")
def planar():
    return osculating_cone_waverider(M, BETA, L, B, B, np.inf)


@pytest.fixture(scope="module")
def axisym():
    """Circular shock over the whole span, one cone (apex upstream of the nose)."""
    return osculating_cone_waverider(M, BETA, L, B, 0.0, 0.6)


def _plane_distance(w):
    """Distance of each lower-surface point from its base shock point along the plane normal."""
    dy, dz = w.Y - w.shock_y[:, None], w.Z - w.shock_z[:, None]
    return dy * w.normal_y[:, None] + dz * w.normal_z[:, None], (
        dy * w.normal_z[:, None] - dz * w.normal_y[:, None]
    )


# --- planar limit ---------------------------------------------------------------------------


def test_planar_limit_wedge_streamlines(planar):
    tw = theta_from_beta(M, BETA)
    assert np.all(np.isinf(planar.radius))
    np.testing.assert_array_equal(planar.Y, planar.Y_upper)  # streamlines stay in x-z planes
    expect = planar.le_z[:, None] - (planar.X - planar.le_x[:, None]) * np.tan(tw)
    np.testing.assert_allclose(planar.Z, expect, atol=1e-14)
    p = oblique_shock_from_beta(M, BETA).p_ratio
    np.testing.assert_array_equal(planar.p_ratio, p)


def test_planar_limit_lift_to_drag(planar):
    tw = theta_from_beta(M, BETA)
    assert planar.lift_to_drag == pytest.approx(1.0 / np.tan(tw), rel=1e-10)
    # uniform pressure: the forces are (p - p_inf) times the projected areas
    dp = oblique_shock_from_beta(M, BETA).p_ratio - 1.0
    assert planar.lift == pytest.approx(dp * planar.planform_area, rel=1e-12)
    assert planar.drag == pytest.approx(dp * planar.base_area, rel=1e-12)


def test_planar_spanwise_radius(planar):
    """Section z(y) = const - x_LE(y)(tan beta - tan theta_w) with x_LE = L (y/b)^2; radius by
    eq. 1 of AIAA 2010-1122, R = (1 + z'^2)^(3/2) / |z''|."""
    k = np.tan(BETA) - np.tan(theta_from_beta(M, BETA))
    zp = -2.0 * L * planar.Y / B**2 * k
    zpp = 2.0 * L / B**2 * k
    np.testing.assert_allclose(planar.spanwise_radius, (1 + zp**2) ** 1.5 / zpp, rtol=1e-5)
    assert np.all(np.isinf(planar.axis_distance))


# --- axisymmetric limit -------------------------------------------------------------------------


def test_axisymmetric_limit_single_cone(axisym):
    assert np.all(axisym.radius == 0.6)
    xa = axisym.apex_x[0]
    np.testing.assert_array_equal(axisym.apex_x, xa)
    # every plane's axis is the same line y = 0, z = R_s
    cy = axisym.shock_y + axisym.radius * axisym.normal_y
    cz = axisym.shock_z + axisym.radius * axisym.normal_z
    np.testing.assert_allclose(cy, 0.0, atol=1e-15)
    np.testing.assert_allclose(cz, 0.6, atol=1e-15)
    eta = np.hypot(axisym.Y, axisym.Z - 0.6)
    np.testing.assert_allclose(axisym.axis_distance, eta, rtol=1e-12)


def test_axisymmetric_streamlines_against_solve_ivp(axisym):
    """Independent scipy integration of the Taylor-Maccoll ODE (Anderson MCF eq. 10.15) and of
    the streamline equation dr / (r dtheta) = V_r / V_theta in the cone's spherical coordinates."""
    w = axisym
    xa = w.apex_x[0]
    sh = oblique_shock_from_beta(M, BETA)
    v1 = (2.0 / ((G - 1.0) * M * M) + 1.0) ** -0.5
    vr0, vt0 = v1 * np.cos(BETA), -v1 * np.sin(BETA) / sh.rho_ratio  # oblique-shock jump

    def rhs(th, y):
        vr, vt, _ = y
        a = 0.5 * (G - 1) * (1 - vr * vr - vt * vt)
        dvt = (vt * vt * vr - a * (2 * vr + vt / np.tan(th))) / (a - vt * vt)
        return [vt, dvt, vr / vt]

    eta = np.hypot(w.Y, w.Z - 0.6)
    theta = np.arctan2(eta, w.X - xa)
    r = np.hypot(eta, w.X - xa)
    sol = solve_ivp(rhs, (BETA, theta.min() - 1e-9), [vr0, vt0, 0.0], method="DOP853",
                    rtol=1e-12, atol=1e-14, dense_output=True)
    for i in range(0, w.X.shape[0] - 1, 4):
        ln_r = np.log(r[i, 0]) + sol.sol(theta[i])[2]
        np.testing.assert_allclose(np.log(r[i]), ln_r, atol=1e-6)
        # in-plane: the point lies on the plane's normal through the base shock point
        _, off = _plane_distance(w)
        np.testing.assert_allclose(off[i], 0.0, atol=1e-14)
        # surface pressure from the independent field at the streamline's theta
        vr, vt, _ = sol.sol(theta[i])
        mach = np.sqrt(2 * (vr**2 + vt**2) / ((G - 1) * (1 - vr**2 - vt**2)))
        p = sh.p0_ratio * ((1 + 0.2 * M**2) / (1 + 0.2 * mach**2)) ** 3.5
        np.testing.assert_allclose(w.p_ratio[i], p, rtol=1e-8)


# --- leading edge, thickness, planform ----------------------------------------------------------


@pytest.mark.parametrize("name", ["general", "planar", "axisym"])
def test_leading_edge_on_shock_and_closed(name, request):
    w = request.getfixturevalue(name)
    # LE on the shock surface: (L - x_LE) tan(beta) from the base shock point along the normal
    d_le = (w.le_y - w.shock_y) * w.normal_y + (w.le_z - w.shock_z) * w.normal_z
    np.testing.assert_allclose(d_le, (L - w.le_x) * np.tan(BETA), atol=1e-14)
    cone = np.isfinite(w.radius)
    eta_le = w.radius[cone] - d_le[cone]
    np.testing.assert_allclose(eta_le, (w.le_x[cone] - w.apex_x[cone]) * np.tan(BETA),
                               atol=1e-13)
    # upper and lower surfaces meet at the LE (zero thickness there)
    for a, b in ((w.X, w.X_upper), (w.Y, w.Y_upper), (w.Z, w.Z_upper)):
        np.testing.assert_allclose(a[:, 0], b[:, 0], atol=1e-14)
    np.testing.assert_allclose(w.thickness[:, 0], 0.0, atol=1e-14)
    assert np.all(w.thickness >= -1e-15)
    # the base-plane lower-surface point lies inside the shock (on the vehicle side)
    d, _ = _plane_distance(w)
    assert np.all(d[:, -1] >= -1e-15)
    assert np.all(d[:-1, -1] > 0.0)
    assert np.all(w.X[:, -1] == L)
    # on-design pressure: shock value at the LE, compression towards the base
    p_sh = oblique_shock_from_beta(M, BETA).p_ratio
    np.testing.assert_allclose(w.p_ratio[:, 0], p_sh, rtol=1e-12)
    assert np.all(np.diff(w.p_ratio, axis=1) >= -1e-12)
    assert w.volume > 0.0 and w.base_area > 0.0 and w.lift > 0.0 and w.drag > 0.0


def test_default_planform(general):
    np.testing.assert_allclose(general.le_x, L * (general.le_y / B) ** 2, atol=1e-10)
    assert general.le_y[0] == 0.0 and general.le_y[-1] == pytest.approx(B, abs=1e-12)


def test_custom_planform():
    def planform(y):
        return L * (y / B) ** 1.5  # any vectorised callable

    w = osculating_cone_waverider(M, BETA, L, B, 0.1, 0.5, le_planform=planform)
    np.testing.assert_allclose(w.le_x, planform(w.le_y), atol=1e-10)
    assert w.le_y[-1] == pytest.approx(B, abs=1e-12)
    # planform area (trapezoid rule on the LE) against the exact 2 L b (1 - 1/(1 + 1.5))
    assert w.planform_area == pytest.approx(2 * L * B * (1 - 1 / (1 + 1.5)), rel=1e-3)


def test_planform_too_steep_for_the_planes():
    """An elliptic LE (vertical tangent at the tip) meets the tip-cone planes twice."""

    def planform(y):
        return L * (1.0 - np.sqrt(np.maximum(1.0 - (y / B) ** 2, 0.0)))

    with pytest.raises(GeometryError, match="single-valued"):
        osculating_cone_waverider(M, BETA, L, B, 0.1, 0.5, le_planform=planform)


def test_lift_to_drag_between_cone_and_wedge_bounds(general, axisym, planar):
    assert planar.lift_to_drag > general.lift_to_drag > axisym.lift_to_drag > 1.0
    assert np.isfinite(general.spanwise_radius).all() and (general.spanwise_radius > 0).all()


def test_convergence():
    a = osculating_cone_waverider(M, BETA, L, B, 0.2, 0.6, n_planes=41, n_points=41)
    b = osculating_cone_waverider(M, BETA, L, B, 0.2, 0.6, n_planes=81, n_points=81)
    for name in ("lift", "drag", "lift_to_drag", "CL", "CD", "planform_area", "volume",
                 "base_area"):
        assert getattr(a, name) == pytest.approx(getattr(b, name), rel=5e-3), name


# --- errors --------------------------------------------------------------------------------------


def test_leading_edge_outside_shock():
    # straight-across LE at x = 0 lies upstream of the apex of the small tip cone
    with pytest.raises(GeometryError, match="apex"):
        osculating_cone_waverider(M, BETA, L, B, 0.4, 0.1, le_planform=lambda y: 0.0 * y)


def test_leading_edge_behind_base():
    with pytest.raises(GeometryError, match="downstream"):
        osculating_cone_waverider(M, BETA, L, B, 0.2, 0.6, le_planform=lambda y: 1.5 * y / B)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"mach": 1.0},
        {"shock_angle": 0.05},  # below the Mach angle
        {"shock_angle": 1.2},  # beyond the weak-wedge branch
        {"arc_radius": 0.2},  # arc shorter than b - w_f
        {"flat_half_width": 0.6},
        {"length": -1.0},
        {"n_planes": 2},
        {"mach": 8.0 + 1e-30j},
        {"le_planform": lambda y: 0.5},
    ],
)
def test_bad_arguments(kwargs):
    args = {"mach": M, "shock_angle": BETA, "length": L, "half_span": B,
            "flat_half_width": 0.2, "arc_radius": 0.6}
    args.update(kwargs)
    with pytest.raises(ValueError):
        osculating_cone_waverider(**args)


def test_spanwise_radius_matches_base_section():
    """At the base every streamline ends at x = L, so the section x = L is the polyline of the
    last grid points; its three-point circumradius is an independent estimate of the radius."""
    w = osculating_cone_waverider(M, BETA, L, B, 0.2, 0.6, n_planes=161, n_points=3)
    y, z = w.Y[:, -1], w.Z[:, -1]
    a = np.hypot(y[1:-1] - y[:-2], z[1:-1] - z[:-2])
    b = np.hypot(y[2:] - y[1:-1], z[2:] - z[1:-1])
    c = np.hypot(y[2:] - y[:-2], z[2:] - z[:-2])
    area2 = np.abs((y[1:-1] - y[:-2]) * (z[2:] - z[:-2]) - (y[2:] - y[:-2]) * (z[1:-1] - z[:-2]))
    kappa_disc = 2.0 * area2 / (a * b * c)  # 1 / circumradius
    kappa = 1.0 / w.spanwise_radius[1:-1, -1]
    keep = np.ones(kappa.shape, dtype=bool)
    j = np.flatnonzero(np.isfinite(w.radius))[0] - 1  # junction plane, interior index
    keep[j - 1 : j + 2] = False  # triples straddling the spanwise step at the junction
    np.testing.assert_allclose(kappa_disc[keep], kappa[keep], atol=2e-3 * kappa.max())

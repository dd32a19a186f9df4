"""SEM geometry (astpe_mdao.vehicle.geometry): stations, closed forms, errors, complex step.

Independent references: the shock-on-lip condition of the first ramp (NACA 1135 eq. 150 through
astpe_mdao.gasdynamics), the waverider planform closed form (waverider_and_mixing.md section 1.4)
and brute-force quadrature of the surfaces in the test.
"""

import dataclasses

import numpy as np
import pytest

from astpe_mdao.errors import GeometryError
from astpe_mdao.gasdynamics import oblique_shock
from astpe_mdao.vehicle.geometry import BOUNDS, body_properties, build_geometry

D = np.pi / 180.0


def test_shock_on_lip_and_stations(sem_base):
    g = build_geometry(sem_base)
    beta = oblique_shock(7.0, 6 * D).beta
    # The nose shock passes through the lip (shock-on-lip at the design Mach number).
    assert -g.z_lip / g.x_lip == pytest.approx(np.tan(beta), rel=1e-12)
    # The first ramp corner is the end of the forebody.
    assert g.corner_x[1] == pytest.approx(1.2, rel=1e-12)
    assert g.corner_z[1] == pytest.approx(-1.2 * np.tan(6 * D), rel=1e-12)
    # Stations in order, duct height grows by the area ratio.
    order = [g.x_shoulder, g.x_combustor_entry, g.x_expansion_start, g.x_combustor_exit,
             g.x_cowl_te, g.x_hinge, g.x_tail]
    assert np.all(np.diff(order) > 0)
    assert (g.z_body_exit - g.z_lip) == pytest.approx(2.0 * g.throat_height, rel=1e-12)
    assert g.length == pytest.approx(g.x_combustor_exit + 1.0, rel=1e-12)


def test_planform_and_volume_against_quadrature(sem_base):
    g = build_geometry(sem_base)
    props = body_properties(g)
    # Planform: the closed form against the integral of the section widths.
    assert props["planform_area"] == pytest.approx(g.planform_area(), rel=1e-9)
    # Volume: brute-force trapezoid of the thickness on a fine (x, y) grid, half body doubled.
    x = np.linspace(1e-6, g.x_tail * (1 - 1e-9), 1601)
    eta = np.linspace(0.0, 1.0, 801)
    b = g.halfspan(x)
    X = x[:, None] + 0 * eta
    Y = b[:, None] * eta
    t = g.z_upper(X, Y) - g.z_lower(X, Y)
    area = 2.0 * np.trapezoid(t, Y, axis=1)
    vol = np.trapezoid(area, x)
    assert props["volume"] == pytest.approx(vol, rel=2e-3)
    sec = g.section(x[::200])
    assert np.allclose(sec["area"], area[::200], rtol=2e-3)


def test_sharp_leading_edge_and_positive_thickness(sem_base):
    g = build_geometry(sem_base)
    x = np.linspace(0.05, 1.2, 12)
    b = g.halfspan(x)
    assert np.allclose(g.z_upper(x, b), g.z_lower(x, b), atol=1e-12)
    X, E = np.meshgrid(np.linspace(0.01, 1.0, 30) * g.x_tail, np.linspace(0, 0.99, 20))
    assert np.all(g.z_upper(X, E * g.halfspan(X)) > g.z_lower(X, E * g.halfspan(X)))


@pytest.mark.parametrize(
    "change, match",
    [
        ({"nozzle_ramp_angle": 30 * D, "base_height": 0.01}, "negative thickness"),
        ({"flap_chord": 0.95}, "control surface"),
        ({"inner_span": 0.6}, "inner_span"),
        ({"flap_span": 0.3}, "flap_span"),
        ({"boattail_start": 0.5}, "boattail_start"),
    ],
)
def test_infeasible_geometry_raises(sem_base, change, match):
    with pytest.raises(GeometryError, match=match):
        build_geometry(dataclasses.replace(sem_base, **change))


def test_out_of_bounds_is_value_error(sem_base):
    lo = BOUNDS["wedge_angle"][0]
    with pytest.raises(ValueError, match="wedge_angle"):
        build_geometry(dataclasses.replace(sem_base, wedge_angle=0.5 * lo))


@pytest.mark.parametrize(
    "name", ["forebody_length", "span", "wedge_angle", "wedge_exponent", "upper_height",
             "nozzle_ramp_angle", "combustor_area_ratio", "design_mach"]
)
def test_complex_step_of_properties(sem_base, name):
    base = sem_base
    v0 = getattr(base, name)

    def f(v):
        g = build_geometry(dataclasses.replace(base, **{name: v}))
        pr = body_properties(g)
        s = g.section(np.array([0.6, 2.0, 4.0]))
        return np.array([pr["volume"], pr["wetted_area"], pr["planform_area"],
                         pr["x_centroid"], *s["area"], *s["perimeter"]])

    h = 1e-30
    cs = np.imag(f(v0 + 1j * h)) / h
    dv = 1e-6 * abs(v0)
    fd = (f(v0 + dv) - f(v0 - dv)) / (2 * dv)
    assert np.allclose(cs, fd, rtol=1e-5, atol=1e-8 * np.max(np.abs(fd)))


def test_planar_ramps_behind_an_osculating_cone_forebody_meet_shock_on_lip():
    from astpe_mdao.vehicle.geometry import forebody_inlet
    from astpe_mdao.vehicle.waverider.osculating_cone import osculating_cone_waverider

    oc = osculating_cone_waverider(8.0, 12 * D, 1.0, 0.25, 0.1, 0.3)
    inl = forebody_inlet(8.0, oc.wedge_angle, np.array([4 * D, 4 * D]), oc.length)
    # The centre (planar) plane's lower surface ends where the first ramp starts ...
    assert inl.corner_x[1] == pytest.approx(oc.X[0, -1], rel=1e-12)
    assert -inl.corner_y[1] == pytest.approx(oc.Z[0, -1] - oc.le_z[0], rel=1e-9)
    # ... and the lip lies on the forebody's design shock (shock-on-lip).
    assert inl.y_lip / inl.x_lip == pytest.approx(np.tan(oc.shock_angle), rel=1e-12)

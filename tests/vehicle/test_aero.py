"""SEM external aerodynamics (astpe_mdao.vehicle.aero): exact limits, force bookkeeping,
elastic-mode and control-surface behaviour, complex-step derivatives.

References: NACA Report 1135 oblique-shock relations (through astpe_mdao.gasdynamics) for the
first forebody panel; the consistency identities of lumped loads (hat functions reproduce linear
fields exactly), of wind/body axes and of rigid-body modes.
"""

import dataclasses

import numpy as np
import pytest

from astpe_mdao.errors import ShockDetachedError
from astpe_mdao.gasdynamics import oblique_shock
from astpe_mdao.vehicle.aero import Discretisation, external_aero
from astpe_mdao.vehicle.geometry import build_geometry

D = np.pi / 180.0
P_INF, T_INF = 1849.0, 223.0


@pytest.fixture(scope="module")
def geom(sem_base):
    return build_geometry(sem_base)


def run(g, mach=7.0, alpha=0.0, delta=0.0, **kw):
    kw.setdefault("x_ref", 3.0)
    return external_aero(g, mach, alpha, delta, P_INF, T_INF, **kw)


def test_forebody_keel_panel_is_the_oblique_shock(geom):
    for alpha in (0.0, 2 * D, -1 * D):
        r = run(geom, alpha=alpha)
        ref = oblique_shock(7.0, 6 * D + alpha)
        assert r.p[0, 0] / P_INF == pytest.approx(ref.p_ratio, rel=1e-10)
        assert r.mach[0, 0] == pytest.approx(ref.mach2, rel=1e-10)
        # Second inlet ramp: the chained oblique shock of the inlet model.
        j = Discretisation().forebody
        ref2 = oblique_shock(ref.mach2, 5 * D)
        assert r.p[0, j] / P_INF == pytest.approx(ref.p_ratio * ref2.p_ratio, rel=1e-10)


def test_wind_and_body_axes(geom):
    a = 3 * D
    r = run(geom, alpha=a)
    # Body F_x forward, F_z down: lift = -F_z cos a + F_x sin a, drag = -F_x cos a - F_z sin a.
    assert r.lift == pytest.approx(-r.F_z * np.cos(a) + r.F_x * np.sin(a), rel=1e-12)
    assert r.drag == pytest.approx(-r.F_x * np.cos(a) - r.F_z * np.sin(a), rel=1e-12)
    assert r.C_L == pytest.approx(r.lift / (r.q_inf * r.S_ref), rel=1e-12)


def test_line_load_and_rigid_modes(geom):
    r = run(geom, alpha=2 * D, n_nodes=11)
    x = r.x_nodes
    dx = x[1] - x[0]
    trib = np.full(len(x), dx)
    trib[[0, -1]] = 0.5 * dx
    # The nodal loads sum to the total up-force.
    assert np.sum(r.line_load * trib) == pytest.approx(-r.F_z, rel=1e-10)
    # Heave and pitch modes: generalised forces are the total up-force and the moment of the
    # vertical forces (hat functions reproduce linear shapes exactly).
    modes = np.array([np.ones_like(x), -(x - 3.0)])
    r2 = run(geom, alpha=2 * D, n_nodes=11, eta=[0.0, 0.0], mode_shape=modes)
    assert r2.Q_eta[0] == pytest.approx(-r.F_z, rel=1e-10)
    fz_up = 2.0 * np.sum(r2.p * 0)  # placeholder shape check below
    del fz_up
    m_vertical = r.M_y - _moment_of_axial_forces(r)
    assert r2.Q_eta[1] == pytest.approx(m_vertical, rel=1e-9)


def _moment_of_axial_forces(r):
    """Pitching moment of the panel x-forces alone, recomputed from the result."""
    pan = r.panels
    vhat = np.array([np.cos(2 * D), 0.0, np.sin(2 * D)])
    n = pan.normal
    vn = np.tensordot(vhat, n, axes=1)
    t = vhat[:, None, None] - vn * n
    t = t / np.sqrt(np.sum(t * t, axis=0))
    fx = (-(r.p - P_INF) * n[0] + r.tau_w * t[0]) * pan.area
    return 2.0 * np.sum(pan.centroid[2] * fx)


def test_rigid_pitch_mode_equals_angle_of_attack(geom):
    eps = 1.5 * D
    x = geom.x_tail * np.linspace(0.0, 1.0, 11)
    mode = -np.tan(eps) * (x - 3.0)[None, :]  # nose up by eps
    r_mode = run(geom, n_nodes=11, eta=[1.0], mode_shape=mode)
    r_alpha = run(geom, alpha=eps, n_nodes=11)
    assert np.allclose(r_mode.p, r_alpha.p, rtol=1e-11)


def test_control_surface(geom):
    r0 = run(geom, delta=0.0)
    assert abs(r0.dF_z) < 1e-9 * abs(r0.F_z)
    assert abs(r0.dM_y) < 1e-9 * abs(r0.M_y)
    r = run(geom, delta=5 * D)
    # Trailing edge down on the lower surface compresses: up-force, nose-down moment, and a
    # hinge moment that pushes the trailing edge back up.
    assert r.dF_z < 0.0 and r.dM_y < 0.0
    assert r.hinge_moment > r0.hinge_moment
    fl = r.panels.flap
    assert np.all(r.p[fl] > r0.p[fl])
    # The increments are the differences of the totals (only the flap panels change).
    assert r.F_z - r0.F_z == pytest.approx(r.dF_z, rel=1e-9)
    assert r.M_y - r0.M_y == pytest.approx(r.dM_y, rel=1e-9)


def test_lift_grows_with_alpha_and_detachment_raises(geom):
    cl = [run(geom, alpha=a * D).C_L for a in (-2, 0, 2, 4, 6)]
    assert np.all(np.diff(cl) > 0)
    with pytest.raises(ShockDetachedError):
        run(geom, alpha=40 * D)  # 6 + 40 deg on the forebody wedge exceeds 43 deg at Mach 7


def test_grid_convergence(geom):
    coarse = run(geom, alpha=2 * D)
    fine = run(
        geom,
        alpha=2 * D,
        disc=Discretisation(forebody=12, per_ramp=4, cowl=6, nozzle=8, flap=6, upper_strips=8,
                            outer_strips=4),
    )
    assert fine.C_L == pytest.approx(coarse.C_L, rel=0.05)
    assert fine.C_D == pytest.approx(coarse.C_D, rel=0.05)


@pytest.mark.parametrize("name", ["mach", "alpha", "delta", "wedge_angle", "upper_height"])
def test_complex_step(sem_base, name):
    base = sem_base
    vals = {"mach": 7.0, "alpha": 2 * D, "delta": 4 * D}

    def f(v):
        kw = dict(vals)
        p = base
        if name in kw:
            kw[name] = v
        else:
            p = dataclasses.replace(base, **{name: v})
        g = build_geometry(p)
        r = external_aero(g, kw["mach"], kw["alpha"], kw["delta"], P_INF, T_INF, x_ref=3.0)
        return np.array([r.F_x, r.F_z, r.M_y, r.hinge_moment, r.q_w.sum(), r.tau_w.sum()])

    v0 = vals[name] if name in vals else getattr(base, name)
    cs = np.imag(f(v0 + 1e-30j)) / 1e-30
    h = 1e-6 * max(abs(v0), 1e-2)
    fd = (f(v0 + h) - f(v0 - h)) / (2 * h)
    assert np.allclose(cs, fd, rtol=2e-5, atol=1e-6 * np.max(np.abs(fd)))

"""UCDA components (geometry and external aero): complex-step partials vs central differences,
consistency with the physics package, and the study wiring."""

import dataclasses

import numpy as np
import openmdao.api as om
import pytest

from astpe_mdao.components.ucda import UCDA, ExternalAeroComp, SEMGeometryComp
from astpe_mdao.vehicle.aero import external_aero
from astpe_mdao.vehicle.geometry import SEMParams, build_geometry

D = np.pi / 180.0
def _problem(comp, base, **values):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("c", comp, promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for name in SEMParams.names():
        prob.set_val(name, getattr(base, name))
    for k, v in values.items():
        prob.set_val(k, v)
    prob.run_model()
    return prob


def test_geometry_partials(sem_base, assert_partials):
    """Step 1e-6 on inputs of scale >= 1e-2: truncation <= 2e-9, below rtol 1e-6."""
    assert_partials(_problem(SEMGeometryComp(n_ramps=2, n_nodes=7), sem_base), rtol=1e-6)


def test_aero_partials(sem_base, assert_partials):
    prob = _problem(
        ExternalAeroComp(n_ramps=2, n_nodes=7, n_modes=1),
        sem_base,
        mach=7.0,
        alpha=1.5 * D,
        delta=3 * D,
        p_inf=1850.0,
        T_inf=223.0,
        x_mrp=3.0,
        eta=[0.02],
        mode_shape=np.sin(np.linspace(0, np.pi, 7))[None, :],
    )
    # The spanwise-curvature differences carry ~1e-11 relative round-off into the pressures
    # (noise), so the central differences take a 1e-4 relative step (roundoff 1e-11 / 1e-4 of
    # the outputs per unit input); truncation (1e-4 x / X)^2 / 6 < 1e-5 for inputs x that change
    # the flow on scales X >= x / 100.
    assert_partials(prob, includes=["c"], step=1e-4, step_calc="rel_avg", rtol=1e-5, noise=1e-11)


def test_component_matches_physics(sem_base):
    prob = _problem(
        ExternalAeroComp(n_ramps=2, n_nodes=9),
        sem_base,
        mach=6.5,
        alpha=2 * D,
        delta=-2 * D,
        p_inf=1500.0,
        T_inf=225.0,
        x_mrp=2.9,
    )
    g = build_geometry(sem_base)
    r = external_aero(g, 6.5, 2 * D, -2 * D, 1500.0, 225.0, x_ref=2.9, n_nodes=9)
    for name in ("F_x", "F_z", "M_y", "lift", "drag", "hinge_moment"):
        assert prob.get_val(name)[0] == pytest.approx(getattr(r, name), rel=1e-12)
    assert np.allclose(prob.get_val("line_load"), r.line_load, rtol=1e-12)
    # The geometry/panel cache must follow every change of a geometric input or of delta.
    for name, value in (("delta", 3 * D), ("span", 0.62), ("mach", 7.5), ("delta", -2 * D)):
        prob.set_val(name, value)
        prob.run_model()
        p = dataclasses.replace(sem_base, span=prob.get_val("span")[0])
        r = external_aero(
            build_geometry(p), prob.get_val("mach")[0], 2 * D, prob.get_val("delta")[0],
            1500.0, 225.0, x_ref=2.9, n_nodes=9,
        )
        assert prob.get_val("F_z")[0] == pytest.approx(r.F_z, rel=1e-12), name
        assert prob.get_val("hinge_moment")[0] == pytest.approx(r.hinge_moment, rel=1e-12), name


def test_ucda_group_moment_reference_from_centroid(sem_base):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("ucda", UCDA(n_ramps=2, n_nodes=9), promotes=["*"])
    prob.model.connect("x_centroid", "x_mrp")
    prob.setup()
    for name in SEMParams.names():
        prob.set_val(name, getattr(sem_base, name))
    prob.set_val("mach", 7.0)
    prob.set_val("p_inf", 1850.0)
    prob.set_val("T_inf", 223.0)
    prob.run_model()
    assert prob.get_val("x_mrp")[0] == pytest.approx(prob.get_val("x_centroid")[0])
    assert prob.get_val("lift")[0] > 0.0
    # A changed design moves the reference point with it.
    prob.set_val("nozzle_length", 1.3)
    prob.run_model()
    assert prob.get_val("length")[0] == pytest.approx(
        build_geometry(dataclasses.replace(sem_base, nozzle_length=1.3)).length
    )

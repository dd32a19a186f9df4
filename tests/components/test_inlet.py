"""Inlet components: complex-step partials against central differences, and wiring."""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_totals

from astpe_mdao.components.inlet import Inlet, InletFlowComp, InletGeometryComp
from astpe_mdao.vehicle.inlet import inlet_flow, inlet_geometry

RAMPS = np.radians([5.0, 6.0, 7.0])


def _problem(comp, **values):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("c", comp, promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for k, v in values.items():
        prob.set_val(k, v)
    prob.run_model()
    return prob


def test_geometry_partials(assert_partials):
    """Step 1e-7 on angles ~0.1 rad and heights ~0.3 m: truncation ~1e-12, far below rtol."""
    prob = _problem(
        InletGeometryComp(n_ramps=3), design_mach=7.0, ramp_angles=RAMPS, capture_height=0.3
    )
    assert_partials(prob, step=1e-7, rtol=1e-6)


@pytest.mark.parametrize("mach", [5.5, 8.5])  # spillage branch and control-volume branch
def test_flow_partials(mach, assert_partials):
    g = inlet_geometry(7.0, RAMPS, 0.3)
    prob = _problem(
        InletFlowComp(n_ramps=3),
        mach=mach,
        alpha=0.02,
        p_inf=2.0e3,
        T_inf=222.0,
        width=0.4,
        ramp_angles=RAMPS,
        corner_x=g.corner_x,
        corner_y=g.corner_y,
        x_lip=g.x_lip,
        y_lip=g.y_lip,
        throat_height=g.throat_height,
    )
    # Pressures are ~5e4 Pa: the round-off of their central differences, 64 eps 5e4 / 1e-6 =
    # 7e-4 Pa per unit input, is the helper's noise term.
    assert_partials(prob, rtol=1e-6)


def test_group_matches_the_physics_and_total_derivatives():
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("inlet", Inlet(n_ramps=3), promotes=["*"])
    prob.model.add_design_var("mach")
    prob.model.add_design_var("ramp_angles")
    prob.model.add_objective("ke_efficiency_throat")
    prob.model.add_constraint("mass_capture", lower=0.0)
    prob.setup(force_alloc_complex=True)
    prob.set_val("mach", 6.0)
    prob.set_val("ramp_angles", RAMPS)
    prob.set_val("capture_height", 0.3)
    prob.set_val("p_inf", 2.0e3)
    prob.set_val("T_inf", 222.0)
    prob.run_model()
    g = inlet_geometry(7.0, RAMPS, 0.3)
    f = inlet_flow(6.0, 0.0, 2.0e3, 222.0, RAMPS, g)
    assert prob.get_val("mass_capture")[0] == pytest.approx(f.mass_capture, rel=1e-14)
    data = prob.check_totals(method="fd", form="central", step=1e-7, out_stream=None)
    assert_check_totals(data, atol=1e-7, rtol=1e-6)

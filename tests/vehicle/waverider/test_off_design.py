"""Osculating-cone waverider off design by modified shock-expansion (waverider.off_design).

Exact references: the planar limit (wedge flow, L/D = cot theta_w; NACA 1135 oblique shock) and
the generator's own conical-flow pressures on design.
"""

import numpy as np
import pytest

from astpe_mdao.gasdynamics import theta_from_beta
from astpe_mdao.vehicle.waverider.off_design import oc_off_design
from astpe_mdao.vehicle.waverider.osculating_cone import osculating_cone_waverider

D = np.pi / 180.0


@pytest.fixture(scope="module")
def planar():
    return osculating_cone_waverider(8.0, 12 * D, 1.0, 0.25, 0.25, 0.3)


@pytest.fixture(scope="module")
def curved():
    return osculating_cone_waverider(8.0, 12 * D, 1.0, 0.25, 0.1, 0.3)


def test_planar_limit_is_exact_on_design(planar):
    r = oc_off_design(planar, 8.0, 0.0)
    assert r.L_over_D == pytest.approx(1.0 / np.tan(theta_from_beta(8.0, 12 * D)), rel=1e-10)
    assert r.CL == pytest.approx(planar.CL, rel=1e-10)


def test_on_design_against_the_conical_flow(curved):
    # The march treats each traced streamline as two-dimensional: on the exact conical design
    # flow it under-predicts the lift (measured 8 %) and L/D (1.3 %). These bounds guard that.
    r = oc_off_design(curved, 8.0, 0.0)
    assert r.CL == pytest.approx(curved.CL, rel=0.10)
    assert r.L_over_D == pytest.approx(curved.lift_to_drag, rel=0.03)
    assert r.CL < curved.CL  # the blend relieves the compression


def test_off_design_trends(curved):
    cl = [oc_off_design(curved, 8.0, a * D).CL for a in (-2, 0, 2, 4, 6)]
    assert np.all(np.diff(cl) > 0)
    # At alpha = 0 a higher Mach number lowers CL (weaker relative compression).
    assert oc_off_design(curved, 12.0, 0.0).CL < oc_off_design(curved, 6.0, 0.0).CL

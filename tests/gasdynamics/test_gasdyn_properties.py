"""Hypothesis property tests: second law and monotonicity across random attached shocks."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from astpe_mdao.gasdynamics import (
    mach_angle,
    max_deflection,
    normal_shock,
    oblique_shock,
    prandtl_meyer,
    prandtl_meyer_inverse,
    theta_from_beta,
)

machs = st.floats(1.01, 30.0)
fracs = st.floats(0.0, 0.999)
gammas = st.floats(1.1, 1.67)


@settings(max_examples=200, deadline=None)
@given(mach=machs, frac=fracs, gamma=gammas, strong=st.booleans())
def test_attached_oblique_shock_properties(mach, frac, gamma, strong):
    """Any attached shock: M2 < M1, p02/p01 <= 1 (second law), p2/p1 >= 1, beta in [mu, 90 deg].

    NACA 1135 eqs. 127-132 and 138: the solution satisfies the theta-beta-M relation.
    """
    theta = frac * max_deflection(mach, gamma)
    s = oblique_shock(mach, theta, gamma, strong=strong)
    assert s.mach2 < mach * (1.0 + 1e-12)
    assert s.p0_ratio <= 1.0 + 1e-12
    assert s.p_ratio >= 1.0 - 1e-12 and s.rho_ratio >= 1.0 - 1e-12 and s.T_ratio >= 1.0 - 1e-12
    assert mach_angle(mach) - 1e-12 <= s.beta <= np.pi / 2 + 1e-12
    assert abs(theta_from_beta(mach, s.beta, gamma) - theta) < 1e-10
    if strong:
        assert s.mach2 < 1.0 + 1e-9


@settings(max_examples=100, deadline=None)
@given(mach=st.floats(1.0, 50.0), gamma=gammas)
def test_normal_shock_and_prandtl_meyer_properties(mach, gamma):
    """Normal shock: M2 <= 1 <= M1, p02/p01 <= 1 (NACA 1135 eq. 96, 99); PM round trip (eq. 171)."""
    n = normal_shock(mach, gamma)
    assert n.mach2 <= 1.0 + 1e-12 and n.p0_ratio <= 1.0 + 1e-12
    assert abs(prandtl_meyer_inverse(prandtl_meyer(mach, gamma), gamma) - mach) < 1e-9 * mach

"""Failure modes: detached shocks are OpenMDAO AnalysisErrors (DESIGN.md section 5)."""

import numpy as np
import pytest
from openmdao.core.analysis_error import AnalysisError

from astpe_mdao.errors import ShockDetachedError
from astpe_mdao.gasdynamics import (
    area_ratio,
    mach_angle,
    mach_from_area_ratio,
    max_cone_angle,
    max_deflection,
    normal_shock,
    oblique_shock,
    prandtl_meyer,
    prandtl_meyer_inverse,
    taylor_maccoll,
)


def test_wedge_detachment_raises_analysis_error():
    """theta > theta_max (NACA 1135 eq. 168: 34.0734 deg at M = 3) raises ShockDetachedError."""
    with pytest.raises(ShockDetachedError) as info:
        oblique_shock(3.0, np.radians(35.0))
    assert isinstance(info.value, AnalysisError)
    msg = str(info.value)
    assert "Mach 3.0000" in msg and "35.0000 deg" in msg and "34.0734 deg" in msg


def test_wedge_detachment_vectorised_names_offending_point():
    """In a vector only the detached entry is reported (Mach and angle of that entry)."""
    mach = np.array([2.0, 3.0, 2.5])
    theta = np.radians([10.0, 20.0, 31.0])  # theta_max(2.5) = 29.7974 deg
    with pytest.raises(ShockDetachedError, match=r"31\.0000 deg.*29\.7974 deg.*Mach 2\.5000"):
        oblique_shock(mach, theta)
    # Just below detachment still works, for both branches.
    th = max_deflection(mach) * (1.0 - 1e-9)
    assert np.all(oblique_shock(mach, th).beta < oblique_shock(mach, th, strong=True).beta)


def test_cone_detachment_raises_analysis_error():
    """Cone beyond the maximum cone angle (40.69 deg at M = 2, Taylor & Maccoll 1933)."""
    with pytest.raises(ShockDetachedError) as info:
        taylor_maccoll(np.array([3.0, 2.0]), np.radians([20.0, 42.0]))
    assert isinstance(info.value, AnalysisError)
    msg = str(info.value)
    assert "Mach 2.0000" in msg and "42.0000 deg" in msg and "40.6885 deg" in msg


def test_cone_detachment_boundary():
    """Just below max_cone_angle attached, just above detached (the narrow-window search)."""
    cmax = max_cone_angle(5.0)
    assert np.isfinite(taylor_maccoll(5.0, cmax - 1e-4).shock_angle)
    with pytest.raises(ShockDetachedError):
        taylor_maccoll(5.0, cmax + 1e-4)


def test_expansion_is_not_a_shock():
    """Negative deflection is an expansion: ValueError pointing to prandtl_meyer."""
    with pytest.raises(ValueError, match="prandtl_meyer"):
        oblique_shock(3.0, -0.1)


@pytest.mark.parametrize(
    "call",
    [
        lambda: normal_shock([2.0, 0.9]),
        lambda: oblique_shock(0.8, 0.1),
        lambda: taylor_maccoll(0.9, 0.1),
        lambda: taylor_maccoll(2.0, -0.1),
        lambda: mach_from_area_ratio(0.99),
        lambda: mach_from_area_ratio(0.5, supersonic=False),
        lambda: prandtl_meyer(0.5),
        lambda: prandtl_meyer_inverse(-0.1),
        lambda: prandtl_meyer_inverse(2.5),
        lambda: mach_angle(0.5),
        lambda: area_ratio(0.0),
        lambda: max_cone_angle(1.0),
    ],
)
def test_invalid_inputs_raise_value_error(call):
    """Subsonic input to shock functions, A/A* < 1, nu outside [0, nu_max): ValueError."""
    with pytest.raises(ValueError):
        call()

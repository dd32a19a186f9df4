"""Gas-dynamics library: isentropic flow, shocks, Prandtl-Meyer expansion, Taylor-Maccoll cones.

Plain numpy (no OpenMDAO), vectorised over numpy arrays, angles in radians, complex-step safe
(DESIGN.md section 4). Failures at a design point raise
:class:`~astpe_mdao.errors.ShockDetachedError` or :class:`~astpe_mdao.errors.ConvergenceError`
(OpenMDAO ``AnalysisError`` subclasses); invalid inputs raise ``ValueError``.
"""

from astpe_mdao.gasdynamics.cones import ConeFlow, max_cone_angle, taylor_maccoll
from astpe_mdao.gasdynamics.expansion import nu_max, prandtl_meyer, prandtl_meyer_inverse
from astpe_mdao.gasdynamics.isentropic_flow import (
    IsentropicRatios,
    area_ratio,
    isentropic,
    mach_from_area_ratio,
)
from astpe_mdao.gasdynamics.shocks import (
    NormalShock,
    ObliqueShock,
    beta_max_deflection,
    mach_angle,
    max_deflection,
    normal_shock,
    oblique_shock,
    oblique_shock_from_beta,
    theta_from_beta,
)

__all__ = [
    "ConeFlow",
    "IsentropicRatios",
    "NormalShock",
    "ObliqueShock",
    "area_ratio",
    "beta_max_deflection",
    "isentropic",
    "mach_angle",
    "mach_from_area_ratio",
    "max_cone_angle",
    "max_deflection",
    "normal_shock",
    "nu_max",
    "oblique_shock",
    "oblique_shock_from_beta",
    "prandtl_meyer",
    "prandtl_meyer_inverse",
    "taylor_maccoll",
    "theta_from_beta",
]

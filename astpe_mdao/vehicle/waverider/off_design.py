"""Off-design inviscid aerodynamics of an osculating-cone waverider by modified shock-expansion.

The osculating-cone surface is known only as traced streamlines of its design flow. Off design
(another Mach number or angle of attack) each traced streamline is treated as a two-dimensional
streamline and marched with the modified shock-expansion method of AIAA 2010-1122 section II.B
(:func:`astpe_mdao.vehicle.shock_expansion.march`): the compression at every panel blends the
wedge and cone solutions with the weight of paper eq. 1, here w = 1 - kappa d with kappa the
spanwise curvature of the lower-surface section and d the distance to the local cone axis (both
provided by the generator), so planar osculating planes march as wedges and conical ones as cones.
A panel's inclination is measured in its streamline's osculating plane (the panel normal with its
component across that plane removed), as in strip theory.
The upper (freestream) surface is turned by -alpha (expansion for alpha > 0). The base is at
freestream pressure; forces are gauge-pressure integrals over flat quadrilateral panels.

This is the same local reasoning that the paper applies to the SEM; it is not the design-flow
solution, so on design it is compared with the exact conical-field pressures in the tests.
"""

from dataclasses import dataclass

import numpy as np

from astpe_mdao.vehicle.shock_expansion import blend_weight, march


@dataclass(frozen=True)
class OffDesignAero:
    """Inviscid force coefficients on the planform area (whole vehicle).

    Attributes
    ----------
    CL, CD, L_over_D : float
    p_lower : ndarray (n_planes - 1, n_points - 1)
        Lower-surface panel pressures over p_inf.
    """

    CL: float
    CD: float
    L_over_D: float
    p_lower: np.ndarray


def _panels(X, Y, Z):
    """Centroids, outward-agnostic unit normals (+z facing) and areas of the quad grid."""
    p00 = np.stack([X[:-1, :-1], Y[:-1, :-1], Z[:-1, :-1]])
    p10 = np.stack([X[:-1, 1:], Y[:-1, 1:], Z[:-1, 1:]])
    p01 = np.stack([X[1:, :-1], Y[1:, :-1], Z[1:, :-1]])
    p11 = np.stack([X[1:, 1:], Y[1:, 1:], Z[1:, 1:]])
    cr = np.cross(p11 - p00, p01 - p10, axis=0)
    twice = np.sqrt(np.sum(cr * cr, axis=0))
    n = cr / np.where(twice > 0.0, twice, 1.0)
    n = np.where(n[2] < 0.0, -n, n)  # +z facing
    c = 0.25 * (p00 + p10 + p01 + p11)
    return c, n, 0.5 * twice


def oc_off_design(wr, mach, alpha, gamma=1.4):
    """CL, CD and L/D of an osculating-cone waverider at (mach, alpha).

    Parameters
    ----------
    wr : OsculatingConeWaverider
        From :func:`astpe_mdao.vehicle.waverider.osculating_cone.osculating_cone_waverider`
        (lower surface ``X, Y, Z`` as streamlines along axis 1; z up).
    mach, alpha : float
        Flight Mach number and angle of attack (rad, nose up).
    gamma : float

    Returns
    -------
    OffDesignAero

    Raises
    ------
    ShockDetachedError, ExpansionLimitError
        From the march.
    """
    va = np.array([np.cos(alpha), 0.0, np.sin(alpha)])
    forces = np.zeros(3)
    # Lower surface: strips between neighbouring osculating planes, marched along the streamline.
    c, n, a = _panels(wr.X, wr.Y, wr.Z)
    n = -n  # outward = downward
    # Inclination in the streamline's own (osculating) plane: drop the normal's component
    # across the plane, e = x x nu (the plane contains x and its normal nu).
    ny = 0.5 * (wr.normal_y[:-1] + wr.normal_y[1:])[:, None]
    nz = 0.5 * (wr.normal_z[:-1] + wr.normal_z[1:])[:, None]
    e = np.stack([0.0 * ny, -nz, ny]) / np.sqrt(ny**2 + nz**2)
    ns = n - np.sum(n * e, axis=0) * e
    ns = ns / np.sqrt(np.sum(ns * ns, axis=0))
    theta = np.arcsin(-np.tensordot(va, ns, axes=1))
    kappa = 1.0 / (0.5 * (wr.spanwise_radius[:-1, :-1] + wr.spanwise_radius[1:, 1:]))
    d = 0.5 * (wr.axis_distance[:-1, :-1] + wr.axis_distance[1:, 1:])
    d = np.where(np.isfinite(d), d, 0.0)
    w = blend_weight(kappa, d)
    lower = march(theta, w, mach, 1.0, 1.0, gamma=gamma)
    forces += np.sum(-(lower.p - 1.0) * n * a, axis=(1, 2))
    # Upper surface: the freestream surface, turned by -alpha as a flat plate.
    cu, nu, au = _panels(wr.X_upper, wr.Y_upper, wr.Z_upper)
    theta_u = np.arcsin(-np.tensordot(va, nu, axes=1))
    upper = march(theta_u, np.ones_like(theta_u), mach, 1.0, 1.0, gamma=gamma)
    forces += np.sum(-(upper.p - 1.0) * nu * au, axis=(1, 2))
    forces *= 2.0  # both halves
    lift = -np.sin(alpha) * forces[0] + np.cos(alpha) * forces[2]
    drag = np.cos(alpha) * forces[0] + np.sin(alpha) * forces[2]
    q = 0.5 * gamma * mach * mach  # over p_inf
    s = wr.planform_area
    return OffDesignAero(
        CL=float(lift / (q * s)),
        CD=float(drag / (q * s)),
        L_over_D=float(lift / drag),
        p_lower=lower.p,
    )

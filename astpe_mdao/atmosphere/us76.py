"""US Standard Atmosphere 1976, 0 (-5) to 86 km geometric altitude.

Source: *U.S. Standard Atmosphere, 1976*, NOAA/NASA/USAF, NASA-TM-X-74335 (NOAA-S/T 76-1562),
hereafter "USSA76". Below 86 km the standard defines the atmosphere through the molecular-scale
temperature ``T_M``, linear in geopotential altitude ``H`` over seven layers (USSA76 Table 4), and
the hydrostatic equation (USSA76 eqs. 33a/33b). Pressure and density follow from ``T_M`` alone:

* ``p``: USSA76 eq. 33a (``L != 0``) and eq. 33b (``L = 0``);
* ``rho = p M0 / (R* T_M) = p / (R T_M)`` (USSA76 eq. 42 with ``T/M = T_M/M0``);
* ``a = sqrt(gamma R* T_M / M0)`` (USSA76 eq. 50, which uses ``T_M``);
* ``mu = beta T^1.5 / (T + S)`` (Sutherland, USSA76 eq. 51, which uses the kinetic ``T``).

**Temperature returned.** ``T`` is the *kinetic* temperature ``T = T_M (M/M0)`` (USSA76 eq. 21),
where ``M/M0`` is 1 below 80 km geometric and follows USSA76 Table 8 between 80 and 86 km,
interpolated linearly in geometric altitude (as the standard suggests for intermediate heights).
At 86 km this gives ``T = 186.946 * 0.999579 = 186.867 K``, the published kinetic value. ``T_M``
is returned as well (186.946 K at 86 km). ``a`` and ``rho`` use ``T_M`` as the standard does, so
they are unaffected by the Table 8 correction.

Complex-step safety (DESIGN.md section 4): the layer index and the Table 8 segment are chosen on
the real part of the altitude; every value is then computed on the complex altitude, so
``Im f(z + ih) / h`` is the exact derivative. The piecewise-linear ``M/M0`` makes the slope of
``T`` (and ``mu``) discontinuous every 0.5 km between 80 and 86 km, as in the standard.
"""

from dataclasses import dataclass

import numpy as np

from astpe_mdao.constants import G0, R_AIR
from astpe_mdao.constants import GAMMA_AIR as GAMMA
from astpe_mdao.errors import AtmosphereRangeError
from astpe_mdao.numerics import csmath

# --- Defining constants (USSA76 Table 2 / Section 1.2; reference section 1.1 [V]) -------------
# g0 = 9.80665 m/s^2, R = R*/M0 = 8314.32 / 28.9644 = 287.053072 J/(kg K) and gamma = 1.4
# (USSA76 Table 2 and eq. 50) are :data:`astpe_mdao.constants.G0`, ``R_AIR`` and ``GAMMA_AIR``.
R0 = 6356766.0
"""Effective Earth radius r0 for H <-> z conversion [m] (USSA76 eq. 18)."""
SUTHERLAND_BETA = 1.458e-6
"""Sutherland constant beta [kg/(m s K^0.5)] (USSA76 eq. 51 / Table 2)."""
SUTHERLAND_S = 110.4
"""Sutherland temperature S [K] (USSA76 eq. 51 / Table 2)."""
T0 = 288.15
"""Sea-level temperature [K] (USSA76 Table 2)."""
P0 = 101325.0
"""Sea-level pressure [Pa] (USSA76 Table 2)."""

# --- Layers (USSA76 Table 4): base geopotential altitude [m], lapse rate dT_M/dH [K/m] ---------
LAYER_H = np.array([0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0])
"""Geopotential altitudes of the seven layer bases [m] (USSA76 Table 4)."""
LAYER_LAPSE = np.array([-6.5, 0.0, 1.0, 2.8, 0.0, -2.8, -2.0]) * 1e-3
"""Molecular-scale temperature gradients L_b [K/m] (USSA76 Table 4)."""

Z_MIN = -5000.0
"""Lowest geometric altitude [m] (USSA76 tabulates from -5 km)."""
Z_MAX = 86000.0
"""Top of the USSA76 lower atmosphere, geometric [m] (USSA76 section 1.2: 86 km)."""

# --- M/M0 between 80 and 86 km geometric (USSA76 Table 8) ---------------------------------------
MM0_Z = np.arange(80000.0, 86000.0 + 1.0, 500.0)
"""Geometric altitudes of USSA76 Table 8 [m]."""
MM0_RATIO = np.array(
    [
        1.000000,
        0.999996,
        0.999989,
        0.999971,
        0.999941,
        0.999909,
        0.999870,
        0.999829,
        0.999786,
        0.999741,
        0.999694,
        0.999641,
        0.999579,
    ]
)
"""Mean-molecular-weight ratio M/M0 of USSA76 Table 8 (the 86 km value 0.999579 turns
T_M = 186.946 K into the published kinetic 186.867 K; cf. USSA76 Appendix A, M7/M0)."""


def _base_values():
    """Layer-base T_M [K] and p [Pa] from USSA76 eqs. 23 and 33a/33b, starting at (T0, P0)."""
    tb = [T0]
    pb = [P0]
    for i in range(len(LAYER_H) - 1):
        dh = LAYER_H[i + 1] - LAYER_H[i]
        lapse = LAYER_LAPSE[i]
        t_next = tb[i] + lapse * dh
        if lapse == 0.0:
            p_next = pb[i] * np.exp(-G0 * dh / (R_AIR * tb[i]))
        else:
            p_next = pb[i] * (tb[i] / t_next) ** (G0 / (R_AIR * lapse))
        tb.append(t_next)
        pb.append(p_next)
    return np.array(tb), np.array(pb)


LAYER_T, LAYER_P = _base_values()
"""Layer-base molecular-scale temperatures [K] and pressures [Pa], derived (USSA76 Table 4)."""


@dataclass
class AtmosphereState:
    """Atmospheric state at one or more altitudes (arrays shaped like the altitude input).

    Attributes
    ----------
    T : array
        Kinetic temperature [K].
    p : array
        Pressure [Pa].
    rho : array
        Density [kg/m^3].
    a : array
        Speed of sound [m/s].
    mu : array
        Dynamic viscosity (Sutherland) [Pa s].
    H : array
        Geopotential altitude [m'].
    T_M : array
        Molecular-scale temperature ``T M0 / M`` [K] (``= p / (rho R)``).
    """

    T: np.ndarray
    p: np.ndarray
    rho: np.ndarray
    a: np.ndarray
    mu: np.ndarray
    H: np.ndarray
    T_M: np.ndarray


def _as_altitude(z):
    """Altitude as a float or complex ndarray."""
    z = np.asarray(z)
    if not np.iscomplexobj(z):
        z = z.astype(float)
    return z


def _scalarise(x):
    """0-d arrays become numpy scalars; other arrays are returned as they are."""
    return x[()] if np.ndim(x) == 0 else x


def geopotential_altitude(z):
    """Geopotential altitude ``H = r0 z / (r0 + z)`` [m'] from geometric ``z`` [m] (USSA76 eq. 18).

    Parameters
    ----------
    z : array_like
        Geometric altitude [m]; real or complex.

    Returns
    -------
    array
        Geopotential altitude [m'].
    """
    z = _as_altitude(z)
    return R0 * z / (R0 + z)


def geometric_altitude(H):
    """Geometric altitude ``z = r0 H / (r0 - H)`` [m] from geopotential ``H`` [m'] (USSA76 eq. 18).

    Parameters
    ----------
    H : array_like
        Geopotential altitude [m']; real or complex.

    Returns
    -------
    array
        Geometric altitude [m].
    """
    H = _as_altitude(H)
    return R0 * H / (R0 - H)


def sutherland(T):
    """Dynamic viscosity ``beta T^1.5 / (T + S)`` [Pa s] (USSA76 eq. 51); complex-safe."""
    return SUTHERLAND_BETA * T**1.5 / (T + SUTHERLAND_S)


def check_range(z, z_min, z_max, model):
    """Raise :class:`AtmosphereRangeError` if any real part of ``z`` lies outside the range.

    NaN altitudes are rejected as well.
    """
    zr = np.atleast_1d(csmath.real(z))
    bad = ~((zr >= z_min) & (zr <= z_max))
    if np.any(bad):
        first = zr[bad][0]
        raise AtmosphereRangeError(
            f"altitude {first!r} m is outside the {model} range "
            f"[{z_min:g}, {z_max:g}] m (geometric)"
        )


def molecular_weight_ratio(z):
    """``M/M0`` at geometric altitude ``z`` [m]: 1 below 80 km, USSA76 Table 8 up to 86 km.

    Linear interpolation in ``z`` between the Table 8 rows (complex-safe).
    """
    z = _as_altitude(z)
    table = csmath.cs_interp(z, MM0_Z, MM0_RATIO)
    return csmath.cs_where(csmath.real(z) >= MM0_Z[0], table, np.ones_like(z))


def us76(altitude):
    """US Standard Atmosphere 1976 at geometric altitude ``altitude`` [m], -5 to 86 km.

    Parameters
    ----------
    altitude : array_like
        Geometric altitude [m]; scalar or array, real or complex (complex step).

    Returns
    -------
    AtmosphereState
        ``T`` (kinetic, with the USSA76 Table 8 ``M/M0`` correction above 80 km), ``p``, ``rho``,
        ``a``, ``mu``, ``H`` (geopotential) and ``T_M``, shaped like ``altitude``.

    Raises
    ------
    AtmosphereRangeError
        If any altitude is below -5 km, above 86 km, or NaN.
    """
    z = _as_altitude(altitude)
    check_range(z, Z_MIN, Z_MAX, "US Standard Atmosphere 1976")
    H = geopotential_altitude(z)
    i = np.clip(np.searchsorted(LAYER_H, csmath.real(H), side="right") - 1, 0, len(LAYER_H) - 1)
    hb, tb, pb, lapse = LAYER_H[i], LAYER_T[i], LAYER_P[i], LAYER_LAPSE[i]
    dh = H - hb
    t_m = tb + lapse * dh
    isothermal = lapse == 0.0
    lapse_safe = np.where(isothermal, 1.0, lapse)
    p_gradient = pb * (tb / t_m) ** (G0 / (R_AIR * lapse_safe))
    p_isothermal = pb * np.exp(-G0 * dh / (R_AIR * tb))
    p = csmath.cs_where(isothermal, p_isothermal, p_gradient)
    rho = p / (R_AIR * t_m)
    a = np.sqrt(GAMMA * R_AIR * t_m)
    T = t_m * molecular_weight_ratio(z)
    mu = sutherland(T)
    return AtmosphereState(
        T=_scalarise(T),
        p=_scalarise(p),
        rho=_scalarise(rho),
        a=_scalarise(a),
        mu=_scalarise(mu),
        H=_scalarise(H),
        T_M=_scalarise(t_m),
    )

"""NRLMSISE-00 through ``pymsis`` and the combined atmosphere (USSA76 below 86 km, MSIS above).

Model: NRLMSISE-00 (Picone, Hedin, Drob and Aikin, J. Geophys. Res. 107(A12), 1468, 2002), called
as ``pymsis.msis.calculate(..., version=0)`` (pymsis bundles the NRL Fortran code; see reference
section 1.4). Altitudes are passed to pymsis as geodetic km; this module treats the geometric
altitude above the WGS84 ellipsoid as that geodetic altitude.

Space weather is always passed explicitly: pymsis downloads SW-All.csv from CelesTrak whenever
F10.7, F10.7a or Ap is omitted, which this module never lets happen. The daily Ap is used for all
seven Ap entries (only the daily value is read with the default switches, ``sw(9) = 1``).

Defaults (documented choices, not measurements): ``f107 = f107a = 150`` and ``ap = 4`` (the
moderate-activity values of the official NRLMSISE-00 test case, reference section 1.5),
``date = 2000-03-20T12:00`` UT (an equinox noon), ``lat = 45`` deg N (the latitude that USSA76
represents) and ``lon = 0`` deg.

Derived quantities above 86 km
------------------------------
* ``p = n k T`` with ``n`` the sum of the N2, O2, O, He, H, Ar, N and anomalous-O number densities
  (NO is not part of NRLMSISE-00 and is NaN there) and ``k`` the Boltzmann constant;
* ``T`` is the MSIS local kinetic temperature and ``rho`` the MSIS total mass density;
* ``a = sqrt(gamma p / rho) = sqrt(gamma R* T / M)`` with ``M = rho N_A / n`` the MSIS mean
  molecular weight and ``gamma = 1.4`` (a frozen-diatomic value; atomic O makes the true gamma
  larger at high altitude, ignored here as in USSA76 eq. 50);
* ``mu`` by the Sutherland law (USSA76 eq. 51) on ``T``; ``T_M = p / (rho R)``.

Hand-off at 86 km (continuous in value and slope)
-------------------------------------------------
For each of ``q = T, p, rho`` the MSIS value above 86 km is multiplied by a correction
``exp(g(s))``, ``s = z - 86 km``, with ``g(s) = (c0 + c1 s) exp(-s / L)`` and
``L = BLEND_HEIGHT = 15 km``. ``c0 = ln(q_us76 / q_msis)`` at 86 km makes the value continuous;
``c1 = (d ln q_us76/dz - d ln q_msis/dz) + c0 / L`` at 86 km makes the slope continuous (the
USSA76 slope is its exact complex-step derivative from below, the MSIS slope a central difference).
The correction decays to 1 (it is below 1e-3 of its initial size about 100 km above the hand-off
for typical values). ``a`` and ``mu`` follow from the corrected ``T, p, rho`` and are continuous
too. At exactly 86 km USSA76 is used.

Complex step
------------
pymsis is a compiled black box with single-precision (float32) inputs and outputs, so it cannot
carry a complex perturbation. For complex altitude ``z = x + i y`` above 86 km this module returns
``q(x) + i y dq/dz(x)`` where ``dq/dz`` is a *central finite difference* of the pymsis output
with step ``FD_STEP = 50 m``. This is a finite-difference derivative of a black box: its relative
accuracy is about 1e-4 (float32 round-off over the step, and the truncation error of the step
against a ~6 km density scale height), not the machine precision of a true complex step.
"""

import functools

import numpy as np

from astpe_mdao.atmosphere.us76 import (
    GAMMA,
    R_AIR,
    Z_MAX,
    Z_MIN,
    AtmosphereState,
    _as_altitude,
    _scalarise,
    check_range,
    geopotential_altitude,
    sutherland,
    us76,
)
from astpe_mdao.constants import K_BOLTZMANN
from astpe_mdao.numerics import csmath

MSIS_TOP = 1000.0e3
"""Highest geometric altitude accepted [m] (NRLMSISE-00 is formulated up to the exosphere and
validated to about 1000 km, Picone et al. 2002)."""
HANDOFF = Z_MAX
"""Altitude of the USSA76 -> NRLMSISE-00 hand-off [m] (the USSA76 top, 86 km)."""
BLEND_HEIGHT = 15.0e3
"""e-folding height L of the hand-off correction [m] (a choice of this module)."""
FD_STEP = 50.0
"""Central-difference step in altitude for derivatives of pymsis output [m] (a choice of this
module: balances float32 round-off against truncation)."""

DEFAULT_F107 = 150.0
"""Default daily F10.7 [sfu] (official NRLMSISE-00 test case, reference section 1.5)."""
DEFAULT_F107A = 150.0
"""Default 81-day mean F10.7 [sfu] (official NRLMSISE-00 test case)."""
DEFAULT_AP = 4.0
"""Default daily Ap (official NRLMSISE-00 test case)."""
DEFAULT_DATE = "2000-03-20T12:00"
"""Default date and time (UT), ISO 8601 (a choice: an equinox noon)."""
DEFAULT_LAT = 45.0
"""Default geodetic latitude [deg] (45 N, the latitude USSA76 represents)."""
DEFAULT_LON = 0.0
"""Default longitude [deg east] (a choice)."""

# pymsis output columns (pymsis.msis.calculate docstring)
_RHO, _T = 0, 10
_SPECIES = slice(1, 9)  # N2, O2, O, He, H, Ar, N, anomalous O (NO, column 9, is NaN in MSIS-00)


def msis00(altitude, f107=DEFAULT_F107, f107a=DEFAULT_F107A, ap=DEFAULT_AP, date=DEFAULT_DATE,
           lat=DEFAULT_LAT, lon=DEFAULT_LON):
    """Raw NRLMSISE-00 (pymsis ``version=0``) at real geometric altitudes [m].

    Parameters
    ----------
    altitude : array_like
        Real geometric (taken as geodetic) altitude [m].
    f107, f107a, ap : float
        Daily F10.7, 81-day mean F10.7 [sfu] and daily Ap; always passed to pymsis.
    date : str or numpy.datetime64 or datetime.datetime
        Date and time, UT.
    lat, lon : float
        Geodetic latitude and longitude [deg].

    Returns
    -------
    dict
        ``T`` [K], ``rho`` [kg/m^3], ``n`` (total number density) [1/m^3] and ``p = n k T`` [Pa],
        float64 arrays shaped like ``altitude``.
    """
    from pymsis import msis  # imported here: pymsis is only needed above 86 km

    z = np.asarray(altitude, dtype=float)
    flat = z.ravel()
    n = flat.size
    out = msis.calculate(
        np.full(n, np.datetime64(date, "s")),
        np.full(n, float(lon)),
        np.full(n, float(lat)),
        flat / 1000.0,
        np.full(n, float(f107)),
        np.full(n, float(f107a)),
        np.full((n, 7), float(ap)),
        version=0,
    ).astype(float)
    out = out.reshape(n, 11)
    T = out[:, _T]
    ndens = np.nansum(out[:, _SPECIES], axis=1)
    return {
        "T": T.reshape(z.shape),
        "rho": out[:, _RHO].reshape(z.shape),
        "n": ndens.reshape(z.shape),
        "p": (ndens * K_BOLTZMANN * T).reshape(z.shape),
    }


def _msis_tpr(z, params):
    """MSIS ``(T, p, rho)`` stacked on a leading axis, float64."""
    d = msis00(z, *params)
    return np.stack([d["T"], d["p"], d["rho"]])


@functools.lru_cache(maxsize=64)
def _blend_coefficients(params):
    """``(c0, c1)`` for ``T, p, rho`` of the hand-off correction (see the module docstring)."""
    h = FD_STEP
    q_msis = _msis_tpr(np.array([HANDOFF - h, HANDOFF, HANDOFF + h]), params)
    ln_msis = np.log(q_msis)
    slope_msis = (ln_msis[:, 2] - ln_msis[:, 0]) / (2.0 * h)
    step = 1e-30
    below = us76(HANDOFF + 1j * step)
    q_us = np.array([below.T, below.p, below.rho])
    slope_us = np.imag(q_us) / step / np.real(q_us)
    c0 = np.log(np.real(q_us)) - ln_msis[:, 1]
    c1 = slope_us - slope_msis + c0 / BLEND_HEIGHT
    return c0, c1


def _params(f107, f107a, ap, date, lat, lon):
    """Hashable tuple of the MSIS inputs (the cache key of the blend coefficients)."""
    return (float(f107), float(f107a), float(ap), str(np.datetime64(date, "s")), float(lat),
            float(lon))


def _above(z, params):
    """Blended MSIS ``T, p, rho`` at altitudes ``z`` (1-D, all above 86 km), complex-aware."""
    zr = csmath.real(z)
    q = _msis_tpr(zr, params)
    if csmath.is_complex(z):
        h = FD_STEP
        dq = (_msis_tpr(zr + h, params) - _msis_tpr(zr - h, params)) / (2.0 * h)
        q = q + 1j * np.imag(z) * dq
    c0, c1 = _blend_coefficients(params)
    s = z - HANDOFF
    g = (c0[:, None] + c1[:, None] * s) * np.exp(-s / BLEND_HEIGHT)
    return q * np.exp(g)


def atmosphere(altitude, f107=DEFAULT_F107, f107a=DEFAULT_F107A, ap=DEFAULT_AP,
               date=DEFAULT_DATE, lat=DEFAULT_LAT, lon=DEFAULT_LON):
    """Atmosphere from -5 to 1000 km: USSA76 up to 86 km, blended NRLMSISE-00 above.

    Parameters
    ----------
    altitude : array_like
        Geometric altitude [m]; scalar or array, real or complex (complex step; above 86 km the
        derivative is a finite difference of pymsis, see the module docstring).
    f107 : float, optional
        Daily F10.7 of the previous day [sfu]; default 150.
    f107a : float, optional
        81-day centred mean of F10.7 [sfu]; default 150.
    ap : float, optional
        Daily Ap index; default 4.
    date : str or numpy.datetime64 or datetime.datetime, optional
        Date and time, UT; default ``"2000-03-20T12:00"``.
    lat : float, optional
        Geodetic latitude [deg]; default 45.
    lon : float, optional
        Longitude [deg east]; default 0.

    Returns
    -------
    AtmosphereState
        The same fields as :func:`us76`, shaped like ``altitude``.

    Raises
    ------
    AtmosphereRangeError
        If any altitude is below -5 km, above 1000 km, or NaN.
    """
    z = _as_altitude(altitude)
    check_range(z, Z_MIN, MSIS_TOP, "US76 + NRLMSISE-00 atmosphere")
    params = _params(f107, f107a, ap, date, lat, lon)
    zf = np.atleast_1d(z).ravel()
    hi = csmath.real(zf) > HANDOFF
    dtype = csmath.result_dtype(zf)
    T, p, rho = (np.empty(zf.shape, dtype=dtype) for _ in range(3))
    if np.any(~hi):
        low = us76(zf[~hi])
        T[~hi], p[~hi], rho[~hi] = low.T, low.p, low.rho
    if np.any(hi):
        T[hi], p[hi], rho[hi] = _above(zf[hi], params)
    shape = np.shape(z)
    T, p, rho = T.reshape(shape), p.reshape(shape), rho.reshape(shape)
    return AtmosphereState(
        T=_scalarise(T),
        p=_scalarise(p),
        rho=_scalarise(rho),
        a=_scalarise(np.sqrt(GAMMA * p / rho)),
        mu=_scalarise(sutherland(T)),
        H=_scalarise(geopotential_altitude(z)),
        T_M=_scalarise(p / (rho * R_AIR)),
    )

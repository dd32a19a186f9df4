"""Prandtl-Meyer expansion function and its inverse.

Sources: NACA Report 1135 eq. 171; Anderson, *Modern Compressible Flow*, 3rd ed., eq. 4.44;
Hall, I. M., "Inversion of the Prandtl-Meyer relation", Aeronautical Journal 79 (1975) p. 417.
"""

import numpy as np

from astpe_mdao.errors import ConvergenceError
from astpe_mdao.gasdynamics._util import out, prep
from astpe_mdao.gasdynamics.isentropic_flow import _converged, _t0_t


def _nu(mach, gamma):
    """nu(M) = sqrt((g+1)/(g-1)) atan sqrt((g-1)(M^2-1)/(g+1)) - atan sqrt(M^2-1)."""
    k = (gamma + 1.0) / (gamma - 1.0)
    w = mach * mach - 1.0
    return np.sqrt(k) * np.arctan(np.sqrt(w / k)) - np.arctan(np.sqrt(w))


def nu_max(gamma=1.4):
    """Maximum turning angle nu(inf) = pi/2 (sqrt((g+1)/(g-1)) - 1) (Anderson MCF sec. 4.14)."""
    (gamma,) = prep(gamma)
    return out(0.5 * np.pi * (np.sqrt((gamma + 1.0) / (gamma - 1.0)) - 1.0))


def prandtl_meyer(mach, gamma=1.4):
    """Prandtl-Meyer function nu(M) in radians (NACA 1135 eq. 171; Anderson MCF eq. 4.44).

    Parameters
    ----------
    mach : array_like
        Mach number (>= 1).
    gamma : array_like, optional
        Ratio of specific heats.
    """
    mach, gamma = prep(mach, gamma)
    if np.any(np.real(mach) < 1.0):
        raise ValueError("prandtl_meyer: Mach number must be >= 1")
    return out(_nu(mach, gamma))


# Hall (1975) rational approximation, exact for gamma = 1.4 to about 0.05 % in M.
_HALL = (1.3604, 0.0962, -0.5127, -0.6722, -0.3278)


def prandtl_meyer_inverse(nu, gamma=1.4, tol=1e-12, maxiter=40):
    """Mach number with Prandtl-Meyer angle ``nu`` (radians).

    Initial guess from Hall (1975): M = (1 + A y + B y^2 + C y^3) / (1 + D y + E y^2),
    y = (nu / nu_max)^(2/3); then Newton's method in complex arithmetic with
    d nu / dM = sqrt(M^2 - 1) / (M (1 + (g-1)/2 M^2)) (differentiating Anderson MCF eq. 4.44)
    until both the real and the imaginary parts of the step are converged.

    Parameters
    ----------
    nu : array_like
        Prandtl-Meyer angle, 0 <= nu < nu_max(gamma).
    gamma : array_like, optional
        Ratio of specific heats.
    tol : float, optional
        Relative convergence tolerance on both parts of the Newton step (one more step is taken
        after it is met).
    maxiter : int, optional
        Maximum number of Newton iterations.

    Raises
    ------
    ValueError
        If nu is negative or not below nu_max.
    ConvergenceError
        If Newton's method does not converge.
    """
    nu, gamma = prep(nu, gamma)
    numax = np.real(nu_max(np.real(gamma)))
    if np.any(np.real(nu) < 0.0) or np.any(np.real(nu) >= numax):
        raise ValueError("prandtl_meyer_inverse: nu must lie in [0, nu_max(gamma))")
    a, b, c, d, e = _HALL
    y = (np.real(nu) / numax) ** (2.0 / 3.0)
    mach = ((1.0 + a * y + b * y * y + c * y**3) / (1.0 + d * y + e * y * y)).astype(nu.dtype)
    sonic = np.real(nu) == 0.0
    mach = np.where(sonic, 1.0 + 0.0 * nu, np.where(np.real(mach) > 1.0, mach, 1.0 + 1e-6))
    for _ in range(maxiter):
        f = _nu(mach, gamma) - nu
        df = np.sqrt(mach * mach - 1.0) / (mach * _t0_t(mach, gamma))
        step = np.where(sonic, 0.0, f / np.where(sonic, 1.0, df))
        new = mach - step
        # Keep M > 1 (the 3/2-power behaviour near M = 1 makes overshoot impossible from above,
        # but guard against a poor guess): halve the distance to 1 instead.
        bad = (np.real(new) <= 1.0) & ~sonic
        mach = np.where(bad, 1.0 + 0.5 * (mach - 1.0), new)
        if not np.any(bad) and _converged(step, mach, tol):
            # One more step polishes both parts to round-off (quadratic convergence).
            f = _nu(mach, gamma) - nu
            df = np.sqrt(mach * mach - 1.0) / (mach * _t0_t(mach, gamma))
            return out(mach - np.where(sonic, 0.0, f / np.where(sonic, 1.0, df)))
    raise ConvergenceError("prandtl_meyer_inverse: Newton iteration did not converge")

"""Normal and oblique shock waves in a calorically perfect gas.

Sources: NACA Report 1135 (Ames Research Staff, 1953): normal-shock relations eqs. 93-99,
oblique-shock relations eqs. 127-132 (with M1 sin(beta) as the normal Mach number), the
theta-beta-M relation eq. 138, the cubic in sin^2(beta) eq. 150 and the detachment condition
eq. 168; Anderson, *Modern Compressible Flow*, 3rd ed., eqs. 3.57-3.67 and 4.7-4.17; Thompson,
*Compressible-Fluid Dynamics* (1972), section 7.4 (trigonometric solution of the cubic).

All functions are vectorised (mach, angle and gamma broadcast), take angles in radians and are
complex-step safe (branches on real parts, values computed on the complex inputs).
"""

from dataclasses import dataclass

import numpy as np

from astpe_mdao.errors import ShockDetachedError
from astpe_mdao.gasdynamics._util import first_index, out, prep


@dataclass(frozen=True)
class NormalShock:
    """Jump conditions across a normal shock (state 2 behind, state 1 ahead)."""

    mach2: np.ndarray
    p_ratio: np.ndarray
    T_ratio: np.ndarray
    rho_ratio: np.ndarray
    p0_ratio: np.ndarray


@dataclass(frozen=True)
class ObliqueShock:
    """Oblique shock solution: wave angle, downstream Mach and jump ratios (2 over 1)."""

    beta: np.ndarray
    mach2: np.ndarray
    p_ratio: np.ndarray
    T_ratio: np.ndarray
    rho_ratio: np.ndarray
    p0_ratio: np.ndarray
    mach_n1: np.ndarray
    theta: np.ndarray


def _normal_relations(mn1, gamma):
    """Normal-shock jumps at normal Mach number ``mn1`` (no checks).

    p2/p1 = 1 + 2g/(g+1) (M^2 - 1)                  NACA 1135 eq. 93
    rho2/rho1 = (g+1) M^2 / ((g-1) M^2 + 2)          NACA 1135 eq. 94
    T2/T1 = (p2/p1) / (rho2/rho1)                     NACA 1135 eq. 95
    M2^2 = ((g-1) M^2 + 2) / (2 g M^2 - (g-1))        NACA 1135 eq. 96
    p02/p01 = (rho2/rho1)^(g/(g-1)) (p2/p1)^(-1/(g-1))  NACA 1135 eq. 99
    """
    m2 = mn1 * mn1
    gp1, gm1 = gamma + 1.0, gamma - 1.0
    p = 1.0 + 2.0 * gamma / gp1 * (m2 - 1.0)
    rho = gp1 * m2 / (gm1 * m2 + 2.0)
    mach2 = np.sqrt((gm1 * m2 + 2.0) / (2.0 * gamma * m2 - gm1))
    p0 = rho ** (gamma / gm1) * p ** (-1.0 / gm1)
    return mach2, p, p / rho, rho, p0


def normal_shock(mach, gamma=1.4):
    """Normal-shock relations (NACA 1135 eqs. 93-99; Anderson MCF eqs. 3.57-3.67).

    Parameters
    ----------
    mach : array_like
        Upstream Mach number (>= 1).
    gamma : array_like, optional
        Ratio of specific heats.

    Returns
    -------
    NormalShock
        ``mach2``, ``p_ratio``, ``T_ratio``, ``rho_ratio``, ``p0_ratio``.

    Raises
    ------
    ValueError
        If any Mach number is below 1.
    """
    mach, gamma = prep(mach, gamma)
    if np.any(np.real(mach) < 1.0):
        raise ValueError(f"normal_shock: upstream Mach must be >= 1, got {np.min(mach.real)}")
    m2, p, t, rho, p0 = _normal_relations(mach, gamma)
    return NormalShock(out(m2), out(p), out(t), out(rho), out(p0))


def mach_angle(mach):
    """Mach angle mu = asin(1/M) in radians (NACA 1135 eq. 52; Anderson MCF eq. 4.1)."""
    (mach,) = prep(mach)
    if np.any(np.real(mach) < 1.0):
        raise ValueError("mach_angle: Mach number must be >= 1")
    return out(np.arcsin(1.0 / mach))


def _tan_theta(mach, beta, gamma):
    """tan(theta) = 2 cot(b) (M^2 sin^2 b - 1) / (M^2 (g + cos 2b) + 2) (NACA 1135 eq. 138)."""
    s, c = np.sin(beta), np.cos(beta)
    m2 = mach * mach
    return 2.0 * c / s * (m2 * s * s - 1.0) / (m2 * (gamma + np.cos(2.0 * beta)) + 2.0)


def _tan_theta_and_slope(mach, beta, gamma):
    """tan(theta) of NACA 1135 eq. 138 and its analytic d/d(beta) (quotient rule), sharing trig."""
    s, c = np.sin(beta), np.cos(beta)
    m2 = mach * mach
    cot = c / s
    w = m2 * s * s - 1.0
    num = 2.0 * cot * w
    dnum = -2.0 * w / (s * s) + 4.0 * m2 * c * c
    den = m2 * (gamma + c * c - s * s) + 2.0  # cos 2b = c^2 - s^2
    dden = -4.0 * m2 * s * c  # d/db of M^2 cos 2b = -2 M^2 sin 2b
    return num / den, (dnum * den - num * dden) / (den * den)


def theta_from_beta(mach, beta, gamma=1.4):
    """Flow deflection theta for wave angle ``beta`` (theta-beta-M relation).

    tan(theta) = 2 cot(beta) (M^2 sin^2 beta - 1) / (M^2 (gamma + cos 2 beta) + 2),
    NACA 1135 eq. 138; Anderson MCF eq. 4.17. Negative for beta below the Mach angle.
    """
    mach, beta, gamma = prep(mach, beta, gamma)
    return out(np.arctan(_tan_theta(mach, beta, gamma)))


def _sin2_beta_max(mach, gamma):
    """sin^2(beta) at detachment (NACA 1135 eq. 168; reference file form)."""
    m2 = mach * mach
    gp1 = gamma + 1.0
    root = np.sqrt(gp1 * (gp1 * m2 * m2 / 16.0 + 0.5 * (gamma - 1.0) * m2 + 1.0))
    return (0.25 * gp1 * m2 - 1.0 + root) / (gamma * m2)


def beta_max_deflection(mach, gamma=1.4):
    """Wave angle at the detachment (maximum-deflection) condition, NACA 1135 eq. 168."""
    mach, gamma = prep(mach, gamma)
    return out(np.arcsin(np.sqrt(_sin2_beta_max(mach, gamma))))


def max_deflection(mach, gamma=1.4):
    """Detachment angle theta_max(M) in radians.

    sin^2(beta_max) = [(g+1)M^2/4 - 1 + sqrt((g+1)((g+1)M^4/16 + (g-1)M^2/2 + 1))] / (g M^2)
    (NACA 1135 eq. 168), then theta_max = theta(beta_max) from eq. 138.
    """
    mach, gamma = prep(mach, gamma)
    if np.any(np.real(mach) < 1.0):
        raise ValueError("max_deflection: Mach number must be >= 1")
    beta = np.arcsin(np.sqrt(_sin2_beta_max(mach, gamma)))
    return out(np.arctan(_tan_theta(mach, beta, gamma)))


def _from_beta(mach, beta, theta, gamma):
    """Oblique-shock state from the wave angle (NACA 1135 eqs. 127-132, Anderson MCF 4.7-4.12)."""
    mn1 = mach * np.sin(beta)
    mn2, p, t, rho, p0 = _normal_relations(mn1, gamma)
    mach2 = mn2 / np.sin(beta - theta)
    return ObliqueShock(
        beta=out(beta),
        mach2=out(mach2),
        p_ratio=out(p),
        T_ratio=out(t),
        rho_ratio=out(rho),
        p0_ratio=out(p0),
        mach_n1=out(mn1),
        theta=out(theta),
    )


def oblique_shock_from_beta(mach, beta, gamma=1.4):
    """Oblique-shock state for a given wave angle ``beta`` (between the Mach angle and 90 deg).

    The deflection follows from NACA 1135 eq. 138, the jumps from eqs. 127-132.
    """
    mach, beta, gamma = prep(mach, beta, gamma)
    theta = np.arctan(_tan_theta(mach, beta, gamma))
    return _from_beta(mach, beta, theta, gamma)


def _beta_cubic(mach, theta, gamma, strong):
    """Wave angle from the exact solution of the cubic in x = sin^2(beta).

    x^3 + B x^2 + C x + D = 0 (NACA 1135 eq. 150) with
    B = -(M^2+2)/M^2 - g sin^2 th, C = (2M^2+1)/M^4 + [(g+1)^2/4 + (g-1)/M^2] sin^2 th,
    D = -cos^2 th / M^4. The three real roots (attached shock) are, in the trigonometric form of
    Thompson (1972) section 7.4, x_k = -B/3 + 2 sqrt(-p/3) cos(phi/3 - 2 pi k/3) with
    p = C - B^2/3, q = 2B^3/27 - BC/3 + D, cos(phi) = (3q/2p) sqrt(-3/p):
    k = 0 is the strong root, k = 1 the weak root, k = 2 the entropy-decreasing root.
    """
    m2 = mach * mach
    s2, c2 = np.sin(theta) ** 2, np.cos(theta) ** 2
    b = -(m2 + 2.0) / m2 - gamma * s2
    c = (2.0 * m2 + 1.0) / (m2 * m2) + (0.25 * (gamma + 1.0) ** 2 + (gamma - 1.0) / m2) * s2
    d = -c2 / (m2 * m2)
    p = c - b * b / 3.0
    q = 2.0 * b**3 / 27.0 - b * c / 3.0 + d
    arg = 1.5 * q / p * np.sqrt(-3.0 / p)
    # Round-off can push |Re arg| just past 1 at theta = 0 or at detachment: clamp there.
    arg = np.where(np.real(arg) > 1.0, 1.0 + 0.0 * arg, arg)
    arg = np.where(np.real(arg) < -1.0, -1.0 + 0.0 * arg, arg)
    k = 0.0 if strong else 1.0
    x = -b / 3.0 + 2.0 * np.sqrt(-p / 3.0) * np.cos(np.arccos(arg) / 3.0 - 2.0 * np.pi * k / 3.0)
    x = np.where(np.real(x) > 1.0, 1.0 + 0.0 * x, x)
    return np.arcsin(np.sqrt(x))


def _detach_message(mach, theta, theta_max, what="wedge deflection"):
    return (
        f"shock detached: {what} {np.degrees(np.real(theta)):.4f} deg exceeds the detachment "
        f"angle {np.degrees(np.real(theta_max)):.4f} deg at Mach {np.real(mach):.4f}"
    )


def oblique_shock(mach, theta, gamma=1.4, strong=False, newton_steps=2):
    """Attached oblique shock for a wedge/ramp deflection ``theta`` (radians).

    The wave angle comes from the closed-form solution of the cubic in sin^2(beta)
    (NACA 1135 eq. 150, trigonometric roots after Thompson 1972), polished by Newton steps on
    tan(theta) = f(beta) (NACA 1135 eq. 138) in complex arithmetic so the complex-step part is
    exact. The jumps are the normal-shock relations at M1 sin(beta) (NACA 1135 eqs. 127-132);
    M2 = Mn2 / sin(beta - theta) (Anderson MCF eq. 4.12).

    Parameters
    ----------
    mach : array_like
        Upstream Mach number (>= 1).
    theta : array_like
        Flow deflection in radians, 0 <= theta <= theta_max(M).
    gamma : array_like, optional
        Ratio of specific heats.
    strong : bool, optional
        Return the strong solution instead of the weak one.
    newton_steps : int, optional
        Number of Newton polish steps on the theta-beta-M relation.

    Returns
    -------
    ObliqueShock
        ``beta``, ``mach2``, ``p_ratio``, ``T_ratio``, ``rho_ratio``, ``p0_ratio``,
        ``mach_n1``, ``theta``. At theta = 0 the weak solution is the Mach wave (beta = asin 1/M,
        unit ratios) and the strong solution the normal shock.

    Raises
    ------
    ValueError
        For Mach < 1, or theta < 0 (an expansion: use :func:`prandtl_meyer`).
    ShockDetachedError
        Where theta exceeds the detachment angle (:func:`max_deflection`).
    """
    mach, theta, gamma = prep(mach, theta, gamma)
    mr, tr, gr = np.real(mach), np.real(theta), np.real(gamma)
    if np.any(mr < 1.0):
        raise ValueError(f"oblique_shock: upstream Mach must be >= 1, got {np.min(mr)}")
    if np.any(tr < 0.0):
        raise ValueError(
            "oblique_shock: negative deflection is an expansion, not a shock; use prandtl_meyer"
        )
    th_max = max_deflection(mr, gr)
    detached = tr > th_max + 1e-13
    if np.any(detached):
        i = first_index(detached)
        raise ShockDetachedError(_detach_message(mr.flat[i], tr.flat[i], np.ravel(th_max)[i]))
    beta = _beta_cubic(mach, theta, gamma, strong)
    zero = tr == 0.0
    if np.any(zero):
        exact = (0.5 * np.pi + 0.0 * mach) if strong else np.arcsin(1.0 / mach)
        beta = np.where(zero, exact, beta)
    tan_th = np.tan(theta)
    for _ in range(newton_steps):
        f, df = _tan_theta_and_slope(mach, beta, gamma)
        f = f - tan_th
        ok = np.abs(np.real(df)) > 1e-8
        step = np.where(ok, f / np.where(ok, df, 1.0), 0.0)
        step = np.where(np.abs(np.real(step)) < 1e-3, step, 0.0)
        beta = beta - step
    return _from_beta(mach, beta, theta, gamma)

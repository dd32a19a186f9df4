"""Quasi-one-dimensional scramjet combustor flow (AIAA 2010-1122 eqs. 2-13; O'Brien, Starkey
and Lewis, J. Propulsion and Power 17(6), 2001): the governing equations and their right-hand
side.

Steady quasi-one-dimensional flow of a reacting ideal-gas mixture in a duct of area A(x) and
wetted perimeter P_w(x), with distributed mass addition m'(x) (the fuel as it mixes), wall
friction and wall heat transfer:

* mass:     d(rho u A)/dx = m'
* momentum: rho u A du/dx + A dp/dx = -tau_w P_w - m' (u - u_inj)
* energy:   mdot d(h + u^2/2)/dx = m' (h0_inj - h - u^2/2) + q_w P_w
* species:  mdot dY_k/dx = m' (Y_k,inj - Y_k) + A omega_k W_k
* state:    p = rho R_u T / W,  h = sum Y_k h_k(T),  1/W = sum Y_k / W_k

with tau_w = C_f rho u^2 / 2 and, by the Reynolds analogy, q_w = C_f/2 Pr^(-2/3) rho u c_p
(T_aw - T_w) into the gas (T_aw the recovery temperature; the paper's eq. 7 wall term). These
are the paper's eqs. 2-7 written for the primitive state (rho, u, T, Y_k); eliminating dp/dx
and dT/dx gives the velocity equation (the paper's eq. 11),

    du/dx [rho (u^2 - gamma_f R T) / (gamma_f u)] = F - p (m'/mdot - A'/A + E/(c_p T) - W'/W),

with F the momentum sources per unit area, E the energy sources per unit mass flow minus
sum h_k dY_k/dx, and gamma_f = c_p / (c_p - R) the frozen ratio of specific heats. The bracket
vanishes at the frozen sonic point: thermal choking (M_f -> 1 inside the duct) is singular, and
the integrator's event on M_f - 1 reports it.

Everything is complex-step safe: plain arithmetic on the state, branches on real parts.
"""

from dataclasses import dataclass

import numpy as np

from astpe_mdao.csmath import cs_where, real

#: Universal gas constant, J/(kmol K) (CODATA 2018, as Cantera uses).
R_U = 8314.462618


@dataclass(frozen=True)
class PerfectGas:
    """One calorically perfect gas (for the generalised one-dimensional flow limits).

    Attributes
    ----------
    gamma : float
        Ratio of specific heats.
    R : float
        Specific gas constant, J/(kg K).
    """

    gamma: float = 1.4
    R: float = 287.05287

    @property
    def molecular_weights(self):
        return np.array([R_U / self.R])

    def h_species(self, T):
        """Specific enthalpy of each species, J/kg (c_p T)."""
        return np.atleast_1d(self.gamma * self.R / (self.gamma - 1.0) * T)

    def cp_species(self, T):
        """Specific heat of each species, J/(kg K)."""
        return np.atleast_1d(self.gamma * self.R / (self.gamma - 1.0) + 0.0 * T)

    def production(self, T, rho, Y):
        """Mass production rates omega_k W_k, kg/(m^3 s): none (frozen)."""
        return 0.0 * Y


@dataclass(frozen=True)
class Duct:
    """Two-dimensional duct: constant width, piecewise-linear height between stations.

    Attributes
    ----------
    x : ndarray
        Station positions from the combustor entry, m (ascending, real).
    height : ndarray
        Duct height at the stations, m.
    width : float
        Duct width, m.
    """

    x: np.ndarray
    height: np.ndarray
    width: float

    def geometry(self, x):
        """Area A, dA/dx and wetted perimeter P_w = 2 (w + h) at ``x`` (complex-safe)."""
        xs = np.asarray(self.x, dtype=float)
        i = int(np.clip(np.searchsorted(xs, real(x), side="right") - 1, 0, len(xs) - 2))
        slope = (self.height[i + 1] - self.height[i]) / (xs[i + 1] - xs[i])
        h = self.height[i] + slope * (x - xs[i])
        return self.width * h, self.width * slope, 2.0 * (self.width + h)

    @property
    def hydraulic_diameter_at_entry(self):
        h = self.height[0]
        return 4.0 * self.width * h / (2.0 * (self.width + h))


@dataclass(frozen=True)
class MassAddition:
    """Distributed mass addition: mass flow ``mdot`` entering at ``x0`` over ``length``.

    ``profile(s)`` is the mixed fraction at s = (x - x0) / length (0 at s = 0, 1 at s >= 1);
    ``dprofile(s)`` its derivative. ``Y`` is the injectant composition, ``T`` its static
    temperature and ``u_axial`` its axial velocity (momentum per unit mass added).
    """

    x0: float
    length: float
    mdot: float
    Y: np.ndarray
    T: float
    u_axial: float
    profile: object
    dprofile: object

    def rate(self, x):
        """m'(x) = mdot d(profile)/dx, kg/(m s)."""
        s = (x - self.x0) / self.length
        inside = (real(s) > 0.0) & (real(s) < 1.0)
        sc = cs_where(inside, s, 0.5 + 0.0 * s)
        return cs_where(inside, self.mdot * self.dprofile(sc) / self.length, 0.0 * s)


def linear_profile():
    """Uniform mixing over the mixing length (the parallel-injection limit, eta = x / L)."""
    return (lambda s: s), (lambda s: 1.0 + 0.0 * s)


@dataclass(frozen=True)
class Walls:
    """Wall friction and heat transfer: skin-friction coefficient and wall temperature.

    ``T_wall = None`` makes the walls adiabatic. The heat flux uses the Reynolds analogy with the
    Colburn factor Pr^(-2/3) and the recovery temperature T_aw = T (1 + r (gamma_f - 1)/2 M_f^2),
    r = Pr^(1/3) (turbulent), Pr = 0.72.
    """

    cf: float = 0.0
    T_wall: float | None = None
    Pr: float = 0.72


def rhs(x, y, gas, duct, additions=(), walls=Walls(), q_extra=None):
    """d/dx of the state y = (rho, u, T, Y_1..Y_n) of the quasi-1-D reacting flow.

    Parameters
    ----------
    x : scalar
        Axial position, m.
    y : ndarray (n + 3,)
        Density [kg/m^3], velocity [m/s], temperature [K] and mass fractions.
    gas : PerfectGas or mixture gas
        Provides ``molecular_weights``, ``h_species(T)``, ``cp_species(T)`` and
        ``production(T, rho, Y)`` (kg/(m^3 s) per species).
    duct : Duct
    additions : sequence of MassAddition
    walls : Walls
    q_extra : callable, optional
        ``q_extra(x)``: additional heat added to the gas per unit length, W/m (the Rayleigh-flow
        limit of the tests; a heat-release model otherwise).

    Returns
    -------
    ndarray (n + 3,)
    """
    rho, u, T = y[0], y[1], y[2]
    Y = y[3:]
    W_k = gas.molecular_weights
    A, dA, P = duct.geometry(x)
    mdot = rho * u * A
    W = 1.0 / np.sum(Y / W_k)
    R = R_U / W
    p = rho * R * T
    h_k = gas.h_species(T)
    cp = np.sum(Y * gas.cp_species(T))
    h = np.sum(Y * h_k)
    # Sources: mass addition, its momentum and total enthalpy, wall friction and heat.
    m_add = 0.0 * rho
    mom = 0.0 * rho
    en = 0.0 * rho
    sp = 0.0 * Y
    for a in additions:
        r = a.rate(x)
        h0_inj = np.sum(a.Y * gas.h_species(a.T + 0.0 * T)) + 0.5 * a.u_axial**2
        m_add = m_add + r
        mom = mom - r * (u - a.u_axial)
        en = en + r * (h0_inj - h - 0.5 * u * u)
        sp = sp + r * (a.Y - Y)
    tau = 0.5 * walls.cf * rho * u * u
    mom = mom - tau * P
    if walls.T_wall is not None:
        gam = cp / (cp - R)
        m2 = u * u / (gam * R * T)
        t_aw = T * (1.0 + walls.Pr ** (1.0 / 3.0) * 0.5 * (gam - 1.0) * m2)
        q_w = 0.5 * walls.cf * walls.Pr ** (-2.0 / 3.0) * rho * u * cp * (walls.T_wall - t_aw)
        en = en + q_w * P
    if q_extra is not None:
        en = en + q_extra(x)
    dY = (sp + A * gas.production(T, rho, Y)) / mdot
    dW = -W * W * np.sum(dY / W_k)
    F = mom / A
    E = en / mdot - np.sum(h_k * dY)
    gam_f = cp / (cp - R)
    coef = rho * (u * u - gam_f * R * T) / (gam_f * u)
    du = (F - p * (m_add / mdot - dA / A + E / (cp * T) - dW / W)) / coef
    dT = (E - u * du) / cp
    drho = rho * (m_add / mdot - du / u - dA / A)
    return np.concatenate([[drho, du, dT], dY])


def frozen_mach(y, gas):
    """Frozen Mach number u / sqrt(gamma_f R T) of the state (the choking event's function)."""
    u, T = y[1], y[2]
    Y = y[3:]
    R = R_U * np.sum(Y / gas.molecular_weights)
    cp = np.sum(Y * gas.cp_species(T))
    return u / np.sqrt(cp / (cp - R) * R * T)

"""Viscous skin friction and convective heating by Eckert's reference-temperature method.

Formulas as collected in ../shared/reference/atmosphere_thermal_structure.md, rows "Eckert
reference temperature" and "flat plate with reference properties" (Hirschel, *Basics of
Aerothermodynamics*, eqs. 7.62/7.70/7.150; Anderson, *Hypersonic and High-Temperature Gas
Dynamics*, section 16.3; Eckert, E. R. G., WADC TR 59-624, 1960):

- reference temperature T*/T_e = 1 + 0.032 M_e^2 + 0.58 (T_w/T_e - 1) (``form="mach"``, default),
  or T* = 0.28 T_e + 0.5 T_w + 0.22 T_r (``form="recovery"``);
- laminar flat plate c_f* = 0.664 Re*_x^-1/2, St* = 0.332 Re*_x^-1/2 Pr^-2/3;
- turbulent flat plate c_f* = 0.0592 Re*_x^-0.2, St* = 0.0296 Re*_x^-0.2 Pr^-2/3;
- recovery factor r = Pr^1/2 (laminar), Pr^1/3 (turbulent); T_aw = T_e (1 + r (g-1)/2 M_e^2);
- q_w = rho* u_e c_p St* (T_aw - T_w) (positive into the wall), tau_w = 0.5 rho* u_e^2 c_f*,
  Re*_x = rho* u_e x / mu*, rho* = p_e / (R T*), mu* = mu(T*) (Sutherland).

The turbulent relations are applied from x = 0 (no virtual origin), as the textbook formulas are.
All functions are vectorised and complex-step safe (branches decided on real parts).
"""

from dataclasses import dataclass

import numpy as np

from astpe_mdao.constants import R_AIR
from astpe_mdao.numerics.csmath import cs_max, cs_min

# US Standard Atmosphere 1976 (NOAA-S/T 76-1562), eq. 51: mu = beta T^(3/2) / (T + S) (as in
# astpe_mdao/atmosphere/us76.py).
SUTHERLAND_BETA = 1.458e-6  # kg / (m s K^0.5)
SUTHERLAND_S = 110.4  # K


def sutherland_viscosity(T):
    """Dynamic viscosity of air (Pa s), Sutherland's law with US Standard Atmosphere 1976 eq. 51
    constants beta = 1.458e-6 kg/(m s K^0.5), S = 110.4 K."""
    T = np.asarray(T)
    return SUTHERLAND_BETA * T**1.5 / (T + SUTHERLAND_S)


@dataclass(frozen=True)
class EckertResult:
    """Local flat-plate boundary-layer quantities by the reference-temperature method."""

    T_ref: np.ndarray
    rho_ref: np.ndarray
    mu_ref: np.ndarray
    Re_x: np.ndarray  # reference Reynolds number rho* u_e x / mu*
    Re_theta: np.ndarray  # edge-based momentum-thickness Reynolds number (laminar thickness)
    x_transition: np.ndarray  # where Re_theta / M_e reaches the criterion at this edge state
    turbulent: np.ndarray  # bool
    cf: np.ndarray  # skin-friction coefficient based on rho* (c_f*)
    tau_w: np.ndarray  # Pa
    St: np.ndarray  # Stanton number based on rho* (St*)
    q_w: np.ndarray  # W/m^2, positive into the wall
    T_aw: np.ndarray
    recovery: np.ndarray
    u_e: np.ndarray
    rho_e: np.ndarray


def reference_temperature(T_e, M_e, T_wall, gamma=1.4, Pr=0.72, turbulent=False, form="mach"):
    """Eckert reference temperature T* (K).

    ``form="mach"``: T*/T_e = 1 + 0.032 M_e^2 + 0.58 (T_w/T_e - 1);
    ``form="recovery"``: T* = 0.28 T_e + 0.5 T_w + 0.22 T_r with T_r the recovery temperature
    (r = Pr^1/2 laminar, Pr^1/3 turbulent, per element through ``turbulent``). Both as given in
    the reference file (module docstring); they agree to a few per cent, not exactly.
    """
    T_e, M_e, T_wall = np.asarray(T_e), np.asarray(M_e), np.asarray(T_wall)
    if form == "mach":
        return T_e * (1.0 + 0.032 * M_e * M_e + 0.58 * (T_wall / T_e - 1.0))
    if form == "recovery":
        r = np.where(turbulent, Pr ** (1.0 / 3.0), Pr**0.5)
        t_r = T_e * (1.0 + r * 0.5 * (gamma - 1.0) * M_e * M_e)
        return 0.28 * T_e + 0.5 * T_wall + 0.22 * t_r
    raise ValueError(f"reference_temperature: form must be 'mach' or 'recovery', got {form!r}")


def _edge(p_e, T_e, M_e, gamma, R):
    u_e = M_e * np.sqrt(gamma * R * T_e)
    return u_e, p_e / (R * T_e)


def _check(x, Pr, crit):
    if np.any(np.real(x) <= 0.0):
        raise ValueError("eckert: running length x must be > 0")
    if np.real(Pr) <= 0.0 or np.real(crit) <= 0.0:
        raise ValueError("eckert: Pr and the transition criterion must be > 0")


def eckert(
    p_e,
    T_e,
    M_e,
    x,
    T_wall,
    gamma=1.4,
    R=R_AIR,
    Pr=0.72,
    transition_re_theta_over_me=250.0,
    form="mach",
):
    """Local skin friction and heating at running length ``x`` (module docstring formulas).

    Transition: turbulent where Re_theta / M_e >= ``transition_re_theta_over_me``. Re_theta is
    the edge-based momentum-thickness Reynolds number rho_e u_e theta / mu_e of the laminar
    thickness theta = 0.664 x / sqrt(Re*_x). The default 250 is the value given in the project
    brief as the Space Shuttle Orbiter smooth-body design criterion (not checked here against a
    primary source); it is a chosen design criterion, not a prediction, and user-settable.
    Since Re_theta grows like sqrt(x) at a fixed edge state, the transition location at this
    state is x_tr = x (crit M_e / Re_theta)^2 (returned as ``x_transition``).

    Pointwise values switch at transition; use :func:`panel_friction` for panel-integrated shear
    and heat, which are continuous in the inputs.

    Parameters
    ----------
    p_e, T_e, M_e : array_like
        Boundary-layer edge pressure (Pa), temperature (K) and Mach number.
    x : array_like
        Running length from the leading edge (m, > 0).
    T_wall : array_like
        Wall temperature (K).
    gamma, R, Pr : float, optional
        Ratio of specific heats, gas constant (J/(kg K)), Prandtl number (used as Pr*).
    transition_re_theta_over_me : float, optional
        Transition criterion on Re_theta / M_e.
    form : {"mach", "recovery"}, optional
        Reference-temperature formula (:func:`reference_temperature`).

    Returns
    -------
    EckertResult
    """
    p_e, T_e, M_e, x, T_wall = np.broadcast_arrays(*(np.asarray(a) for a in (p_e, T_e, M_e, x,
                                                                             T_wall)))
    _check(x, Pr, transition_re_theta_over_me)
    cp = gamma * R / (gamma - 1.0)
    u_e, rho_e = _edge(p_e, T_e, M_e, gamma, R)
    mu_e = sutherland_viscosity(T_e)
    # Regime first (it only needs the laminar thickness, which uses the "mach" form of T* unless
    # the recovery form is asked for, where the laminar recovery factor is used for the decision).
    t_ref0 = reference_temperature(T_e, M_e, T_wall, gamma, Pr, False, form)
    rho0 = p_e / (R * t_ref0)
    re0 = rho0 * u_e * x / sutherland_viscosity(t_ref0)
    re_theta = 0.664 * (rho_e * u_e * x / mu_e) / np.sqrt(re0)
    crit = transition_re_theta_over_me
    turbulent = np.real(re_theta) >= crit * np.real(M_e)
    x_tr = x * (crit * M_e / re_theta) ** 2
    t_ref = t_ref0 if form == "mach" else reference_temperature(T_e, M_e, T_wall, gamma, Pr,
                                                                turbulent, form)
    rho_ref = p_e / (R * t_ref)
    mu_ref = sutherland_viscosity(t_ref)
    re_x = rho_ref * u_e * x / mu_ref
    pr23 = Pr ** (-2.0 / 3.0)
    lam_cf = 0.664 / np.sqrt(re_x)
    tur_cf = 0.0592 * re_x**-0.2
    cf = np.where(turbulent, tur_cf, lam_cf)
    st = np.where(turbulent, 0.0296 * re_x**-0.2, 0.332 / np.sqrt(re_x)) * pr23
    r = np.where(turbulent, Pr ** (1.0 / 3.0), Pr**0.5)
    t_aw = T_e * (1.0 + r * 0.5 * (gamma - 1.0) * M_e * M_e)
    return EckertResult(
        T_ref=t_ref,
        rho_ref=rho_ref,
        mu_ref=mu_ref,
        Re_x=re_x,
        Re_theta=re_theta,
        x_transition=x_tr,
        turbulent=turbulent,
        cf=cf,
        tau_w=0.5 * rho_ref * u_e * u_e * cf,
        St=st,
        q_w=rho_ref * u_e * cp * st * (t_aw - T_wall),
        T_aw=t_aw,
        recovery=r + 0.0 * T_e,
        u_e=u_e,
        rho_e=rho_e,
    )


@dataclass(frozen=True)
class PanelFriction:
    """Panel-integrated viscous loads per unit span (edge state constant over the panel)."""

    shear: np.ndarray  # integral of tau_w dx over [x0, x1], N/m
    heat: np.ndarray  # integral of q_w dx over [x0, x1], W/m (positive into the wall)
    laminar_fraction: np.ndarray  # (x_tr - x0) / (x1 - x0) clipped to [0, 1]
    x_transition: np.ndarray


def panel_friction(
    x0,
    x1,
    p_e,
    T_e,
    M_e,
    T_wall,
    gamma=1.4,
    R=R_AIR,
    Pr=0.72,
    transition_re_theta_over_me=250.0,
):
    """Shear and heat integrated over a panel [x0, x1] with a continuous transition treatment.

    The edge state (p_e, T_e, M_e, T_wall) is that of the panel. The transition location at this
    state, x_tr = x (crit M_e / Re_theta)^2 (:func:`eckert`; exact because Re_theta is
    proportional to sqrt(x) at fixed edge state), is clipped to the panel, [x0, x1], giving the
    laminar fraction f = (x_tr - x0) / (x1 - x0). The laminar law is integrated in closed form
    over [x0, x_tr] (tau ~ x^-1/2) and the turbulent law over [x_tr, x1] (tau ~ x^-0.2), so the
    panel loads are continuous in every input as transition moves across the panel ends (only
    their derivatives jump there). This replaces the pointwise laminar/turbulent switch, which
    would make the panel force jump. (Deviation from a linear interpolation of the criterion
    between the panel ends: the exact square-root law is used instead; both are continuous.)
    The reference temperature uses the "mach" form, independent of the regime.

    Returns
    -------
    PanelFriction
        ``shear`` (N/m), ``heat`` (W/m), ``laminar_fraction``, ``x_transition``.
    """
    x0, x1, p_e, T_e, M_e, T_wall = np.broadcast_arrays(
        *(np.asarray(a) for a in (x0, x1, p_e, T_e, M_e, T_wall))
    )
    if np.any(np.real(x0) < 0.0) or np.any(np.real(x1) <= np.real(x0)):
        raise ValueError("panel_friction: need 0 <= x0 < x1")
    mid = 0.5 * (x0 + x1)
    loc = eckert(p_e, T_e, M_e, mid, T_wall, gamma, R, Pr, transition_re_theta_over_me)
    xt = cs_min(cs_max(loc.x_transition, x0), x1)
    cp = gamma * R / (gamma - 1.0)
    a = loc.rho_ref * loc.u_e / loc.mu_ref  # Re*_x = a x
    dyn = 0.5 * loc.rho_ref * loc.u_e**2
    # Closed-form integrals of x^-1/2 and x^-0.2.
    i_lam = 2.0 * (np.sqrt(xt) - np.sqrt(x0)) / np.sqrt(a)
    i_tur = (x1**0.8 - xt**0.8) / (0.8 * a**0.2)
    shear = dyn * (0.664 * i_lam + 0.0592 * i_tur)
    pr23 = Pr ** (-2.0 / 3.0)
    h = gamma - 1.0
    t_aw_l = T_e * (1.0 + Pr**0.5 * 0.5 * h * M_e * M_e)
    t_aw_t = T_e * (1.0 + Pr ** (1.0 / 3.0) * 0.5 * h * M_e * M_e)
    q_coef = loc.rho_ref * loc.u_e * cp * pr23
    heat = q_coef * (0.332 * i_lam * (t_aw_l - T_wall) + 0.0296 * i_tur * (t_aw_t - T_wall))
    return PanelFriction(
        shear=shear,
        heat=heat,
        laminar_fraction=(xt - x0) / (x1 - x0),
        x_transition=loc.x_transition,
    )

"""Adiabatic constant-pressure 0-D reactor: the ignition problem, with its analytic Jacobian.

Ideal gas at fixed pressure p; the state is (T, Y_1..Y_K):

    dY_k/dt = omega_k W_k / rho,     dT/dt = -sum_k h_k (dY_k/dt) / c_p,

(h_k specific enthalpies including formation, c_p the mixture specific heat; e.g. Kee, Coltrin
and Glarborg, *Chemically Reacting Flow*, 2003, section 9.2), integrated by the complex-safe
Rosenbrock solver :func:`astpe_mdao.numerics.stiff.solve_stiff` with the analytic Jacobian of
:func:`astpe_mdao.chemistry.kinetics.mass_source_jacobian` (constant pressure) and the exact
temperature row below. The ignition delay is the time of the largest dT/dt (Cantera's usual
definition in its examples), located on the solver's dense output.
"""

from dataclasses import dataclass

import numpy as np

from astpe_mdao.chemistry.kinetics import mass_source, mass_source_jacobian
from astpe_mdao.chemistry.mechanism import GAS_CONSTANT
from astpe_mdao.chemistry.thermo import thermo_all
from astpe_mdao.numerics.stiff import solve_stiff


def _dcp_R_dT(mech, T):
    """d(cp_k/R)/dT from the NASA-7 polynomials (range on real T)."""
    low = np.real(T) <= mech.t_mid
    a = np.where(low[:, None], mech.nasa_low, mech.nasa_high)
    return a[:, 1] + T * (2.0 * a[:, 2] + T * (3.0 * a[:, 3] + T * 4.0 * a[:, 4]))


def _density(mech, T, p, Y):
    return p / (GAS_CONSTANT * T * np.sum(Y / mech.molecular_weights))


def reactor_rhs(mech, p):
    """``f(t, y)`` and ``jac(t, y)`` of the constant-pressure reactor at pressure ``p``."""
    W = mech.molecular_weights

    def thermo(T, Y):
        cpR, hRT, _ = thermo_all(mech, T)
        h = hRT * GAS_CONSTANT * T / W
        cpk = cpR * GAS_CONSTANT / W
        return h, cpk, np.sum(Y * cpk)

    def fun(t, y):
        T, Y = y[0], y[1:]
        rho = _density(mech, T, p, Y)
        Ydot = mass_source(mech, T, rho, Y)
        h, _, cp = thermo(T, Y)
        return np.concatenate([[-np.sum(h * Ydot) / cp], Ydot])

    def jac(t, y):
        T, Y = y[0], y[1:]
        rho = _density(mech, T, p, Y)
        dYdT, dYdY, _ = mass_source_jacobian(mech, T, rho, Y, constant="pressure")
        Ydot = mass_source(mech, T, rho, Y)
        h, cpk, cp = thermo(T, Y)
        n = len(y)
        J = np.zeros((n, n), dtype=np.result_type(y, Ydot))
        J[1:, 0] = dYdT
        J[1:, 1:] = dYdY
        q = np.sum(h * Ydot)
        dcp_dT = np.sum(Y * _dcp_R_dT(mech, T) * GAS_CONSTANT / W)
        # d/dT of -q/cp: dh_k/dT = cp_k.
        J[0, 0] = -(np.sum(cpk * Ydot) + np.sum(h * dYdT)) / cp + q * dcp_dT / cp**2
        J[0, 1:] = -(h @ dYdY) / cp + q * cpk / cp**2
        return J

    return fun, jac


@dataclass
class Ignition:
    """Result of :func:`ignite`: times, temperatures, mass fractions, delay, solver counts."""

    t: np.ndarray
    T: np.ndarray
    Y: np.ndarray
    delay: float
    n_fev: int
    n_jev: int
    n_steps: int


def ignite(mech, T0, p, Y0, t_end, rtol=1e-8, atol=1e-14, n_out=2001):
    """Constant-pressure adiabatic ignition from (T0, p, Y0) to ``t_end`` seconds.

    The delay is the time of max dT/dt (central differences of the dense-output temperature on
    ``n_out`` points) refined by a parabola through the largest and its neighbours.
    """
    fun, jac = reactor_rhs(mech, p)
    y0 = np.concatenate([[T0], np.asarray(Y0)])
    t_eval = np.linspace(0.0, t_end, n_out)
    sol = solve_stiff(fun, jac, (0.0, t_end), y0, rtol=rtol, atol=atol, t_eval=t_eval,
                      autonomous=True)
    T = sol.y[0]
    # The slope of the dense-output temperature (re-evaluating the source at interpolated
    # states is fragile: a slightly negative interpolated radical can spike a fractional order).
    dTdt = np.gradient(np.real(T), t_eval)
    i = int(np.clip(np.argmax(dTdt), 1, len(t_eval) - 2))
    a, b, c = dTdt[i - 1 : i + 2]
    h = t_eval[1] - t_eval[0]
    den = a - 2.0 * b + c
    delay = t_eval[i] + (0.5 * h * (a - c) / den if den != 0 else 0.0)
    return Ignition(
        t=t_eval, T=T, Y=sol.y[1:], delay=float(delay), n_fev=sol.n_fev, n_jev=sol.n_jev,
        n_steps=getattr(sol, "n_steps", len(sol.t)),
    )

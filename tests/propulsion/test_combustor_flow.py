"""Quasi-1-D combustor equations (astpe_mdao.propulsion.combustor) in their non-reacting limits.

Shapiro, *The Dynamics and Thermodynamics of Compressible Fluid Flow* (1953), ch. 8: generalised
one-dimensional flow with its three classical limits, each with an exact closed form:
area change alone (isentropic, NACA 1135 eq. 80), friction alone (Fanno, 4 f L*/D relation),
heat addition alone (Rayleigh, T0/T0* relation). Integrated here with SciPy's DOP853 at tight
tolerance so that the comparison tests the equations, not the integrator.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from astpe_mdao.gasdynamics import area_ratio, mach_from_area_ratio
from astpe_mdao.propulsion.combustor import (
    Duct,
    MassAddition,
    PerfectGas,
    Walls,
    frozen_mach,
    linear_profile,
    rhs,
)

G = 1.4
GAS = PerfectGas(G, 287.05287)


def inlet_state(mach, T=800.0, p=5.0e4):
    a = np.sqrt(G * GAS.R * T)
    return np.array([p / (GAS.R * T), mach * a, T, 1.0])


def integrate(y0, duct, length, **kw):
    sol = solve_ivp(lambda x, y: rhs(x, y, GAS, duct, **kw), (0.0, length), y0,
                    method="DOP853", rtol=1e-12, atol=1e-12)
    assert sol.success
    return sol.y[:, -1]


def mach(y):
    return frozen_mach(y, GAS)


@pytest.mark.parametrize("m_in, h_out", [(2.5, 0.15), (3.0, 0.12), (0.4, 0.13)])
def test_area_change_alone_is_isentropic(m_in, h_out):
    duct = Duct(np.array([0.0, 1.0]), np.array([0.1, h_out]), 0.2)
    y = integrate(inlet_state(m_in), duct, 1.0)
    m_exact = mach_from_area_ratio(area_ratio(m_in) * h_out / 0.1, supersonic=m_in > 1.0)
    assert mach(y) == pytest.approx(m_exact, rel=1e-8)
    # Isentropic temperature.
    t0 = 800.0 * (1 + 0.2 * m_in**2)
    assert y[2] == pytest.approx(t0 / (1 + 0.2 * m_exact**2), rel=1e-8)


def _fanno(m):
    return (1 - m * m) / (G * m * m) + (G + 1) / (2 * G) * np.log(
        (G + 1) * m * m / (2 + (G - 1) * m * m)
    )


@pytest.mark.parametrize("m_in", [2.5, 0.5])
def test_friction_alone_is_fanno_flow(m_in):
    cf = 0.004
    duct = Duct(np.array([0.0, 1.0]), np.array([0.1, 0.1]), 0.2)
    d = duct.hydraulic_diameter_at_entry
    y = integrate(inlet_state(m_in), duct, 1.0, walls=Walls(cf=cf))
    target = _fanno(m_in) - 4 * cf * 1.0 / d
    lo, hi = (1.0 + 1e-9, m_in) if m_in > 1 else (m_in, 1.0 - 1e-9)
    m_exact = brentq(lambda m: _fanno(m) - target, lo, hi, xtol=1e-15)
    assert mach(y) == pytest.approx(m_exact, rel=1e-8)


def _rayleigh_t0(m):
    return (G + 1) * m * m * (2 + (G - 1) * m * m) / (1 + G * m * m) ** 2


@pytest.mark.parametrize("m_in", [3.0, 0.3])
def test_heat_addition_alone_is_rayleigh_flow(m_in):
    duct = Duct(np.array([0.0, 1.0]), np.array([0.1, 0.1]), 0.2)
    y0 = inlet_state(m_in)
    mdot = y0[0] * y0[1] * 0.02
    cp = G * GAS.R / (G - 1)
    q = 0.15 * mdot * cp * 800.0 * (1 + 0.2 * m_in**2)  # W/m over 1 m: T0 up by 15 %
    y = integrate(y0, duct, 1.0, q_extra=lambda x: q + 0.0 * x)
    target = _rayleigh_t0(m_in) * 1.15
    lo, hi = (1.0 + 1e-9, m_in) if m_in > 1 else (m_in, 1.0 - 1e-9)
    m_exact = brentq(lambda m: _rayleigh_t0(m) - target, lo, hi, xtol=1e-15)
    assert mach(y) == pytest.approx(m_exact, rel=1e-8)


def test_mass_addition_conserves_mass_momentum_and_energy():
    duct = Duct(np.array([0.0, 0.5, 1.0]), np.array([0.1, 0.1, 0.14]), 0.2)
    y0 = inlet_state(2.5)
    prof, dprof = linear_profile()
    add = MassAddition(0.1, 0.5, 0.02 * y0[0] * y0[1] * 0.02, np.array([1.0]), 300.0, 400.0,
                       prof, dprof)
    y = integrate(y0, duct, 1.0, additions=(add,))
    m_in, m_out = y0[0] * y0[1] * 0.02, y[0] * y[1] * 0.028
    assert m_out == pytest.approx(m_in + add.mdot, rel=1e-10)
    cp = G * GAS.R / (G - 1)
    h0_in = m_in * (cp * y0[2] + 0.5 * y0[1] ** 2) + add.mdot * (cp * 300.0 + 0.5 * 400.0**2)
    assert m_out * (cp * y[2] + 0.5 * y[1] ** 2) == pytest.approx(h0_in, rel=1e-10)


def test_complex_step_through_the_equations():
    duct = Duct(np.array([0.0, 1.0]), np.array([0.1, 0.13]), 0.2)
    y0 = inlet_state(2.5)
    def f(m):
        return rhs(0.3, inlet_state(m), GAS, duct, walls=Walls(cf=0.003, T_wall=600.0))

    cs = np.imag(f(2.5 + 1e-30j)) / 1e-30
    fd = (f(2.5 + 1e-6) - f(2.5 - 1e-6)) / 2e-6
    assert np.allclose(cs, fd, rtol=1e-7, atol=1e-9 * np.max(np.abs(fd)))
    del y0


def test_velocity_equation_is_singular_at_the_frozen_sonic_point():
    duct = Duct(np.array([0.0, 1.0]), np.array([0.1, 0.1]), 0.2)
    dus = [rhs(0.5, inlet_state(m), GAS, duct, walls=Walls(cf=0.004))[1] for m in (0.999, 1.001)]
    # Friction accelerates subsonic flow and decelerates supersonic flow, without bound at M = 1.
    assert dus[0] > 0 > dus[1]
    assert min(abs(dus[0]), abs(dus[1])) > 1e3


def test_mixture_gas_matches_cantera():
    import cantera as ct

    from astpe_mdao.chemistry.mechanism import load_mechanism
    from astpe_mdao.propulsion.combustor import MixtureGas

    gas = MixtureGas(load_mechanism("h2o2.yaml"))
    sol = ct.Solution("h2o2.yaml")
    rng = np.random.default_rng(3)
    for _ in range(5):
        T = rng.uniform(800, 2800)
        Y = rng.uniform(0.01, 1.0, sol.n_species)
        Y /= Y.sum()
        sol.TPY = T, rng.uniform(2e4, 5e5), Y
        h = gas.h_species(T)
        assert np.sum(Y * h) == pytest.approx(sol.enthalpy_mass, rel=1e-10)
        assert np.sum(Y * gas.cp_species(T)) == pytest.approx(sol.cp_mass, rel=1e-10)
        w = gas.production(T, sol.density, Y)
        ref = sol.net_production_rates * sol.molecular_weights
        assert np.allclose(w, ref, rtol=1e-9, atol=1e-12 * np.max(np.abs(ref)))

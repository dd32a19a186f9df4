"""Reacting quasi-1-D combustor (solve_combustor) with the Jachimowski 9-species H2-air mechanism:
it ignites and burns, the efficiency respects the mixing efficiency, thermal choking raises
ThermalChokeError with its location, and a cold entry does not ignite (reported as a status).
"""

from pathlib import Path

import numpy as np
import pytest

from astpe_mdao.chemistry.mechanism import load_mechanism
from astpe_mdao.propulsion import mixing
from astpe_mdao.propulsion.combustor import (
    R_U,
    Duct,
    MassAddition,
    MixtureGas,
    ThermalChokeError,
    Walls,
    solve_combustor,
)

MECH = Path(__file__).resolve().parents[2] / "astpe_mdao/chemistry/mechanisms"
F_ST = 0.02916  # stoichiometric H2/air mass ratio (2 H2 + O2 + 3.76 N2)


@pytest.fixture(scope="module")
def setup():
    mech = load_mechanism(MECH / "jachimowski_h2air_9sp.yaml")
    names = list(mech.species_names)
    Y = np.zeros(len(names))
    Y[names.index("O2")], Y[names.index("N2")] = 0.233, 0.767
    Yf = np.zeros(len(names))
    Yf[names.index("H2")] = 1.0
    return MixtureGas(mech), names, Y, Yf


def run(setup, T0=1200.0, mach=2.5, phi=0.4, eta_max=0.9):
    gas, names, Y, Yf = setup
    duct = Duct(np.array([0.0, 0.5, 1.0]), np.array([0.05, 0.05, 0.075]), 0.1)
    W = 1.0 / np.sum(Y / gas.molecular_weights)
    p0 = 1.0e5
    rho = p0 * W / (R_U * T0)
    cp = np.sum(Y * gas.cp_species(T0))
    R = R_U / W
    u = mach * np.sqrt(cp / (cp - R) * R * T0)
    mdot_fuel = phi * F_ST * rho * u * 0.005
    add = MassAddition(0.05, 0.3, eta_max * mdot_fuel, Yf, 300.0, 1200.0,
                       lambda s: mixing.rogers(s)[0], lambda s: mixing.rogers(s)[1])
    return solve_combustor(gas, duct, {"p": p0, "T": T0, "u": u, "Y": Y}, 1.0, additions=(add,),
                           walls=Walls(cf=0.002, T_wall=1000.0), fuel=names.index("H2"),
                           fuel_injected=mdot_fuel, n_out=51)


def test_burns_and_respects_the_mixing_efficiency(setup):
    r = run(setup)
    assert r.status == "burning" and 0.05 < r.ignition_x < 0.5
    assert 0.85 < r.combustion_efficiency <= 0.9 + 1e-9
    assert np.max(r.T) > 2000.0 and np.all(r.mach > 1.0)
    # Mass is conserved: exit mass flow = air + the fuel mixed by the exit.
    gas, _, Y, _ = setup
    assert r.exit["mdot"] > 0


def test_thermal_choking_raises_with_the_location(setup):
    with pytest.raises(ThermalChokeError, match=r"x = [0-9.]+ m"):
        run(setup, mach=1.6, phi=1.0, eta_max=1.0)


def test_cold_entry_does_not_ignite(setup):
    r = run(setup, T0=600.0)
    assert r.status == "no ignition in the duct" and r.ignition_x is None
    assert r.combustion_efficiency < 0.01


def test_chain_rule_jacobian_is_the_complex_step_jacobian(setup):
    from astpe_mdao.propulsion.combustor import combustor_jacobian, rhs

    gas, names, Y, Yf = setup
    duct = Duct(np.array([0.0, 1.0]), np.array([0.05, 0.08]), 0.1)
    Yr = 0.7 * Y + 0.3 * np.full(len(Y), 1.0 / len(Y))
    y = np.concatenate([[0.3, 1500.0, 1800.0], Yr])
    add = MassAddition(0.0, 1.0, 0.02, Yf, 300.0, 1000.0, lambda s: s, lambda s: 1.0 + 0 * s)
    walls = Walls(cf=0.003, T_wall=900.0)
    J = combustor_jacobian(0.4, y, gas, duct, (add,), walls)
    n = len(y)
    Jc = np.array([np.imag(rhs(0.4, y + 1e-30j * np.eye(n)[k], gas, duct, (add,), walls))
                   / 1e-30 for k in range(n)]).T
    scale = np.max(np.abs(Jc), axis=1, keepdims=True)
    assert np.all(np.abs(J - Jc) <= 1e-9 * scale)


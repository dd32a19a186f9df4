"""Constant-pressure ignition (astpe_mdao.chemistry.reactor) against Cantera's ReactorNet.

Issue 4, validation item 3: the ignition delay (time of max dT/dt) of our kinetics and our
Rosenbrock integrator matches Cantera's IdealGasConstPressureReactor within 1 %, for the
Kundu Jet-A mechanism at several initial temperatures (and Cantera's h2o2.yaml).
"""

from pathlib import Path

import cantera as ct
import numpy as np
import pytest

from astpe_mdao.chemistry.mechanism import load_mechanism
from astpe_mdao.chemistry.reactor import ignite, reactor_rhs

MECH = Path(__file__).resolve().parents[2] / "astpe_mdao" / "chemistry" / "mechanisms"
KUNDU = str(MECH / "kundu_jeta.yaml")


def _cantera_delay(path, fuel, T0, t_end):
    g = ct.Solution(path)
    g.set_equivalence_ratio(1.0, fuel, "O2:1, N2:3.76")
    g.TP = T0, ct.one_atm
    Y0 = g.Y.copy()
    r = ct.IdealGasConstPressureReactor(g, clone=False)
    net = ct.ReactorNet([r])
    net.rtol, net.atol = 1e-10, 1e-16
    ts, Ts = [], []
    while net.time < t_end:
        net.step()
        ts.append(net.time)
        Ts.append(r.T)
    ts, Ts = np.array(ts), np.array(Ts)
    return ts[np.argmax(np.gradient(Ts, ts))], Y0, Ts[-1]


@pytest.mark.parametrize(
    "path, fuel, T0, t_end",
    [
        ("h2o2.yaml", "H2", 1000.0, 1e-3),
        (KUNDU, "C12H23", 1200.0, 3e-3),
        pytest.param(KUNDU, "C12H23", 1400.0, 1e-3, marks=pytest.mark.slow),
        pytest.param(KUNDU, "C12H23", 1600.0, 3e-4, marks=pytest.mark.slow),
    ],
)
def test_ignition_delay_matches_cantera(path, fuel, T0, t_end):
    ref, Y0, T_end = _cantera_delay(path, fuel, T0, t_end)
    r = ignite(load_mechanism(path), T0, ct.one_atm, Y0, t_end, rtol=1e-6, atol=1e-12,
               n_out=601)
    assert r.delay == pytest.approx(ref, rel=0.01)
    assert r.T[-1] == pytest.approx(T_end, rel=1e-3)


def test_reactor_jacobian_is_the_complex_step_jacobian():
    mech = load_mechanism(KUNDU)
    g = ct.Solution(KUNDU)
    g.set_equivalence_ratio(1.0, "C12H23", "O2:1, N2:3.76")
    fun, jac = reactor_rhs(mech, ct.one_atm)
    y = np.concatenate([[1500.0], g.Y + 1e-3])
    J = jac(0.0, y)
    n = len(y)
    Jc = np.array([np.imag(fun(0.0, y + 1e-30j * np.eye(n)[k])) / 1e-30 for k in range(n)]).T
    scale = np.max(np.abs(Jc), axis=1, keepdims=True)
    assert np.all(np.abs(J - Jc) <= 1e-8 * scale + 1e-300)


@pytest.mark.parametrize("path, fuel", [("h2o2.yaml", "H2"),
                                        (str(MECH / "jachimowski_h2air.yaml"), "H2")])
def test_long_constant_pressure_flow_relaxes_to_hp_equilibrium(path, fuel):
    # Issue 4, item 5. A constant-pressure duct is, following a fluid particle (x = u t), the
    # constant-pressure reactor; run long after ignition it must reach Cantera's HP equilibrium
    # of the same species (temperature to 0.5 K, major species to 1e-5 in mass fraction).
    g = ct.Solution(path)
    g.set_equivalence_ratio(0.8, fuel, "O2:1, N2:3.76")
    g.TP = 1100.0, 2.0 * ct.one_atm
    Y0 = g.Y.copy()
    r = ignite(load_mechanism(path), 1100.0, 2.0 * ct.one_atm, Y0, 0.05, rtol=1e-8,
               atol=1e-14, n_out=11)
    g.equilibrate("HP")
    assert r.T[-1] == pytest.approx(g.T, abs=0.5)
    major = g.Y > 1e-3
    assert np.allclose(r.Y[major, -1], g.Y[major], atol=1e-5)

"""The compiled (numba) kinetics kernels: against Cantera (issue 4 item 1), against the numpy
evaluation to rounding, and complex-step safe (their complex specialisation carries the
perturbation: the analytic Jacobian equals the complex step of the compiled rates, item 2)."""

from pathlib import Path

import cantera as ct
import numpy as np
import pytest

from astpe_mdao.chemistry import compiled as cmp
from astpe_mdao.chemistry import kinetics as kin
from astpe_mdao.chemistry import thermo
from astpe_mdao.chemistry.mechanism import load_mechanism

SHIPPED = sorted((Path(kin.__file__).parent / "mechanisms").glob("*.yaml"))
NAMES = ["h2o2.yaml", "gri30.yaml", "features"] + [str(p) for p in SHIPPED]


def _path(name, test_mech_path):
    return test_mech_path if name == "features" else name


def _compiled(mech, T, C, jac=True):
    K = mech.n_species
    dt = complex if np.iscomplexobj(C) or np.iscomplexobj(T) else float
    om, dT, dC = np.empty(K, dt), np.empty(K, dt), np.empty((K, K), dt)
    cmp.rates(dt(T), np.asarray(C, dt), *cmp.kernel_data(mech), kin.C_MIN, jac, om, dT, dC)
    return om, dT, dC


def _states(gas, n, seed):
    """Random states with T 700-3200 K, p 0.2-5 bar, mole fractions >= 1e-12 (above C_MIN)."""
    rng = np.random.default_rng(seed)
    K = gas.n_species
    T = rng.uniform(700.0, 3200.0, n)
    p = rng.uniform(0.2e5, 5e5, n)
    X = np.maximum(rng.random((n, K)) ** 3, 1e-12)
    out = []
    for i in range(n):
        gas.TPX = T[i], p[i], X[i]
        out.append((T[i], gas.concentrations.copy(), gas.net_production_rates.copy()))
    return out


@pytest.mark.parametrize("name", NAMES)
def test_rates_match_cantera_and_numpy(name, test_mech_path):
    path = _path(name, test_mech_path)
    mech = load_mechanism(path)
    gas = ct.Solution(path, transport_model=None)
    for T, C, ref in _states(gas, 100, seed=3):
        om, dT, dC = _compiled(mech, T, C)
        tol = 1e-10 * np.abs(ref) + 1e-12 * np.abs(ref).max()
        assert np.all(np.abs(om - ref) <= tol)
        o2, dT2, dC2 = kin.jacobian(mech, T, C)
        np.testing.assert_allclose(om, o2, rtol=1e-11, atol=1e-13 * np.abs(o2).max())
        np.testing.assert_allclose(dT, dT2, rtol=1e-9, atol=1e-11 * np.abs(dT2).max())
        np.testing.assert_allclose(dC, dC2, rtol=1e-9, atol=1e-11 * np.abs(dC2).max())


@pytest.mark.parametrize("name", NAMES)
def test_analytic_jacobian_is_the_complex_step_of_the_kernel(name, test_mech_path):
    mech = load_mechanism(_path(name, test_mech_path))
    gas = ct.Solution(_path(name, test_mech_path), transport_model=None)
    K = mech.n_species
    for T, C, _ in _states(gas, 5, seed=8):
        om, dT, dC = _compiled(mech, T, C)
        h = 1e-30
        cs_T = _compiled(mech, T + 1j * h, C.astype(complex), jac=False)[0].imag / h
        np.testing.assert_allclose(dT, cs_T, rtol=1e-8, atol=1e-8 * np.abs(cs_T).max())
        cs_C = np.empty((K, K))
        for j in range(K):
            Cj = C.astype(complex)
            Cj[j] += 1j * h * max(C[j], 1e-20)
            cs_C[:, j] = _compiled(mech, T, Cj, jac=False)[0].imag / (h * max(C[j], 1e-20))
        np.testing.assert_allclose(dC, cs_C, rtol=1e-8, atol=1e-8 * np.abs(cs_C).max())
        # the complex specialisation carries a perturbation of T into the Jacobian itself
        _, dTc, _ = _compiled(mech, T + 1j * h, C.astype(complex))
        assert np.any(dTc.imag != 0.0)


def test_thermo_matches_numpy():
    mech = load_mechanism("gri30.yaml")
    K = mech.n_species
    for T in (300.0, 999.0, 1000.0, 1001.0, 2500.0):
        cp, h, s = np.empty(K), np.empty(K), np.empty(K)
        cmp.thermo(T, *cmp.kernel_data(mech)[:3], cp, h, s)
        cp2, h2, s2 = thermo.thermo_all(mech, T)
        np.testing.assert_allclose([cp, h, s], [cp2, h2, s2], rtol=1e-13, atol=1e-12)


def test_fractional_orders_at_zero_concentration(test_mech_path):
    """As the numpy evaluation: fuel absent gives zero rate and a finite Jacobian."""
    mech = load_mechanism(test_mech_path)
    C = np.full(mech.n_species, 1e-3)
    C[mech.species_index("H2")] = 0.0
    om, dT, dC = _compiled(mech, 1500.0, C)
    o2, dT2, dC2 = kin.jacobian(mech, 1500.0, C)
    assert np.all(np.isfinite(dC))
    np.testing.assert_allclose(dC, dC2, rtol=1e-10, atol=1e-12 * np.abs(dC2).max())

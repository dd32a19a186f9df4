"""NASA-7 thermodynamics against Cantera 3 (the reference of issue 4, item 1) and complex step.

Reference values: Cantera's own evaluation of the same NASA-7 data (``h2o2.yaml`` and
``gri30.yaml``, shipped with Cantera; GRI-Mech 3.0, Smith et al. 1999) at 1 atm.
"""

import pickle

import cantera as ct
import numpy as np
import pytest

from astpe_mdao.chemistry import thermo
from astpe_mdao.chemistry.mechanism import GAS_CONSTANT, load_mechanism

MECHS = ["h2o2.yaml", "gri30.yaml"]


def _random_states(gas, n, seed):
    """T 700-3200 K, p 0.2-5 bar, random mole fractions with some species near or at zero."""
    rng = np.random.default_rng(seed)
    K = gas.n_species
    T = rng.uniform(700.0, 3200.0, n)
    p = rng.uniform(0.2e5, 5e5, n)
    X = rng.random((n, K)) ** 3
    X[rng.random((n, K)) < 0.3] *= 1e-15
    X[rng.random((n, K)) < 0.05] = 0.0
    X[:, 0] += 1e-3  # never an all-zero composition
    return T, p, X


@pytest.mark.parametrize("name", MECHS)
def test_species_properties_match_cantera(name):
    mech = load_mechanism(name)
    gas = ct.Solution(name, transport_model=None)
    T = np.concatenate([np.linspace(200.0, 3500.0, 67), mech.t_mid[:3], [999.999, 1000.001]])
    cp, h, s = thermo.thermo_all(mech, T)
    for i, Ti in enumerate(T):
        gas.TP = Ti, ct.one_atm
        np.testing.assert_allclose(cp[i], gas.standard_cp_R, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(h[i], gas.standard_enthalpies_RT, rtol=1e-12, atol=1e-11)
        np.testing.assert_allclose(s[i], gas.standard_entropies_R, rtol=1e-12, atol=1e-11)
        np.testing.assert_allclose(
            thermo.g_RT(mech, Ti), gas.standard_gibbs_RT, rtol=1e-12, atol=1e-11
        )
    np.testing.assert_allclose(thermo.cp_R(mech, T), cp, rtol=0, atol=0)
    np.testing.assert_allclose(thermo.h_RT(mech, T), h, rtol=0, atol=0)
    np.testing.assert_allclose(thermo.s_R(mech, T), s, rtol=0, atol=0)


@pytest.mark.parametrize("name", MECHS)
def test_mixture_properties_match_cantera(name):
    """h and cp of 300 random mixtures to 1e-10 (h relative to the scale cp T, as h crosses 0)."""
    mech = load_mechanism(name)
    gas = ct.Solution(name, transport_model=None)
    T, p, X = _random_states(gas, 300, seed=3)
    Y = np.empty_like(X)
    ref = np.empty((len(T), 5))
    for i in range(len(T)):
        gas.TPX = T[i], p[i], X[i]
        Y[i] = gas.Y
        ref[i] = (
            gas.cp_mass,
            gas.enthalpy_mass,
            gas.mean_molecular_weight,
            gas.cp_mole,
            (gas.density),
        )
    cp = thermo.cp_mass(mech, T, Y)
    np.testing.assert_allclose(cp, ref[:, 0], rtol=1e-10)
    assert np.all(np.abs(thermo.h_mass(mech, T, Y) - ref[:, 1]) <= 1e-10 * cp * T)
    np.testing.assert_allclose(thermo.mean_molecular_weight(mech, Y), ref[:, 2], rtol=1e-12)
    np.testing.assert_allclose(thermo.cp_mole(mech, T, Y), ref[:, 3], rtol=1e-10)
    np.testing.assert_allclose(thermo.density(mech, T, p, Y), ref[:, 4], rtol=1e-12)
    assert np.all(np.abs(thermo.h_mole(mech, T, Y) / ref[:, 2] - ref[:, 1]) <= 1e-10 * cp * T)
    np.testing.assert_allclose(thermo.mole_fractions(mech, Y), X / X.sum(1)[:, None], atol=1e-14)


def test_complex_step_in_temperature():
    """d(h/R)/dT = cp/R and d(s/R)/dT = cp/(R T) (NASA-7 identities) by complex step, and the
    complex step of the mixture cp agrees with a central difference of the real function."""
    mech = load_mechanism("gri30.yaml")
    T = np.array([350.0, 999.0, 1001.0, 2800.0])
    hcs = 1e-30
    dh = np.imag(thermo.h_RT(mech, T + 1j * hcs) * (T + 1j * hcs)[:, None]) / hcs
    np.testing.assert_allclose(dh, thermo.cp_R(mech, T), rtol=1e-12)
    ds = np.imag(thermo.s_R(mech, T + 1j * hcs)) / hcs
    np.testing.assert_allclose(ds, thermo.cp_R(mech, T) / T[:, None], rtol=1e-12)
    Y = np.full(mech.n_species, 1.0 / mech.n_species)
    dcs = np.imag(thermo.cp_mass(mech, T + 1j * hcs, Y)) / hcs
    step = 1e-3
    dfd = (thermo.cp_mass(mech, T + step, Y) - thermo.cp_mass(mech, T - step, Y)) / (2 * step)
    np.testing.assert_allclose(dcs, dfd, rtol=1e-6)
    dhm = np.imag(thermo.h_mass(mech, T + 1j * hcs, Y)) / hcs
    np.testing.assert_allclose(dhm, thermo.cp_mass(mech, T, Y), rtol=1e-12)


def test_range_is_chosen_on_the_real_part():
    """A complex T just below T_mid uses the low range, just above it the high range."""
    mech = load_mechanism("h2o2.yaml")
    for T, a in ((1000.0 - 1e-9, mech.nasa_low), (1000.0 + 1e-9, mech.nasa_high)):
        cp = thermo.cp_R(mech, T + 1e-30j)
        ref = a[:, 0] + T * (a[:, 1] + T * (a[:, 2] + T * (a[:, 3] + T * a[:, 4])))
        np.testing.assert_allclose(cp.real, ref, rtol=1e-14)
    assert np.max(np.abs(mech.nasa_low[:, 1] - mech.nasa_high[:, 1])) > 1e-4  # ranges differ


def test_mechanism_is_plain_numpy_and_picklable():
    mech = load_mechanism("h2o2.yaml")
    back = pickle.loads(pickle.dumps(mech))
    np.testing.assert_array_equal(thermo.cp_R(back, 1500.0), thermo.cp_R(mech, 1500.0))
    assert back.species_names == mech.species_names
    assert mech.molecular_weights.dtype == float and not mech.molecular_weights.flags.writeable
    np.testing.assert_allclose(mech.molecular_weights[mech.species_index("H2O")], 18.015, rtol=1e-4)
    assert GAS_CONSTANT == ct.gas_constant
    with pytest.raises(ValueError, match="species 'XYZ' is not in mechanism"):
        mech.species_index("XYZ")

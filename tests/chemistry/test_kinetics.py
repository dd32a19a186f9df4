"""Kinetics against Cantera 3 (issue 4, items 1 and 2), complex step and central differences.

Reference: Cantera's own rates for ``h2o2.yaml`` and ``gri30.yaml`` (shipped with Cantera;
GRI-Mech 3.0: Arrhenius, three-body, Lindemann and Troe falloff) and for a small test mechanism
written in ``conftest.py`` (fractional and non-reactant orders, fractional stoichiometry,
specific-collider Lindemann, 3-parameter Troe, chemically-activated Troe, default efficiency), at
random states with T 700-3200 K and p 0.2-5 bar.
"""

import pickle
import subprocess
import sys
import textwrap
from pathlib import Path

import cantera as ct
import numpy as np
import pytest

from astpe_mdao.chemistry import kinetics as kin
from astpe_mdao.chemistry import thermo
from astpe_mdao.chemistry.mechanism import load_mechanism

RTOL = 1e-10  # issue 4 item 1
FLOOR = 1e-12  # ... relative to the largest rate of the state

def _states(gas, n, seed, tiny=1e-15, zero=0.05, xmin=0.0):
    """Random T, p and mole fractions (some species near or at zero); Cantera's concentrations
    and reference rates."""
    rng = np.random.default_rng(seed)
    K, R = gas.n_species, gas.n_reactions
    T = rng.uniform(700.0, 3200.0, n)
    p = rng.uniform(0.2e5, 5e5, n)
    X = rng.random((n, K)) ** 3
    X[rng.random((n, K)) < 0.3] *= tiny
    X[rng.random((n, K)) < zero] = 0.0
    X[:, 0] += 1e-3
    X = np.maximum(X, xmin)
    C = np.empty((n, K))
    ref = {k: np.empty((n, m)) for k, m in (("om", K), ("qf", R), ("qr", R), ("Kc", R))}
    ref["kf"] = np.empty((n, R))
    for i in range(n):
        gas.TPX = T[i], p[i], X[i]
        C[i] = gas.concentrations
        ref["om"][i] = gas.net_production_rates
        ref["qf"][i] = gas.forward_rates_of_progress
        ref["qr"][i] = gas.reverse_rates_of_progress
        ref["Kc"][i] = gas.equilibrium_constants
        ref["kf"][i] = gas.forward_rate_constants
    return T, C, ref


def _assert_rates(ours, ref, what):
    """Issue 4's tolerance: |ours - ref| <= RTOL |ref| + FLOOR * (largest |ref| of the state).

    (For h2o2 and gri30 the stricter RTOL * max(|ref|, FLOOR * largest) also holds, to ~1e-12.)
    """
    tol = RTOL * np.abs(ref) + FLOOR * np.max(np.abs(ref), axis=1, keepdims=True)
    err = np.abs(ours - ref)
    assert np.all(err <= tol), f"{what}: max error / tolerance {np.max(err / tol):.3e}"


@pytest.mark.parametrize("name", ["h2o2.yaml", "gri30.yaml", "features"])
def test_rates_match_cantera(name, test_mech_path):
    path = test_mech_path if name == "features" else name
    mech = load_mechanism(path)
    gas = ct.Solution(path, transport_model=None)
    # the features mechanism has fractional orders: keep concentrations above C_MIN there
    T, C, ref = _states(
        gas,
        300,
        seed=7,
        **({"tiny": 1e-8, "zero": 0.0, "xmin": 1e-12} if name == "features" else {}),
    )
    if name == "features":
        assert np.all(C >= 1e3 * kin.C_MIN)
    _assert_rates(kin.net_production_rates(mech, T, C), ref["om"], "omega")
    qf, qr = kin.rates_of_progress(mech, T, C)
    _assert_rates(qf, ref["qf"], "forward rates of progress")
    _assert_rates(qr, ref["qr"], "reverse rates of progress")
    np.testing.assert_allclose(kin.equilibrium_constants(mech, T), ref["Kc"], rtol=RTOL)
    np.testing.assert_allclose(kin.forward_rate_constants(mech, T, C), ref["kf"], rtol=RTOL)
    # states all in one NASA-7 interval take the shared-matrix path: same results
    hot = T > 1500.0
    np.testing.assert_allclose(
        kin.net_production_rates(mech, T[hot], C[hot]),
        kin.net_production_rates(mech, T, C)[hot],
        rtol=1e-13,
        atol=1e-14 * np.abs(ref["om"][hot]).max(),
    )
    # a single state takes the same path without the leading axis
    np.testing.assert_allclose(
        kin.net_production_rates(mech, T[5], C[5]),
        ref["om"][5],
        rtol=1e-10,
        atol=FLOOR * np.abs(ref["om"][5]).max(),
    )


SHIPPED = sorted((Path(kin.__file__).parent / "mechanisms").glob("*.yaml"), key=lambda q: q.name)


@pytest.mark.skipif(not SHIPPED, reason="no mechanism shipped yet")
@pytest.mark.parametrize("path", SHIPPED, ids=[q.name for q in SHIPPED])
def test_shipped_mechanisms_match_cantera(path):
    """Issue 4 item 1 for every mechanism in astpe_mdao/chemistry/mechanisms/ (fractional
    orders: mole fractions kept >= 1e-12 so that concentrations stay above C_MIN)."""
    mech = load_mechanism(str(path))
    gas = ct.Solution(str(path), transport_model=None)
    T, C, ref = _states(gas, 200, seed=13, tiny=1e-8, zero=0.0, xmin=1e-12)
    assert np.all(C >= 1e3 * kin.C_MIN)
    _assert_rates(kin.net_production_rates(mech, T, C), ref["om"], "omega")
    qf, qr = kin.rates_of_progress(mech, T, C)
    _assert_rates(qf, ref["qf"], "forward rates of progress")
    _assert_rates(qr, ref["qr"], "reverse rates of progress")
    om, dT, dC = kin.jacobian(mech, T[:8], C[:8])
    cdT, cdC = _cs_jacobian(mech, T[:8], C[:8])
    _assert_jacobian(dT, cdT, axis=1)
    _assert_jacobian(dC, cdC, axis=2)


def test_gri30_is_fully_supported():
    mech = load_mechanism("gri30.yaml")
    assert mech.n_species == 53 and mech.n_reactions == 325
    assert set(np.unique(mech.kind)) == {0, 1, 2}
    assert mech.is_troe.sum() == 26 and (mech.kind == 2).sum() == 29


def _cs_jacobian(mech, T, C):
    h = 1e-30
    dT = np.imag(kin.net_production_rates(mech, T + 1j * h, C)) / h
    dC = np.empty(C.shape + (C.shape[-1],))
    for j in range(C.shape[-1]):
        Cc = C.astype(complex)
        Cc[..., j] += 1j * h
        dC[..., j] = np.imag(kin.net_production_rates(mech, T, Cc)) / h
    return dT, dC


def _assert_jacobian(ana, cs, axis, tol=1e-8):
    """Entries relative to the largest entry of the same row (axis=-1: d omega_k / dC_*)."""
    scale = np.max(np.abs(cs), axis=axis, keepdims=True)
    err = np.abs(ana - cs) / np.where(scale > 0, scale, 1.0)
    assert err.max() <= tol, f"max scaled Jacobian error {err.max():.3e}"


@pytest.mark.parametrize("name", ["h2o2.yaml", "gri30.yaml", "features"])
def test_analytic_jacobian_matches_complex_step(name, test_mech_path):
    """Issue 4 item 2. Rows of d omega_k/d C_j span many decades and entries can be sums of
    cancelling terms, so each entry is measured against the largest entry of its row (the size
    of d omega_k along any unit direction); d omega/dT against its largest entry per state."""
    path = test_mech_path if name == "features" else name
    mech = load_mechanism(path)
    gas = ct.Solution(path, transport_model=None)
    T, C, _ = _states(gas, 12, seed=11)
    C[0, :] = 0.0  # all species zero but one: fractional orders at and below C_MIN
    C[0, 0] = 1e-3
    C[1, 1:4] = [kin.C_MIN, 0.5 * kin.C_MIN, 1e-25]
    om, dT, dC = kin.jacobian(mech, T, C)
    np.testing.assert_allclose(om, kin.net_production_rates(mech, T, C), rtol=1e-13, atol=0)
    cdT, cdC = _cs_jacobian(mech, T, C)
    assert np.all(np.isfinite(dC)) and np.all(np.isfinite(dT))
    _assert_jacobian(dT, cdT, axis=1)
    _assert_jacobian(dC, cdC, axis=2)
    # single state
    o1, dT1, dC1 = kin.jacobian(mech, T[3], C[3])
    _assert_jacobian(dC1[None], dC[3:4], axis=2, tol=1e-12)
    _assert_jacobian(dT1[None], dT[3:4], axis=1, tol=1e-12)


def test_jacobian_carries_a_complex_step():
    """The Jacobian itself is complex-safe (a complex-step Newton uses it): d/dT of the analytic
    d omega/dC agrees with a central difference."""
    mech = load_mechanism("h2o2.yaml")
    gas = ct.Solution("h2o2.yaml", transport_model=None)
    T, C, _ = _states(gas, 3, seed=5, tiny=1e-3, zero=0.0)
    h = 1e-30
    d_cs = np.imag(kin.jacobian(mech, T + 1j * h, C)[2]) / h
    step = 1e-6 * T[:, None, None]
    d_fd = (
        kin.jacobian(mech, T + step[:, 0, 0], C)[2] - kin.jacobian(mech, T - step[:, 0, 0], C)[2]
    ) / (2 * step)
    _assert_jacobian(d_cs, d_fd, axis=2, tol=1e-5)


@pytest.mark.parametrize("name", ["h2o2.yaml", "features"])
def test_complex_step_matches_central_differences(name, test_mech_path):
    """Complex step vs central differences of omega w.r.t. T and one concentration."""
    path = test_mech_path if name == "features" else name
    mech = load_mechanism(path)
    gas = ct.Solution(path, transport_model=None)
    T, C, _ = _states(gas, 6, seed=2, tiny=1e-4, zero=0.0)
    h = 1e-30
    dT_cs = np.imag(kin.net_production_rates(mech, T + 1j * h, C)) / h
    s = 1e-6 * T  # the truncation error of a wider step reaches 1e-6 (Ea/RT up to ~50)
    dT_fd = (
        kin.net_production_rates(mech, T + s, C) - kin.net_production_rates(mech, T - s, C)
    ) / (2 * s[:, None])
    _assert_jacobian(dT_cs, dT_fd, axis=1, tol=1e-6)
    j = mech.species_index("O2")
    C[:, j] = 0.2 * C.sum(axis=1)  # a major species: the difference quotient is not round-off
    Cc = C.astype(complex)
    Cc[:, j] += 1j * h
    dC_cs = np.imag(kin.net_production_rates(mech, T, Cc)) / h
    e = np.zeros_like(C)
    e[:, j] = 1e-6 * C[:, j]
    dC_fd = (
        kin.net_production_rates(mech, T, C + e) - kin.net_production_rates(mech, T, C - e)
    ) / (2 * e[:, j : j + 1])
    _assert_jacobian(dC_cs, dC_fd, axis=1, tol=1e-6)


def test_regularized_power():
    """C^2 extension below C_MIN: continuity of value, slope and curvature, zero at zero,
    monotone, and complex step equal to central differences at, near and below zero."""
    cm = kin.C_MIN
    for f in (0.1, 0.25, 0.5, 0.8, 0.95):
        x = np.linspace(-2.0, 3.0, 2001) * cm
        v, d = kin.regularized_power(x, f, derivative=True)
        assert np.all(np.diff(v) > 0) and np.all(d > 0)
        assert kin.regularized_power(0.0, f) == 0.0
        lo, hi = cm * (1 - 1e-9), cm * (1 + 1e-9)
        vl, dl = kin.regularized_power(lo, f, derivative=True)
        vh, dh = kin.regularized_power(hi, f, derivative=True)
        np.testing.assert_allclose(vl, vh, rtol=1e-8)
        np.testing.assert_allclose(dl, dh, rtol=1e-7)
        # second derivative from the derivative on both sides
        h = 1e-7 * cm
        d2l = (
            kin.regularized_power(cm - h, f, derivative=True)[1]
            - kin.regularized_power(cm - 2 * h, f, derivative=True)[1]
        ) / h
        d2h = (
            kin.regularized_power(cm + 2 * h, f, derivative=True)[1]
            - kin.regularized_power(cm + h, f, derivative=True)[1]
        ) / h
        np.testing.assert_allclose(d2l, d2h, rtol=1e-4)
        # above C_MIN it is exactly C^f
        np.testing.assert_allclose(kin.regularized_power(3e-12, f), 3e-12**f, rtol=1e-14)
        for c in (0.0, 0.3 * cm, cm, -0.5 * cm, 10 * cm):
            cs = np.imag(kin.regularized_power(c + 1e-30j * cm, f)) / (1e-30 * cm)
            hh = 1e-6 * cm
            fd = (kin.regularized_power(c + hh, f) - kin.regularized_power(c - hh, f)) / (2 * hh)
            np.testing.assert_allclose(cs, fd, rtol=1e-6)
            np.testing.assert_allclose(
                cs, kin.regularized_power(c, f, derivative=True)[1], rtol=1e-12
            )


def test_fractional_orders_at_zero_concentration(test_mech_path):
    """With fuel absent the fractional-order step has zero rate and finite derivatives."""
    mech = load_mechanism(test_mech_path)
    C = np.full(mech.n_species, 1e-3)
    C[mech.species_index("H2")] = 0.0
    qf, _ = kin.rates_of_progress(mech, 1500.0, C)
    assert qf[0] == 0.0 and qf[1] == 0.0
    om, dT, dC = kin.jacobian(mech, 1500.0, C)
    assert np.all(np.isfinite(dC))
    i = mech.species_index("H2")
    assert dC[mech.species_index("OH"), i] > 0.0  # d(2 qf_0)/d[H2] through the cubic


def _ydot_p(mech, T, p, Y):
    return kin.mass_source(mech, T, thermo.density(mech, T, p, Y), Y)


@pytest.mark.parametrize("constant", ["density", "pressure"])
def test_mass_source_jacobian(constant):
    mech = load_mechanism("h2o2.yaml")
    gas = ct.Solution("h2o2.yaml", transport_model=None)
    gas.TPX = 1800.0, 2e5, "H2:2, O2:1, AR:3, H:0.01, O:0.02, OH:0.03, H2O:0.5, HO2:1e-4"
    T, p, Y, rho = gas.T, gas.P, gas.Y, gas.density
    np.testing.assert_allclose(
        kin.mass_source(mech, T, rho, Y),
        gas.net_production_rates * gas.molecular_weights / rho,
        rtol=1e-10,
        atol=1e-12 * np.abs(gas.net_production_rates * gas.molecular_weights).max(),
    )
    dT, dY, dz = kin.mass_source_jacobian(mech, T, rho, Y, constant=constant)
    h = 1e-30
    K = mech.n_species
    if constant == "density":
        f = lambda T_, z_, Y_: kin.mass_source(mech, T_, z_, Y_)  # noqa: E731
        z = rho
    else:
        f = lambda T_, z_, Y_: _ydot_p(mech, T_, z_, Y_)  # noqa: E731
        z = p
    cT = np.imag(f(T + 1j * h, z, Y)) / h
    cz = np.imag(f(T, z + 1j * h * z, Y)) / (h * z)
    cY = np.empty((K, K))
    for j in range(K):
        Yc = Y.astype(complex)
        Yc[j] += 1j * h
        cY[:, j] = np.imag(f(T, z, Yc)) / h
    np.testing.assert_allclose(dT, cT, rtol=1e-8, atol=1e-8 * np.abs(cT).max())
    np.testing.assert_allclose(dz, cz, rtol=1e-8, atol=1e-8 * np.abs(cz).max())
    _assert_jacobian(dY, cY, axis=1)
    with pytest.raises(ValueError, match="constant must be"):
        kin.mass_source_jacobian(mech, T, rho, Y, constant="volume")


def test_evaluation_needs_no_cantera(tmp_path):
    """A pickled Mechanism evaluates in a process where Cantera cannot be imported."""
    mech = load_mechanism("gri30.yaml")
    f = tmp_path / "m.pkl"
    f.write_bytes(pickle.dumps(mech))
    C = np.full(mech.n_species, 1e-4)
    ref = kin.net_production_rates(mech, 1800.0, C)
    code = textwrap.dedent(f"""
        import sys, pickle
        sys.modules["cantera"] = None
        import numpy as np
        from astpe_mdao.chemistry import kinetics
        m = pickle.loads(open({str(f)!r}, "rb").read())
        np.save(sys.stdout.buffer, kinetics.net_production_rates(m, 1800.0, np.full(53, 1e-4)))
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, check=True)
    import io

    np.testing.assert_array_equal(np.load(io.BytesIO(out.stdout)), ref)


def test_shape_errors():
    mech = load_mechanism("h2o2.yaml")
    with pytest.raises(ValueError, match="10 species"):
        kin.net_production_rates(mech, 1000.0, np.ones(3))
    with pytest.raises(ValueError, match="states"):
        kin.net_production_rates(mech, np.ones(3) * 1000.0, np.ones((2, 10)))


_HEADER = """\
units: {length: cm, quantity: mol, activation-energy: cal/mol}
phases:
- name: gas
  thermo: ideal-gas
  elements: [O, H, Ar]
  species:
  - h2o2.yaml/species: [H2, H, O, O2, OH, H2O, HO2, H2O2, AR]
  kinetics: gas
  reactions: all
reactions:
"""

_UNSUPPORTED = {
    "pressure-dependent-Arrhenius": """\
- equation: H + O2 <=> O + OH
  type: pressure-dependent-Arrhenius
  rate-constants:
  - {P: 0.01 atm, A: 1.0e+13, b: 0.0, Ea: 1000.0}
  - {P: 1.0 atm, A: 1.0e+14, b: 0.0, Ea: 1000.0}
""",
    "Chebyshev": """\
- equation: H + O2 <=> O + OH
  type: Chebyshev
  temperature-range: [290.0, 3000.0]
  pressure-range: [0.0098692326671601 atm, 98.692326671601 atm]
  data:
  - [8.2883, -1.1397, -0.12059, 0.016034]
  - [1.9764, 1.0037, 7.2865e-03, -0.030432]
""",
    "falloff-SRI": """\
- equation: H + O2 (+M) <=> HO2 (+M)
  type: falloff
  low-P-rate-constant: {A: 6.366e+20, b: -1.72, Ea: 524.8}
  high-P-rate-constant: {A: 4.65e+12, b: 0.44, Ea: 0.0}
  SRI: {A: 1.641, B: 4334.0, C: 2725.0}
""",
    "Blowers-Masel": """\
- equation: H + O2 <=> O + OH
  type: Blowers-Masel
  rate-constant: {A: 3.87e+04, b: 2.7, Ea0: 6260.0, w: 1.0e+09}
""",
}


@pytest.mark.parametrize("kind", sorted(_UNSUPPORTED))
def test_unsupported_reactions_are_refused(kind, tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(_HEADER + _UNSUPPORTED[kind])
    with pytest.raises(ValueError, match=r"reaction 0 '.*' of .*not supported; supported: "):
        load_mechanism(str(path))


def test_other_refusals(tmp_path):
    with pytest.raises(ValueError, match="species 'N2' of .* only NASA-7"):
        load_mechanism("airNASA9.yaml")
    with pytest.raises(ValueError, match="thermo model 'ideal-surface' is not supported"):
        load_mechanism("ptcombust.yaml", phase="Pt_surf")
    with pytest.raises(ValueError, match="cannot load mechanism"):
        load_mechanism(str(tmp_path / "missing.yaml"))
    path = tmp_path / "neg.yaml"
    path.write_text(
        _HEADER
        + """\
- equation: H2 + O2 => 2 OH
  rate-constant: {A: 1.0e+13, b: 0.0, Ea: 40000}
  orders: {H2: -0.5}
  negative-orders: true
"""
    )
    with pytest.raises(ValueError, match="negative reaction orders"):
        load_mechanism(str(path))

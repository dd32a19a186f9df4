"""Fixtures of the chemistry tests: a small mechanism exercising every supported feature."""

import pytest

TEST_MECH = """\
description: astpe-mdao test mechanism (artificial rates exercising every supported feature)
units: {length: cm, quantity: mol, activation-energy: cal/mol}
phases:
- name: gas
  thermo: ideal-gas
  elements: [O, H, Ar]
  species:
  - h2o2.yaml/species: [H2, H, O, O2, OH, H2O, HO2, H2O2, AR]
  kinetics: gas
  reactions: all
  state: {T: 300.0, P: 1 atm}
reactions:
- equation: H2 + O2 => 2 OH
  rate-constant: {A: 1.0e+13, b: 0.0, Ea: 40000}
  orders: {H2: 0.8, O2: 1.3, AR: 0.5}
  nonreactant-orders: true
- equation: H2 + 0.5 O2 => H2O
  rate-constant: {A: 2.0e+12, b: 0.5, Ea: 30000}
- equation: 2 OH (+AR) <=> H2O2 (+AR)
  type: falloff
  low-P-rate-constant: {A: 2.3e+18, b: -0.9, Ea: -1700.0}
  high-P-rate-constant: {A: 7.4e+13, b: -0.37, Ea: 0.0}
- equation: H + O2 (+M) <=> HO2 (+M)
  type: falloff
  low-P-rate-constant: {A: 6.366e+20, b: -1.72, Ea: 524.8}
  high-P-rate-constant: {A: 4.65e+12, b: 0.44, Ea: 0.0}
  Troe: {A: 0.5, T3: 30.0, T1: 9.0e+04}
  efficiencies: {H2: 2.0, H2O: 14.0, O2: 0.78, AR: 0.67}
- equation: H + OH (+M) <=> H2O (+M)
  type: chemically-activated
  low-P-rate-constant: {A: 2.8e+11, b: -0.46, Ea: 1000.0}
  high-P-rate-constant: {A: 5.0e+11, b: 0.0, Ea: 2000.0}
  Troe: {A: 0.6, T3: 200.0, T1: 1500.0, T2: 4000.0}
  efficiencies: {H2O: 12.0}
- equation: 2 O + M <=> O2 + M
  type: three-body
  rate-constant: {A: 1.2e+17, b: -1.0, Ea: 0.0}
  default-efficiency: 0.5
  efficiencies: {AR: 0.83, H2O: 15.4}
- equation: O + H2 <=> H + OH
  rate-constant: {A: 3.87e+04, b: 2.7, Ea: 6260.0}
- equation: HO2 + OH => H2O + O2
  rate-constant: {A: 1.45e+13, b: 0.0, Ea: -500.0}
  orders: {HO2: 1.5, OH: 2.25}
"""


@pytest.fixture(scope="module")
def test_mech_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("mech") / "features.yaml"
    path.write_text(TEST_MECH)
    return str(path)

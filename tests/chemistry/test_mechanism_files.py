"""The mechanism files shipped in ``astpe_mdao/chemistry/mechanisms`` load in Cantera and carry
the published data.

Reference data (transcribed in the project's reference notes, shared/reference/mechanisms.md):

- Kundu, Penko and VanOverbeke, "A Practical Mechanism for Computing Combustion in Gas Turbine
  Engines", AIAA 99-2218 (1999), Appendix A (sections 1.1 of the notes): 16 species, 23 steps.
- Jachimowski, NASA TP-2791 (1988), Table I and its third-body efficiencies (section 1.3):
  13 species / 33 reactions, and the 9-species subset (reactions 1-20).
- Thermo: Cantera 3.2.0's own ``gri30.yaml`` (GRI-Mech 3.0) and ``nasa_gas.yaml`` ("Jet-A(g)",
  McBride et al., NASA TM-4513).

The ignition runs check that the files are physically usable; they are not a validation.
"""

import math
import re
import warnings
from pathlib import Path

import cantera as ct
import numpy as np
import pytest

MECH = Path(__file__).resolve().parents[2] / "astpe_mdao" / "chemistry" / "mechanisms"
KUNDU = MECH / "kundu_jeta.yaml"
J13 = MECH / "jachimowski_h2air.yaml"
J9 = MECH / "jachimowski_h2air_9sp.yaml"
FILES = [KUNDU, J13, J9]

# Exact SI constants (2019 SI): R = N_A k_B; thermochemical calorie 4.184 J.
R_J_PER_MOL_K = 6.02214076e23 * 1.380649e-23
CAL = 4.184
# 1 cm^3/mol = 1e-3 m^3/kmol.
CM3_PER_MOL_IN_SI = 1e-3

# Air of the runs: the mechanisms carry no argon, so the 1 % Ar is lumped into N2.
AIR = "O2:0.21, N2:0.79"


def load(path):
    """Load a file, turning any Cantera warning into an error (none is expected)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return ct.Solution(str(path))


@pytest.fixture(scope="module")
def kundu():
    return load(KUNDU)


@pytest.fixture(scope="module")
def j13():
    return load(J13)


@pytest.fixture(scope="module")
def j9():
    return load(J9)


def by_note(gas, note):
    """Index of the reaction whose YAML ``note`` is ``note``."""
    idx = [i for i, r in enumerate(gas.reactions()) if r.input_data.get("note") == note]
    assert len(idx) == 1, note
    return idx[0]


def k_hand(a_cgs, b, e_cal, order, temperature):
    """A T^b exp(-E/RT), A in (cm^3/mol)^(order-1)/s and E in cal/mol, returned in kmol-m-s."""
    a_si = a_cgs * CM3_PER_MOL_IN_SI ** (order - 1.0)
    return a_si * temperature**b * math.exp(-e_cal * CAL / (R_J_PER_MOL_K * temperature))


# ---------------------------------------------------------------------------------------------
# Loading, counts, element balance


@pytest.mark.parametrize(
    ("path", "n_species", "n_reactions"),
    [(KUNDU, 16, 26), (J13, 13, 33), (J9, 9, 20)],
)
def test_file_loads_without_warnings_with_source_counts(path, n_species, n_reactions):
    """Kundu: 16 species; 23 steps = 26 Cantera reactions (steps 2, 3, 5 are f/b pairs)."""
    gas = load(path)
    assert gas.n_species == n_species
    assert gas.n_reactions == n_reactions
    header = path.read_text()[:4000]
    assert "Source (rate data)" in header


def test_kundu_species_and_step_labels(kundu):
    """Species of AIAA 99-2218 Appendix A; the 26 reactions map onto its 23 steps."""
    assert set(kundu.species_names) == {
        "H", "O", "N", "H2", "O2", "N2", "OH", "CH", "CO", "NH", "NO", "CO2", "HO2", "H2O",
        "C2H2", "C12H23",
    }  # fmt: skip
    notes = [r.input_data["note"] for r in kundu.reactions()]
    steps = {re.match(r"Kundu 1999 step (\d+)", n).group(1) for n in notes}
    assert steps == {str(i) for i in range(1, 24)}
    for i, r in enumerate(kundu.reactions()):
        step = int(re.match(r"Kundu 1999 step (\d+)", notes[i]).group(1))
        assert r.reversible == (step >= 6), notes[i]


def test_header_documents_the_missing_seed_mechanism():
    text = KUNDU.read_text()[:6000]
    assert "AIAA 98-0803" in text
    assert "no public copy" in text
    assert "AIAA Paper\n  99-2218" in text or "AIAA Paper 99-2218" in text


@pytest.mark.parametrize("path", FILES)
def test_every_reaction_balances_in_elements(path):
    gas = load(path)
    comp = np.array([[gas.n_atoms(k, e) for e in gas.element_names] for k in range(gas.n_species)])
    net = gas.product_stoich_coeffs - gas.reactant_stoich_coeffs  # (n_species, n_reactions)
    np.testing.assert_array_equal(net.T @ comp, 0.0)


# ---------------------------------------------------------------------------------------------
# Rate constants recomputed by hand from the tables

# (note, A [cm-mol-s], b, E [cal/mol], overall order): AIAA 99-2218 Appendix A.
KUNDU_RATES = [
    ("Kundu 1999 step 1-J", 5.50e10, 0.0, 30000.0, 1.6),
    ("Kundu 1999 step 2f", 1.00e16, 0.0, 78000.0, 3.1),
    ("Kundu 1999 step 2b", 1.95e15, 0.0, 53900.0, 3.0),
    ("Kundu 1999 step 3f", 1.95e08, 0.5, 41900.0, 1.6),
    ("Kundu 1999 step 3b", 1.25e10, 0.0, 6000.0, 2.0),
    ("Kundu 1999 step 4", 3.50e13, 0.0, 22934.0, 2.1),
    ("Kundu 1999 step 5f", 1.00e18, 0.0, 122239.0, 2.0),
    ("Kundu 1999 step 5b", 1.00e18, 0.0, 0.0, 3.0),
    ("Kundu 1999 step 6", 1.17e11, 1.3, 3626.0, 2.0),
    ("Kundu 1999 step 9", 4.00e20, -1.0, 0.0, 3.0),
    ("Kundu 1999 step 10", 1.00e15, -0.87, 0.0, 2.0),
    ("Kundu 1999 step 13", 1.51e07, 1.3, -758.0, 2.0),
    ("Kundu 1999 step 14 (E = -758 cal/mol as printed)", 1.00e18, 0.0, -758.0, 3.0),
    ("Kundu 1999 step 22", 2.50e04, 2.64, 0.0, 2.0),
]

# NASA TP-2791 Table I; three-body reactions have order = molecularity + 1 (M).
JACH_RATES = [
    (1, 1.70e13, 0.0, 48000.0, 2.0),
    (3, 1.80e10, 1.0, 8900.0, 2.0),
    (6, 2.20e22, -2.0, 0.0, 3.0),
    (7, 6.40e17, -1.0, 0.0, 3.0),
    (9, 2.10e15, 0.0, -1000.0, 3.0),
    (19, 1.20e17, 0.0, 45500.0, 2.0),
    (20, 6.00e17, 0.0, -1800.0, 3.0),
    (21, 2.80e17, -0.75, 0.0, 3.0),
    (24, 6.30e11, 0.5, 0.0, 2.0),
    (30, 3.40e12, 0.0, -260.0, 2.0),
    (33, 1.16e16, 0.0, 66000.0, 2.0),
]

TEMPS = [800.0, 1500.0, 2600.0]


@pytest.mark.parametrize("temperature", TEMPS)
def test_kundu_rate_constants_by_hand(kundu, temperature):
    kundu.TPX = temperature, ct.one_atm, "C12H23:0.01, O2:0.2, N2:0.79"
    kf = kundu.forward_rate_constants
    for note, a, b, e, order in KUNDU_RATES:
        k = k_hand(a, b, e, order, temperature)
        assert kf[by_note(kundu, note)] == pytest.approx(k, rel=1e-12), note


@pytest.mark.parametrize("path", [J13, J9])
@pytest.mark.parametrize("temperature", TEMPS)
def test_jachimowski_rate_constants_by_hand(path, temperature):
    """Cantera 3.2's forward_rate_constants exclude the third-body concentration."""
    gas = load(path)
    gas.TPX = temperature, ct.one_atm, "H2:0.3, O2:0.15, N2:0.55"
    kf = gas.forward_rate_constants
    for num, a, b, e, order in JACH_RATES:
        if num > gas.n_reactions:
            continue
        k = k_hand(a, b, e, order, temperature)
        idx = by_note(gas, f"Jachimowski 1988 Table I reaction {num}")
        assert kf[idx] == pytest.approx(k, rel=1e-12), num


# Orders of the global steps (AIAA 99-2218 Appendix A) and their net stoichiometry without the
# catalysts in braces.
KUNDU_GLOBAL = {
    "Kundu 1999 step 1-J": ({"N2": 0.8, "C12H23": 0.8}, {"C12H23": -1, "CH": 12, "H": 11}),
    "Kundu 1999 step 2f": ({"CH": 2.0, "H2": 0.1, "N2": 1.0}, {"H2": -1, "N2": -1, "NH": 2}),
    "Kundu 1999 step 2b": ({"CH": 1.0, "NH": 2.0}, {"NH": -2, "N2": 1, "H2": 1}),
    "Kundu 1999 step 3f": ({"O": 0.1, "N2": 0.5, "HO2": 1.0}, {"N2": -1, "HO2": -1, "NO": 2,
                                                               "H": 1}),
    "Kundu 1999 step 3b": ({"NO": 1.0, "H": 1.0}, {"NO": -2, "H": -1, "N2": 1, "HO2": 1}),
    "Kundu 1999 step 4": ({"N2": 0.1, "CO": 1.0, "HO2": 1.0}, {"CO": -1, "HO2": -1, "CO2": 1,
                                                               "OH": 1}),
    "Kundu 1999 step 5f": ({"N2": 1.0, "O2": 1.0}, {"O2": -1, "O": 2}),
    "Kundu 1999 step 5b": ({"H2": 1.0, "O": 2.0}, {"O": -2, "O2": 1}),
}  # fmt: skip


def test_kundu_global_orders_and_rates_of_progress(kundu):
    """q = k prod C^order with the tabulated (fractional, non-reactant) orders."""
    rng = np.random.default_rng(4)
    x = rng.uniform(0.01, 1.0, kundu.n_species)
    kundu.TPX = 1700.0, 2.0 * ct.one_atm, x / x.sum()
    conc = kundu.concentrations  # kmol/m^3
    kf = kundu.forward_rate_constants
    q = kundu.forward_rates_of_progress
    net = kundu.product_stoich_coeffs - kundu.reactant_stoich_coeffs
    for note, (orders, stoich) in KUNDU_GLOBAL.items():
        i = by_note(kundu, note)
        r = kundu.reaction(i)
        assert not r.reversible
        assert r.orders == pytest.approx(orders, rel=0, abs=0), note
        expected = kf[i] * math.prod(conc[kundu.species_index(s)] ** o for s, o in orders.items())
        assert q[i] == pytest.approx(expected, rel=1e-12), note
        full = {s: stoich.get(s, 0) for s in kundu.species_names}
        got = {s: net[kundu.species_index(s), i] for s in kundu.species_names}
        assert got == full, note


# Third-body efficiencies relative to N2 = 1 (NASA TP-2791; all unlisted species 1).
JACH_EFF = {
    6: {"H2O": 6.0},
    7: {"H2": 2.0, "H2O": 6.0},
    8: {"H2O": 5.0},
    9: {"H2": 2.0, "H2O": 16.0},
    19: {"H2O": 15.0},
    20: {},
    21: {},
    25: {},
    33: {},
}


@pytest.mark.parametrize("path", [J13, J9])
def test_jachimowski_third_body_efficiencies(path):
    gas = load(path)
    three_body = set()
    for r in gas.reactions():
        num = int(r.input_data["note"].rsplit(" ", 1)[1])
        assert r.reversible
        if r.reaction_type.startswith("three-body"):
            three_body.add(num)
            assert r.third_body.default_efficiency == 1.0
            assert r.third_body.efficiencies == JACH_EFF[num], num
    assert three_body == {n for n in JACH_EFF if n <= gas.n_reactions}


def test_nine_species_file_is_reactions_1_to_20_of_the_full_one(j13, j9):
    assert j9.species_names == j13.species_names[:9]
    for r9, r13 in zip(j9.reactions(), j13.reactions()[:20], strict=True):
        assert r9.equation == r13.equation
        assert r9.input_data == r13.input_data


@pytest.mark.parametrize(
    ("path", "note"),
    [
        (KUNDU, "Kundu 1999 step 9"),
        (KUNDU, "Kundu 1999 step 13"),
        (J13, "Jachimowski 1988 Table I reaction 2"),
        (J13, "Jachimowski 1988 Table I reaction 9"),
    ],
)
def test_reverse_rates_from_equilibrium_constant(path, note):
    """k_r = k_f / K_c with K_c from the NASA-7 Gibbs energies (net stoichiometry)."""
    gas = load(path)
    gas.TPX = 2000.0, ct.one_atm, {gas.species_names[0]: 1.0}
    i = by_note(gas, note)
    nu = gas.product_stoich_coeffs[:, i] - gas.reactant_stoich_coeffs[:, i]
    c0 = ct.one_atm / (ct.gas_constant * gas.T)  # kmol/m^3
    kc = math.exp(-nu @ gas.standard_gibbs_RT) * c0 ** nu.sum()
    assert gas.reverse_rate_constants[i] == pytest.approx(
        gas.forward_rate_constants[i] / kc, rel=1e-10
    )


# ---------------------------------------------------------------------------------------------
# Thermo copied from Cantera's data files

THERMO_T = [300.0, 700.0, 999.0, 1000.0, 1001.0, 1800.0, 2600.0, 3400.0]


def test_jet_a_thermo_equals_nasa_gas(kundu):
    """C12H23 is nasa_gas.yaml's "Jet-A(g)" (McBride et al., NASA TM-4513), renamed."""
    ref = {s.name: s for s in ct.Species.list_from_file("nasa_gas.yaml")}["Jet-A(g)"]
    ours = kundu.species("C12H23")
    assert ours.composition == ref.composition == {"C": 12.0, "H": 23.0}
    np.testing.assert_array_equal(ours.thermo.coeffs, ref.thermo.coeffs)
    k = kundu.species_index("C12H23")
    for temperature in THERMO_T:
        for prop in ("cp", "h", "s"):
            assert getattr(ours.thermo, prop)(temperature) == getattr(ref.thermo, prop)(temperature)
        kundu.TP = temperature, ct.one_atm
        assert kundu.standard_cp_R[k] * ct.gas_constant == pytest.approx(
            ref.thermo.cp(temperature), rel=1e-14
        )
        assert kundu.standard_enthalpies_RT[k] * ct.gas_constant * temperature == pytest.approx(
            ref.thermo.h(temperature), rel=1e-14
        )


@pytest.mark.parametrize("path", FILES)
def test_small_species_thermo_equals_gri30(path):
    gri = {s.name: s for s in ct.Species.list_from_file("gri30.yaml")}
    gas = load(path)
    for name in gas.species_names:
        if name == "C12H23":
            continue
        ours, ref = gas.species(name), gri[name]
        assert ours.composition == ref.composition, name
        np.testing.assert_array_equal(ours.thermo.coeffs, ref.thermo.coeffs, err_msg=name)
        assert ours.thermo.min_temp == ref.thermo.min_temp
        assert ours.thermo.max_temp == ref.thermo.max_temp


# ---------------------------------------------------------------------------------------------
# 0-D ignition (usability check, not a validation)


def ignition(path, fuel, t0, t_end, reactor=ct.IdealGasConstPressureReactor):
    """Stoichiometric fuel/air at 1 atm; returns (delay at max dT/dt, T history, HP-eq gas)."""
    gas = load(path)
    gas.set_equivalence_ratio(1.0, fuel, AIR)
    gas.TP = t0, ct.one_atm
    eq = load(path)
    eq.TPX = gas.TPX
    eq.equilibrate("HP")
    r = reactor(gas, clone=True)
    net = ct.ReactorNet([r])
    ts, temps = [0.0], [r.T]
    while net.time < t_end:
        net.step()
        ts.append(net.time)
        temps.append(r.T)
    ts, temps = np.array(ts), np.array(temps)
    i = np.argmax(np.diff(temps) / np.diff(ts))
    return 0.5 * (ts[i] + ts[i + 1]), temps, eq


def reference_equilibrium_t(path, fuel, t0):
    """HP equilibrium over all GRI-3.0 species (no Ar) plus Jet-A(g): an independent, larger
    species set for the same elements."""
    species = [s for s in ct.Species.list_from_file("gri30.yaml") if "Ar" not in s.composition]
    if fuel == "C12H23":
        jet = {s.name: s for s in ct.Species.list_from_file("nasa_gas.yaml")}["Jet-A(g)"]
        c12 = ct.Species("C12H23", jet.composition)
        c12.thermo = jet.thermo
        species.append(c12)
    big = ct.Solution(thermo="ideal-gas", species=species)
    gas = load(path)
    gas.set_equivalence_ratio(1.0, fuel, AIR)
    gas.TP = t0, ct.one_atm
    big.TPX = t0, ct.one_atm, dict(zip(gas.species_names, gas.X, strict=True))
    big.equilibrate("HP")
    return big.T


# (file, fuel, T0, end time, delay bounds [s], |T_eq - T_eq(GRI species)| bound [K]).
# Measured with Cantera 3.2.0 (constant pressure, max dT/dt): Kundu 1200 K 0.668 ms;
# Jachimowski 13 and 9 species 1000 K 0.158 ms. The 9-species set has no NO, hence the wider
# equilibrium bound (it misses the NO formation of the full sets).
IGNITION_CASES = [
    (KUNDU, "C12H23", 1200.0, 0.05, (2e-4, 3e-3), 5.0),
    (J13, "H2", 1000.0, 0.01, (5e-5, 5e-4), 5.0),
    (J9, "H2", 1000.0, 0.01, (5e-5, 5e-4), 15.0),
]


@pytest.mark.parametrize(
    ("path", "fuel", "t0", "t_end", "bounds", "eq_tol"),
    IGNITION_CASES,
    ids=["kundu", "jach13", "jach9"],
)
def test_constant_pressure_ignition(path, fuel, t0, t_end, bounds, eq_tol):
    tau, temps, eq = ignition(path, fuel, t0, t_end)
    assert np.isfinite(temps).all()
    assert temps.max() - t0 > 1000.0
    assert bounds[0] < tau < bounds[1], tau
    # The end state approaches the HP equilibrium of the same file (slow NO still forming).
    assert temps[-1] == pytest.approx(eq.T, abs=10.0)
    # Sane equilibrium: stoichiometric preheated flames, 2500-2900 K, and close to the
    # equilibrium over the (larger) GRI-3.0 species set.
    assert 2500.0 < eq.T < 2900.0
    assert eq.T == pytest.approx(reference_equilibrium_t(path, fuel, t0), abs=eq_tol)


def test_jachimowski_constant_volume_delay_matches_notes():
    """Stoichiometric H2-air, 1000 K, 1 atm, constant volume: 152 us (Jachimowski) and 305 us
    (Cantera h2o2.yaml), as reported by a notes file transcribed in the reference notes
    (section 1.3, repository not resolved; delay definition not stated). The h2o2.yaml
    value checks that our delay definition is theirs."""
    tau_j, _, _ = ignition(J13, "H2", 1000.0, 0.005, reactor=ct.IdealGasReactor)
    tau_ref, _, _ = ignition("h2o2.yaml", "H2", 1000.0, 0.005, reactor=ct.IdealGasReactor)
    assert tau_ref == pytest.approx(305e-6, rel=0.02)
    assert tau_j == pytest.approx(152e-6, rel=0.02)

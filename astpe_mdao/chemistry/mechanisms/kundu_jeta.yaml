description: |-
  Kundu-Penko-VanOverbeke Jet-A/air reduced mechanism: 16 species, 23 steps.

  Source (rate data): K.P. Kundu, P.F. Penko, T.J. VanOverbeke, "A Practical
  Mechanism for Computing Combustion in Gas Turbine Engines", AIAA Paper
  99-2218, 35th Joint Propulsion Conference, 1999, Appendix A. Transcribed
  from the project's checked copy of that table (reference notes
  "mechanisms.md", section 1.1). The same constants are coded in CFDWARP,
  model/chem/_C12H23_Air_16s_23r_Kundu/chem.c (B. Parent, BSD-2-Clause),
  which also ships a copy of the paper.

  The seed paper (ASTPE, AIAA 2010-1122) used the 17-species/14-reaction
  mechanism of Kundu et al., AIAA 98-0803. That mechanism has no public copy;
  this 1999 mechanism by the same authors is the closest published, checkable
  one.

  Thermo (NASA-7), copied verbatim from the data files of Cantera 3.2.0:
    C12H23: nasa_gas.yaml species "Jet-A(g)" (McBride, Gordon and Reno,
      NASA TM-4513, 1993; note "L 6/88"), renamed C12H23; 273.15-5000 K.
    the other 15 species: GRI-Mech 3.0 (gri30.yaml); 200-3500 K, except
      N2 300-5000 K and N, NH, NO 200-6000 K. The phase is valid 300-3500 K.
  No transport data (not needed by the quasi-1-D model; Jet-A(g) has none).

  Encoding in Cantera YAML (choices made in transcription):
  - Rate form k = A T^b exp(-E/RT) in cm-mol-s-cal-K (units line below).
    Cantera converts E with R = 8.314462618 J/(mol K) and 1 cal = 4.184 J, i.e.
    R = 1.9872043 cal/(mol K); CFDWARP uses 1.987192 (6e-6 relative in E/R).
  - The 23 tabulated steps are 26 Cantera reactions: steps 2, 3 and 5 are
    given as separate forward (f) and backward (b) irreversible global steps
    with their own rates; steps 1 and 4 are irreversible (forward only);
    steps 6-23 are reversible with the reverse rate from the equilibrium
    constant (the table gives no reverse data).
  - Step 1-P (propane, C3H8) of the table is not included: C3H8 is not one of
    the 16 species; this is the Jet-A variant.
  - Global steps 1-5 have non-stoichiometric (fractional) orders, given with
    `orders`. A catalyst in braces {X} (on both sides in the paper) is left
    out of the equation, which leaves the net stoichiometry unchanged, and its
    order is given with `orders` plus `nonreactant-orders: true`. Cantera
    derives the units of A from the sum of the orders (e.g. step 1-J:
    (cm3/mol)^0.6/s).
  - The paper states the orders are pressure-independent.
  - Steps 9 (H2 + 2 H = 2 H2) and 14 ({N2} + 2 CH = C2H2 + {N2}) have a
    species on both sides and are reversible (Cantera accepts explicit orders
    only on irreversible reactions), so the species stays in the equation and
    the reaction is marked `type: elementary`: plain mass action, as coded in
    CFDWARP. Without the type, Cantera would read them as three-body
    reactions with that single species as collider; the rates are identical.
  - Step 14: E = -758 cal/mol as printed (the same as step 13); CFDWARP uses
    the same value.
  - Every step balances in elements as tabulated; Cantera checks this on load.
  - CFDWARP sets all rates to zero below 750 K and floors the H2, N2, C12H23
    and O concentrations at 1e-40 mol/cm3 before the fractional powers. Those
    are solver choices, not mechanism data, and are not encoded here.
  - The paper imposes ignition rather than computing it (the single global
    pyrolysis step does not model ignition chemistry).

units: {length: cm, time: s, quantity: mol, activation-energy: cal/mol}

phases:
- name: gas
  thermo: ideal-gas
  elements: [O, H, C, N]
  species: [H, O, N, H2, O2, N2, OH, CH, CO, NH, NO, CO2, HO2, H2O, C2H2, C12H23]
  kinetics: gas
  state: {T: 300.0, P: 1 atm}

species:
- name: H
  composition: {H: 1}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 3500.0]
    data:
    - [2.5, 7.05332819e-13, -1.99591964e-15, 2.30081632e-18, -9.27732332e-22,
      2.54736599e+04, -0.446682853]
    - [2.50000001, -2.30842973e-11, 1.61561948e-14, -4.73515235e-18, 4.98197357e-22,
      2.54736599e+04, -0.446682914]
    note: L7/88
- name: O
  composition: {O: 1}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 3500.0]
    data:
    - [3.1682671, -3.27931884e-03, 6.64306396e-06, -6.12806624e-09, 2.11265971e-12,
      2.91222592e+04, 2.05193346]
    - [2.56942078, -8.59741137e-05, 4.19484589e-08, -1.00177799e-11, 1.22833691e-15,
      2.92175791e+04, 4.78433864]
    note: |-
      L1/90
       GRI-Mech Version 3.0 Thermodynamics released 7/30/99
       NASA Polynomial format for CHEMKIN-II
       see README file for disclaimer
- name: N
  composition: {N: 1}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 6000.0]
    data:
    - [2.5, 0.0, 0.0, 0.0, 0.0, 5.6104637e+04, 4.1939087]
    - [2.4159429, 1.7489065e-04, -1.1902369e-07, 3.0226245e-11, -2.0360982e-15,
      5.6133773e+04, 4.6496096]
    note: L6/88
- name: H2
  composition: {H: 2}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 3500.0]
    data:
    - [2.34433112, 7.98052075e-03, -1.9478151e-05, 2.01572094e-08, -7.37611761e-12,
      -917.935173, 0.683010238]
    - [3.3372792, -4.94024731e-05, 4.99456778e-07, -1.79566394e-10, 2.00255376e-14,
      -950.158922, -3.20502331]
    note: TPIS78
- name: O2
  composition: {O: 2}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 3500.0]
    data:
    - [3.78245636, -2.99673416e-03, 9.84730201e-06, -9.68129509e-09, 3.24372837e-12,
      -1063.94356, 3.65767573]
    - [3.28253784, 1.48308754e-03, -7.57966669e-07, 2.09470555e-10, -2.16717794e-14,
      -1088.45772, 5.45323129]
    note: TPIS89
- name: N2
  composition: {N: 2}
  thermo:
    model: NASA7
    temperature-ranges: [300.0, 1000.0, 5000.0]
    data:
    - [3.298677, 1.4082404e-03, -3.963222e-06, 5.641515e-09, -2.444854e-12,
      -1020.8999, 3.950372]
    - [2.92664, 1.4879768e-03, -5.68476e-07, 1.0097038e-10, -6.753351e-15,
      -922.7977, 5.980528]
    note: '121286'
- name: OH
  composition: {O: 1, H: 1}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 3500.0]
    data:
    - [3.99201543, -2.40131752e-03, 4.61793841e-06, -3.88113333e-09, 1.3641147e-12,
      3615.08056, -0.103925458]
    - [3.09288767, 5.48429716e-04, 1.26505228e-07, -8.79461556e-11, 1.17412376e-14,
      3858.657, 4.4766961]
    note: RUS78
- name: CH
  composition: {C: 1, H: 1}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 3500.0]
    data:
    - [3.48981665, 3.23835541e-04, -1.68899065e-06, 3.16217327e-09, -1.40609067e-12,
      7.07972934e+04, 2.08401108]
    - [2.87846473, 9.70913681e-04, 1.44445655e-07, -1.30687849e-10, 1.76079383e-14,
      7.10124364e+04, 5.48497999]
    note: TPIS79
- name: CO
  composition: {C: 1, O: 1}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 3500.0]
    data:
    - [3.57953347, -6.1035368e-04, 1.01681433e-06, 9.07005884e-10, -9.04424499e-13,
      -1.4344086e+04, 3.50840928]
    - [2.71518561, 2.06252743e-03, -9.98825771e-07, 2.30053008e-10, -2.03647716e-14,
      -1.41518724e+04, 7.81868772]
    note: TPIS79
- name: NH
  composition: {N: 1, H: 1}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 6000.0]
    data:
    - [3.4929085, 3.1179198e-04, -1.4890484e-06, 2.4816442e-09, -1.0356967e-12,
      4.1880629e+04, 1.8483278]
    - [2.7836928, 1.329843e-03, -4.2478047e-07, 7.8348501e-11, -5.504447e-15,
      4.2120848e+04, 5.7407799]
    note: And94
- name: NO
  composition: {N: 1, O: 1}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 6000.0]
    data:
    - [4.2184763, -4.638976e-03, 1.1041022e-05, -9.3361354e-09, 2.803577e-12,
      9844.623, 2.2808464]
    - [3.2606056, 1.1911043e-03, -4.2917048e-07, 6.9457669e-11, -4.0336099e-15,
      9920.9746, 6.3693027]
    note: RUS78
- name: CO2
  composition: {C: 1, O: 2}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 3500.0]
    data:
    - [2.35677352, 8.98459677e-03, -7.12356269e-06, 2.45919022e-09, -1.43699548e-13,
      -4.83719697e+04, 9.90105222]
    - [3.85746029, 4.41437026e-03, -2.21481404e-06, 5.23490188e-10, -4.72084164e-14,
      -4.8759166e+04, 2.27163806]
    note: L7/88
- name: HO2
  composition: {H: 1, O: 2}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 3500.0]
    data:
    - [4.30179801, -4.74912051e-03, 2.11582891e-05, -2.42763894e-08, 9.29225124e-12,
      294.80804, 3.71666245]
    - [4.0172109, 2.23982013e-03, -6.3365815e-07, 1.1424637e-10, -1.07908535e-14,
      111.856713, 3.78510215]
    note: L5/89
- name: H2O
  composition: {H: 2, O: 1}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 3500.0]
    data:
    - [4.19864056, -2.0364341e-03, 6.52040211e-06, -5.48797062e-09, 1.77197817e-12,
      -3.02937267e+04, -0.849032208]
    - [3.03399249, 2.17691804e-03, -1.64072518e-07, -9.7041987e-11, 1.68200992e-14,
      -3.00042971e+04, 4.9667701]
    note: L8/89
- name: C2H2
  composition: {C: 2, H: 2}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 3500.0]
    data:
    - [0.808681094, 0.0233615629, -3.55171815e-05, 2.80152437e-08, -8.50072974e-12,
      2.64289807e+04, 13.9397051]
    - [4.14756964, 5.96166664e-03, -2.37294852e-06, 4.67412171e-10, -3.61235213e-14,
      2.59359992e+04, -1.23028121]
    note: L1/91
# C12H23: nasa_gas.yaml species "Jet-A(g)", renamed.
- name: C12H23
  composition: {C: 12, H: 23}
  thermo:
    model: NASA7
    temperature-ranges: [273.15, 1000.0, 5000.0]
    data:
    - [2.0869217, 0.13314965, -8.1157452e-05, 2.9409286e-08, -6.5195213e-12,
      -3.5912814e+04, 27.3552972]
    - [24.880201, 0.078250048, -3.1550973e-05, 5.78789e-09, -3.9827968e-13,
      -4.3110684e+04, -93.6552468]
    note: L 6/88

reactions:
# Global steps 1-5: irreversible, orders from Appendix A. {X}: catalyst, see header.
- equation: C12H23 => 12 CH + 11 H  # step 1-J: {N2} + C12H23 -> 12 CH + 11 H + {N2}
  rate-constant: {A: 5.50e+10, b: 0.0, Ea: 30000.0}
  orders: {N2: 0.8, C12H23: 0.8}
  nonreactant-orders: true
  note: Kundu 1999 step 1-J
- equation: H2 + N2 => 2 NH  # step 2f: {CH} + H2 + N2 -> 2 NH + {CH}
  rate-constant: {A: 1.00e+16, b: 0.0, Ea: 78000.0}
  orders: {CH: 2.0, H2: 0.1, N2: 1.0}
  nonreactant-orders: true
  note: Kundu 1999 step 2f
- equation: 2 NH => N2 + H2  # step 2b: {CH} + 2 NH -> N2 + H2 + {CH}
  rate-constant: {A: 1.95e+15, b: 0.0, Ea: 53900.0}
  orders: {CH: 1.0, NH: 2.0}
  nonreactant-orders: true
  note: Kundu 1999 step 2b
- equation: N2 + HO2 => 2 NO + H  # step 3f: {O} + N2 + HO2 -> 2 NO + H + {O}
  rate-constant: {A: 1.95e+08, b: 0.5, Ea: 41900.0}
  orders: {O: 0.1, N2: 0.5, HO2: 1.0}
  nonreactant-orders: true
  note: Kundu 1999 step 3f
- equation: 2 NO + H => N2 + HO2  # step 3b
  rate-constant: {A: 1.25e+10, b: 0.0, Ea: 6000.0}
  orders: {NO: 1.0, H: 1.0}
  note: Kundu 1999 step 3b
- equation: CO + HO2 => CO2 + OH  # step 4: {N2} + CO + HO2 -> CO2 + OH + {N2}
  rate-constant: {A: 3.50e+13, b: 0.0, Ea: 22934.0}
  orders: {N2: 0.1, CO: 1.0, HO2: 1.0}
  nonreactant-orders: true
  note: Kundu 1999 step 4
- equation: O2 => 2 O  # step 5f: {N2} + O2 -> 2 O + {N2}
  rate-constant: {A: 1.00e+18, b: 0.0, Ea: 122239.0}
  orders: {N2: 1.0, O2: 1.0}
  nonreactant-orders: true
  note: Kundu 1999 step 5f
- equation: 2 O => O2  # step 5b: {H2} + 2 O -> O2 + {H2}
  rate-constant: {A: 1.00e+18, b: 0.0, Ea: 0.0}
  orders: {H2: 1.0, O: 2.0}
  nonreactant-orders: true
  note: Kundu 1999 step 5b
# Steps 6-23: reversible, reverse rate from the equilibrium constant.
- equation: H2 + OH <=> H2O + H  # step 6
  rate-constant: {A: 1.17e+11, b: 1.3, Ea: 3626.0}
  note: Kundu 1999 step 6
- equation: H2 + O <=> H + OH  # step 7
  rate-constant: {A: 2.50e+15, b: 0.0, Ea: 6000.0}
  note: Kundu 1999 step 7
- equation: H + O2 <=> O + OH  # step 8
  rate-constant: {A: 4.00e+14, b: 0.0, Ea: 18000.0}
  note: Kundu 1999 step 8
- equation: H2 + 2 H <=> 2 H2  # step 9 (species on both sides: see header)
  type: elementary
  rate-constant: {A: 4.00e+20, b: -1.0, Ea: 0.0}
  note: Kundu 1999 step 9
- equation: H + O2 <=> HO2  # step 10
  rate-constant: {A: 1.00e+15, b: -0.87, Ea: 0.0}
  note: Kundu 1999 step 10
- equation: H + HO2 <=> H2 + O2  # step 11
  rate-constant: {A: 1.50e+14, b: 0.0, Ea: 0.0}
  note: Kundu 1999 step 11
- equation: O + HO2 <=> OH + O2  # step 12
  rate-constant: {A: 2.50e+13, b: 0.0, Ea: 0.0}
  note: Kundu 1999 step 12
- equation: CO + OH <=> CO2 + H  # step 13
  rate-constant: {A: 1.51e+07, b: 1.3, Ea: -758.0}
  note: Kundu 1999 step 13
- equation: N2 + 2 CH <=> C2H2 + N2  # step 14: {N2} + 2 CH = C2H2 + {N2}
  type: elementary
  rate-constant: {A: 1.00e+18, b: 0.0, Ea: -758.0}
  note: Kundu 1999 step 14 (E = -758 cal/mol as printed)
- equation: C2H2 + O2 <=> 2 CO + H2  # step 15
  rate-constant: {A: 3.00e+16, b: 0.0, Ea: 19000.0}
  note: Kundu 1999 step 15
- equation: CH + O <=> CO + H  # step 16
  rate-constant: {A: 1.00e+12, b: 0.7, Ea: 0.0}
  note: Kundu 1999 step 16
- equation: CH + OH <=> CO + H2  # step 17
  rate-constant: {A: 1.00e+13, b: 0.0, Ea: 0.0}
  note: Kundu 1999 step 17
- equation: CH + NO <=> NH + CO  # step 18
  rate-constant: {A: 1.00e+11, b: 0.0, Ea: 0.0}
  note: Kundu 1999 step 18
- equation: N2 + O <=> N + NO  # step 19
  rate-constant: {A: 9.00e+13, b: 0.0, Ea: 75000.0}
  note: Kundu 1999 step 19
- equation: N + O2 <=> NO + O  # step 20
  rate-constant: {A: 6.30e+09, b: 1.0, Ea: 6300.0}
  note: Kundu 1999 step 20
- equation: NO + H <=> N + OH  # step 21
  rate-constant: {A: 1.00e+12, b: 0.0, Ea: 0.0}
  note: Kundu 1999 step 21
- equation: NH + O <=> NO + H  # step 22
  rate-constant: {A: 2.50e+04, b: 2.64, Ea: 0.0}
  note: Kundu 1999 step 22
- equation: NH + NO <=> N2 + OH  # step 23
  rate-constant: {A: 2.00e+15, b: -0.8, Ea: 0.0}
  note: Kundu 1999 step 23

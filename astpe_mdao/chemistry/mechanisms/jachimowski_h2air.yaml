description: |-
  Jachimowski hydrogen-air mechanism: 13 species, 33 reactions.

  Source (rate data): C.J. Jachimowski, "An Analytical Study of the
  Hydrogen-Air Reaction Mechanism With Application to Scramjet Combustion",
  NASA TP-2791, 1988, Table I. Transcribed from the project's checked copy
  of that table (reference notes "mechanisms.md", section 1.3), which was
  checked against the PDF (a copy ships in CFDWARP,
  model/chem/_H2_Air_9s/refs/jachimowski1988.pdf); CFDWARP's
  _H2_Air_13s/jachimowski1988.c (B. Parent, BSD-2-Clause) codes the same
  constants.

  Thermo (NASA-7): every species from GRI-Mech 3.0 (gri30.yaml as shipped with
  Cantera 3.2.0), copied verbatim; 200-3500 K, except N2 300-5000 K and
  N, NO, HNO, NO2 (13-species file) 200-6000 K; the phase is valid
  300-3500 K. No species
  needed nasa_gas.yaml. No transport data (not needed by the quasi-1-D model).

  Encoding in Cantera YAML (choices made in transcription):
  - k = A T^n exp(-E/RT) in cm-mol-s-cal-K (units line below); Cantera uses
    1 cal = 4.184 J and R = 8.314462618 J/(mol K).
  - Table I writes every reaction forward; as in the CFDWARP codes, all are
    run reversibly with the reverse rate from the equilibrium constant.
  - Third-body (M) efficiencies relative to N2 = 1 as given in the paper;
    every species not listed has efficiency 1 (also as coded in CFDWARP).
  - Every reaction balances in elements; Cantera checks this on load.
  - The nitrogen chemistry (reactions 21-33, species N, NO, HNO, NO2) is
    included as in the paper.

units: {length: cm, time: s, quantity: mol, activation-energy: cal/mol}

phases:
- name: gas
  thermo: ideal-gas
  elements: [O, H, N]
  species: [H2, O2, H, O, OH, H2O, HO2, H2O2, N2, N, NO, HNO, NO2]
  kinetics: gas
  state: {T: 300.0, P: 1 atm}

species:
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
- name: H2O2
  composition: {H: 2, O: 2}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 3500.0]
    data:
    - [4.27611269, -5.42822417e-04, 1.67335701e-05, -2.15770813e-08, 8.62454363e-12,
      -1.77025821e+04, 3.43505074]
    - [4.16500285, 4.90831694e-03, -1.90139225e-06, 3.71185986e-10, -2.87908305e-14,
      -1.78617877e+04, 2.91615662]
    note: L7/88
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
- name: HNO
  composition: {H: 1, N: 1, O: 1}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 6000.0]
    data:
    - [4.5334916, -5.6696171e-03, 1.8473207e-05, -1.7137094e-08, 5.5454573e-12,
      1.1548297e+04, 1.7498417]
    - [2.9792509, 3.4944059e-03, -7.8549778e-07, 5.7479594e-11, -1.9335916e-16,
      1.1750582e+04, 8.6063728]
    note: And93
- name: NO2
  composition: {N: 1, O: 2}
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 6000.0]
    data:
    - [3.9440312, -1.585429e-03, 1.6657812e-05, -2.0475426e-08, 7.8350564e-12,
      2896.6179, 6.3119917]
    - [4.8847542, 2.1723956e-03, -8.2806906e-07, 1.574751e-10, -1.0510895e-14,
      2316.4983, -0.11741695]
    note: L7/88

reactions:
- equation: H2 + O2 <=> OH + OH  # reaction 1
  rate-constant: {A: 1.70e+13, b: 0.0, Ea: 48000.0}
  note: Jachimowski 1988 Table I reaction 1
- equation: H + O2 <=> OH + O  # reaction 2
  rate-constant: {A: 2.60e+14, b: 0.0, Ea: 16800.0}
  note: Jachimowski 1988 Table I reaction 2
- equation: O + H2 <=> OH + H  # reaction 3
  rate-constant: {A: 1.80e+10, b: 1.0, Ea: 8900.0}
  note: Jachimowski 1988 Table I reaction 3
- equation: OH + H2 <=> H2O + H  # reaction 4
  rate-constant: {A: 2.20e+13, b: 0.0, Ea: 5150.0}
  note: Jachimowski 1988 Table I reaction 4
- equation: OH + OH <=> H2O + O  # reaction 5
  rate-constant: {A: 6.30e+12, b: 0.0, Ea: 1090.0}
  note: Jachimowski 1988 Table I reaction 5
- equation: H + OH + M <=> H2O + M  # reaction 6
  type: three-body
  rate-constant: {A: 2.20e+22, b: -2.0, Ea: 0.0}
  efficiencies: {H2O: 6.0}
  note: Jachimowski 1988 Table I reaction 6
- equation: H + H + M <=> H2 + M  # reaction 7
  type: three-body
  rate-constant: {A: 6.40e+17, b: -1.0, Ea: 0.0}
  efficiencies: {H2: 2.0, H2O: 6.0}
  note: Jachimowski 1988 Table I reaction 7
- equation: H + O + M <=> OH + M  # reaction 8
  type: three-body
  rate-constant: {A: 6.00e+16, b: -0.6, Ea: 0.0}
  efficiencies: {H2O: 5.0}
  note: Jachimowski 1988 Table I reaction 8
- equation: H + O2 + M <=> HO2 + M  # reaction 9
  type: three-body
  rate-constant: {A: 2.10e+15, b: 0.0, Ea: -1000.0}
  efficiencies: {H2: 2.0, H2O: 16.0}
  note: Jachimowski 1988 Table I reaction 9
- equation: HO2 + H <=> H2 + O2  # reaction 10
  rate-constant: {A: 1.30e+13, b: 0.0, Ea: 0.0}
  note: Jachimowski 1988 Table I reaction 10
- equation: HO2 + H <=> OH + OH  # reaction 11
  rate-constant: {A: 1.40e+14, b: 0.0, Ea: 1080.0}
  note: Jachimowski 1988 Table I reaction 11
- equation: HO2 + H <=> H2O + O  # reaction 12
  rate-constant: {A: 1.00e+13, b: 0.0, Ea: 1080.0}
  note: Jachimowski 1988 Table I reaction 12
- equation: HO2 + O <=> O2 + OH  # reaction 13
  rate-constant: {A: 1.50e+13, b: 0.0, Ea: 950.0}
  note: Jachimowski 1988 Table I reaction 13
- equation: HO2 + OH <=> H2O + O2  # reaction 14
  rate-constant: {A: 8.00e+12, b: 0.0, Ea: 0.0}
  note: Jachimowski 1988 Table I reaction 14
- equation: HO2 + HO2 <=> H2O2 + O2  # reaction 15
  rate-constant: {A: 2.00e+12, b: 0.0, Ea: 0.0}
  note: Jachimowski 1988 Table I reaction 15
- equation: H + H2O2 <=> H2 + HO2  # reaction 16
  rate-constant: {A: 1.40e+12, b: 0.0, Ea: 3600.0}
  note: Jachimowski 1988 Table I reaction 16
- equation: O + H2O2 <=> OH + HO2  # reaction 17
  rate-constant: {A: 1.40e+13, b: 0.0, Ea: 6400.0}
  note: Jachimowski 1988 Table I reaction 17
- equation: OH + H2O2 <=> H2O + HO2  # reaction 18
  rate-constant: {A: 6.10e+12, b: 0.0, Ea: 1430.0}
  note: Jachimowski 1988 Table I reaction 18
- equation: H2O2 + M <=> OH + OH + M  # reaction 19
  type: three-body
  rate-constant: {A: 1.20e+17, b: 0.0, Ea: 45500.0}
  efficiencies: {H2O: 15.0}
  note: Jachimowski 1988 Table I reaction 19
- equation: O + O + M <=> O2 + M  # reaction 20
  type: three-body
  rate-constant: {A: 6.00e+17, b: 0.0, Ea: -1800.0}
  note: Jachimowski 1988 Table I reaction 20
- equation: N + N + M <=> N2 + M  # reaction 21
  type: three-body
  rate-constant: {A: 2.80e+17, b: -0.75, Ea: 0.0}
  note: Jachimowski 1988 Table I reaction 21
- equation: N + O2 <=> NO + O  # reaction 22
  rate-constant: {A: 6.40e+09, b: 1.0, Ea: 6300.0}
  note: Jachimowski 1988 Table I reaction 22
- equation: N + NO <=> N2 + O  # reaction 23
  rate-constant: {A: 1.60e+13, b: 0.0, Ea: 0.0}
  note: Jachimowski 1988 Table I reaction 23
- equation: N + OH <=> NO + H  # reaction 24
  rate-constant: {A: 6.30e+11, b: 0.5, Ea: 0.0}
  note: Jachimowski 1988 Table I reaction 24
- equation: H + NO + M <=> HNO + M  # reaction 25
  type: three-body
  rate-constant: {A: 5.40e+15, b: 0.0, Ea: -600.0}
  note: Jachimowski 1988 Table I reaction 25
- equation: H + HNO <=> NO + H2  # reaction 26
  rate-constant: {A: 4.80e+12, b: 0.0, Ea: 0.0}
  note: Jachimowski 1988 Table I reaction 26
- equation: O + HNO <=> NO + OH  # reaction 27
  rate-constant: {A: 5.00e+11, b: 0.5, Ea: 0.0}
  note: Jachimowski 1988 Table I reaction 27
- equation: OH + HNO <=> NO + H2O  # reaction 28
  rate-constant: {A: 3.60e+13, b: 0.0, Ea: 0.0}
  note: Jachimowski 1988 Table I reaction 28
- equation: HO2 + HNO <=> NO + H2O2  # reaction 29
  rate-constant: {A: 2.00e+12, b: 0.0, Ea: 0.0}
  note: Jachimowski 1988 Table I reaction 29
- equation: HO2 + NO <=> NO2 + OH  # reaction 30
  rate-constant: {A: 3.40e+12, b: 0.0, Ea: -260.0}
  note: Jachimowski 1988 Table I reaction 30
- equation: H + NO2 <=> NO + OH  # reaction 31
  rate-constant: {A: 3.50e+14, b: 0.0, Ea: 1500.0}
  note: Jachimowski 1988 Table I reaction 31
- equation: O + NO2 <=> NO + O2  # reaction 32
  rate-constant: {A: 1.00e+13, b: 0.0, Ea: 600.0}
  note: Jachimowski 1988 Table I reaction 32
- equation: NO2 + M <=> NO + O + M  # reaction 33
  type: three-body
  rate-constant: {A: 1.16e+16, b: 0.0, Ea: 66000.0}
  note: Jachimowski 1988 Table I reaction 33

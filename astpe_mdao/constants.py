"""Physical constants used across the physics packages, each once, with its source.

SI units throughout; molar quantities per kmol (the unit of the molecular weights in kg/kmol that
the mechanisms and the US Standard Atmosphere 1976 use). Plain floats, no imports: every layer
may import this module (DESIGN.md section 2).

Sources
-------
* CODATA 2018: E. Tiesinga, P. J. Mohr, D. B. Newell, B. N. Taylor, "CODATA recommended values
  of the fundamental physical constants: 2018", Rev. Mod. Phys. 93, 025010 (2021). Since the
  2019 redefinition of the SI, N_A, k, h and c are exact, so R = N_A k and sigma are exact too.
* CGPM 1901: 3rd General Conference on Weights and Measures, declaration on the unit of mass and
  the value of standard gravity (BIPM, The International System of Units, 9th ed., 2019;
  NIST SP 330).
* US76: U.S. Standard Atmosphere, 1976, NOAA/NASA/USAF, NASA-TM-X-74335, Table 2 (also
  ``../shared/reference/atmosphere_thermal_structure.md`` section 1.1).
"""

# --- Universal constants (CODATA 2018, exact in the SI since 2019) ------------------------------
N_AVOGADRO = 6.02214076e26
"""Avogadro constant per kmol [1/kmol] (CODATA 2018, exact: 6.02214076e23 1/mol)."""
K_BOLTZMANN = 1.380649e-23
"""Boltzmann constant k [J/K] (CODATA 2018, exact)."""
GAS_CONSTANT = 8314.46261815324
"""Molar gas constant R = N_A k [J/(kmol K)] (CODATA 2018, exact; equals the float product
``N_AVOGADRO * K_BOLTZMANN`` and ``cantera.gas_constant``). The chemistry uses it; the US76
atmosphere uses its own defining value :data:`R_STAR_US76`."""
SIGMA_SB = 5.670374419e-8
"""Stefan-Boltzmann constant sigma = 2 pi^5 k^4 / (15 h^3 c^2) [W/(m^2 K^4)] (CODATA 2018,
exact, quoted to 10 digits)."""

# --- Conventional constants -----------------------------------------------------------------
G0 = 9.80665
"""Standard acceleration of gravity g0 [m/s^2] (CGPM 1901; the same value is US76's sea-level
g0). Used for weights, load factors, specific impulse and the geopotential."""

# --- Air (US Standard Atmosphere 1976) --------------------------------------------------------
R_STAR_US76 = 8314.32
"""Universal gas constant R* [J/(kmol K)] as the US76 standard defines it (US76 Table 2). It
differs from :data:`GAS_CONSTANT` by 1.7e-5 relative; the standard's tables are computed with it."""
M0_US76 = 28.9644
"""Sea-level mean molecular weight of air M0 [kg/kmol] (US76 Table 2)."""
R_AIR = R_STAR_US76 / M0_US76
"""Specific gas constant of air R = R*/M0 = 287.053072 J/(kg K) (US76 Table 2 values). The
freestream states come from the US76 tables, so the inlet, the external aerodynamics and the
aeroheating use the same value. (The often-quoted 287.05287 is ISO 2533's R*/28.96442.)"""
GAMMA_AIR = 1.4
"""Ratio of specific heats of calorically perfect air (the value US76 eq. 50 uses for the speed
of sound; diatomic gas with frozen vibration, 7/5)."""
CP_AIR = GAMMA_AIR * R_AIR / (GAMMA_AIR - 1.0)
"""Specific heat at constant pressure of calorically perfect air c_p = gamma R / (gamma - 1) =
1004.686 J/(kg K), derived from :data:`GAMMA_AIR` and :data:`R_AIR` (not an independent datum)."""

"""The shared physical constants agree with their defining relations and published values."""

import math

import pytest

from astpe_mdao import constants as c


def test_molar_gas_constant_is_avogadro_times_boltzmann():
    # CODATA 2018: R = N_A k exactly (both defining constants of the SI since 2019).
    assert c.GAS_CONSTANT == pytest.approx(c.N_AVOGADRO * c.K_BOLTZMANN, rel=1e-15)


def test_stefan_boltzmann_from_the_defining_constants():
    # sigma = 2 pi^5 k^4 / (15 h^3 c^2), h = 6.62607015e-34 J s, c = 299792458 m/s (exact, SI
    # 2019); the module quotes it to 10 significant digits.
    h, c0 = 6.62607015e-34, 299792458.0
    sigma = 2.0 * math.pi**5 * c.K_BOLTZMANN**4 / (15.0 * h**3 * c0**2)
    assert c.SIGMA_SB == pytest.approx(sigma, rel=1e-9)


def test_air_gas_constant_reproduces_the_us76_sea_level_density():
    # US76 Table 1 at 0 m: rho = 1.2250 kg/m^3 (5 digits) from p = 101325 Pa, T = 288.15 K; the
    # speed of sound 340.294 m/s (6 digits).
    assert 101325.0 / (c.R_AIR * 288.15) == pytest.approx(1.2250, abs=5e-5)
    assert math.sqrt(c.GAMMA_AIR * c.R_AIR * 288.15) == pytest.approx(340.294, abs=5e-4)
    assert c.R_AIR == pytest.approx(8314.32 / 28.9644, rel=1e-15)


def test_cp_is_derived_from_gamma_and_r():
    assert c.CP_AIR - c.CP_AIR / c.GAMMA_AIR == pytest.approx(c.R_AIR, rel=1e-14)

"""The inlet-combustor gas interface (astpe_mdao.propulsion.combustor.air_frozen_mach)."""

import numpy as np
import pytest

from astpe_mdao.propulsion.combustor import air_frozen_mach


def test_cold_air_is_the_perfect_gas():
    """At 300 K the mechanism's air has gamma 1.3992 (the NASA-7 fits of N2 and O2) and R 288.19
    J/(kg K) (argon counted as N2, air_mass_fractions), against the inlet's 1.4 and 287.05:
    the Mach numbers differ by the square root of the ratio of gamma R (2e-3)."""
    u = 2.0 * np.sqrt(1.4 * 287.05 * 300.0)
    m = air_frozen_mach("kundu_jeta.yaml", u, 300.0)
    assert m == pytest.approx(2.0 * np.sqrt(1.4 * 287.05 / (1.3992 * 288.19)), rel=1e-4)


def test_hot_air_has_a_lower_gamma():
    """At 1200 K vibration lowers gamma (about 1.33 for air, Anderson, Modern Compressible
    Flow, 3rd ed., fig. 16.9): the same speed is a higher frozen Mach number than with 1.4."""
    a14 = np.sqrt(1.4 * 287.05 * 1200.0)
    m = air_frozen_mach("kundu_jeta.yaml", 2.0 * a14, 1200.0)
    assert 2.0 * np.sqrt(1.4 / 1.34) < m < 2.0 * np.sqrt(1.4 / 1.31)
    h = 1e-30
    d_cs = np.imag(air_frozen_mach("kundu_jeta.yaml", 2.0 * a14, 1200.0 + 1j * h)) / h
    d_fd = (air_frozen_mach("kundu_jeta.yaml", 2.0 * a14, 1200.0 + 1e-3)
            - air_frozen_mach("kundu_jeta.yaml", 2.0 * a14, 1200.0 - 1e-3)) / 2e-3
    assert d_cs == pytest.approx(d_fd, rel=1e-7)

"""Tests of the US Standard Atmosphere 1976 (astpe_mdao.atmosphere.us76).

Oracle: reference/atmosphere_thermal_structure.md section 1.1 (layer bases computed with
``ambiance`` 1.3.1 and ``ussa1976`` 0.3.4, agreeing to 1e-5, and the published USSA76 layer-base
pressures), NASA-TM-X-74335 (USSA76) Tables 4 and 8.
"""

import numpy as np
import pytest

from astpe_mdao.atmosphere import geometric_altitude, geopotential_altitude, us76
from astpe_mdao.atmosphere.us76 import LAYER_H, MM0_Z, Z_MAX
from astpe_mdao.errors import AtmosphereRangeError

# (H geopotential km, z geometric m, T, p, rho, a): reference section 1.1 table
LAYER_ROWS = [
    (0.0, 0.0, 288.150, 101325.0, 1.22500, 340.294),
    (11.0, 11019.07, 216.650, 22632.0, 0.363918, 295.070),
    (20.0, 20063.12, 216.650, 5474.87, 0.0880347, 295.070),
    (32.0, 32161.90, 228.650, 868.015, 0.0132250, 303.131),
    (47.0, 47350.09, 270.650, 110.906, 1.42753e-3, 329.799),
    (51.0, 51412.48, 270.650, 66.9384, 8.61600e-4, 329.799),
    (71.0, 71801.97, 214.650, 3.95639, 6.42105e-5, 293.704),
]
PUBLISHED_BASE_P = [101325.0, 22632.06, 5474.889, 868.0187, 110.9063, 66.93887, 3.956420, 0.3733836]
ALL_BASES_KM = [0.0, 11.0, 20.0, 32.0, 47.0, 51.0, 71.0, 84.852]


def rel(a, b):
    return np.abs(np.asarray(a) / np.asarray(b) - 1.0)


@pytest.mark.parametrize("row", LAYER_ROWS, ids=[f"H={r[0]}km" for r in LAYER_ROWS])
def test_layer_base_rows(row):
    """Layer-base T, p, rho, a against reference section 1.1 (ambiance/ussa1976, 1e-5)."""
    h_km, z, T, p, rho, a = row
    z_exact = geometric_altitude(h_km * 1e3)
    assert z_exact == pytest.approx(z, abs=0.01)
    s = us76(z_exact)
    assert rel(s.T, T) < 1e-5
    assert rel(s.p, p) < 1e-5
    assert rel(s.rho, rho) < 1e-5
    assert rel(s.a, a) < 1e-5
    assert s.H == pytest.approx(h_km * 1e3, abs=1e-6)


def test_published_base_pressures():
    """Published USSA76 layer-base pressures (reference section 1.1 [V]) to 1e-6."""
    s = us76(geometric_altitude(np.array(ALL_BASES_KM) * 1e3))
    assert np.all(rel(s.p, PUBLISHED_BASE_P) < 1e-6)


def test_86km_row_and_kinetic_temperature():
    """86 km geometric: T_M = 186.946 K, kinetic T = 186.87 K (USSA76 Table 8 M/M0 = 0.999579).

    Reference section 1.1 row 84.852 (from ussa1976 0.3.4 only; ambiance stops at 81 km):
    p = 0.373376, rho = 6.95775e-6 agree to 1.2e-5 here, against 0.37338 Pa and 6.958e-6 kg/m^3
    printed in USSA76 itself, so the tolerance is 2e-5 for p and rho. a uses T_M (USSA76 eq. 50).
    """
    s = us76(86000.0)
    assert s.T_M == pytest.approx(186.946, abs=1e-3)
    assert s.T == pytest.approx(186.87, abs=5e-3)
    assert s.T == pytest.approx(186.946 * 0.999579, abs=1e-3)
    assert rel(s.p, 0.373376) < 2e-5
    assert rel(s.rho, 6.95775e-6) < 2e-5
    assert rel(s.a, 274.096) < 1e-5


def test_molecular_weight_correction_below_80km_is_one():
    """Kinetic T equals T_M below 80 km geometric (USSA76 Table 8 starts at M/M0 = 1 at 80 km)."""
    z = np.linspace(-5000.0, 80000.0, 200)
    s = us76(z)
    np.testing.assert_array_equal(s.T, s.T_M)


def test_sea_level_viscosity():
    """Sea-level Sutherland viscosity 1.7894e-5 Pa s (reference section 1.1, ambiance)."""
    assert us76(0.0).mu == pytest.approx(1.7894e-5, rel=1e-4)


def test_geopotential_round_trip():
    """z -> H -> z round trip (USSA76 eq. 18), including complex inputs."""
    z = np.linspace(-5000.0, 86000.0, 101)
    np.testing.assert_allclose(geometric_altitude(geopotential_altitude(z)), z, rtol=0, atol=1e-8)
    H = geopotential_altitude(86000.0)
    assert H == pytest.approx(84852.05, abs=0.01)
    zc = 40000.0 + 1e-30j
    assert np.imag(geometric_altitude(geopotential_altitude(zc))) == pytest.approx(1e-30, rel=1e-12)


@pytest.mark.parametrize("h_base", LAYER_H[1:].tolist())
def test_continuity_at_layer_boundaries(h_base):
    """T, p, rho, a, mu continuous across each USSA76 Table 4 layer boundary."""
    zb = geometric_altitude(h_base)
    lo, hi = us76(zb - 1e-6), us76(zb + 1e-6)
    for f in ("T", "p", "rho", "a", "mu"):
        assert rel(getattr(hi, f), getattr(lo, f)) < 1e-9, f


def test_continuity_in_table8_segments():
    """T continuous across the USSA76 Table 8 nodes (80 to 86 km, every 0.5 km)."""
    for zb in MM0_Z[1:-1]:
        lo, hi = us76(zb - 1e-6), us76(zb + 1e-6)
        assert rel(hi.T, lo.T) < 1e-9


def _cs_altitudes():
    """Three altitudes inside each layer and inside a Table 8 segment (away from kinks)."""
    zb = geometric_altitude(LAYER_H).tolist() + [80000.0]
    zt = zb[1:] + [Z_MAX]
    pts = []
    for a, b in zip(zb, zt, strict=True):
        pts += [a + f * (b - a) for f in (0.17, 0.45, 0.83)]
    pts += [80250.0, 83100.0, 85800.0, -3000.0]
    return pts


@pytest.mark.parametrize("z", _cs_altitudes())
def test_complex_step_matches_central_difference(z):
    """Complex-step derivative vs central difference of the real function (DESIGN.md section 4).

    h = 1e-30 (complex step), 0.1 m (central difference, truncation ~(0.1/6000)^2 ~ 3e-10).
    """
    hc, hd = 1e-30, 0.1
    cs = us76(z + 1j * hc)
    up, dn = us76(z + hd), us76(z - hd)
    for f in ("T", "p", "rho", "a", "mu"):
        d_cs = np.imag(getattr(cs, f)) / hc
        d_fd = (getattr(up, f) - getattr(dn, f)) / (2 * hd)
        scale = np.abs(getattr(cs, f).real) / 1e4  # a derivative scale, per 10 km
        assert abs(d_cs - d_fd) <= 1e-7 * max(abs(d_fd), scale), (f, d_cs, d_fd)
        assert getattr(cs, f).real == pytest.approx(getattr(us76(z), f), rel=1e-13)


def test_vectorised_shapes():
    """Array input returns arrays of the same shape; scalar input returns scalars."""
    z = np.linspace(0.0, 80000.0, 12).reshape(3, 4)
    s = us76(z)
    assert s.p.shape == (3, 4) and s.mu.shape == (3, 4)
    assert np.ndim(us76(1000.0).T) == 0
    np.testing.assert_allclose(s.p.ravel(), [us76(v).p for v in z.ravel()], rtol=1e-15)


@pytest.mark.parametrize("z", [-5001.0, 86000.5, 120000.0, np.nan])
def test_out_of_range(z):
    """Outside -5 to 86 km (or NaN) raises AtmosphereRangeError naming altitude and range."""
    with pytest.raises(AtmosphereRangeError) as err:
        us76(np.array([1000.0, z]))
    msg = str(err.value)
    assert "-5000" in msg and "86000" in msg
    if np.isfinite(z):
        assert repr(float(z)) in msg or f"{z}" in msg

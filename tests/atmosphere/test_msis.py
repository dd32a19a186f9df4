"""Tests of NRLMSISE-00 through pymsis and of the combined atmosphere (astpe_mdao.atmosphere).

Oracles: the official NRLMSISE-00 C-distribution test cases (``nrlmsise-00_test.c``; reference
section 1.5a), and the continuity/derivative requirements of DESIGN.md section 4.
"""

import socket
import urllib.request

import numpy as np
import pytest

import astpe_mdao.atmosphere.nrlmsise as nrl
from astpe_mdao.atmosphere import atmosphere, msis00, us76
from astpe_mdao.errors import AtmosphereRangeError

# Official case 1 (reference section 1.5a): doy 172, sec 29000 UT, lat 60, f107 = f107a = 150,
# ap = 4. The C test forces lst = 16 while keeping g_long = -70; pymsis derives lst from
# longitude and UT (lst = sec/3600 + lon/15), so lon is chosen to make lst = 16.
CASE_DATE = "2001-06-21T08:03:20"  # doy 172 of a non-leap year, 29000 s UT
CASE_LON = 15.0 * (16.0 - 29000.0 / 3600.0)  # = 119.1667 deg, lst = 16 h
CASE = {"f107": 150.0, "f107a": 150.0, "ap": 4.0, "date": CASE_DATE, "lat": 60.0, "lon": CASE_LON}


@pytest.fixture
def no_network(monkeypatch):
    """Make every network path raise: urllib, pymsis's space-weather download, sockets."""

    def refuse(*args, **kwargs):
        raise AssertionError("network access attempted")

    import pymsis.msis
    import pymsis.utils

    monkeypatch.setattr(urllib.request, "urlopen", refuse)
    monkeypatch.setattr(urllib.request, "urlretrieve", refuse)
    monkeypatch.setattr(socket.socket, "connect", refuse)
    monkeypatch.setattr(pymsis.utils, "get_f107_ap", refuse)
    if hasattr(pymsis.msis, "get_f107_ap"):
        monkeypatch.setattr(pymsis.msis, "get_f107_ap", refuse)
    nrl._blend_coefficients.cache_clear()
    yield
    nrl._blend_coefficients.cache_clear()


def test_case_lon_gives_lst_16():
    """lst = sec/3600 + lon/15 = 16 h at sec = 29000 (NRLMSISE-00 local solar time)."""
    assert 29000.0 / 3600.0 + CASE_LON / 15.0 == pytest.approx(16.0, abs=1e-12)


@pytest.mark.parametrize(
    ("alt_km", "rho_gcc", "tol"),
    [(400.0, 4.074714e-15, 3e-2), (100.0, 3.584426e-10, 1.5e-2)],
    ids=["case1-400km", "case4-100km"],
)
def test_official_cases(no_network, alt_km, rho_gcc, tol):
    """Official NRLMSISE-00 test cases 1 (400 km) and 4 (100 km), total mass density in g/cm^3.

    Source: nrlmsise-00_test.c (reference section 1.5a). With lon = 119.17 (lst = 16) pymsis
    version=0 gives, measured: case 1 +2.23e-2 relative, case 4 -1.01e-2. The official run keeps
    g_long = -70 in the longitude-dependent (non-migrating) terms while forcing lst = 16; pymsis
    cannot decouple the two, so those terms are evaluated at 119.17 deg instead. The tolerances
    3e-2 (case 1) and 1.5e-2 (case 4) cover exactly that residual. Case 4's T(100 km) = 206.8878 K
    is reproduced to 1e-6 (the longitude terms do not reach the temperature there).
    """
    d = msis00(alt_km * 1e3, **CASE)
    rho = d["rho"] * 1e-3  # kg/m^3 -> g/cm^3
    assert abs(rho / rho_gcc - 1.0) < tol
    if alt_km == 100.0:
        assert d["T"] == pytest.approx(206.8878, rel=1e-6)


def test_pressure_from_number_density(no_network):
    """p = n k T and a = sqrt(gamma R* T / M) with M the MSIS mean molecular weight."""
    d = msis00(200e3)
    assert d["p"] == pytest.approx(d["n"] * 1.380649e-23 * d["T"], rel=1e-12)
    s = atmosphere(600e3)
    m_mean = s.rho * 6.02214076e26 / msis00(600e3)["n"]  # kg/kmol, uncorrected n
    assert 10.0 < m_mean < 20.0  # O-dominated at 600 km
    assert s.a == pytest.approx(np.sqrt(1.4 * s.p / s.rho), rel=1e-14)


def test_no_network_through_atmosphere(no_network):
    """The combined model never reaches the network (F10.7, F10.7a and Ap are always passed)."""
    s = atmosphere(np.array([50e3, 90e3, 300e3]) + 1e-30j, f107=70.0, f107a=80.0, ap=15.0)
    assert np.all(np.isfinite(s.rho))


def test_handoff_continuity_at_86km(no_network):
    """Value from below (USSA76) equals value from above (blended MSIS) at 86 km to 1e-9."""
    lo = atmosphere(86000.0)
    hi = atmosphere(86000.0 + 1e-6)
    ref = us76(86000.0)
    for f in ("T", "p", "rho", "a", "mu", "T_M"):
        assert getattr(lo, f) == pytest.approx(getattr(ref, f), rel=1e-14)
        assert getattr(hi, f) == pytest.approx(getattr(lo, f), rel=1e-9), f


def test_handoff_slope_continuity(no_network):
    """Slopes match across 86 km (blend c1 term): complex-step slopes 1 m either side."""
    lo = atmosphere(86000.0 - 1.0 + 1e-30j)
    hi = atmosphere(86000.0 + 1.0 + 1e-30j)
    for f in ("T", "p", "rho", "a", "mu"):
        d_lo, d_hi = np.imag(getattr(lo, f)), np.imag(getattr(hi, f))
        # 2 m of curvature of ln p (1 / H^2 ~ 1/6 km^2) explains up to ~4e-4
        assert d_hi / d_lo == pytest.approx(1.0, abs=1e-3), f


def test_correction_relaxes_to_msis(no_network):
    """Far above 86 km the correction tends to 1: blended values equal raw MSIS (L = 15 km)."""
    z = 500e3
    s, d = atmosphere(z), msis00(z)
    assert s.rho == pytest.approx(d["rho"], rel=1e-9)
    assert s.T == pytest.approx(d["T"], rel=1e-9)


@pytest.mark.parametrize("z", [86500.0, 95e3, 120e3, 200e3, 400e3])
def test_complex_step_above_86km(no_network, z):
    """Complex-step (FD of pymsis inside, 50 m) vs central difference (100 m) of the real model.

    pymsis is float32: both derivatives carry ~1e-4 noise (measured up to 9e-4 for a), hence the
    2e-3 relative tolerance. T and mu are checked below 200 km only (T is nearly isothermal and
    float32-quantised higher up, where its slope is noise).
    """
    hd = 100.0
    cs = atmosphere(z + 1e-30j)
    up, dn = atmosphere(z + hd), atmosphere(z - hd)
    fields = ("T", "p", "rho", "a", "mu") if z < 200e3 else ("p", "rho", "a")
    for f in fields:
        d_cs = np.imag(getattr(cs, f)) / 1e-30
        d_fd = (getattr(up, f) - getattr(dn, f)) / (2 * hd)
        assert d_cs == pytest.approx(d_fd, rel=2e-3), f
        assert np.real(getattr(cs, f)) == pytest.approx(getattr(atmosphere(z), f), rel=1e-12)


def test_mixed_array_and_shape(no_network):
    """Arrays spanning both models keep their shape and match the scalar calls."""
    z = np.array([[0.0, 50e3], [86e3, 150e3]])
    s = atmosphere(z)
    assert s.p.shape == (2, 2)
    for idx in np.ndindex(z.shape):
        assert s.p[idx] == pytest.approx(atmosphere(z[idx]).p, rel=1e-14)
    np.testing.assert_allclose(s.p[0], us76(z[0]).p, rtol=1e-14)


@pytest.mark.parametrize("z", [-6000.0, 1000.5e3, np.nan])
def test_out_of_range(z):
    """Outside -5 to 1000 km raises AtmosphereRangeError naming the allowed range."""
    with pytest.raises(AtmosphereRangeError, match=r"\[-5000, 1e\+06\] m"):
        atmosphere(z)

"""Tests of the OpenMDAO Atmosphere component (astpe_mdao.components.atmosphere).

Oracles: the physics function it wraps (USSA76, NASA-TM-X-74335, tested in tests/atmosphere), and
DESIGN.md section 4: cs partials checked against central finite differences.
"""

import numpy as np
import openmdao.api as om
import pytest

from astpe_mdao.atmosphere import atmosphere, us76
from astpe_mdao.components.atmosphere import Atmosphere

OUT = {"p_inf": "p", "T_inf": "T", "rho_inf": "rho", "a_inf": "a", "mu_inf": "mu"}


def make_problem(altitudes, **options):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("atm", Atmosphere(num_nodes=len(altitudes), **options), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("altitude", np.asarray(altitudes, dtype=float), units="m")
    prob.run_model()
    return prob


def test_values_and_partials_below_86km(assert_partials):
    """5 nodes over 0-80 km: outputs equal us76 (USSA76); cs partials vs central FD (1 m step).

    Central-difference truncation with a 1 m step is ~(1/6000)^2 ~ 3e-8 relative (the scale
    height is ~6 km), below rtol 1e-6; USSA76 is closed-form (the default noise).
    """
    z = np.array([500.0, 15000.0, 30000.0, 55000.0, 78000.0])
    prob = make_problem(z)
    ref = us76(z)
    for name, field in OUT.items():
        np.testing.assert_allclose(prob.get_val(name), getattr(ref, field), rtol=1e-14)
    assert_partials(prob, step=1.0, rtol=1e-6)


def test_partials_above_86km(assert_partials):
    """One node at 120 km (NRLMSISE-00 via pymsis): cs (an FD of float32 MSIS) vs central FD.

    Step 100 m; both sides carry the float32 noise of pymsis (measured ~1e-4), hence rtol 1e-3
    and the noise of two float32 roundings (the cs side is itself a difference of pymsis).
    """
    prob = make_problem([120e3])
    ref = atmosphere(120e3)
    for name, field in OUT.items():
        assert prob.get_val(name)[0] == pytest.approx(getattr(ref, field), rel=1e-14)
    assert_partials(prob, step=100.0, rtol=1e-3, noise=2 * float(np.finfo(np.float32).eps))


def test_options_reach_msis():
    """Space-weather options change the state above 86 km (higher F10.7, denser at 400 km)."""
    quiet = make_problem([400e3], f107=70.0, f107a=70.0, ap=4.0).get_val("rho_inf")[0]
    active = make_problem([400e3], f107=250.0, f107a=250.0, ap=4.0).get_val("rho_inf")[0]
    assert active > 3.0 * quiet


def test_io_metadata():
    """Outputs carry units and descriptions; the input is altitude in m."""
    prob = make_problem([1000.0, 2000.0])
    meta = prob.model.atm.get_io_metadata(metadata_keys=["units", "desc", "shape"])
    assert meta["altitude"]["units"] == "m" and meta["altitude"]["shape"] == (2,)
    units = {"p_inf": "Pa", "T_inf": "K", "rho_inf": "kg/m**3", "a_inf": "m/s", "mu_inf": "Pa*s"}
    for name, u in units.items():
        assert meta[name]["units"] in (u, "degK" if u == "K" else u) and meta[name]["desc"]

"""Issue 4, validation item 6: complex-step derivatives through the reacting combustor solve.

The derivatives of the exit state with respect to the entry temperature and pressure, the
equivalence ratio and the area ratio, by complex step through the whole Rosenbrock march (at the
default tolerance rtol = 1e-6), agree with central differences of tightly converged real solves
(rtol = 1e-10, relative step 1e-3, so the differences' truncation error ~1e-6 dominates their
integration noise). The comparison is in the natural scale of each derivative: the change of an
output, relative to the output, per unit relative change of the input.

A 9-species H2-air burning duct keeps it affordable; the chemistry is as stiff as in the Jet-A
case (ignition right after the injector).
"""

import numpy as np
import pytest

from astpe_mdao.propulsion.combustor import CombustorSpec, run_combustor

SPEC = CombustorSpec(mechanism="jachimowski_h2air_9sp.yaml", fuel="H2", constant_length=0.2,
                     expanding_length=0.3, injector_x=0.02, mixing_length=0.2)
BASE = dict(p_in=1e5, T_in=1200.0, M_in=2.5, phi=0.4, area_ratio=1.5)


def outputs(r):
    e = r.exit
    return np.array([e["T"], e["p"], e["u"], e["stream_thrust"], r.combustion_efficiency])


@pytest.fixture(scope="module")
def base():
    r = run_combustor(SPEC, *BASE.values(), rtol=1e-6, n_out=11)
    assert r.status == "burning"
    return outputs(r)


@pytest.mark.parametrize("name", ["T_in", "p_in", "phi", "area_ratio"])
def test_complex_step_matches_central_differences(base, name):
    a = dict(BASE)
    a[name] = a[name] + 1e-30j
    r = run_combustor(SPEC, *a.values(), rtol=1e-6, n_out=11)
    d_cs = outputs(r).imag / 1e-30
    assert np.allclose(outputs(r).real, base, rtol=1e-5)  # the real part is the real solve's
    h = 1e-3 * BASE[name]
    up, dn = dict(BASE), dict(BASE)
    up[name] += h
    dn[name] -= h
    d_fd = (outputs(run_combustor(SPEC, *up.values(), rtol=1e-10, n_out=11))
            - outputs(run_combustor(SPEC, *dn.values(), rtol=1e-10, n_out=11))) / (2 * h)
    scale = BASE[name] / np.abs(base)  # d ln(out) / d ln(x)
    assert np.all(np.abs(d_cs * scale) > 5e-4)  # every output responds: the test can fail
    np.testing.assert_allclose(d_cs * scale, d_fd * scale, rtol=0, atol=3e-5)


@pytest.mark.parametrize("field", ["constant_length", "expanding_length", "injector_x", "width",
                                   "entry_height", "fuel_T", "fuel_speed"])
def test_geometry_and_injection_derivatives(base, field):
    """The duct stations, the injector station and the injectant state carry a complex step
    too (the breaks of the piecewise march move with them). Measured: 2e-8 of the output per
    relative change."""
    from dataclasses import replace

    v = getattr(SPEC, field)
    r = run_combustor(replace(SPEC, **{field: v + 1e-30j}), *BASE.values(), n_out=11)
    d_cs = outputs(r).imag / 1e-30
    h = 1e-3 * v
    up = outputs(run_combustor(replace(SPEC, **{field: v + h}), *BASE.values(), rtol=1e-10,
                               n_out=11))
    dn = outputs(run_combustor(replace(SPEC, **{field: v - h}), *BASE.values(), rtol=1e-10,
                               n_out=11))
    scale = v / np.abs(base)
    assert np.max(np.abs(d_cs) * scale) > 1e-3
    np.testing.assert_allclose(d_cs * scale, (up - dn) / (2 * h) * scale, rtol=0, atol=1e-6)


@pytest.mark.parametrize("name", ["p_in", "T_in", "M_in", "phi"])
def test_complex_step_is_step_independent(name):
    """The complex-step derivatives of the exit state do not depend on the step h.

    The imaginary parts are a linear recurrence in h, so Im(out) / h must agree between
    h = 1e-10, 1e-20 and 1e-30 to O(h^2) and rounding. They did not (1.8e-9 relative for
    p_in): the integrator's f_t = df/dsigma was a one-sided difference with step sqrt(eps),
    which rounds its imaginary part to ~1e-8 relative, differently for every h. f_t is now exact
    (``combustor_kernels.flow_jacobian``). Measured after the fix: 3e-12 (these outputs at
    this case; 3e-13 on cases/sem_baseline.toml's combustor)."""
    ds = []
    for h in (1e-10, 1e-20, 1e-30):
        a = dict(BASE)
        a[name] = a[name] * (1.0 + 1j * h)
        r = run_combustor(SPEC, *a.values(), rtol=1e-6, n_out=11)
        e = r.exit
        ds.append(np.array([e["p"], e["T"], e["mach"], e["u"], e["stream_thrust"]]).imag / h)
    ds = np.array(ds)
    spread = np.max(np.abs(ds - ds[-1]) / np.abs(ds[-1]))
    assert spread < 3e-11, spread

"""The compiled combustor RHS and Jacobian (propulsion/combustor_kernels.py) equal the numpy
reference functions of propulsion/combustor.py to rounding, in real and complex arithmetic, and a
whole solve gives the same result either way."""

import numpy as np
import pytest

from astpe_mdao.chemistry.compiled import kernel_data
from astpe_mdao.chemistry.mechanism import load_mechanism
from astpe_mdao.propulsion import combustor_kernels as ck
from astpe_mdao.propulsion.combustor import (
    Duct,
    MassAddition,
    MixtureGas,
    Walls,
    _injectant_h0,
    combustor_jacobian,
    rhs,
)
from astpe_mdao.propulsion.mixing import profile


@pytest.fixture(scope="module", params=["jachimowski_h2air_9sp.yaml", "kundu_jeta.yaml"])
def case(request):
    mech = load_mechanism(request.param)
    gas = MixtureGas(mech)
    K = mech.n_species
    rng = np.random.default_rng(4)
    Y = rng.random(K) + 1e-3
    Y /= Y.sum()
    Yf = np.zeros(K)
    Yf[0] = 1.0
    y = np.concatenate([[0.25, 1400.0, 1700.0], Y])
    duct = Duct(np.array([0.0, 1.0]), np.array([0.05, 0.08]), 0.1)
    add = MassAddition.with_profile(0.1, 0.5, 0.02, Yf, 300.0, 800.0, profile("rogers"))
    add = add.on_piece(0.5)
    walls = Walls(cf=0.003, T_wall=900.0)
    return gas, y, duct, add, walls


def _kernel_args(x, gas, duct, add, walls, dt):
    A, dA, P = duct.geometry(x)
    mech = gas.mech
    return (dt(A), dt(dA), dt(P), np.array([add.rate(x)], dt), np.array([add.u_axial], dt),
            np.array([_injectant_h0(add, gas)], dt), np.array([add.Y], dt), dt(walls.cf),
            dt(walls.T_wall), dt(walls.Pr), True, False, kernel_data(mech),
            np.asarray(mech.molecular_weights, float), gas.c_min)


def test_rhs_and_jacobian_equal_the_numpy_functions(case):
    gas, y, duct, add, walls = case
    x = 0.4
    f = ck.rhs(y, *_kernel_args(x, gas, duct, add, walls, float))
    f_ref = rhs(x, y, gas, duct, (add,), walls)
    np.testing.assert_allclose(f, f_ref, rtol=1e-11, atol=1e-13 * np.abs(f_ref).max())
    J = ck.jacobian(y, *_kernel_args(x, gas, duct, add, walls, float), False)
    J_ref = combustor_jacobian(x, y, gas, duct, (add,), walls)
    scale = np.abs(J_ref).max(axis=1, keepdims=True)
    assert np.all(np.abs(J - J_ref) <= 1e-9 * scale)


def test_complex_run_carries_the_perturbation(case):
    """Complex state: the RHS's imaginary part is its directional derivative, and the complex
    run's (central-difference) Jacobian has the real one as its real part and the derivative of
    J along the perturbation as its imaginary part."""
    gas, y, duct, add, walls = case
    x, h = 0.4, 1e-30
    v = np.zeros_like(y)
    v[2] = 1.0  # perturb T
    args_c = _kernel_args(x, gas, duct, add, walls, complex)
    f_c = ck.rhs(y + 1j * h * v, *args_c)
    J = ck.jacobian(y, *_kernel_args(x, gas, duct, add, walls, float), False)
    np.testing.assert_allclose(f_c.imag / h, J @ v, rtol=1e-8, atol=1e-8 * np.abs(J @ v).max())
    J_c = ck.jacobian(y + 1j * h * v, *args_c, True)
    scale = np.abs(J).max(axis=1, keepdims=True)
    assert np.all(np.abs(J_c.real - J) <= 1e-7 * scale)
    dT = 1e-3
    up = ck.jacobian(y + dT * v, *_kernel_args(x, gas, duct, add, walls, float), False)
    dn = ck.jacobian(y - dT * v, *_kernel_args(x, gas, duct, add, walls, float), False)
    dJ = (up - dn) / (2 * dT)
    sc = np.abs(dJ).max(axis=1, keepdims=True) + 1e-300
    assert np.all(np.abs(J_c.imag / h - dJ) <= 1e-4 * sc)


def test_frozen_mach_equals_the_numpy_function(case):
    from astpe_mdao.propulsion.combustor import frozen_mach

    gas, y, *_ = case
    kd = kernel_data(gas.mech)
    m = ck.frozen_mach(y, kd[0], kd[1], kd[2], np.asarray(gas.mech.molecular_weights, float))
    assert m == pytest.approx(frozen_mach(y, gas), rel=1e-13)


def test_solve_is_the_same_with_the_numpy_functions():
    from astpe_mdao.propulsion.combustor import CombustorSpec, run_combustor

    spec = CombustorSpec(mechanism="jachimowski_h2air_9sp.yaml", fuel="H2", constant_length=0.2,
                         expanding_length=0.3, injector_x=0.02, mixing_length=0.2)
    r = run_combustor(spec, 1e5, 1200.0, 2.5, 0.4, 1.5, n_out=11)
    import astpe_mdao.propulsion.combustor as cb

    orig = cb.solve_combustor
    try:
        cb.solve_combustor = lambda *a, **k: orig(*a, **k, numpy_only=True)
        r2 = run_combustor(spec, 1e5, 1200.0, 2.5, 0.4, 1.5, n_out=11)
    finally:
        cb.solve_combustor = orig
    assert r.n_steps == r2.n_steps
    for k in ("T", "p", "u", "stream_thrust"):
        assert r.exit[k] == pytest.approx(r2.exit[k], rel=1e-9)

"""Complex-step helpers (astpe_mdao.numerics.csmath)."""

import numpy as np
import pytest

from astpe_mdao.numerics.csmath import scalar_root


def test_scalar_root_real_and_its_complex_step():
    # x^3 - a = 0: root a^(1/3), d root / d a = a^(-2/3) / 3
    a = 2.5
    r = scalar_root(lambda x: x**3 - a, 1.0, 1.1)
    assert isinstance(r, float)
    assert r == pytest.approx(a ** (1 / 3), rel=1e-14)
    for h in (1e-10, 1e-20, 1e-30):
        rc = scalar_root(lambda x, h=h: x**3 - (a + 1j * h), 1.0, 1.1)
        assert np.imag(rc) / h == pytest.approx(a ** (-2 / 3) / 3, rel=1e-13)
        assert np.real(rc) == pytest.approx(a ** (1 / 3), rel=1e-14)


def test_scalar_root_reports_failure():
    with pytest.raises(ArithmeticError):
        scalar_root(lambda x: np.exp(x) + 1.0, 0.0, 1.0, maxiter=5)


def test_scalar_root_flat_function_is_an_error():
    with pytest.raises(ArithmeticError, match="slope vanished"):
        scalar_root(lambda x: 1.0 + 0.0 * x, 0.0, 1.0)

"""The fast Taylor-Maccoll path (DOP853 shooting + Newton) agrees with the robust one.

Both solve the same conical-flow problem (Taylor and Maccoll 1933; Anderson, Modern Compressible
Flow, section 10.4) with independent integrators and root finders, so their agreement checks
each: the robust path is the fallback whenever the fast path does not converge.
"""

import numpy as np
import pytest

from astpe_mdao.gasdynamics import max_cone_angle
from astpe_mdao.gasdynamics.cones import _fast_solve, _solve_slow


def _cones():
    mach = np.repeat([1.5, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0], 5)
    frac = np.tile([0.05, 0.3, 0.6, 0.85, 0.95], 7)
    return mach, frac * max_cone_angle(mach), np.full(mach.size, 1.4)


def test_fast_path_converges_and_matches_the_robust_path():
    m, c, g = _cones()
    _, beta_fast, _, _, _, _, ok = _fast_solve(m, c, g)
    assert ok.all()
    beta_slow, _ = _solve_slow(m, c, g, 1e-12, 10)
    assert beta_fast == pytest.approx(beta_slow, abs=1e-9)


def test_robust_path_converges_the_complex_part():
    m, c, g = _cones()
    h = 1e-30
    b, _ = _solve_slow(m + 1j * h, c, g, 1e-12, 10)
    bp, _ = _solve_slow(m * (1 + 1e-6), c, g, 1e-12, 10)
    bm, _ = _solve_slow(m * (1 - 1e-6), c, g, 1e-12, 10)
    fd = (bp - bm) / (2e-6 * m)
    assert np.imag(b) / h == pytest.approx(fd, rel=1e-4, abs=1e-9)

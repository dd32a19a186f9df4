"""Mixing profiles (astpe_mdao.propulsion.mixing): the properties the reconstruction guarantees.

The reconstructed Rogers form (waverider_and_mixing.md section 2.3) is tested only for its
derived properties, not for published numbers (none could be retrieved): eta(0) = 0, monotone,
the cap at s = 0.7823, eta_raw(1) = 1.091. The Northam-Anderson law is tested at the values the
reference tabulates (0.483 / 0.605 / 0.798 / 0.888 / 0.971 at s = 0.05 / 0.1 / 0.3 / 0.5 / 0.8).
"""

import numpy as np
import pytest

from astpe_mdao.propulsion import mixing


def test_rogers_properties():
    s = np.linspace(1e-6, 1.0, 2001)
    eta, slope = mixing.rogers(s)
    assert mixing.rogers(0.0)[0] == 0.0
    assert np.all(np.diff(eta) >= 0)
    assert mixing.S_CAP == pytest.approx(0.7823, abs=1e-4)
    assert mixing._rogers_raw(1.0) == pytest.approx(1.0906, abs=1e-4)
    assert np.all(eta <= 1.0) and eta[-1] == 1.0
    # The slope is the derivative of the profile (central differences) away from the cap.
    m = (s > 0.05) & (s < 0.77)
    fd = np.gradient(eta, s)
    assert np.allclose(slope[m][5:-5], fd[m][5:-5], rtol=1e-4)


def test_northam_anderson_values():
    s = np.array([0.05, 0.1, 0.3, 0.5, 0.8])
    eta, _ = mixing.northam_anderson(s, 0.5 * np.pi)
    assert eta == pytest.approx([0.483, 0.605, 0.798, 0.888, 0.971], abs=1e-3)
    eta0, d0 = mixing.northam_anderson(s, 0.0)
    assert eta0 == pytest.approx(s) and d0 == pytest.approx(np.ones(5))
    mid, _ = mixing.northam_anderson(s, 0.25 * np.pi)
    assert mid == pytest.approx(0.5 * (eta + eta0))


@pytest.mark.parametrize("fun", [mixing.rogers, lambda s: mixing.northam_anderson(s, 1.0)])
def test_complex_step(fun):
    for s0 in (0.05, 0.4, 0.7):
        cs = np.imag(fun(s0 + 1e-30j)[0]) / 1e-30
        assert cs == pytest.approx(fun(s0)[1], rel=1e-10)


@pytest.mark.parametrize("name,angle", [("rogers", 0.0), ("northam_anderson", 0.0),
                                        ("northam_anderson", 0.6), ("linear", 0.0)])
def test_profile_pieces_are_the_curve_between_its_kinks(name, angle):
    """Each interval's branch-free slope equals the profile's slope inside the interval, and the
    profile's slope jumps at each listed kink (so the combustor's segment breaks are real)."""
    from astpe_mdao.propulsion.mixing import profile

    prof = profile(name, angle)
    bp = (0.0, *prof.kinks, 1.0)
    for j, (lo, hi) in enumerate(zip(bp[:-1], bp[1:], strict=True)):
        s = lo + (hi - lo) * np.array([0.01, 0.3, 0.7, 0.99])
        np.testing.assert_allclose(prof.slopes[j](s), prof.curve(s)[1], rtol=1e-13, atol=1e-13)
    for j, k in enumerate(prof.kinks):
        left, right = prof.slopes[j](k), prof.slopes[j + 1](k)
        if name == "northam_anderson" and angle == 0.0:
            continue  # the parallel limit: the normal-injection kinks carry zero weight
        assert abs(left - right) > 1e-3

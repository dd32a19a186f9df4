"""Fuel-air mixing profiles for the quasi-1-D combustor (AIAA 2010-1122 eqs. 14-15).

A profile gives the mixed fraction eta(s) of the injected fuel at s = (x - x_inj) / L_mix
(0 at the injector, 1 at the end of the mixing length) and its derivative; the combustor adds
eta_max * mdot_fuel * eta(s) to the reacting stream (eta_max the mixing efficiency, eq. 15).

* ``rogers``: the paper's eq. 14 with the Henry and Anderson constants a = 1.1703,
  b = 0.62925, c = 0.42632, d = 1.4615, f = 0.32655. The printed equation is garbled; the form
  eta = a s^b exp(-c s^d) + f s is the reconstruction of ``../shared/reference/
  waverider_and_mixing.md`` section 2.3 (the only simple form that uses exactly the surviving
  tokens; its first term peaks at s = 1.007, consistent with a fit on [0, 1]). It exceeds 1 for
  s > 0.7823 (eta(1) = 1.091), so it is capped at 1 there. A reconstruction, not the paper's
  verified formula: it is pluggable.
* ``northam_anderson``: the sourced alternative (Northam and Anderson, as restated by two public
  codes in the same reference): eta_0 = s for parallel injection, eta_90 = 1.01 + 0.176 ln s
  (clipped to [0, 1]) for normal injection, linear in the injection angle between them.
* ``linear``: eta = s (the parallel limit alone).

Complex-step safe in s (branches on real parts).

Each profile is also available as a :class:`Profile` (:func:`profile`), which lists its slope
discontinuities ("kinks") in (0, 1) and gives the slope on each interval between them as its own
analytic function. The combustor integrates piecewise between kinks, with the interval's own
formula (so that no step straddles a kink, and the kink's location, which moves with the mixing
length, carries a complex-step perturbation).
"""

from dataclasses import dataclass

import numpy as np

from astpe_mdao.numerics.csmath import cs_where, real

#: Henry and Anderson constants of the Rogers profile as printed in the paper (eq. 14).
ROGERS = {"a": 1.1703, "b": 0.62925, "c": 0.42632, "d": 1.4615, "f": 0.32655}


def _rogers_raw(s):
    k = ROGERS
    return k["a"] * s ** k["b"] * np.exp(-k["c"] * s ** k["d"]) + k["f"] * s


def _rogers_slope(s):
    k = ROGERS
    return (
        k["a"] * s ** (k["b"] - 1.0) * (k["b"] - k["c"] * k["d"] * s ** k["d"])
        * np.exp(-k["c"] * s ** k["d"])
        + k["f"]
    )


def _cap_point():
    """s where the Rogers profile reaches 1 (Newton on the real function; 0.7823)."""
    s = 0.78
    for _ in range(30):
        s -= (_rogers_raw(s) - 1.0) / _rogers_slope(s)
    return s


S_CAP = _cap_point()


#: Below this s the Rogers profile is continued linearly to 0: its s^0.63 law has an infinite
#: slope at the injector, which no integrator can step through (the mass it moves is < 0.4 %).
S_LIN = 1e-4


def rogers(s):
    """Rogers mixed fraction (reconstructed eq. 14) and its slope d eta / ds at s in (0, 1]."""
    s = np.asarray(s)
    pos = real(s) > 0.0
    lin = real(s) < S_LIN
    sc = cs_where(pos & ~lin, s, 0.5 + 0.0 * s)
    cap = real(s) >= S_CAP
    e_lin = _rogers_raw(S_LIN) / S_LIN
    eta = cs_where(cap, 1.0 + 0.0 * s, cs_where(lin, e_lin * s, _rogers_raw(sc)))
    eta = cs_where(pos, eta, 0.0 * s)
    slope = cs_where(lin, e_lin + 0.0 * s, _rogers_slope(sc))
    slope = cs_where(pos & ~cap, slope, 0.0 * s)
    return eta, slope


#: Where the normal-injection log law crosses 0 and 1: s = exp(-1.01/0.176) and exp(-0.01/0.176).
_S0, _S1 = np.exp(-1.01 / 0.176), np.exp(-0.01 / 0.176)


def northam_anderson(s, angle):
    """Northam-Anderson mixed fraction and slope; ``angle`` from the axis (0 parallel, pi/2
    normal)."""
    s = np.asarray(s)
    w = angle / (0.5 * np.pi)
    pos = real(s) > _S0
    full = real(s) >= _S1
    sc = cs_where(pos, s, 1.0 + 0.0 * s)
    e90 = cs_where(pos, cs_where(full, 1.0 + 0.0 * s, 1.01 + 0.176 * np.log(sc)), 0.0 * s)
    d90 = cs_where(pos & ~full, 0.176 / sc, 0.0 * s)
    inside = real(s) < 1.0
    e0 = cs_where(inside, s, 1.0 + 0.0 * s)
    d0 = cs_where(inside, 1.0 + 0.0 * s, 0.0 * s)
    return e0 + w * (e90 - e0), d0 + w * (d90 - d0)


def linear(s):
    """Linear mixing eta = s on [0, 1]."""
    return northam_anderson(s, 0.0)


@dataclass(frozen=True)
class Profile:
    """A mixing profile with its slope discontinuities.

    Attributes
    ----------
    name : str
    curve : callable ``s -> (eta, d eta/ds)``, the whole profile (branches on Re s)
    kinks : tuple of float
        Slope discontinuities strictly inside (0, 1), ascending.
    slopes : tuple of callables ``s -> d eta/ds``
        The slope on each interval [0, k_1], [k_1, k_2], ..., [k_m, 1], as one analytic
        expression each (no branches), ``len(kinks) + 1`` of them.
    codes : tuple of (int, float)
        The same slopes as codes for the compiled combustor kernels
        (:func:`astpe_mdao.propulsion.combustor_kernels.profile_slope`): (0, -) zero, (1, c) the
        constant c, (2, -) the Rogers slope, (3, w) the Northam-Anderson log-law blend
        (1 - w) + w 0.176 / s.
    """

    name: str
    curve: object
    kinks: tuple
    slopes: tuple
    codes: tuple = ()


def _const(c):
    return lambda s: c + 0.0 * s


def profile(name, angle=0.0):
    """The :class:`Profile` ``name`` ("rogers", "northam_anderson" with the injection ``angle``
    in rad from the axis, or "linear")."""
    if name == "rogers":
        e_lin = _rogers_raw(S_LIN) / S_LIN
        return Profile(name, rogers, (S_LIN, S_CAP), (_const(e_lin), _rogers_slope, _const(0.0)),
                       ((1, e_lin), (2, 0.0), (0, 0.0)))
    if name == "northam_anderson":
        w = angle / (0.5 * np.pi)
        return Profile(
            name, lambda s: northam_anderson(s, angle), (_S0, _S1),
            (_const(1.0 - w), lambda s: (1.0 - w) + w * 0.176 / s, _const(1.0 - w)),
            ((1, 1.0 - w), (3, w), (1, 1.0 - w)))
    if name == "linear":
        return Profile(name, linear, (), (_const(1.0),), ((1, 1.0),))
    raise ValueError(f"mixing profile must be rogers, northam_anderson or linear: {name!r}")

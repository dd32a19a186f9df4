"""Benchmark of the vectorised gas-dynamics solvers against straightforward scipy references.

Run with ``python benchmarks/gasdynamics.py``. Times

* the oblique-shock solve (closed-form cubic, NACA 1135 eq. 150, plus Newton polish) over 1e5
  random attached (M, theta) pairs, real and complex (complex-step) inputs, against scipy
  ``brentq`` on the theta-beta-M relation (NACA 1135 eq. 138) one point at a time on a subset;
* the Taylor-Maccoll cone solve (vectorised RK4 shooting) over 1e3 cones, real and complex,
  against scipy ``solve_ivp`` + ``brentq`` one cone at a time on a subset,

and prints throughputs, speed ratios (per point) and the maximum deviation from the reference.
Targets: >= 50x for oblique shocks and >= 10x for cones.
"""

import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from astpe_mdao.gasdynamics import (
    beta_max_deflection,
    max_cone_angle,
    max_deflection,
    oblique_shock,
    taylor_maccoll,
)

GAMMA = 1.4


def _theta_beta_m(beta, mach, gamma=GAMMA):
    """NACA 1135 eq. 138."""
    return np.arctan(
        2.0
        / np.tan(beta)
        * ((mach * np.sin(beta)) ** 2 - 1.0)
        / (mach**2 * (gamma + np.cos(2.0 * beta)) + 2.0)
    )


def ref_oblique(mach, theta):
    """Weak shock angle by brentq between the Mach angle and beta_max (one point)."""
    lo, hi = np.arcsin(1.0 / mach), float(beta_max_deflection(mach))
    return brentq(lambda b: _theta_beta_m(b, mach) - theta, lo, hi, xtol=1e-14)


def ref_cone(mach, cone, gamma=GAMMA, method="DOP853", rtol=1e-10):
    """Cone shock angle by solve_ivp + brentq (Anderson MCF section 10.4)."""

    def rhs(theta, y):
        vr, vt = y
        a = 0.5 * (gamma - 1.0) * (1.0 - vr**2 - vt**2)
        return [vt, (vt**2 * vr - a * (2.0 * vr + vt / np.tan(theta))) / (a - vt**2)]

    def surface(theta, y):
        return y[1]

    surface.terminal = True

    def resid(beta):
        mn1 = mach * np.sin(beta)
        mn2 = np.sqrt((1.0 + 0.2 * mn1**2) / (gamma * mn1**2 - 0.2))
        delta = _theta_beta_m(beta, mach, gamma)
        m2 = mn2 / np.sin(beta - delta)
        v = (2.0 / ((gamma - 1.0) * m2**2) + 1.0) ** -0.5
        y0 = [v * np.cos(beta - delta), -v * np.sin(beta - delta)]
        # Stop at the surface V_theta = 0 (beyond it the continued solution is singular).
        sol = solve_ivp(
            rhs, (beta, cone), y0, method=method, rtol=rtol, atol=1e-3 * rtol, events=surface
        )
        if sol.t_events[0].size:
            return sol.t_events[0][0] - cone  # surface reached before the cone: beta too big
        return sol.y[1, -1]

    upper = float(oblique_shock(mach, cone).beta) if cone < max_deflection(mach) else 1.2
    mu = np.arcsin(1.0 / mach)
    return brentq(resid, mu + 1e-6 * (upper - mu), upper, xtol=1e-12)


def timeit(fun, repeat=3):
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        res = fun()
        best = min(best, time.perf_counter() - t)
    return best, res


def report(name, n, t_ours, n_ref, t_ref, dev):
    ours, ref = n / t_ours, n_ref / t_ref
    print(
        f"{name:<24s} n={n:>6d}  {t_ours:8.4f} s  {ours:12.0f} pts/s   "
        f"scipy (n={n_ref}) {ref:9.1f} pts/s   speed-up {ours / ref:7.1f}x   "
        f"max |dev| {dev:.2e} rad"
    )


def main():
    rng = np.random.default_rng(2026)
    print("astpe_mdao.gasdynamics benchmark (gamma = 1.4); speed-up = ours / scipy per point")

    # Oblique shocks: 1e5 random attached (M, theta) pairs.
    n = 100_000
    mach = rng.uniform(1.2, 20.0, n)
    theta = rng.uniform(0.0, 0.99, n) * max_deflection(mach)
    t_real, s = timeit(lambda: oblique_shock(mach, theta))
    t_cplx, sc = timeit(lambda: oblique_shock(mach + 1e-30j, theta))
    n_ref = 2000
    t_ref, ref = timeit(
        lambda: np.array(
            [ref_oblique(m, t) for m, t in zip(mach[:n_ref], theta[:n_ref], strict=True)]
        ),
        repeat=1,
    )
    dev = np.max(np.abs(s.beta[:n_ref] - ref))
    report("oblique shock (real)", n, t_real, n_ref, t_ref, dev)
    report(
        "oblique shock (complex)",
        n,
        t_cplx,
        n_ref,
        t_ref,
        np.max(np.abs(sc.beta.real[:n_ref] - ref)),
    )

    # Cones: 1e3 random attached cones, 10-95 % of the maximum cone angle.
    nc = 1000
    mach_c = rng.uniform(1.5, 20.0, nc)
    cone = rng.uniform(0.1, 0.95, nc) * max_cone_angle(mach_c)
    t_real, r = timeit(lambda: taylor_maccoll(mach_c, cone), repeat=1)
    t_cplx, rc = timeit(lambda: taylor_maccoll(mach_c + 1e-30j, cone), repeat=1)
    nc_ref = 20
    # scipy reference: DOP853 at rtol 1e-10 (as accurate as ours). Two subsets: the first 20 of
    # the random cones (weak shocks near the sonic singular line of the ODE make the adaptive
    # integrator slow; RK45 at rtol 1e-8 did not finish one of them in two minutes), and 20
    # "easy" cones at Mach 5-20 and 30-70 % of the maximum cone angle, timed against our solve
    # of the same 20 cones in one call and per point from the 1000-cone call.
    easy_m = rng.uniform(5.0, 20.0, nc_ref)
    easy_c = rng.uniform(0.3, 0.7, nc_ref) * max_cone_angle(easy_m)
    for label, ms, cs in (
        ("random cones", mach_c[:nc_ref], cone[:nc_ref]),
        ("easy cones", easy_m, easy_c),
    ):
        t_ref, ref = timeit(
            lambda ms=ms, cs=cs: np.array([ref_cone(m, c) for m, c in zip(ms, cs, strict=True)]),
            repeat=1,
        )
        ours = taylor_maccoll(ms, cs)
        oursc = taylor_maccoll(ms + 1e-30j, cs)
        print(f"  cone reference: solve_ivp DOP853 rtol 1e-10 + brentq on {nc_ref} {label}")
        report(
            "Taylor-Maccoll (real)",
            nc,
            t_real,
            nc_ref,
            t_ref,
            np.max(np.abs(ours.shock_angle - ref)),
        )
        report(
            "Taylor-Maccoll (complex)",
            nc,
            t_cplx,
            nc_ref,
            t_ref,
            np.max(np.abs(oursc.shock_angle.real - ref)),
        )


if __name__ == "__main__":
    main()

"""Supersonic flow over a sharp cone at zero incidence (Taylor-Maccoll conical flow).

Sources: Taylor, G. I. and Maccoll, J. W., "The air pressure on a cone moving at high speeds",
Proc. R. Soc. Lond. A 139 (1933) 278-311; Anderson, *Modern Compressible Flow*, 3rd ed.,
section 10.4, eq. 10.15 (the Taylor-Maccoll equation in V' = V / V_max) and eq. 10.16
(V' = [2 / ((g-1) M^2) + 1]^(-1/2)); NACA Report 1135 (oblique-shock jump at the conical shock).

Method (vectorised over all cones at once, no scipy). For a trial shock angle beta the state just
behind the shock follows from the oblique-shock relations. The Taylor-Maccoll ODE is integrated
inwards from theta = beta with a hand-written classical RK4 on a fixed grid (steps growing
geometrically away from the shock, where the cross-flow of a weak shock is nearly sonic, then
ln(theta) proportional to s^2 so that steps are proportional to theta near the cone, where the
cot(theta) term grows; see ``_grid``) down to half the target cone angle. The first zero of
V_theta' = dV_r'/dtheta is the cone surface theta_c(beta); it is located inside its RK4 step by
Newton's method on the length of a partial RK4 step. The residual is

    R(beta) = theta_c(beta) - cone_angle             (V_theta' reaches 0 before theta_end)
    R(beta) = theta_end - cone_angle + V_theta'(theta_end)   (it does not; continuous in beta),

so R > 0 exactly when V_theta'(cone_angle) > 0, the usual shooting residual, but without
integrating the ODE past the cone surface, where the continued solution is singular.
The weak root is bracketed on a coarse beta grid (no sign change -> detached), refined with the
Illinois method on real values, and then, for complex input, Newton steps in complex arithmetic
(dR/dbeta from a real central difference) converge the complex-step part of beta.

That robust path is the fallback. The fast path (``_fast_solve``, tried first for every cone
with theta_c >= 0.03 rad)
integrates from the shock to the cone itself with a fixed-grid eighth-order Dormand-Prince
(DOP853) scheme on 45 steps (graded as in ``_grid``), takes the shooting residual
V_theta'(theta_c), and runs Newton on the shock angle from Rasmussen's hypersonic approximation,
first on a 15-step grid and then on the fine one, with dR/dbeta from a complex step on beta. Only
weak-branch roots inside [max(mu, theta_c), pi/2] are accepted; cones that do not converge (and
detached cones) go through the robust path. For complex input one complex Newton step at the
converged real root converges the complex-step part exactly. Measured (``python
benchmarks/gasdynamics.py`` and single calls): one cone 9 ms real / 11 ms complex, 1000 cones
0.27 s / 0.33 s, against 226 / 357 ms and 2.1 / 2.8 s for the robust path alone; shock angles
agree with it to 4e-10 rad, within its own discretisation error.

Small cones. With beta - mu ~ theta_c^4 the fast grid does not resolve the layer behind the
nearly-Mach-wave shock, and the fast Newton iteration converges to wrong roots (measured up to
theta_c = 0.0148 rad, Mach 1.05-30, gamma 1.1-1.67; e.g. 20 % error in p at M = 5,
theta_c = 3e-3), while the robust path's bracket fails once theta_c(mu + 1e-9) > theta_c. Cones
with theta_c < ``_SMALL_CONE`` = 0.03 rad therefore take ``_solve_small``: Illinois iteration on
theta_c(beta) - theta_c in u = (beta - mu)^(1/4), on the RK4 integration of ``_surface``
(against an independent solve_ivp + brentq solution, tests/gasdynamics/test_gasdyn_small_cones.py:
shock angle within 1e-10 rad; p - 1 within 1.1e-6 of itself next to the slender threshold at
Mach 30, ~1e-7 at Mach <= 5, ~3e-8 from M theta_c ~ 0.03). Below M theta_c = ``_SLENDER_K``
= 6e-3 the shooting problem is ill-conditioned (beta - mu < 1e-10 to 5e-9 rad) and the
closed-form slender-body solution is used (``_slender_surface``: shock angle = Mach angle,
p0 ratio 1, error ~7 (M theta_c)^2 of p - 1, i.e. <= 2.6e-4 of p - 1 or 1e-7 of p). Measured
cost of the small-cone path (3-8 RK4 shootings per cone): one cone 0.21 s real / 0.31 s
complex, 100 cones 0.31 / 0.45 s (similar to the robust path); slender cones ~0.25 ms a call.
"""

import math
from dataclasses import dataclass

import numpy as np

from astpe_mdao.errors import ConvergenceError, ShockDetachedError
from astpe_mdao.gasdynamics._util import first_index, out, prep
from astpe_mdao.gasdynamics.isentropic_flow import _t0_t
from astpe_mdao.gasdynamics.shocks import _normal_relations, _tan_theta

_N_GRID = 24  # trial shock angles per cone in the bracketing pass


@dataclass(frozen=True)
class ConeFlow:
    """Taylor-Maccoll solution for a sharp cone at zero incidence (ratios to freestream)."""

    shock_angle: np.ndarray
    mach_surface: np.ndarray
    p_surface_ratio: np.ndarray
    p_shock_ratio: np.ndarray
    T_surface_ratio: np.ndarray
    rho_surface_ratio: np.ndarray
    p0_ratio: np.ndarray
    mach_shock: np.ndarray


def _v_prime(mach, gamma):
    """V' = V / V_max = [2 / ((g-1) M^2) + 1]^(-1/2) (Anderson MCF eq. 10.16)."""
    return (2.0 / ((gamma - 1.0) * mach * mach) + 1.0) ** -0.5


def _mach_from_v(v, gamma):
    """Inverse of Anderson MCF eq. 10.16: M^2 = 2 V'^2 / ((g-1)(1 - V'^2))."""
    return np.sqrt(2.0 * v * v / ((gamma - 1.0) * (1.0 - v * v)))


def _rhs(theta, vr, vt, gamma):
    """Taylor-Maccoll ODE as a first-order system (Anderson MCF eq. 10.15).

    With a = (g-1)/2 (1 - V_r^2 - V_theta^2) (the sound speed squared over V_max^2):
    dV_r/dtheta = V_theta,
    dV_theta/dtheta = [V_theta^2 V_r - a (2 V_r + V_theta cot theta)] / (a - V_theta^2).
    """
    a = 0.5 * (gamma - 1.0) * (1.0 - vr * vr - vt * vt)
    dvt = (vt * vt * vr - a * (2.0 * vr + vt * np.cos(theta) / np.sin(theta))) / (a - vt * vt)
    return vt, dvt


def _rk4_step(theta, vr, vt, h, gamma):
    """One classical fourth-order Runge-Kutta step of size ``h`` (arrays broadcast)."""
    half = 0.5 * h
    k1r, k1t = _rhs(theta, vr, vt, gamma)
    k2r, k2t = _rhs(theta + half, vr + half * k1r, vt + half * k1t, gamma)
    k3r, k3t = _rhs(theta + half, vr + half * k2r, vt + half * k2t, gamma)
    k4r, k4t = _rhs(theta + h, vr + h * k3r, vt + h * k3t, gamma)
    return (
        vr + h / 6.0 * (k1r + 2.0 * (k2r + k3r) + k4r),
        vt + h / 6.0 * (k1t + 2.0 * (k2t + k3t) + k4t),
    )


def _post_shock(mach, beta, gamma):
    """Velocity components just behind a conical shock of angle ``beta``.

    Deflection delta from NACA 1135 eq. 138, normal Mach M sin(beta) through the normal-shock
    relations, M2 = Mn2 / sin(beta - delta); V_r = V' cos(beta - delta),
    V_theta = -V' sin(beta - delta) (Anderson MCF section 10.4).
    """
    delta = np.arctan(_tan_theta(mach, beta, gamma))
    mn2 = _normal_relations(mach * np.sin(beta), gamma)[0]
    ang = beta - delta
    v = _v_prime(mn2 / np.sin(ang), gamma)
    return v * np.cos(ang), -v * np.sin(ang)


def _surface(mach, beta, gamma, theta_end):
    """Integrate inwards from the shock at ``beta`` and locate the cone surface V_theta' = 0.

    Parameters
    ----------
    theta_end : ndarray
        Real inner end of the integration (theta_end < beta).

    Returns
    -------
    theta_c, vr_c, found, vt_end
        Cone angle and V_r' on the surface where found, V_theta' at ``theta_end`` otherwise.
    """
    vr, vt = _post_shock(mach, beta, gamma)
    shape = np.broadcast(vr, beta).shape
    vr, vt, beta = (np.broadcast_to(x, shape) for x in (vr, vt, beta))
    offsets = _grid(np.real(mach), np.real(beta), theta_end)
    found = np.zeros(shape, dtype=bool)
    th0, vr0, vt0 = beta, vr, vt
    theta = beta
    with np.errstate(all="ignore"):
        for k in range(1, len(offsets)):
            theta_next = beta + offsets[k]
            vrn, vtn = _rk4_step(theta, vr, vt, theta_next - theta, gamma)
            cross = ~found & (np.real(vtn) >= 0.0)
            if cross.any():
                th0 = np.where(cross, theta, th0)
                vr0 = np.where(cross, vr, vr0)
                vt0 = np.where(cross, vt, vt0)
                found = found | cross
                if found.all():
                    break
            theta, vr, vt = theta_next, vrn, vtn
        # Newton on the length s of a partial RK4 step from the start of the crossing step.
        s = -vt0 / _rhs(th0, vr0, vt0, gamma)[1]
        for _ in range(5):
            vrs, vts = _rk4_step(th0, vr0, vt0, s, gamma)
            s = s - vts / _rhs(th0 + s, vrs, vts, gamma)[1]
        vrs, _ = _rk4_step(th0, vr0, vt0, s, gamma)
    return th0 + s, vrs, found, vt


# Integration grid (shock angle error <~ 1e-9 rad against solve_ivp at rtol 1e-13, M 1.2-20).
_GRID = {"n1": 80, "n2": 200, "eps": 1e-3, "d1": 0.01, "p": 2.0}


def _grid(m, beta, theta_end, grid=None):
    """Real offsets theta_k - beta of the integration grid (k = 0 .. n1 + n2).

    Near the shock, a weak conical shock leaves a nearly sonic cross-flow (a^2 - V_theta^2 ~ 0,
    a singular line of eq. 10.15) and the solution varies on the scale beta - mu: ``n1`` steps
    grow geometrically from eps (beta - mu) to d1 (beta - theta_end). The remaining ``n2`` steps
    to ``theta_end`` have ln(theta) proportional to s^p, fine at the start and proportional to
    theta near the cone, where the cot(theta) term grows.
    """
    grid = _GRID if grid is None else grid
    n1, n2, p = grid["n1"], grid["n2"], grid["p"]
    mu = np.arcsin(1.0 / m)
    span = beta - theta_end
    eps = grid["eps"] * (beta - mu) + 1e-14 * beta
    d1 = grid["d1"] * span
    ratio = np.maximum(d1 / eps, 1.0)
    expand = (1,) * np.ndim(beta)
    near = -eps * ratio ** (np.arange(n1).reshape((n1,) + expand) / (n1 - 1))
    th1 = beta - d1
    s = (np.arange(1, n2 + 1) / n2) ** p
    far = th1 * np.exp(np.log(theta_end / th1) * s.reshape((n2,) + expand)) - beta
    return np.concatenate([np.zeros((1,) + np.shape(beta)), near, far])


def _residual(mach, beta, cone, gamma):
    """Shooting residual R(beta) (module docstring); positive iff V_theta'(cone) > 0."""
    theta_end = 0.5 * np.real(cone) + 0.0 * np.real(beta)
    theta_c, _, found, vt_end = _surface(mach, beta, gamma, theta_end)
    return np.where(found, theta_c - cone, theta_end - cone + vt_end)


def _golden_max(fun, lo, hi, iters):
    """Vectorised golden-section maximisation of ``fun`` on [lo, hi] (real values)."""
    r = 0.5 * (np.sqrt(5.0) - 1.0)
    x1, x2 = hi - r * (hi - lo), lo + r * (hi - lo)
    f1, f2 = fun(x1), fun(x2)
    for _ in range(iters):
        left = f1 > f2  # the maximum lies in [lo, x2]
        hi = np.where(left, x2, hi)
        lo = np.where(left, lo, x1)
        xn = np.where(left, hi - r * (hi - lo), lo + r * (hi - lo))
        fn = fun(xn)
        x1, x2, f1, f2 = (
            np.where(left, xn, x2),
            np.where(left, x1, xn),
            np.where(left, fn, f2),
            np.where(left, f1, fn),
        )
    best = f1 > f2
    return np.where(best, x1, x2), np.where(best, f1, f2)


def _bracket(m, c, g):
    """Bracket the weak root of R(beta) for real cones; returns (lo, hi, ok)."""
    start = np.maximum(np.arcsin(1.0 / m), c) + 1e-9
    s = np.linspace(0.0, 1.0, _N_GRID + 1) ** 2
    betas = start[:, None] + (0.5 * np.pi - 1e-9 - start[:, None]) * s[None, :]
    r = _residual(m[:, None], betas, c[:, None], g[:, None])
    r = np.where(np.isfinite(r), r, -np.inf)
    pos = r > 0.0
    if pos[:, 0].any():
        raise ConvergenceError("taylor_maccoll: residual positive at the Mach angle (no bracket)")
    ok = pos.any(axis=1)
    k = np.clip(np.argmax(pos, axis=1), 1, _N_GRID)
    idx = np.arange(len(m))
    lo, hi = betas[idx, k - 1], betas[idx, k]
    if not np.all(ok):
        # The window where R > 0 shrinks to a point at the maximum cone angle: maximise R
        # around the best grid point before declaring the shock detached.
        bad = np.flatnonzero(~ok)
        kk = np.clip(np.argmax(r[bad], axis=1), 1, _N_GRID - 1)
        a, b = betas[bad, kk - 1], betas[bad, kk + 1]
        bmax, rmax = _golden_max(lambda x: _residual(m[bad], x, c[bad], g[bad]), a, b, 30)
        found = rmax > 0.0
        ok[bad] = found
        hi[bad] = np.where(found, bmax, hi[bad])
        lo[bad] = np.where(found, a, lo[bad])
    return lo, hi, ok


def _illinois(m, c, g, lo, hi, tol=1e-14, maxiter=80):
    """Vectorised Illinois (modified regula falsi) for R(beta) = 0 on real values."""
    flo, fhi = _residual(m, lo, c, g), _residual(m, hi, c, g)
    x = 0.5 * (lo + hi)
    active = np.ones(len(m), dtype=bool)
    side = np.zeros(len(m))
    for _ in range(maxiter):
        ia = np.flatnonzero(active)
        if ia.size == 0:
            return x
        a, b, fa, fb = lo[ia], hi[ia], flo[ia], fhi[ia]
        xn = b - fb * (b - a) / (fb - fa)
        xn = np.where((xn > a) & (xn < b), xn, 0.5 * (a + b))
        fx = _residual(m[ia], xn, c[ia], g[ia])
        neg = fx < 0.0  # R < 0 below the weak root
        lo[ia] = np.where(neg, xn, a)
        hi[ia] = np.where(neg, b, xn)
        # Illinois: halve the stale end's residual when the same end is kept twice in a row.
        flo[ia] = np.where(neg, fx, np.where(side[ia] == -1, 0.5 * fa, fa))
        fhi[ia] = np.where(neg, np.where(side[ia] == 1, 0.5 * fb, fb), fx)
        side[ia] = np.where(neg, 1, -1)
        done = (np.abs(xn - x[ia]) < tol) | (hi[ia] - lo[ia] < tol) | (fx == 0.0)
        x[ia] = xn
        active[ia] = ~done
    raise ConvergenceError("taylor_maccoll: shock-angle iteration did not converge")


def _solve_slow(mach, cone, gamma, tol, maxiter):
    """Bracketing + Illinois shooting on the RK4 grid (robust path); returns beta, V_r' surface."""
    m, c, g = np.real(mach), np.real(cone), np.real(gamma)
    lo, hi, ok = _bracket(m, c, g)
    if not np.all(ok):
        i = first_index(~ok)
        raise ShockDetachedError(_cone_message(m[i], c[i], g[i]))
    b = _illinois(m, c, g, lo, hi)
    if np.iscomplexobj(mach):
        h = 1e-7 * b
        dr = (_residual(m, b + h, c, g) - _residual(m, b - h, c, g)) / (2.0 * h)
        b = b.astype(complex)
        for it in range(maxiter):
            step = _residual(mach, b, cone, gamma) / dr
            b = b - step
            if np.all(np.abs(step.imag) <= tol * np.abs(b.imag) + 1e-300):
                break
            if it == maxiter - 1:
                raise ConvergenceError(
                    "taylor_maccoll: complex Newton on the shock angle did not converge"
                )
    _, vr_c, found, _ = _surface(mach, b, gamma, 0.5 * c)
    if not found.all():
        raise ConvergenceError("taylor_maccoll: cone surface not reached")
    return b, vr_c


def _solve_live(mach, cone, gamma, tol, maxiter):
    """Shock angle and surface V_r' of cones with a positive half-angle.

    Fast path (``_fast_solve``) first; for complex input one complex Newton step at the converged
    real beta_e converges the complex-step part exactly (R is linear in it; dR/dbeta is the exact
    complex-step slope of the same discrete residual), and V_r' on the surface follows from the
    implicit-function theorem, V_r'(beta) = V_r'(beta_e) + dV_r'/dbeta (beta - beta_e). Cones
    where the fast path does not converge go through ``_solve_slow`` (detachment is detected
    there).
    """
    m, c, g = np.real(mach), np.real(cone), np.real(gamma)
    be, b, dr, vr_e, dvr, frac, ok = _fast_solve(m, c, g)
    if np.iscomplexobj(mach):
        vr_x, vt_x = _shoot(mach, be + 0j, cone, gamma, frac)
        b = be - vt_x / dr
        vr_c = vr_x + dvr * (b - be)
    else:
        vr_c = vr_e + dvr * (b - be)
    if not ok.all():
        bad = np.flatnonzero(~ok)
        b[bad], vr_c[bad] = _solve_slow(mach[bad], cone[bad], gamma[bad], tol, maxiter)
    return b, vr_c


# --- Small cones -----------------------------------------------------------------------------
#
# The fast path's fixed grid does not resolve the near-shock layer once beta - mu << beta - theta_c
# (beta - mu ~ theta_c^4). Measured against the Illinois/RK4 solution (``_solve_small``, and
# ``cone_table._solve_nodes``) on a 40 x 60 grid (Mach 1.05-30, theta_c 2e-4 to 0.05 rad, gamma
# 1.4), 2 x 750 points at gamma 1.15 and 1.67 and 1500 random points (Mach 1.1-30, theta_c
# 0.01-0.08 rad, gamma 1.1-1.67), it accepts wrong roots (shock angle off by ~1e-3 rad, p - 1
# off by up to a factor 600) for theta_c up to 0.0148 rad and never above; where it converges
# above 0.03 rad the shock angles agree to 8e-10 rad.
# Cones below _SMALL_CONE (2x margin, chosen here) therefore take ``_solve_small``, and below
# M theta_c = _SLENDER_K slender-body theory (``_slender_surface``).
_SMALL_CONE = 0.03
# Slender-body threshold on M theta_c: slender theory's error in p - 1 is ~7 (M theta_c)^2, i.e.
# 2.6e-4 of p - 1 (1e-7 of p) at the threshold, while the shooting solution loses accuracy below
# it (beta - mu -> 1e-10 rad or less, where the rounding of beta limits theta_c(beta)); the
# same value as the cone-table generator (cone_table._SLENDER_K), measured there.
_SLENDER_K = 6e-3


def _slender_surface(mach, cone, gamma):
    """Surface p, T ratios and Mach number of a slender cone (M theta_c < ``_SLENDER_K``).

    Linearised slender-body theory of the cone (e.g. Liepmann, H. W. and Roshko, A., *Elements
    of Gasdynamics*, Wiley 1957, chapter 9): Cp = theta^2 (2 ln(2 / (B theta)) - 1),
    B = sqrt(M^2 - 1), p/p_inf = 1 + (gamma/2) M^2 Cp. The shock is a Mach wave to this order
    (its strength is O(theta^4), its entropy jump third order in that), so T and M_c follow from
    the isentropic relations (NACA 1135 eqs. 43-44). Same formulas as
    ``cone_table._slender_nodes`` (duplicated here to avoid an import cycle). Relative error of
    p - 1, measured against ``_solve_small`` and an independent solve_ivp solution: -(4 to 7.3)
    (M theta)^2 at M theta = 6e-3 (Mach 1.5 to 30), i.e. at most 2.6e-4 of p - 1 there.
    """
    bb = np.sqrt(mach * mach - 1.0)
    cp = cone * cone * (2.0 * np.log(2.0 / (bb * cone)) - 1.0)
    p = 1.0 + 0.5 * gamma * mach * mach * cp
    t0t = _t0_t(mach, gamma)
    t = p ** ((gamma - 1.0) / gamma)
    mc = np.sqrt((t0t / t - 1.0) / (0.5 * (gamma - 1.0)))
    return p, t, mc


def _small_residual(mach, beta, cone, gamma):
    """theta_c(beta) - cone from ``_surface`` (inner end 0.2 cone); -0.8 cone if not reached.

    The constant -0.8 cone is where theta_c(beta) - cone would be if theta_c were proportional
    to (beta - mu)^(1/4) (so the residual stays monotone in u = (beta - mu)^(1/4)). Returns the
    residual and V_r' on the surface.
    """
    theta_end = 0.2 * np.real(cone) + 0.0 * np.real(beta)
    theta_c, vr_c, found, _ = _surface(mach, beta, gamma, theta_end)
    return np.where(found, theta_c - cone, -0.8 * cone), vr_c, found


def _solve_small(mach, cone, gamma, tol, maxiter, itmax=100):
    """Shock angle and surface V_r' of small cones (theta_c < ``_SMALL_CONE``).

    Illinois iteration on R(u) = theta_c(mu + u^4) - theta_c with u = (beta - mu)^(1/4), in
    which theta_c is nearly linear for slender cones (beta - mu ~ theta_c^4, measured). The
    lower end u = 0 (the Mach cone) has R = -theta_c exactly (theta_c(mu) = 0); the upper end
    starts at 1.5 times a rough estimate beta - mu ~ 2.5 ((g+1)/2.4)^2 M^4 theta^4 / sqrt(M^2-1)
    (fitted here to the measured shock angles at gamma = 1.4, within a factor 1.8 over Mach
    1.5-30; only a starting point) and is widened until R > 0. The cone surface is found by
    ``_surface`` (as in ``cone_table._solve_nodes``, whose logic this duplicates). Cones without
    a bracket (near detachment at Mach -> 1) go through ``_solve_slow``. For complex input,
    complex Newton steps on R(beta) at the converged real beta (dR/dbeta by a complex step on
    the real beta) converge the complex-step part, as in ``_solve_slow`` but with the real part
    held fixed.
    """
    m, c, g = np.real(mach), np.real(cone), np.real(gamma)
    mu = np.arcsin(1.0 / m)
    top = 0.5 * np.pi - 1e-9

    def res(u, idx):
        return _small_residual(m[idx], mu[idx] + u**4, c[idx], g[idx])

    n = len(m)
    d_est = 2.5 * ((g + 1.0) / 2.4) ** 2 * m**4 * c**4 / np.sqrt(m * m - 1.0)
    hi = np.minimum(1.2 * d_est**0.25, (top - mu) ** 0.25)
    all_idx = np.arange(n)
    fhi = res(hi, all_idx)[0]
    for _ in range(20):
        need = np.flatnonzero(~(fhi > 0.0) & (mu + hi**4 < top))
        if need.size == 0:
            break
        hi[need] = np.minimum(1.5 * hi[need], (top - mu[need]) ** 0.25)
        fhi[need] = res(hi[need], need)[0]
    ok = fhi > 0.0
    vr_c = np.zeros(n, dtype=np.result_type(mach, cone, gamma))
    b = np.zeros(n, dtype=vr_c.dtype)
    if not ok.all():
        bad = np.flatnonzero(~ok)
        b[bad], vr_c[bad] = _solve_slow(mach[bad], cone[bad], gamma[bad], tol, maxiter)
    idx = np.flatnonzero(ok)
    if idx.size == 0:
        return b, vr_c
    lo, hi, fhi = np.zeros(idx.size), hi[idx], fhi[idx]
    flo = -c[idx]
    x = hi.copy()
    side = np.zeros(idx.size)
    active = np.arange(idx.size)
    vr_last, found_last = np.zeros(idx.size), np.zeros(idx.size, dtype=bool)
    for _ in range(itmax):
        a, bb, fa, fb = lo[active], hi[active], flo[active], fhi[active]
        xn = bb - fb * (bb - a) / (fb - fa)
        xn = np.where((xn > a) & (xn < bb), xn, 0.5 * (a + bb))
        fx, vr_x, found_x = res(xn, idx[active])
        vr_last[active], found_last[active] = vr_x, found_x
        neg = fx < 0.0
        lo[active] = np.where(neg, xn, a)
        hi[active] = np.where(neg, bb, xn)
        s = side[active]
        flo[active] = np.where(neg, fx, np.where(s == -1, 0.5 * fa, fa))
        fhi[active] = np.where(neg, np.where(s == 1, 0.5 * fb, fb), fx)
        side[active] = np.where(neg, 1, -1)
        # Converged when |R| < 1e-12 theta_c (p - 1 then within ~2e-12 of itself, far below
        # the discretisation error) or beta (not u) is resolved to a few ulp: near the root R
        # is rounding noise of theta_c(beta) (up to ~1e-8 theta_c near the slender threshold).
        # The ulp test on R uses the Newton correction R / (dR/dbeta), dR/dbeta ~ theta_c /
        # (4 (beta - mu)).
        ulp = 4.0 * np.finfo(float).eps * (mu[idx[active]] + xn**4)
        done = (
            (np.abs(fx) <= c[idx[active]] * np.maximum(1e-12, 0.25 * ulp / xn**4))
            | (hi[active] ** 4 - lo[active] ** 4 <= 2.0 * ulp)
            | (np.abs(xn**4 - x[active] ** 4) <= ulp)
        )
        x[active] = xn
        active = active[~done]
        if active.size == 0:
            break
    else:
        raise ConvergenceError("taylor_maccoll: small-cone shock-angle iteration did not converge")
    bs = mu[idx] + x**4
    if np.iscomplexobj(vr_c):
        h = 1e-30 * bs
        dr = np.imag(_small_residual(m[idx], bs + 1j * h, c[idx], g[idx])[0]) / h
        bs = bs.astype(complex)
        mi, ci, gi = mach[idx], cone[idx], gamma[idx]
        for it in range(maxiter):
            # Only the complex part is updated: the real root is converged to rounding, and
            # moving it by an ulp changes dR/dbeta by ~ulp / (beta - mu) (1e-7 near M theta_c
            # = _SLENDER_K at Mach 30), which would stall the iteration at that level.
            r, vr_s, found = _small_residual(mi, bs, ci, gi)
            step = r / dr
            bs = bs - 1j * step.imag
            if np.all(np.abs(step.imag) <= tol * np.abs(bs.imag) + 1e-300):
                break
            if it == maxiter - 1:
                raise ConvergenceError(
                    "taylor_maccoll: complex Newton on the small-cone shock angle did not converge"
                )
        # V_r' is from the last evaluation, before a final step below tol of Im(beta).
    else:
        vr_s, found = vr_last, found_last  # the last iterate is the root
    if not found.all():
        raise ConvergenceError("taylor_maccoll: small-cone surface not reached")
    b[idx], vr_c[idx] = bs, vr_s
    return b, vr_c


# --- Fast path: fixed-grid DOP853 shooting to the cone with Newton on the shock angle ----------
#
# Eighth-order explicit Runge-Kutta tableau of Dormand & Prince (Prince, P. J. and Dormand, J. R.,
# "High order embedded Runge-Kutta formulae", J. Comput. Appl. Math. 7 (1981) 67-75; the 12-stage
# DOP853 coefficients of Hairer, Norsett & Wanner, *Solving Ordinary Differential Equations I*,
# 2nd ed., section II.10, as distributed with Hairer's dop853.f). Rows: (column, a_ij) pairs.
_DP_A = (
    (),
    ((0, 0.05260015195876773),),
    ((0, 0.0197250569845379), (1, 0.0591751709536137)),
    ((0, 0.02958758547680685), (2, 0.08876275643042054)),
    ((0, 0.2413651341592667), (2, -0.8845494793282861), (3, 0.924834003261792)),
    ((0, 0.037037037037037035), (3, 0.17082860872947386), (4, 0.12546768756682242)),
    (
        (0, 0.037109375),
        (3, 0.17025221101954405),
        (4, 0.06021653898045596),
        (5, -0.017578125),
    ),
    (
        (0, 0.03709200011850479),
        (3, 0.17038392571223998),
        (4, 0.10726203044637328),
        (5, -0.015319437748624402),
        (6, 0.008273789163814023),
    ),
    (
        (0, 0.6241109587160757),
        (3, -3.3608926294469414),
        (4, -0.868219346841726),
        (5, 27.59209969944671),
        (6, 20.154067550477894),
        (7, -43.48988418106996),
    ),
    (
        (0, 0.47766253643826434),
        (3, -2.4881146199716677),
        (4, -0.590290826836843),
        (5, 21.230051448181193),
        (6, 15.279233632882423),
        (7, -33.28821096898486),
        (8, -0.020331201708508627),
    ),
    (
        (0, -0.9371424300859873),
        (3, 5.186372428844064),
        (4, 1.0914373489967295),
        (5, -8.149787010746927),
        (6, -18.52006565999696),
        (7, 22.739487099350505),
        (8, 2.4936055526796523),
        (9, -3.0467644718982196),
    ),
    (
        (0, 2.273310147516538),
        (3, -10.53449546673725),
        (4, -2.0008720582248625),
        (5, -17.9589318631188),
        (6, 27.94888452941996),
        (7, -2.8589982771350235),
        (8, -8.87285693353063),
        (9, 12.360567175794303),
        (10, 0.6433927460157636),
    ),
)
_DP_B = (
    (0, 0.054293734116568765),
    (5, 4.450312892752409),
    (6, 1.8915178993145003),
    (7, -5.801203960010585),
    (8, 0.3111643669578199),
    (9, -0.1521609496625161),
    (10, 0.20136540080403034),
    (11, 0.04471061572777259),
)
_DP_C = np.array(
    [
        0.0,
        0.05260015195876773,
        0.0789002279381516,
        0.1183503419072274,
        0.2816496580927726,
        0.3333333333333333,
        0.25,
        0.3076923076923077,
        0.6512820512820513,
        0.6,
        0.8571428571428571,
        1.0,
    ]
)
# Grids of the fast path (same construction as ``_grid``, from beta to the cone itself). "fine":
# shock angle within ~3e-11 rad of a 4x refined RK4 reference over Mach 1.5-20 and 5-95 % of
# max_cone_angle; "coarse" only supplies the starting point of the fine Newton steps.
_FAST_GRID = {
    "fine": {"n1": 15, "n2": 30, "eps": 3e-2, "d1": 0.01, "p": 2.0},
    "coarse": {"n1": 5, "n2": 10, "eps": 3e-2, "d1": 0.01, "p": 2.0},
}
_DP_AM = np.zeros((12, 12))
for _i, _row in enumerate(_DP_A):
    for _j, _a in _row:
        _DP_AM[_i, _j] = _a
_DP_BV = np.zeros(12)
for _j, _b in _DP_B:
    _DP_BV[_j] = _b
_N_SCALAR = 6  # batches up to this size are integrated per cone with Python complex scalars
_H_CS = 1e-30  # complex step on beta for dR/dbeta in the real Newton iterations


def _fast_fractions(m, beta, cone, grid):
    """Real grid fractions (theta_k - beta) / (cone - beta) in [0, 1], shape (n1 + n2 + 1, n).

    The ``_grid`` construction with the fast path's step counts, ending exactly on the cone.
    """
    return _grid(m, beta, cone, grid) / (cone - beta)


def _dp_march(vr, vt, h, cot, k):
    """DOP853 steps of the Taylor-Maccoll system (eq. 10.15) over given steps (generic operands).

    ``vr``, ``vt``, ``k`` are numpy arrays or Python scalars; ``h[j]`` the step sizes and
    ``cot[j][i]`` cot(theta_j + c_i h_j) at the stage nodes.
    """
    for hj, cj in zip(h, cot, strict=True):
        kr, kt = [], []
        for row, ct in zip(_DP_A, cj, strict=True):
            if row:
                yr = vr + hj * sum(a * kr[i] for i, a in row)
                yt = vt + hj * sum(a * kt[i] for i, a in row)
            else:
                yr, yt = vr, vt
            yt2 = yt * yt
            a2 = k * (1.0 - yr * yr - yt2)
            kr.append(yt)
            kt.append((yt2 * yr - a2 * (2.0 * yr + yt * ct)) / (a2 - yt2))
        vr = vr + hj * sum(b * kr[i] for i, b in _DP_B)
        vt = vt + hj * sum(b * kt[i] for i, b in _DP_B)
    return vr, vt


def _dp_march_batch(vr, vt, h, cot, k):
    """As ``_dp_march`` for arrays, the stage sums as one matrix product over stacked stages."""
    n = vr.shape[0]
    y = np.stack([vr, vt])
    kk = np.empty((12, 2, n), dtype=np.result_type(y, h, cot))
    for hj, cj in zip(h, cot, strict=True):
        for i in range(12):
            if i:
                yi = y + hj * (_DP_AM[i, :i] @ kk[:i].reshape(i, 2 * n)).reshape(2, n)
                yr, yt = yi
            else:
                yr, yt = y
            yt2 = yt * yt
            a2 = k * (1.0 - yr * yr - yt2)
            kk[i, 0] = yt
            kk[i, 1] = (yt2 * yr - a2 * (2.0 * yr + yt * cj[i])) / (a2 - yt2)
        y = y + hj * (_DP_BV @ kk.reshape(12, 2 * n)).reshape(2, n)
    return y[0], y[1]


def _shoot(mach, beta, cone, gamma, frac):
    """V_r', V_theta' at theta = cone, integrating eq. 10.15 inwards from the shock at ``beta``.

    The grid theta_k = beta + (cone - beta) frac_k carries complex parts of beta and the cone.
    Small batches run the step loop per cone on Python complex scalars (no array overhead).
    """
    with np.errstate(all="ignore"):
        vr, vt = _post_shock(mach, beta, gamma)
        th = beta + (cone - beta) * frac
        h = th[1:] - th[:-1]
        cot = 1.0 / np.tan(th[:-1, None, :] + h[:, None, :] * _DP_C[None, :, None])
        k = 0.5 * (gamma - 1.0) + 0.0 * vr
        if len(vr) > _N_SCALAR:
            return _dp_march_batch(vr, vt, h, cot, k)
        res = [
            _dp_march(
                complex(vr[i]),
                complex(vt[i]),
                h[:, i].tolist(),
                cot[:, :, i].tolist(),
                complex(k[i]),
            )
            for i in range(len(vr))
        ]
    return np.array([r[0] for r in res]), np.array([r[1] for r in res])


def _fast_solve(m, c, g):
    """Real Newton on R(beta) = V_theta'(cone; beta) with dR/dbeta by complex step on beta.

    Starts from the hypersonic cone approximation of Rasmussen (Rasmussen, M. L., *Hypersonic
    Flow*, Wiley 1994, section 5.3: sin(beta) / sin(theta_c) = [(g+1)/2 + 1/(M sin theta_c)^2]^1/2),
    iterates on the coarse grid, then on the fine grid. Only weak-branch roots (dR/dbeta > 0) are
    accepted. Returns beta_e (last evaluation point), beta, dR/dbeta, V_r', dV_r'/dbeta at beta_e,
    the fine fractions at beta_e and a mask of the converged cones.
    """
    mu = np.maximum(np.arcsin(1.0 / m), c)  # lower bound of the shock angle
    top = 0.5 * np.pi - 1e-6
    s = np.sin(c) * np.sqrt(0.5 * (g + 1.0) + 1.0 / (m * np.sin(c)) ** 2)
    b = np.where(s < 1.0, np.arcsin(np.minimum(s, 1.0)), 0.5 * (mu + top))
    b = np.minimum(np.maximum(b, mu + 1e-3 * (top - mu)), top)
    for grid, nit, tol in (("coarse", 12, 1e-8), ("fine", 4, 1e-11)):
        conv = np.zeros(len(m), dtype=bool)
        for _ in range(nit):
            frac = _fast_fractions(m, b, c, _FAST_GRID[grid])
            vr, vt = _shoot(m, b + 1j * _H_CS * b, c, g, frac)
            r, dr = vt.real, vt.imag / (_H_CS * b)
            good = np.isfinite(r) & np.isfinite(dr) & (dr > 0.0) & (b > mu)
            step = np.where(good, r / np.where(good, dr, 1.0), 0.0)
            bn = b - step
            # Safeguards (real iterates only): stay inside (mu, pi/2); on the strong branch or
            # without a finite residual move halfway back towards the Mach angle.
            bn = np.where(bn <= mu, 0.5 * (b + mu), bn)
            bn = np.where(bn >= top, 0.5 * (b + top), bn)
            bn = np.where(good, bn, 0.5 * (b + mu))
            conv = good & (np.abs(step) < tol)
            if conv.all():
                break
            b = np.where(conv, b, bn)
    return b, b - step, dr, vr.real, vr.imag / (_H_CS * b), frac, conv


def _cone_message(m, c, g):
    cmax = max_cone_angle(m, g)
    return (
        f"shock detached: cone half-angle {np.degrees(c):.4f} deg exceeds the maximum cone angle "
        f"{np.degrees(cmax):.4f} deg at Mach {m:.4f}"
    )


def taylor_maccoll(mach, cone_angle, gamma=1.4, tol=1e-12, maxiter=10):
    """Sharp cone at zero incidence: conical shock angle and surface state (Taylor-Maccoll).

    Parameters
    ----------
    mach : array_like
        Freestream Mach number (> 1).
    cone_angle : array_like
        Cone half-angle in radians (>= 0; 0 gives the Mach cone and freestream values). Cones
        below 0.03 rad use the small-cone shooting path, cones with M theta_c < 6e-3 the
        slender-body closed form (module docstring).
    gamma : array_like, optional
        Ratio of specific heats.
    tol : float, optional
        Relative convergence tolerance of the complex Newton steps on the imaginary part of beta.
    maxiter : int, optional
        Maximum number of complex Newton steps.

    Returns
    -------
    ConeFlow
        ``shock_angle``; ``mach_surface`` (from V' on the surface, Anderson MCF eq. 10.16);
        ``p_surface_ratio`` = p_c / p_inf = (p0_inf/p_inf)(p02/p01)/(p0/p)(M_c) (p0 is constant
        along the isentropic conical streamlines, Taylor & Maccoll 1933; NACA 1135 eq. 44 and
        eq. 99); ``p_shock_ratio`` (jump just behind the shock, NACA 1135 eq. 128);
        ``T_surface_ratio`` = (T0/T)(M_inf) / (T0/T)(M_c); ``rho_surface_ratio``;
        ``p0_ratio`` (shock total-pressure ratio); ``mach_shock`` (just behind the shock).

    Raises
    ------
    ValueError
        For Mach <= 1 or a negative cone angle.
    ShockDetachedError
        Where the cone angle exceeds :func:`max_cone_angle` (no attached conical shock).
    ConvergenceError
        If the shock-angle iteration fails.
    """
    mach, cone, gamma = prep(mach, cone_angle, gamma)
    shape = mach.shape
    mach, cone, gamma = mach.ravel(), cone.ravel(), gamma.ravel()
    m, c = np.real(mach), np.real(cone)
    if np.any(m <= 1.0):
        raise ValueError(f"taylor_maccoll: freestream Mach must be > 1, got {np.min(m)}")
    if np.any(c < 0.0):
        raise ValueError("taylor_maccoll: cone half-angle must be >= 0")
    # cone_angle == 0 and slender cones (M theta_c < _SLENDER_K): the Mach cone.
    beta = np.arcsin(1.0 / mach)
    slender = (c > 0.0) & (m * c < _SLENDER_K)
    small = (c > 0.0) & ~slender & (c < _SMALL_CONE)
    live = np.flatnonzero(c >= _SMALL_CONE)  # never slender (M > 1)
    v_c = _v_prime(mach, gamma)
    if live.size:
        beta[live], v_c[live] = _solve_live(mach[live], cone[live], gamma[live], tol, maxiter)
    if small.any():
        i = np.flatnonzero(small)
        beta[i], v_c[i] = _solve_small(mach[i], cone[i], gamma[i], tol, maxiter)
    mach_c = _mach_from_v(v_c, gamma)
    mn1 = mach * np.sin(beta)
    mach_n2, p_sh, _, _, p0r = _normal_relations(mn1, gamma)
    delta = np.arctan(_tan_theta(mach, beta, gamma))
    t_ratio = _t0_t(mach, gamma) / _t0_t(mach_c, gamma)
    p_c = p0r * t_ratio ** (gamma / (gamma - 1.0))
    if slender.any():
        i = np.flatnonzero(slender)
        p_c[i], t_ratio[i], mach_c[i] = _slender_surface(mach[i], cone[i], gamma[i])

    def o(x):
        return out(np.reshape(x, shape))

    return ConeFlow(
        shock_angle=o(beta),
        mach_surface=o(mach_c),
        p_surface_ratio=o(p_c),
        p_shock_ratio=o(p_sh),
        T_surface_ratio=o(t_ratio),
        rho_surface_ratio=o(p_c / t_ratio),
        p0_ratio=o(p0r),
        mach_shock=o(mach_n2 / np.sin(beta - delta)),
    )


def _cone_of_beta(mach, beta, gamma):
    """Cone half-angle theta_c(beta) whose conical shock has angle ``beta`` (0 if not found)."""
    theta_c, _, found, _ = _surface(mach, beta, gamma, 0.02 * np.real(beta))
    return np.where(found, theta_c, 0.0)


def max_cone_angle(mach, gamma=1.4):
    """Maximum half-angle of a cone with an attached conical shock (Taylor & Maccoll 1933).

    theta_c(beta) is maximised over beta by golden-section search on real values; the result at
    the optimal beta* is then re-evaluated with the (possibly complex) inputs. By the envelope
    theorem (d theta_c / d beta = 0 at beta*) this carries the exact complex-step derivative.

    Parameters
    ----------
    mach : array_like
        Freestream Mach number (> 1).
    gamma : array_like, optional
        Ratio of specific heats.
    """
    mach, gamma = prep(mach, gamma)
    shape = mach.shape
    mach, gamma = mach.ravel(), gamma.ravel()
    m, g = np.real(mach), np.real(gamma)
    if np.any(m <= 1.0):
        raise ValueError("max_cone_angle: freestream Mach must be > 1")
    mu = np.arcsin(1.0 / m)
    bstar, _ = _golden_max(lambda b: _cone_of_beta(m, b, g), mu + 1e-6, 0.5 * np.pi - 1e-6, 42)
    return out(np.reshape(_cone_of_beta(mach, bstar + 0.0 * mach, gamma), shape))


@dataclass(frozen=True)
class ConeField:
    """Conical (Taylor-Maccoll) flow field between the shock and the cone, on a theta grid.

    ``theta`` runs from the shock angle (index 0) down to the cone angle (last index); velocity
    components are normalised by V_max (Anderson MCF eq. 10.16); ratios are to freestream.
    """

    theta: np.ndarray
    v_r: np.ndarray
    v_theta: np.ndarray
    mach: np.ndarray
    p_ratio: np.ndarray
    T_ratio: np.ndarray
    rho_ratio: np.ndarray
    cone_angle: float
    shock_angle: float
    p0_ratio: float


def _march_field(vr, vt, beta, theta_c, n, nsub, k):
    """DOP853 march of eq. 10.15 from the shock to ``theta_c`` on n uniform nodes (real floats).

    Each of the n - 1 intervals takes ``nsub`` equal DOP853 steps (``_dp_march``); returns the
    node values of V_r', V_theta' as lists.
    """
    vrs, vts = [vr], [vt]
    dth = (theta_c - beta) / (n - 1)
    h = dth / nsub
    for i in range(n - 1):
        th0 = beta + i * dth
        hs = [h] * nsub
        cots = [[1.0 / math.tan(th0 + (j + c) * h) for c in _DP_C] for j in range(nsub)]
        vr, vt = _dp_march(vr, vt, hs, cots, k)
        vrs.append(vr)
        vts.append(vt)
    return vrs, vts


def cone_field(mach, shock_angle, gamma=1.4, n=200):
    """Taylor-Maccoll conical flow field behind a conical shock of given angle.

    The state just behind the shock follows from the oblique-shock jump (``_post_shock``, NACA
    1135 eqs. 93-99 and 138); the Taylor-Maccoll equation (Anderson MCF eq. 10.15) is integrated
    inwards with the DOP853 tableau of the fast path (``_dp_march``) on ``n`` equally spaced
    nodes from the shock to the cone surface, where V_theta' = 0. The cone angle is first located
    by the robust RK4 march (``_surface``) and then refined by Newton's method on the end node
    of the DOP853 march (dV_theta'/dtheta from eq. 10.15), so that V_theta' on the last node
    vanishes to rounding. At least 64 DOP853 steps are taken in total (``nsub`` steps per
    interval for small ``n``). Between shock and cone the flow is isentropic (Taylor & Maccoll
    1933): T/T_inf = (T0/T)(M_inf) / (T0/T)(M), p/p_inf = (p02/p01) (T/T_inf)^(g/(g-1)) (NACA
    1135 eqs. 43-44 with the total-pressure ratio of eq. 99), rho/rho_inf = (p/p_inf)/(T/T_inf).

    Real-valued only (a design-time tool, e.g. for osculating-cone waveriders); use
    :func:`taylor_maccoll` where complex-step derivatives are needed.

    Parameters
    ----------
    mach : float
        Freestream Mach number (> 1).
    shock_angle : float
        Conical shock half-angle beta in radians, mach_angle(mach) < beta < pi/2.
    gamma : float, optional
        Ratio of specific heats (> 1).
    n : int, optional
        Number of theta nodes (>= 2), shock first, cone last.

    Returns
    -------
    ConeField
        ``theta``, ``v_r``, ``v_theta`` (over V_max), ``mach``, ``p_ratio``, ``T_ratio``,
        ``rho_ratio`` (arrays of length n), scalars ``cone_angle``, ``shock_angle`` and the shock
        total-pressure ratio ``p0_ratio``.

    Raises
    ------
    ValueError
        For non-scalar or complex arguments, Mach <= 1, gamma <= 1, n < 2 or a shock angle outside
        (mach_angle, pi/2).
    ConvergenceError
        If the cone surface is not found.
    """
    for name, v in (("mach", mach), ("shock_angle", shock_angle), ("gamma", gamma)):
        if np.ndim(v) != 0 or np.iscomplexobj(v):
            raise ValueError(f"cone_field: {name} must be a real scalar, got {v!r}")
    if int(n) != n or n < 2:
        raise ValueError(f"cone_field: n must be an integer >= 2, got {n!r}")
    m, b, g, n = float(mach), float(shock_angle), float(gamma), int(n)
    if not m > 1.0:
        raise ValueError(f"cone_field: freestream Mach must be > 1, got {m}")
    if not g > 1.0:
        raise ValueError(f"cone_field: gamma must be > 1, got {g}")
    mu = math.asin(1.0 / m)
    if not mu < b < 0.5 * math.pi:
        raise ValueError(
            f"cone_field: shock angle {b} rad must lie between the Mach angle {mu} rad and pi/2"
        )
    with np.errstate(all="ignore"):
        vr0, vt0 = (float(v) for v in _post_shock(m, b, g))
        th_c, _, found, _ = _surface(
            np.array([m]), np.array([b]), np.array([g]), np.array([0.02 * b])
        )
    if not found[0]:
        raise ConvergenceError(f"cone_field: cone surface not found (Mach {m}, beta {b} rad)")
    th_c = float(th_c[0])
    k = 0.5 * (g - 1.0)
    nsub = max(1, math.ceil(64 / (n - 1)))
    for _ in range(8):
        vrs, vts = _march_field(vr0, vt0, b, th_c, n, nsub, k)
        dvt = float(_rhs(th_c, vrs[-1], vts[-1], g)[1])
        step = vts[-1] / dvt
        th_c -= step
        if abs(step) < 1e-15:
            break
    else:
        raise ConvergenceError(f"cone_field: cone-angle Newton did not converge (Mach {m})")
    vrs, vts = _march_field(vr0, vt0, b, th_c, n, nsub, k)
    theta = np.linspace(b, th_c, n)
    vr, vt = np.array(vrs), np.array(vts)
    mach_f = _mach_from_v(np.sqrt(vr * vr + vt * vt), g)
    p0r = float(_normal_relations(m * math.sin(b), g)[4])
    t_ratio = _t0_t(m, g) / _t0_t(mach_f, g)
    p_ratio = p0r * t_ratio ** (g / (g - 1.0))
    return ConeField(
        theta=theta,
        v_r=vr,
        v_theta=vt,
        mach=mach_f,
        p_ratio=p_ratio,
        T_ratio=t_ratio,
        rho_ratio=p_ratio / t_ratio,
        cone_angle=th_c,
        shock_angle=b,
        p0_ratio=p0r,
    )

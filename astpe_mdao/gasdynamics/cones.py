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
"""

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


def _grid(m, beta, theta_end):
    """Real offsets theta_k - beta of the integration grid (k = 0 .. n1 + n2).

    Near the shock, a weak conical shock leaves a nearly sonic cross-flow (a^2 - V_theta^2 ~ 0,
    a singular line of eq. 10.15) and the solution varies on the scale beta - mu: ``n1`` steps
    grow geometrically from eps (beta - mu) to d1 (beta - theta_end). The remaining ``n2`` steps
    to ``theta_end`` have ln(theta) proportional to s^p, fine at the start and proportional to
    theta near the cone, where the cot(theta) term grows.
    """
    n1, n2, p = _GRID["n1"], _GRID["n2"], _GRID["p"]
    mu = np.arcsin(1.0 / m)
    span = beta - theta_end
    eps = _GRID["eps"] * (beta - mu) + 1e-14 * beta
    d1 = _GRID["d1"] * span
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
        Cone half-angle in radians (>= 0; 0 gives the Mach cone and freestream values).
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
    m, c, g = np.real(mach), np.real(cone), np.real(gamma)
    if np.any(m <= 1.0):
        raise ValueError(f"taylor_maccoll: freestream Mach must be > 1, got {np.min(m)}")
    if np.any(c < 0.0):
        raise ValueError("taylor_maccoll: cone half-angle must be >= 0")
    beta = np.arcsin(1.0 / mach)  # cone_angle == 0: the Mach cone
    live = np.flatnonzero(c > 0.0)
    cplx = np.iscomplexobj(mach)
    if live.size:
        ml, cl, gl = m[live], c[live], g[live]
        lo, hi, ok = _bracket(ml, cl, gl)
        if not np.all(ok):
            i = first_index(~ok)
            raise ShockDetachedError(_cone_message(ml[i], cl[i], gl[i]))
        b = _illinois(ml, cl, gl, lo, hi)
        if cplx:
            mc, cc, gc = mach[live], cone[live], gamma[live]
            h = 1e-7 * b
            dr = (_residual(ml, b + h, cl, gl) - _residual(ml, b - h, cl, gl)) / (2.0 * h)
            b = b.astype(complex)
            for it in range(maxiter):
                step = _residual(mc, b, cc, gc) / dr
                b = b - step
                if np.all(np.abs(step.imag) <= tol * np.abs(b.imag) + 1e-300):
                    break
                if it == maxiter - 1:
                    raise ConvergenceError(
                        "taylor_maccoll: complex Newton on the shock angle did not converge"
                    )
        beta[live] = b
    # Surface state; for cone_angle == 0 the "surface" is the freestream behind a Mach wave.
    v_inf = _v_prime(mach, gamma)
    v_c = v_inf.copy()
    if live.size:
        _, vr_c, found, _ = _surface(mach[live], beta[live], gamma[live], 0.5 * c[live])
        if not found.all():
            raise ConvergenceError("taylor_maccoll: cone surface not reached")
        v_c[live] = vr_c
    mach_c = _mach_from_v(v_c, gamma)
    mn1 = mach * np.sin(beta)
    mach_n2, p_sh, _, _, p0r = _normal_relations(mn1, gamma)
    delta = np.arctan(_tan_theta(mach, beta, gamma))
    t_ratio = _t0_t(mach, gamma) / _t0_t(mach_c, gamma)
    p_c = p0r * t_ratio ** (gamma / (gamma - 1.0))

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

"""Tabulated Taylor-Maccoll cone solution: a fast, smooth, complex-step-safe interpolant.

The exact solver (:func:`astpe_mdao.gasdynamics.cones.taylor_maccoll`) costs about 0.4 ms per
cone; the modified shock-expansion march (``astpe_mdao.vehicle.shock_expansion``) needs a cone
solution at every compression panel. This module tabulates the solution once (the generator
``python -m astpe_mdao.gasdynamics.cone_table`` rebuilds ``data/cone_table.npz``, ~30 s, from the
Taylor-Maccoll equation, see :func:`build`) and evaluates a tensor-product cubic spline.

Coordinates (chosen here so that the tabulated functions are smooth):

- Mach: ``x = ln sqrt(M^2 - 1)`` (the supersonic similarity parameter sqrt(M^2 - 1) in
  logarithmic form: the transonic end M -> 1 is stretched, the hypersonic end, where the
  solution depends on M through powers, compressed), 72 uniform nodes for 1.05 <= M <= 30.
- Angle: ``s = theta_c / theta_c,max(M)`` (``theta_c,max`` from :func:`max_cone_angle`,
  tabulated as ln theta_c,max(x) on the Mach nodes and spline-interpolated), then
  ``phi = asin(sqrt(s))`` and ``psi = sqrt(phi / phi_max)``, 97 uniform nodes in psi for
  0 <= s <= 0.95. The slender-cone pressure rises like theta^2 (2 ln(2 / (beta theta)) - 1)
  (linearised slender-body theory, e.g. Liepmann and Roshko, *Elements of Gasdynamics*), i.e. like
  s^2 ln s, which a cubic in s resolves badly; in psi it behaves like psi^8 ln psi. Near
  detachment (s -> 1) theta_c(beta) has a maximum, so the solution behaves like
  sqrt(1 - s) = cos(phi): smooth in phi, hence in psi.

Tabulated quantities (gamma = 1.4 only): ln(p_c/p_inf), ln(T_c/T_inf), ln(M_c/M_inf) and
beta - mu (shock angle minus the Mach angle asin(1/M)). At s = 0 the nodes hold the exact limits
(0, 0, 0, 0), so the interpolant gives exactly p, T ratios = 1, M_c = M and beta = mu on the
zero-angle edge, and its psi-derivative there is clamped to zero (the functions are even in psi).

The node slopes are those of the not-a-knot cubic spline (clamped slope zero at psi = 0), so the
interpolant is the C2 tensor-product bicubic spline through the nodes; each cell is stored as a
4 x 4 power-basis coefficient block (computed when the table is loaded; the file holds only node
values, 208 kB). The cell index is chosen from real parts and the polynomial evaluated on the
(possibly complex) local coordinates, so complex-step perturbations propagate. Outside the table
(Mach outside [1.05, 30], s > 0.95, or gamma != 1.4) the exact ``taylor_maccoll`` is called
instead (it raises ``ShockDetachedError`` for a detached shock).

Measured accuracy of the shipped table (generator self-check, 200 random points against the
generator's solver): p ratio 2.5e-7, T ratio 1.7e-7, M_c 1.0e-7 relative, shock angle 1e-7 rad.
Evaluation of 200 points (measured): 0.17 ms real, 0.24 ms complex (``_eval_kernel``); 0.32 ms
and 0.41 ms through :func:`cone_surface` (argument checks and domain masks).
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from astpe_mdao.gasdynamics.cones import max_cone_angle, taylor_maccoll

DATA_FILE = Path(__file__).parent / "data" / "cone_table.npz"
GAMMA = 1.4
MACH_MIN, MACH_MAX = 1.05, 30.0
S_MAX = 0.95
# Table size: chosen so that the p-ratio error at random points is well below 1e-6 (measured by
# the generator's self-check and the tests; the Mach direction dominates at 48 x 81, 1e-6).
N_X, N_PSI = 72, 97
PHI_MAX = float(np.arcsin(np.sqrt(S_MAX)))

# Hermite -> power basis on [0, 1]: p(t) = [1 t t^2 t^3] . (_HM @ [f0, f1, f0', f1']).
_HM = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [-3.0, 3.0, -2.0, -1.0],
                [2.0, -2.0, 1.0, 1.0]])


@dataclass(frozen=True)
class ConeSurface:
    """Cone surface state from the table (ratios to the upstream state)."""

    p_ratio: np.ndarray
    T_ratio: np.ndarray
    mach: np.ndarray
    shock_angle: np.ndarray
    theta_max: np.ndarray


def _x_of_mach(mach):
    return 0.5 * np.log(mach * mach - 1.0)


def _spline_slopes(f, clamp_start=False):
    """Node slopes (per unit index) of the cubic spline through ``f`` along axis 0.

    Not-a-knot end conditions (third derivative continuous at the second and the last-but-one
    node) or, with ``clamp_start``, slope zero at the first node. Dense solve: tables are small.
    """
    n = f.shape[0]
    a = np.zeros((n, n))
    r = np.zeros_like(f)
    for i in range(1, n - 1):
        a[i, i - 1 : i + 2] = (1.0, 4.0, 1.0)
        r[i] = 3.0 * (f[i + 1] - f[i - 1])
    # Not-a-knot (from equal third derivatives of the two end cells): m0 - m2 = 2(2f1 - f0 - f2).
    if clamp_start:
        a[0, 0] = 1.0
    else:
        a[0, 0], a[0, 2] = 1.0, -1.0
        r[0] = 2.0 * (2.0 * f[1] - f[0] - f[2])
    a[-1, -1], a[-1, -3] = 1.0, -1.0
    r[-1] = -2.0 * (2.0 * f[-2] - f[-1] - f[-3])
    return np.linalg.solve(a, r.reshape(n, -1)).reshape(f.shape)


def _cell_coefficients(q):
    """Power-basis bicubic coefficients (nx-1, ny-1, 4, 4, nq) from node values q (nq, nx, ny)."""
    f = np.moveaxis(q, 0, -1)  # (nx, ny, nq)
    fx = _spline_slopes(f)
    fy = np.moveaxis(_spline_slopes(np.moveaxis(f, 1, 0), clamp_start=True), 0, 1)
    fxy = np.moveaxis(_spline_slopes(np.moveaxis(fx, 1, 0), clamp_start=True), 0, 1)
    g = np.empty((f.shape[0] - 1, f.shape[1] - 1, 4, 4, f.shape[2]))
    for a, (sa, da) in enumerate(((0, 0), (1, 0), (0, 1), (1, 1))):  # x: f0, f1, f0', f1'
        for b, (sb, db) in enumerate(((0, 0), (1, 0), (0, 1), (1, 1))):
            src = (f, fy, fx, fxy)[2 * da + db]
            g[:, :, a, b] = src[sa : sa + f.shape[0] - 1, sb : sb + f.shape[1] - 1]
    return np.einsum("ia,xyabq,jb->xyijq", _HM, g, _HM)


class _Table:
    """Loaded table: grid constants and per-cell coefficients."""

    def __init__(self, path=DATA_FILE):
        with np.load(path) as d:
            q = d["q"]
            log_tmax = d["log_theta_max"]
            self.x0, self.hx = float(d["x0"]), float(d["hx"])
            self.hpsi = float(d["hpsi"])
        self.nx, self.npsi = q.shape[1], q.shape[2]
        self.coef = _cell_coefficients(q)
        self.flat_coef = self.coef.reshape((-1,) + self.coef.shape[2:])
        slopes = _spline_slopes(log_tmax)
        g = np.stack([log_tmax[:-1], log_tmax[1:], slopes[:-1], slopes[1:]], axis=-1)
        self.tmax_coef = g @ _HM.T  # (nx-1, 4)
        self.x_max = self.x0 + self.hx * (self.nx - 1)


_TABLE = None


def _table():
    global _TABLE
    if _TABLE is None:
        _TABLE = _Table()
    return _TABLE


def _mach_cell(tab, mach):
    """Mach cell index (from real parts, clipped to the table) and local coordinate in [0, 1]."""
    xi = (_x_of_mach(mach) - tab.x0) / tab.hx
    ix = np.minimum(np.maximum(np.floor(np.real(xi)).astype(np.intp), 0), tab.nx - 2)
    return ix, xi - ix


def _log_theta_max(tab, mach, cell=None):
    """Spline-interpolated ln theta_c,max(M) (no checks)."""
    ix, t = _mach_cell(tab, mach) if cell is None else cell
    c = tab.tmax_coef[ix]
    return c[..., 0] + t * (c[..., 1] + t * (c[..., 2] + t * c[..., 3]))


def _theta_max_kernel(tab, mach):
    """Interpolated max cone angle (no checks)."""
    return np.exp(_log_theta_max(tab, mach))


def _eval_kernel(mach, theta, cell=None, tmax=None, want_beta=True):
    """Table evaluation without domain checks: (p ratio, T ratio, M_c, beta, theta_max, s).

    Horner evaluation of the cell's power-basis bicubic, first in the angle coordinate u, then
    in the Mach coordinate t. ``cell`` (from ``_mach_cell``) and ``tmax`` may be passed
    precomputed; with ``want_beta=False`` the shock angle is returned as None.
    """
    tab = _table()
    ix, t = _mach_cell(tab, mach) if cell is None else cell
    if tmax is None:
        tmax = np.exp(_log_theta_max(tab, mach, (ix, t)))
    s = theta / tmax
    yi = np.sqrt(np.arcsin(np.sqrt(s)) / PHI_MAX) / tab.hpsi
    iy = np.minimum(np.maximum(np.floor(np.real(yi)).astype(np.intp), 0), tab.npsi - 2)
    u = (yi - iy)[..., None, None]
    c = tab.flat_coef.take(ix * (tab.npsi - 1) + iy, axis=0)  # (..., 4 t, 4 u, 4 quantities)
    a = c[..., 0, :] + u * (c[..., 1, :] + u * (c[..., 2, :] + u * c[..., 3, :]))
    t = t[..., None]
    q = a[..., 0, :] + t * (a[..., 1, :] + t * (a[..., 2, :] + t * a[..., 3, :]))
    lp, lt, lm, db = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    beta = np.arcsin(1.0 / mach) + db if want_beta else None
    return np.exp(lp), np.exp(lt), mach * np.exp(lm), beta, tmax, s


def in_table(mach, theta, gamma=GAMMA):
    """Boolean mask (real parts) of the points the table covers (else the exact solver is used)."""
    m, th = np.real(mach), np.real(theta)
    if np.any(np.real(gamma) != GAMMA):
        return np.zeros(np.broadcast(m, th).shape, dtype=bool)
    ok_m = (m >= MACH_MIN) & (m <= MACH_MAX)
    tmax = np.real(_theta_max_kernel(_table(), np.where(ok_m, m, 2.0)))
    return ok_m & (th >= 0.0) & (th <= S_MAX * tmax * (1.0 + 1e-12))


def cone_surface(mach, theta, gamma=GAMMA):
    """Cone surface state (table where covered, exact Taylor-Maccoll elsewhere).

    Parameters
    ----------
    mach : array_like
        Upstream Mach number (> 1), real or complex.
    theta : array_like
        Cone half-angle in radians (>= 0), real or complex.
    gamma : float, optional
        Ratio of specific heats; the table is for 1.4 only, other values use the exact solver.

    Returns
    -------
    ConeSurface
        ``p_ratio``, ``T_ratio`` (surface over upstream), surface ``mach``, ``shock_angle`` and
        the (table) ``theta_max`` of the upstream Mach number (NaN-free; where the Mach number is
        outside the table it is from :func:`max_cone_angle`).

    Raises
    ------
    ValueError
        For Mach <= 1 or a negative angle.
    ShockDetachedError
        From ``taylor_maccoll`` when the cone angle exceeds the maximum cone angle.
    """
    dtype = complex if np.iscomplexobj(mach) or np.iscomplexobj(theta) else float
    mach, theta = np.broadcast_arrays(np.asarray(mach, dtype=dtype), np.asarray(theta, dtype=dtype))
    shape = mach.shape
    mach, theta = mach.ravel(), theta.ravel()
    if np.any(np.real(mach) <= 1.0):
        raise ValueError("cone_surface: Mach number must be > 1")
    if np.any(np.real(theta) < 0.0):
        raise ValueError("cone_surface: cone half-angle must be >= 0")
    inside = in_table(mach, theta, gamma)
    safe_m = np.where(inside, mach, 2.0)
    # At theta = 0 every table output is stationary in theta (p, T ratios 1, M_c = M, beta = mu),
    # so the perturbation of theta is dropped there (the s -> psi map has an infinite slope).
    safe_t = np.where(inside & (np.real(theta) > 0.0), theta, 0.0)
    p, t, mc, beta, tmax, _ = _eval_kernel(safe_m, safe_t)
    if not inside.all():
        out_idx = np.nonzero(~inside)
        cf = taylor_maccoll(mach[out_idx], theta[out_idx], gamma)
        p, t, mc, beta, tmax = (np.array(a, dtype=dtype) for a in (p, t, mc, beta, tmax))
        p[out_idx], t[out_idx] = cf.p_surface_ratio, cf.T_surface_ratio
        mc[out_idx] = cf.mach_surface
        beta[out_idx] = cf.shock_angle
        mo = np.real(mach[out_idx])
        far = (mo < MACH_MIN) | (mo > MACH_MAX) | (np.real(gamma) != GAMMA)
        if far.any():
            tm = np.array(tmax[out_idx])
            tm[far] = max_cone_angle(mo[far], np.real(gamma))
            tmax[out_idx] = tm
    def o(v):
        v = np.reshape(v, shape)
        return v[()] if v.ndim == 0 else v

    return ConeSurface(o(p), o(t), o(mc), o(beta), o(tmax))


# Below this value of M theta_c the exact solver is replaced by slender-body theory at the nodes
# (module docstring of ``build``).
_SLENDER_K = 6e-3


def _solve_nodes(mach, theta, gamma=GAMMA, tol=1e-14, maxiter=200):
    """Accurate Taylor-Maccoll node values by Illinois iteration on the shock angle.

    ``taylor_maccoll`` (cones.py) is not reliable for cone angles below ~5e-3 rad (it converges
    to wrong roots or fails to bracket, e.g. 20 % pressure error at M = 5, theta_c = 3e-3), so
    the generator solves theta_c(beta) = theta with its own bracket [mu, beta*], beta* the shock
    angle of the maximum cone angle (golden-section search as in ``max_cone_angle``), using the
    library's RK4 integration ``cones._surface`` (inner end 0.2 theta). Agrees with
    ``taylor_maccoll`` to ~1e-10 in p where that is reliable. Returns beta, p, T ratios, M_c.
    """
    from astpe_mdao.gasdynamics import cones
    from astpe_mdao.gasdynamics.isentropic_flow import _t0_t
    from astpe_mdao.gasdynamics.shocks import _normal_relations

    m, th = np.asarray(mach, float), np.asarray(theta, float)
    g = gamma + 0.0 * m
    mu = np.arcsin(1.0 / m)
    bstar, _ = cones._golden_max(
        lambda b: cones._cone_of_beta(m, b, g), mu + 1e-6, 0.5 * np.pi - 1e-6, 42
    )

    def resid(b):
        tc, _, found, _ = cones._surface(m, b, g, 0.2 * th)
        return np.where(found, tc - th, -0.8 * th)

    lo, hi = mu + 1e-13, bstar.copy()
    flo, fhi = resid(lo), resid(hi)
    side = np.zeros_like(m)
    for _ in range(maxiter):
        x = hi - fhi * (hi - lo) / (fhi - flo)
        x = np.where((x > lo) & (x < hi), x, 0.5 * (lo + hi))
        fx = resid(x)
        neg = fx < 0.0
        lo, hi = np.where(neg, x, lo), np.where(neg, hi, x)
        flo = np.where(neg, fx, np.where(side == -1, 0.5 * flo, flo))
        fhi = np.where(neg, np.where(side == 1, 0.5 * fhi, fhi), fx)
        side = np.where(neg, 1, -1)
        if np.all((np.abs(fx) < tol * th) | (hi - lo < 1e-15)):
            break
    beta = np.where(np.abs(flo) < np.abs(fhi), lo, hi)
    tc, vr, found, _ = cones._surface(m, beta, g, 0.2 * th)
    if not np.all(found & (np.abs(tc - th) < 1e-7 * th + 1e-10)):  # RK4-grid noise
        raise RuntimeError("cone_table.build: node solve did not converge")
    mc = cones._mach_from_v(vr, g)
    p0r = _normal_relations(m * np.sin(beta), g)[4]
    tr = _t0_t(m, g) / _t0_t(mc, g)
    return beta, p0r * tr ** (gamma / (gamma - 1.0)), tr, mc


def _slender_nodes(mach, theta, gamma=GAMMA):
    """Slender-cone node values where M theta_c < ``_SLENDER_K``.

    Surface pressure coefficient Cp = theta^2 (2 ln(2 / (beta theta)) - 1), beta = sqrt(M^2-1)
    (linearised slender-body theory of the cone, e.g. Liepmann and Roshko, *Elements of
    Gasdynamics*, 1957; verified here against ``_solve_nodes``, see below),
    p/p_inf = 1 + (gamma/2) M^2 Cp; T and M_c from the isentropic relations (the shock strength is
    O(theta^4), its entropy jump third order in it). Relative error of p - 1 measured against
    ``_solve_nodes``: ~5 (M theta)^2, i.e. < 2e-4 of p - 1, < 1e-8 of p, at M theta < 6e-3.
    """
    bb = np.sqrt(mach * mach - 1.0)
    cp = theta * theta * (2.0 * np.log(2.0 / (bb * theta)) - 1.0)
    p = 1.0 + 0.5 * gamma * mach * mach * cp
    t = p ** ((gamma - 1.0) / gamma)
    mc = np.sqrt(((1.0 + 0.5 * (gamma - 1.0) * mach * mach) / t - 1.0) / (0.5 * (gamma - 1.0)))
    return p, t, mc


def build(n_x=N_X, n_psi=N_PSI, path=DATA_FILE):
    """Rebuild the table file from the Taylor-Maccoll equation (about a minute).

    Node values: ``_solve_nodes`` (exact Taylor-Maccoll shooting on the library's integrator);
    where M theta_c < 6e-3 the slender-body values of ``_slender_nodes``, with the shock angle
    from beta - mu proportional to theta_c^4 (the measured scaling of the weak conical shock,
    exponent 4.00 at M = 10 and 30) anchored at the first exact node of the same Mach number.
    theta_c,max from :func:`max_cone_angle`.
    """
    x0, x1 = _x_of_mach(MACH_MIN), _x_of_mach(MACH_MAX)
    x = np.linspace(x0, x1, n_x)
    mach = np.sqrt(1.0 + np.exp(2.0 * x))
    tmax = max_cone_angle(mach, GAMMA)
    psi = np.linspace(0.0, 1.0, n_psi)
    s = np.sin(PHI_MAX * psi * psi) ** 2
    mm, ss = np.meshgrid(mach, s, indexing="ij")
    th = ss * tmax[:, None]
    slender = mm * th < _SLENDER_K
    exact = ~slender
    beta, p, t, mc = (np.zeros_like(mm) for _ in range(4))
    beta[exact], p[exact], t[exact], mc[exact] = _solve_nodes(mm[exact], th[exact])
    live = slender & (th > 0.0)
    p[live], t[live], mc[live] = _slender_nodes(mm[live], th[live])
    dbeta = beta - np.arcsin(1.0 / mm)
    first = np.argmax(exact, axis=1)
    rows = np.arange(n_x)
    anchor = dbeta[rows, first] / th[rows, first] ** 4
    dbeta = np.where(slender, anchor[:, None] * th**4, dbeta)
    q = np.zeros((4, n_x, n_psi))
    q[0, :, 1:] = np.log(p[:, 1:])
    q[1, :, 1:] = np.log(t[:, 1:])
    q[2, :, 1:] = np.log(mc[:, 1:] / mm[:, 1:])
    q[3, :, 1:] = dbeta[:, 1:]
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(
        path,
        q=q,
        log_theta_max=np.log(tmax),
        x0=x0,
        hx=x[1] - x[0],
        hpsi=psi[1] - psi[0],
        gamma=GAMMA,
        mach_range=np.array([MACH_MIN, MACH_MAX]),
        s_max=S_MAX,
    )
    global _TABLE
    _TABLE = None
    return path


def _self_check(n=200, seed=1):
    """Max relative errors (p, T, M_c) and max shock-angle error of the table at random points.

    Reference: ``_solve_nodes`` (``taylor_maccoll`` is unreliable below ~5e-3 rad).
    """
    rng = np.random.default_rng(seed)
    mach = np.exp(rng.uniform(np.log(MACH_MIN), np.log(MACH_MAX), n))
    s = rng.uniform(0.0, S_MAX, n)
    tmax = np.real(_theta_max_kernel(_table(), mach))
    tab = cone_surface(mach, s * tmax)
    beta, p, t, mc = _solve_nodes(mach, s * tmax)
    return (
        np.max(np.abs(tab.p_ratio / p - 1.0)),
        np.max(np.abs(tab.T_ratio / t - 1.0)),
        np.max(np.abs(tab.mach / mc - 1.0)),
        np.max(np.abs(tab.shock_angle - beta)),
    )


if __name__ == "__main__":
    out = build()
    print(f"wrote {out} ({out.stat().st_size / 1024:.1f} kB)")
    print("max rel. error p, T, M_c; abs. error beta (200 random points):", _self_check())

"""Planar method of characteristics (MOC): minimum-length nozzle, truncation, integrated loads.

Flow model: steady, two-dimensional planar, irrotational and homentropic flow of a calorically
perfect gas with a given ratio of specific heats ``gamma`` (the frozen combustor exhaust of
AIAA 2010-1122 sec. II, "Nozzle", Fig. 12).

Relations used (Anderson, J. D., *Modern Compressible Flow*, 3rd ed., McGraw-Hill, 2003):

* characteristic directions dy/dx = tan(theta -+ mu), mu = arcsin(1/M)  (sec. 11.3);
* compatibility relations K- = theta + nu(M) along C-, K+ = theta - nu(M) along C+  (sec. 11.4);
* unit processes theta = (K- + K+)/2, nu = (K- - K+)/2 at an intersection, theta = 0 on the
  symmetry line, and straight characteristic segments whose slope is the average of the
  characteristic angles at their two end points  (sec. 11.5);
* the minimum-length nozzle with a sharp throat: a centred Prandtl-Meyer fan at the throat corner
  with the maximum wall angle theta_w,max = nu(M_e)/2, the wall points where the C+
  characteristics meet the wall streamline, the wall segment slope the average of the flow angles
  at its ends, and the wall straight (theta = 0) at the exit  (sec. 11.7);
* the Prandtl-Meyer function (sec. 4.14) and the isentropic relations (secs. 3.5 and 5.4) from
  :mod:`astpe_mdao.gasdynamics`.

Net indexing. The C- characteristics of the corner fan are numbered i = 1..n with the corner flow
angle theta_i; C+ number j = 1..n starts where C- number j meets the symmetry line. Point (i, j),
1 <= j <= i <= n, is the intersection of C- i and C+ j; (j, j) lies on the symmetry line; the
"point" (i, 0) is the corner seen from C- i. With theta_0 = 0, K- = 2 theta_i along C- i and
K+ = -2 theta_j along C+ j, so every state is known in closed form:

    theta(i, j) = theta_i - theta_j,    nu(i, j) = theta_i + theta_j,

and only the positions need the marching (done along anti-diagonals i + j = const, vectorised).
The wall point W_j is on C+ j downstream of the last fan characteristic, in the simple-wave region
with the state of (n, j); the corner seen from the wall (downstream of the fan) has the state of
(n, 0): theta = nu = theta_max.

Geometry convention. ``y`` is the distance from the plane of symmetry y = 0 and the throat is the
line x = 0, 0 <= y <= ``throat_height``. For a symmetric two-dimensional nozzle
``throat_height`` is the throat half-height; for the single-expansion ramp nozzle of a scramjet
the plane y = 0 is the flat cowl-side wall (a streamline of the symmetric flow, so it replaces the
symmetry plane exactly) and ``throat_height`` is the full throat gap; the contour is the ramp.

Non-dimensionalisation (per unit depth): lengths by nothing (same units as ``throat_height``);
forces and stream thrusts by p0 h*, mass flows by rho0 a0 h*, where h* = ``throat_height`` and
p0, rho0, a0 are the stagnation pressure, density and speed of sound of the flow.

Complex step: ``mach_exit``, ``gamma``, ``throat_height``, ``first_angle`` and the truncation may
be complex; every branch, sort and segment selection is decided on real parts.
"""

from dataclasses import dataclass, field

import numpy as np

from astpe_mdao.csmath import cs_where, real, result_dtype
from astpe_mdao.gasdynamics.expansion import prandtl_meyer, prandtl_meyer_inverse
from astpe_mdao.gasdynamics.isentropic_flow import isentropic

__all__ = [
    "MOCMesh",
    "NozzleFlow",
    "line_fluxes",
    "minimum_length_nozzle",
    "throat_fluxes",
    "truncate_nozzle",
    "wall_axial_force",
]


@dataclass(frozen=True)
class MOCMesh:
    """States at the points (i, j), 1 <= j <= i <= n, of the characteristic net (flat arrays).

    Attributes
    ----------
    i, j : ndarray of int
        Index of the C- (from the corner fan) and of the C+ (from the symmetry line) through the
        point; ``i == j`` on the symmetry line.
    x, y : ndarray
        Position (units of ``throat_height``).
    theta, nu, mach : ndarray
        Flow angle and Prandtl-Meyer angle (radians), Mach number.
    k_minus, k_plus : ndarray
        Riemann invariants K- = theta + nu and K+ = theta - nu (Anderson 2003 sec. 11.4).
    p_p0, T_T0 : ndarray
        Isentropic static-to-stagnation pressure and temperature ratios.
    """

    i: np.ndarray
    j: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    nu: np.ndarray
    mach: np.ndarray
    k_minus: np.ndarray
    k_plus: np.ndarray
    p_p0: np.ndarray
    T_T0: np.ndarray


@dataclass(frozen=True)
class _Net:
    """Full net kept for truncation: (n+1, n+1) arrays over (i, j) (upper triangle unused)."""

    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    nu: np.ndarray
    x_wall: np.ndarray  # W_1..W_n
    y_wall: np.ndarray


@dataclass(frozen=True)
class NozzleFlow:
    """Method-of-characteristics nozzle solution (see the module docstring for conventions).

    Attributes
    ----------
    mach_exit : scalar
        Design exit Mach number M_e.
    gamma : scalar
        Ratio of specific heats.
    n : int
        Number of characteristics of the corner fan.
    throat_height : scalar
        h*: distance from the symmetry plane (or the cowl-side wall) to the throat corner.
    corner_angle : scalar
        Wall angle just downstream of the throat corner, nu(M_e)/2 (radians).
    length : scalar
        Axial length of the wall contour (throat to exit).
    area_ratio : scalar
        A_e/A* = y_wall[-1] / throat_height (exit height over throat height).
    x_wall, y_wall : ndarray
        Wall contour from the throat corner (0, h*) to the exit, n + 1 points (truncated: the
        points upstream of the cut and the cut point).
    theta_wall, mach_wall, p_wall, T_wall : ndarray
        Flow angle, Mach number, p/p0 and T/T0 at the wall points; at the corner the state just
        downstream of the fan (theta = nu = corner_angle).
    mesh : MOCMesh
        The interior and symmetry-line points of the full net (not truncated).
    y_exit, theta_exit, mach_exit_line, p_exit : ndarray
        Profile on the exit line x = length from the symmetry plane to the wall (uniform at M_e
        for the design nozzle).
    mass_throat, mass_exit : scalar
        Mass flow per unit depth across the throat and the exit line, over rho0 a0 h*.
    thrust_throat, thrust_exit : scalar
        Axial stream thrust per unit depth (mdot u + p A) across the throat and the exit line,
        over p0 h*.
    wall_axial_force : scalar
        Integral of p dy along the wall over p0 h*: the axial force of the wall on the gas (+x),
        equal and opposite to the pressure force of the gas on the wall (the thrust, -x). The
        symmetry plane carries no axial force.
    truncated : bool
        True for a nozzle returned by :func:`truncate_nozzle`.
    """

    mach_exit: complex
    gamma: complex
    n: int
    throat_height: complex
    corner_angle: complex
    length: complex
    area_ratio: complex
    x_wall: np.ndarray
    y_wall: np.ndarray
    theta_wall: np.ndarray
    mach_wall: np.ndarray
    p_wall: np.ndarray
    T_wall: np.ndarray
    mesh: MOCMesh
    y_exit: np.ndarray
    theta_exit: np.ndarray
    mach_exit_line: np.ndarray
    p_exit: np.ndarray
    mass_throat: complex
    mass_exit: complex
    thrust_throat: complex
    thrust_exit: complex
    wall_axial_force: complex
    truncated: bool = False
    _net: _Net = field(default=None, repr=False, compare=False)

    @property
    def mass_balance_error(self):
        """mass_exit / mass_throat - 1 (zero for exact conservation)."""
        return self.mass_exit / self.mass_throat - 1.0

    @property
    def momentum_balance_error(self):
        """(thrust_throat + wall_axial_force) / thrust_exit - 1 (zero for exact conservation)."""
        return (self.thrust_throat + self.wall_axial_force) / self.thrust_exit - 1.0


# --- fluxes ------------------------------------------------------------------------------------


def _state(mach, gamma):
    """p/p0, T/T0 and rho/rho0 (Anderson 2003 eqs. 3.28-3.31 via :func:`isentropic`)."""
    r = isentropic(mach, gamma)
    return 1.0 / r.p0_p, 1.0 / r.T0_T, 1.0 / r.rho0_rho


def line_fluxes(x, y, theta, mach, gamma=1.4, throat_height=1.0):
    """Mass flow and axial stream thrust per unit depth across a polyline (trapezoidal rule).

    With the velocity q (angle theta) and the line element (dx, dy), the mass flux is
    rho q (cos theta dy - sin theta dx) and the axial momentum flux plus pressure is
    rho q^2 cos theta (cos theta dy - sin theta dx) + p dy (control-volume momentum balance,
    Anderson 2003 sec. 2.6), with rho q^2 = gamma p M^2 and q / a0 = M sqrt(T/T0).

    Parameters
    ----------
    x, y : array_like
        Points of the line (ordered so that the flow crosses it from left to right when walking
        in +y, e.g. a vertical line from the symmetry plane to the wall).
    theta, mach : array_like
        Flow angle (radians) and Mach number at the points.
    gamma : scalar, optional
        Ratio of specific heats.
    throat_height : scalar, optional
        Reference length h*.

    Returns
    -------
    mass, thrust : scalar
        Mass flow over rho0 a0 h*, axial stream thrust over p0 h*.
    """
    x, y, theta, mach = (np.asarray(a) for a in (x, y, theta, mach))
    p, t, rho = _state(mach, gamma)
    c, s = np.cos(theta), np.sin(theta)
    flux = rho * mach * np.sqrt(t)
    gm2 = gamma * mach * mach
    dx, dy = np.diff(x), np.diff(y)

    def avg(f):
        return 0.5 * (f[1:] + f[:-1])

    mass = np.sum(avg(flux * c) * dy - avg(flux * s) * dx) / throat_height
    thrust = np.sum(avg(p * (1.0 + gm2 * c * c)) * dy - avg(p * gm2 * c * s) * dx)
    return mass, thrust / throat_height


def throat_fluxes(gamma=1.4, mach=1.0):
    """Mass flow over rho0 a0 h* and stream thrust over p0 h* of a uniform throat at ``mach``.

    rho u / (rho0 a0) = (rho/rho0) M sqrt(T/T0) and (p + rho u^2)/p0 = (p/p0)(1 + gamma M^2)
    (Anderson 2003 secs. 3.5 and 5.4).
    """
    p, t, rho = _state(mach, gamma)
    return rho * mach * np.sqrt(t), p * (1.0 + gamma * mach * mach)


def wall_axial_force(y_wall, p_wall, throat_height=1.0):
    """Trapezoidal integral of p dy along the wall over p0 h* (axial force of the wall on the gas).

    Parameters
    ----------
    y_wall : array_like
        Wall ordinates in flow order.
    p_wall : array_like
        p/p0 at those points.
    throat_height : scalar, optional
        Reference length h*.
    """
    y_wall, p_wall = np.asarray(y_wall), np.asarray(p_wall)
    return np.sum(0.5 * (p_wall[1:] + p_wall[:-1]) * np.diff(y_wall)) / throat_height


# --- design mode -------------------------------------------------------------------------------


def _check_scalar(name, value):
    if np.ndim(value) != 0:
        raise ValueError(f"{name} must be a scalar, got shape {np.shape(value)}")


def minimum_length_nozzle(mach_exit, gamma=1.4, n=50, throat_height=1.0, first_angle=None):
    """Minimum-length planar nozzle with a sharp throat by the MOC (Anderson 2003 sec. 11.7).

    The corner fan is discretised into ``n`` C- characteristics with flow angles
    theta_1 < ... < theta_n = theta_max = nu(M_e)/2, equally spaced from ``first_angle``
    (default half a spacing, theta_1 = theta_max / (2 n - 1), which makes the exit area ratio
    converge about twice as fast as theta_1 = theta_max / n; Anderson's example uses a small
    first angle and equal increments). The C- characteristics reflect from the symmetry line as
    C+ characteristics; each C+ defines a wall point where it meets the wall streamline, whose
    slope is the average of the flow angles at its ends (sec. 11.7); the last wall point has
    theta = 0 (the wall is straightened at the exit) and the exit flow is uniform at M_e.

    Parameters
    ----------
    mach_exit : scalar
        Design exit Mach number M_e > 1 (real or complex).
    gamma : scalar, optional
        Ratio of specific heats (> 1).
    n : int, optional
        Number of characteristics in the corner fan (>= 2).
    throat_height : scalar, optional
        h* > 0, distance from the symmetry plane (or the flat cowl-side wall of a
        single-expansion ramp nozzle) to the throat corner.
    first_angle : scalar, optional
        Flow angle theta_1 of the first fan characteristic (radians),
        0 < theta_1 < nu(M_e)/2.

    Returns
    -------
    NozzleFlow
        Contour, net, wall and exit states and the integrated quantities.

    Raises
    ------
    ValueError
        For M_e <= 1, gamma <= 1, n < 2, throat_height <= 0 or first_angle out of range.
    """
    for name, v in (("mach_exit", mach_exit), ("gamma", gamma), ("throat_height", throat_height)):
        _check_scalar(name, v)
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 2:
        raise ValueError(f"n must be an integer >= 2, got {n!r}")
    n = int(n)
    if not real(mach_exit) > 1.0:
        raise ValueError(f"mach_exit must be > 1 (supersonic exit), got {mach_exit!r}")
    if not real(gamma) > 1.0:
        raise ValueError(f"gamma must be > 1, got {gamma!r}")
    if not real(throat_height) > 0.0:
        raise ValueError(f"throat_height must be > 0, got {throat_height!r}")
    dtype = result_dtype(mach_exit, gamma, throat_height, 0.0 if first_angle is None else
                         first_angle)
    h = np.asarray(throat_height, dtype=dtype)[()]
    theta_max = 0.5 * prandtl_meyer(np.asarray(mach_exit, dtype=dtype), gamma)
    if first_angle is None:
        theta_1 = theta_max / (2.0 * n - 1.0)
    else:
        _check_scalar("first_angle", first_angle)
        if not 0.0 < real(first_angle) < real(theta_max):
            raise ValueError(
                f"first_angle must lie in (0, nu(M_e)/2) = (0, {real(theta_max):.6g}) rad, "
                f"got {first_angle!r}"
            )
        theta_1 = np.asarray(first_angle, dtype=dtype)[()]
    frac = np.arange(n) / (n - 1.0)
    th = np.concatenate([np.zeros(1, dtype=dtype), theta_1 + (theta_max - theta_1) * frac])

    # Closed-form states (module docstring): theta = theta_i - theta_j, nu = theta_i + theta_j.
    theta = th[:, None] - th[None, :]
    nu = th[:, None] + th[None, :]
    mach = prandtl_meyer_inverse(nu, gamma)
    mu = np.arcsin(1.0 / mach)
    am, ap = theta - mu, theta + mu  # C- and C+ directions (Anderson 2003 sec. 11.3)

    x = np.zeros((n + 1, n + 1), dtype=dtype)
    y = np.zeros((n + 1, n + 1), dtype=dtype)
    y[:, 0] = h  # (i, 0): the corner
    for d in range(2, 2 * n + 1):
        j = np.arange(max(1, d - n), d // 2 + 1)
        i = d - j
        axis = i == j
        ib = np.where(axis, i, i - 1)  # C+ predecessor (unused on the symmetry line)
        # Straight segments with the average characteristic angle (Anderson 2003 sec. 11.5).
        sa = np.tan(0.5 * (am[i, j - 1] + am[i, j]))
        sb = cs_where(axis, 0.0, np.tan(0.5 * (ap[ib, j] + ap[i, j])))
        xa, ya = x[i, j - 1], y[i, j - 1]
        xb, yb = x[ib, j], cs_where(axis, 0.0, y[ib, j])
        xi = (yb - ya + sa * xa - sb * xb) / (sa - sb)
        x[i, j] = xi
        y[i, j] = cs_where(axis, 0.0, ya + sa * (xi - xa))

    # Wall points: C+ j from (n, j) (straight, state unchanged) meets the wall segment from
    # W_{j-1} whose slope is the average of the wall flow angles (Anderson 2003 sec. 11.7).
    xw = np.zeros(n + 1, dtype=dtype)
    yw = np.zeros(n + 1, dtype=dtype)
    yw[0] = h
    for k in range(1, n + 1):
        s = np.tan(0.5 * (theta[n, k - 1] + theta[n, k]))
        c = np.tan(ap[n, k])
        xw[k] = (y[n, k] - yw[k - 1] + s * xw[k - 1] - c * x[n, k]) / (s - c)
        yw[k] = yw[k - 1] + s * (xw[k] - xw[k - 1])

    net = _Net(x=x, y=y, theta=theta, nu=nu, x_wall=xw[1:], y_wall=yw[1:])
    ii, jj = np.tril_indices(n + 1)
    keep = jj >= 1
    ii, jj = ii[keep], jj[keep]
    p, t, _ = _state(mach, gamma)
    mesh = MOCMesh(
        i=ii, j=jj, x=x[ii, jj], y=y[ii, jj], theta=theta[ii, jj], nu=nu[ii, jj],
        mach=mach[ii, jj], k_minus=(theta + nu)[ii, jj], k_plus=(theta - nu)[ii, jj],
        p_p0=p[ii, jj], T_T0=t[ii, jj],
    )
    wall_theta, wall_mach = theta[n, :], mach[n, :]
    m_t, f_t = throat_fluxes(gamma)
    y_exit = np.stack([0.0 * h, yw[-1]])
    th_exit = np.stack([theta[n, n], theta[n, n]])
    m_exit = np.stack([mach[n, n], mach[n, n]])
    m_e, f_e = line_fluxes(np.stack([xw[-1], xw[-1]]), y_exit, th_exit, m_exit, gamma, h)
    return NozzleFlow(
        mach_exit=np.asarray(mach_exit, dtype=dtype)[()],
        gamma=gamma,
        n=n,
        throat_height=h,
        corner_angle=theta_max,
        length=xw[-1],
        area_ratio=yw[-1] / h,
        x_wall=xw,
        y_wall=yw,
        theta_wall=wall_theta,
        mach_wall=wall_mach,
        p_wall=p[n, :],
        T_wall=t[n, :],
        mesh=mesh,
        y_exit=y_exit,
        theta_exit=th_exit,
        mach_exit_line=m_exit,
        p_exit=_state(m_exit, gamma)[0],
        mass_throat=m_t,
        mass_exit=m_e,
        thrust_throat=f_t,
        thrust_exit=f_e,
        wall_axial_force=wall_axial_force(yw, p[n, :], h),
        _net=net,
    )


# --- truncation --------------------------------------------------------------------------------


def _segments(noz):
    """End points (x, y, theta, nu) of every segment of the net, the wall and the symmetry line.

    Polylines: C- i = (i, 0), (i, 1), ..., (i, i); C+ j = (j, j), ..., (n, j), W_j;
    wall = (n, 0), W_1, ..., W_n; symmetry line = throat foot (0, 0) at M = 1, (1, 1), ...,
    (n, n), exit foot (L, 0). The triangle throat / corner / (1, 1) is thereby interpolated
    between the sonic throat and the first fan characteristic.
    """
    net, n = noz._net, noz.n
    size = (n + 1) ** 2
    # Point table: the flat net, then W_1..W_n, then the throat foot and the exit foot.
    zero = 0.0 * net.x[0, 0]
    px = np.concatenate([net.x.ravel(), net.x_wall, np.stack([zero, net.x_wall[-1]])])
    py = np.concatenate([net.y.ravel(), net.y_wall, np.stack([zero, zero])])
    pt = np.concatenate([net.theta.ravel(), net.theta[n, 1:], np.stack([zero, zero])])
    pn = np.concatenate([net.nu.ravel(), net.nu[n, 1:], np.stack([zero, net.nu[n, n]])])
    foot, efoot = size + n, size + n + 1

    def k(i, j):
        return i * (n + 1) + j

    a, b = [], []
    for i in range(1, n + 1):  # C- lines
        idx = [k(i, j) for j in range(0, i + 1)]
        a += idx[:-1]
        b += idx[1:]
    for j in range(1, n + 1):  # C+ lines
        idx = [k(i, j) for i in range(j, n + 1)] + [size + j - 1]
        a += idx[:-1]
        b += idx[1:]
    wall = [k(n, 0)] + [size + j for j in range(n)]
    axis = [foot] + [k(j, j) for j in range(1, n + 1)] + [efoot]
    for idx in (wall, axis):
        a += idx[:-1]
        b += idx[1:]
    a, b = np.array(a), np.array(b)
    return (px[a], py[a], pt[a], pn[a]), (px[b], py[b], pt[b], pn[b])


def _vertical_profile(noz, x_cut):
    """States on the line x = x_cut (0 < x_cut < length), sorted from the symmetry plane up.

    Every segment whose real end abscissae bracket x_cut (half-open, so a vertex on the line is
    taken once per segment that starts there) gives one point with theta and nu interpolated
    linearly along the segment (the net is linear between its points).
    """
    (xa, ya, ta, na), (xb, yb, tb, nb) = _segments(noz)
    lo = np.minimum(real(xa), real(xb))
    hi = np.maximum(real(xa), real(xb))
    sel = (lo <= real(x_cut)) & (real(x_cut) < hi)
    xa, ya, ta, na, xb, yb, tb, nb = (v[sel] for v in (xa, ya, ta, na, xb, yb, tb, nb))
    s = (x_cut - xa) / (xb - xa)
    yc, tc, nc = ya + s * (yb - ya), ta + s * (tb - ta), na + s * (nb - na)
    order = np.argsort(real(yc), kind="stable")
    return yc[order], tc[order], nc[order]


def truncate_nozzle(nozzle, length=None, area_ratio=None):
    """The nozzle cut at an axial ``length`` or at a wall ``area_ratio`` (exactly one given).

    The supersonic flow upstream of the cut is unchanged (the lip only influences the flow
    downstream of its C- characteristic, Anderson 2003 sec. 11.8), so the wall upstream of the cut
    and its pressures are those of the full nozzle; the exit line x = length is no longer uniform.
    Its profile is interpolated linearly in (theta, nu) on the net segments crossing it.

    Parameters
    ----------
    nozzle : NozzleFlow
        A full (not truncated) nozzle from :func:`minimum_length_nozzle`.
    length : scalar, optional
        Axial length of the truncated nozzle, 0 < length <= nozzle.length (units of
        ``throat_height``; real or complex).
    area_ratio : scalar, optional
        Exit area ratio of the truncated nozzle, 1 < area_ratio <= nozzle.area_ratio.

    Returns
    -------
    NozzleFlow
        With ``truncated = True``; ``mesh`` is the full net.

    Raises
    ------
    ValueError
        If neither or both of length and area_ratio are given, if either is outside the
        nozzle, or if ``nozzle`` is already truncated.
    """
    if nozzle.truncated or nozzle._net is None:
        raise ValueError("nozzle must be a full nozzle from minimum_length_nozzle")
    if (length is None) == (area_ratio is None):
        raise ValueError(
            f"give exactly one of length and area_ratio, got length={length!r}, "
            f"area_ratio={area_ratio!r}"
        )
    xw, yw, h = nozzle.x_wall, nozzle.y_wall, nozzle.throat_height
    if length is not None:
        _check_scalar("length", length)
        if not 0.0 < real(length) <= real(nozzle.length):
            raise ValueError(
                f"length must lie in (0, {real(nozzle.length):.6g}] (the nozzle length), "
                f"got {length!r}"
            )
        x_cut = length
        k = int(np.searchsorted(real(xw), real(x_cut), side="left"))  # xw[k-1] < x_cut <= xw[k]
    else:
        _check_scalar("area_ratio", area_ratio)
        if not 1.0 < real(area_ratio) <= real(nozzle.area_ratio):
            raise ValueError(
                f"area_ratio must lie in (1, {real(nozzle.area_ratio):.6g}] (the nozzle exit "
                f"area ratio), got {area_ratio!r}"
            )
        y_cut = area_ratio * h
        k = int(np.searchsorted(real(yw), real(y_cut), side="left"))
        s = (y_cut - yw[k - 1]) / (yw[k] - yw[k - 1])
        x_cut = xw[k - 1] + s * (xw[k] - xw[k - 1])
    k = max(k, 1)
    if real(x_cut) >= real(nozzle.length):
        return nozzle
    n, g = nozzle.n, nozzle.gamma
    net = nozzle._net
    s = (x_cut - xw[k - 1]) / (xw[k] - xw[k - 1])
    th_w = net.theta[n, :]
    nu_w = net.nu[n, :]
    y_c = yw[k - 1] + s * (yw[k] - yw[k - 1])
    t_c = th_w[k - 1] + s * (th_w[k] - th_w[k - 1])
    n_c = nu_w[k - 1] + s * (nu_w[k] - nu_w[k - 1])
    dtype = result_dtype(xw, x_cut)
    x_cut = np.asarray(x_cut, dtype=dtype)[()]
    xs = np.concatenate([xw[:k], np.stack([x_cut])])
    ys = np.concatenate([yw[:k], np.stack([y_c])])
    ts = np.concatenate([th_w[:k], np.stack([t_c])])
    ms = prandtl_meyer_inverse(np.concatenate([nu_w[:k], np.stack([n_c])]), g)
    p_w, t_w, _ = _state(ms, g)

    y_e, t_e, nu_e = _vertical_profile(nozzle, x_cut)
    m_e = prandtl_meyer_inverse(nu_e, g)
    mass_e, f_e = line_fluxes(0.0 * y_e + x_cut, y_e, t_e, m_e, g, h)
    return NozzleFlow(
        mach_exit=nozzle.mach_exit,
        gamma=g,
        n=n,
        throat_height=h,
        corner_angle=nozzle.corner_angle,
        length=x_cut,
        area_ratio=y_c / h,
        x_wall=xs,
        y_wall=ys,
        theta_wall=ts,
        mach_wall=ms,
        p_wall=p_w,
        T_wall=t_w,
        mesh=nozzle.mesh,
        y_exit=y_e,
        theta_exit=t_e,
        mach_exit_line=m_e,
        p_exit=_state(m_e, g)[0],
        mass_throat=nozzle.mass_throat,
        mass_exit=mass_e,
        thrust_throat=nozzle.thrust_throat,
        thrust_exit=f_e,
        wall_axial_force=wall_axial_force(ys, p_w, h),
        truncated=True,
    )

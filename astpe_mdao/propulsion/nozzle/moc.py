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
* the minimum-length nozzle with a curved (circular-arc) throat, a finite expansion section:
  C- emitted from wall points on the arc, the wall unit process where reflected C+ meet the arc,
  and the same straightening wall that cancels the waves (sec. 11.7; Zucrow, M. J. and
  Hoffman, J. D., *Gas Dynamics* vol. 2, Wiley, 1977, ch. 16), with a straight sonic line;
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

The curved throat (``throat_radius``) has no closed-form net: it is marched C- by C- (see
:func:`minimum_length_nozzle`), its mesh keeps the (i, j) labels (C- in marching order, C+ by the
C- that starts it on the symmetry line) and its wall is the throat point, the arc points and the
straightening points.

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

from astpe_mdao.gasdynamics.expansion import prandtl_meyer, prandtl_meyer_inverse
from astpe_mdao.gasdynamics.isentropic_flow import isentropic
from astpe_mdao.numerics.csmath import cs_where, real, result_dtype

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
    # Curved throat only (x, y, theta, nu above are None): wall states in x_wall order of the
    # NozzleFlow and the precomputed segment end points of the net (see :func:`_segments`).
    wall_theta: np.ndarray = None
    wall_nu: np.ndarray = None
    segments: tuple = None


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
        Number of characteristics of the corner fan (curved throat: of target C- waves).
    throat_height : scalar
        h*: distance from the symmetry plane (or the cowl-side wall) to the throat corner.
    corner_angle : scalar
        Maximum wall angle (radians): just downstream of a sharp throat corner, nu(M_e)/2; for a
        curved throat the wall angle at the end of the throat arc (<= nu(M_e)/2).
    length : scalar
        Axial length of the wall contour (throat to exit).
    area_ratio : scalar
        A_e/A* = y_wall[-1] / throat_height (exit height over throat height).
    x_wall, y_wall : ndarray
        Wall contour from the throat corner (0, h*) to the exit, n + 1 points (truncated: the
        points upstream of the cut and the cut point). Curved throat: the throat point, the
        points on the arc (``n_arc`` with the throat point) and the straightening points.
    theta_wall, mach_wall, p_wall, T_wall : ndarray
        Flow angle, Mach number, p/p0 and T/T0 at the wall points; at the corner the state just
        downstream of the fan (theta = nu = corner_angle); curved throat: sonic at the throat
        point (theta = 0, M = 1).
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
    throat_radius : scalar or None
        Radius of the circular-arc throat in units of ``throat_height`` (None: sharp throat).
    n_arc : int
        Number of leading wall points on the throat arc, the throat point included
        (``x_wall[:n_arc]``; 1 for a sharp throat: the corner).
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
    throat_radius: complex = None
    n_arc: int = 1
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


def minimum_length_nozzle(mach_exit, gamma=1.4, n=50, throat_height=1.0, first_angle=None,
                          throat_radius=None):
    """Minimum-length planar nozzle, sharp or circular-arc throat, by the MOC (Anderson sec. 11.7).

    The corner fan is discretised into ``n`` C- characteristics with flow angles
    theta_1 < ... < theta_n = theta_max = nu(M_e)/2, equally spaced from ``first_angle``
    (default half a spacing, theta_1 = theta_max / (2 n - 1), which makes the exit area ratio
    converge about twice as fast as theta_1 = theta_max / n; Anderson's example uses a small
    first angle and equal increments). The C- characteristics reflect from the symmetry line as
    C+ characteristics; each C+ defines a wall point where it meets the wall streamline, whose
    slope is the average of the flow angles at its ends (sec. 11.7); the last wall point has
    theta = 0 (the wall is straightened at the exit) and the exit flow is uniform at M_e.

    Curved throat (``throat_radius`` given; Anderson 2003 sec. 11.7, the nozzle with a finite
    expansion section; Zucrow and Hoffman, *Gas Dynamics* vol. 2, Wiley, 1977, ch. 16). The wall
    leaves the throat (0, h*) tangentially along a circular arc of radius r = throat_radius h*,
    centre (0, h* + r): x = r sin(psi), y = h* + r (1 - cos psi) at wall angle psi. The sonic
    line is taken straight (x = 0, uniform M = 1, theta = 0: the usual MOC design
    approximation, which ignores the transonic curvature of the sonic line). The expansion is a
    sequence of wall points on the arc, each emitting a C- characteristic; the marching goes
    C- by C- with the interior, symmetry-line and wall unit processes of Anderson 2003 sec. 11.5:

    * an emitted C- number m has K- = 2 theta_m (the target angles of the sharp fan above, so
      the waves have the same strengths); its wall point has nu = psi - K+_w, where K+_w is the
      K+ of the wall flow (0 until the first reflected C+ reaches the arc), so psi_m =
      (2 theta_m + K+_w) / 2;
    * a C+ reflected from the symmetry line that reaches the arc before the next emission gives
      a wall point on the arc (theta = psi from the arc, K+ from the C+, segment slope the
      average of theta + mu at its ends) and a reflected C- with K- = 2 psi - K+;
    * the arc ends with the C- whose K- = nu(M_e) (if a reflection would overshoot it, the arc
      ends at that reflection with K- = nu(M_e) exactly). Its wall angle, the maximum wall angle
      ``corner_angle``, is (nu(M_e) + K+_w) / 2: nu(M_e)/2 while no reflected C+ has reached
      the arc (small radii), smaller otherwise;
    * downstream of that last C- the flow is a simple wave of C+ (K- = nu(M_e)); the
      straightening wall is designed exactly as for the sharp throat (wall points where the
      straight C+ meet the wall streamline, slope the average of the flow angles), so the
      reflected waves are cancelled and the exit is uniform at M_e.

    Accuracy: the exit area ratio converges to the isentropic A/A* at first order, error ~ C r / n
    (the wave interaction region grows with the radius): at n = 50 and r = 0.5 .. 2 h* it is
    below 0.3 % for M_e = 2 .. 5; at r = 5 h* 0.1 %, 0.4 % and 1.0 % for M_e = 2, 3, 5.

    As ``throat_radius`` -> 0 the net tends to the sharp-throat net. ``mesh.i`` numbers every C-
    (emitted or reflected from the arc) in marching order and ``mesh.j`` the C+ born on the
    symmetry line from C- number j; a point exists only while its C+ has not reached the arc.

    Parameters
    ----------
    mach_exit : scalar
        Design exit Mach number M_e > 1 (real or complex).
    gamma : scalar, optional
        Ratio of specific heats (> 1).
    n : int, optional
        Number of characteristics in the corner fan (>= 2); for a curved throat the number of
        target C- waves emitted from the arc (C- reflected from the arc come on top, others are
        skipped when a reflection has already passed their K-).
    throat_height : scalar, optional
        h* > 0, distance from the symmetry plane (or the flat cowl-side wall of a
        single-expansion ramp nozzle) to the throat corner.
    first_angle : scalar, optional
        Flow angle theta_1 of the first fan characteristic (radians),
        0 < theta_1 < nu(M_e)/2.
    throat_radius : scalar, optional
        Radius of the circular-arc throat in units of ``throat_height`` (> 0 and finite, e.g.
        0.5 to 5; real or complex). None (default): the sharp throat.

    Returns
    -------
    NozzleFlow
        Contour, net, wall and exit states and the integrated quantities.

    Raises
    ------
    ValueError
        For M_e <= 1, gamma <= 1, n < 2, throat_height <= 0, first_angle out of range or
        throat_radius not a finite positive scalar.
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
    if throat_radius is not None:
        _check_scalar("throat_radius", throat_radius)
        if not (np.isfinite(real(throat_radius)) and real(throat_radius) > 0.0):
            raise ValueError(
                "throat_radius must be a finite number > 0 (units of throat_height) or None "
                f"(sharp throat), got {throat_radius!r}"
            )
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
    if throat_radius is not None:
        return _curved_nozzle_flow(mach_exit, gamma, n, h, th, throat_radius, dtype)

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


def _curved_nozzle_flow(mach_exit, gamma, n, h, th, throat_radius, dtype):
    """NozzleFlow of the curved-throat design (see :func:`minimum_length_nozzle`)."""
    dtype = result_dtype(dtype(0), throat_radius)
    th = th.astype(dtype)
    h = np.asarray(h, dtype=dtype)[()]
    rad = np.asarray(throat_radius, dtype=dtype)[()]
    mesh, wall, n_arc, segments = _curved_throat_nozzle(gamma, h, th, rad * h, dtype)
    mach = prandtl_meyer_inverse(mesh["nu"], gamma)
    p, t, _ = _state(mach, gamma)
    mm = MOCMesh(
        i=mesh["i"], j=mesh["j"], x=mesh["x"], y=mesh["y"], theta=mesh["theta"], nu=mesh["nu"],
        mach=mach, k_minus=mesh["theta"] + mesh["nu"], k_plus=mesh["theta"] - mesh["nu"],
        p_p0=p, T_T0=t,
    )
    xw, yw = wall["x"], wall["y"]
    mach_w = prandtl_meyer_inverse(wall["nu"], gamma)
    p_w, t_w, _ = _state(mach_w, gamma)
    net = _Net(x=None, y=None, theta=None, nu=None, x_wall=xw, y_wall=yw,
               wall_theta=wall["theta"], wall_nu=wall["nu"], segments=segments)
    m_t, f_t = throat_fluxes(gamma)
    y_exit = np.stack([0.0 * h, yw[-1]])
    th_exit = np.stack([wall["theta"][-1], wall["theta"][-1]])
    m_exit = np.stack([mach_w[-1], mach_w[-1]])
    m_e, f_e = line_fluxes(np.stack([xw[-1], xw[-1]]), y_exit, th_exit, m_exit, gamma, h)
    return NozzleFlow(
        mach_exit=np.asarray(mach_exit, dtype=dtype)[()],
        gamma=gamma,
        n=n,
        throat_height=h,
        corner_angle=wall["theta"][n_arc - 1],
        length=xw[-1],
        area_ratio=yw[-1] / h,
        x_wall=xw,
        y_wall=yw,
        theta_wall=wall["theta"],
        mach_wall=mach_w,
        p_wall=p_w,
        T_wall=t_w,
        mesh=mm,
        y_exit=y_exit,
        theta_exit=th_exit,
        mach_exit_line=m_exit,
        p_exit=_state(m_exit, gamma)[0],
        mass_throat=m_t,
        mass_exit=m_e,
        thrust_throat=f_t,
        thrust_exit=f_e,
        wall_axial_force=wall_axial_force(yw, p_w, h),
        throat_radius=rad,
        n_arc=n_arc,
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
    if net.segments is not None:  # curved throat: built with the net
        return net.segments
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
    curved = net.wall_theta is not None
    th_w = net.wall_theta if curved else net.theta[n, :]
    nu_w = net.wall_nu if curved else net.nu[n, :]
    y_c = yw[k - 1] + s * (yw[k] - yw[k - 1])
    t_c = th_w[k - 1] + s * (th_w[k] - th_w[k - 1])
    n_c = nu_w[k - 1] + s * (nu_w[k] - nu_w[k - 1])
    dtype = result_dtype(xw, x_cut)
    x_cut = np.asarray(x_cut, dtype=dtype)[()]
    xs = np.concatenate([xw[:k], np.stack([x_cut])])
    ys = np.concatenate([yw[:k], np.stack([y_c])])
    ts = np.concatenate([th_w[:k], np.stack([t_c])])
    if curved:
        ms = np.concatenate([nozzle.mach_wall[:k], prandtl_meyer_inverse(np.stack([n_c]), g)])
    else:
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
        throat_radius=nozzle.throat_radius,
        n_arc=min(nozzle.n_arc, k),
    )


# --- curved throat -----------------------------------------------------------------------------


def _mu(nu, gamma):
    """Mach angle arcsin(1/M) at Prandtl-Meyer angle(s) ``nu`` (Anderson 2003 eq. 11.1)."""
    return np.arcsin(1.0 / prandtl_meyer_inverse(nu, gamma))


def _arc_point(psi, h, rc):
    """Point of the throat arc where the wall angle is ``psi``: centre (0, h + rc), radius rc."""
    return rc * np.sin(psi), h + 2.0 * rc * np.sin(0.5 * psi) ** 2


def _c_plus_meets_arc(x1, y1, ap1, k_plus, gamma, h, rc):
    """Wall point where the C+ from (x1, y1) (angle ``ap1``) meets the throat arc, or None.

    Wall unit process of Anderson 2003 sec. 11.5 (Zucrow and Hoffman 1977 ch. 16): the wall
    state is theta = psi (the arc angle) and nu = psi - K+, and the C+ segment is straight with
    the average of theta + mu at its two ends; the line/circle intersection is iterated on psi.
    Returns the arc angle psi of the first crossing (None if the C+ misses the circle or meets it
    at psi >= pi/2, beyond any arc). A point between a wall chord and the arc (inside the circle)
    gives the crossing just behind it.
    """
    yc = h + rc
    psi = None
    ap_w = ap1
    extra = 1  # iterations taken after convergence (the imaginary part converges likewise)
    for it in range(60):
        s = np.tan(0.5 * (ap1 + ap_w))
        a = 1.0 + s * s
        b = x1 + s * (y1 - yc)
        c = x1 * x1 + (y1 - yc) ** 2 - rc * rc
        disc = b * b - a * c
        if real(disc) < 0.0:
            return None
        t = (-b - np.sqrt(disc)) / a
        xq, yq = x1 + t, y1 + s * t
        # c < 0: (x1, y1) lies between a wall chord and the arc, so the C+ has just crossed
        # the arc (t < 0 is that crossing); c > 0 and t <= 0: it leaves the circle.
        if (real(c) > 0.0 and real(t) <= 0.0) or real(yc - yq) <= 0.0:
            return None
        new = np.arctan(xq / (yc - yq))
        if real(new - k_plus) < 0.0:
            return None
        if psi is not None and abs(real(new) - real(psi)) < 1e-15 and it > 2:
            extra -= 1
        psi = new
        if extra < 0:
            break
        ap_w = psi + _mu(psi - k_plus, gamma)
    return psi


def _curved_throat_nozzle(gamma, h, th, rc, dtype):
    """Design-mode net of :func:`minimum_length_nozzle` with a circular-arc throat of radius rc.

    ``th`` holds 0 and the n target angles theta_1..theta_n (theta_n = nu(M_e)/2): C- number m
    of the expansion is emitted from the arc with K- = 2 theta_m (the same wave strengths as the
    sharp fan). See :func:`minimum_length_nozzle` for the method.
    """
    nu_e = 2.0 * th[-1]
    targets = list(2.0 * th[1:])
    kplus = [None]  # K+ of C+ j (born on the symmetry line), 1-based
    # Point table (x, y, theta, nu) for the truncation segments.
    px, py, pt, pn = [0.0 * h, 0.0 * h], [h, 0.0 * h], [0.0 * h, 0.0 * h], [0.0 * h, 0.0 * h]
    throat_id, foot_id = 0, 1
    minus_lines = []  # point ids along each C-
    plus_lines = {}  # C+ label -> point ids
    wall_ids = [throat_id]
    axis_ids = [foot_id]
    mesh = {"i": [], "j": [], "x": [], "y": [], "theta": [], "nu": []}
    wall = {"x": [0.0 * h], "y": [h], "theta": [0.0 * h], "nu": [0.0 * h]}
    arc_angle = [0.0 * h]

    prev = None  # previous C-: dict with x, y, ap, labels (interior points only)
    k_wall = 0.0 * h  # K+ at the wall (sonic uniform flow upstream: K+ = 0)
    km_line = 0.0 * h
    i = 0
    final = False
    while not final:
        i += 1
        # Candidate events along the arc: the next emission and the arrival of the first C+.
        while len(targets) > 1 and not real(targets[0]) > real(km_line):
            targets.pop(0)
        phi = 0.5 * (targets[0] + k_wall)
        psi = None
        if prev is not None and prev["labels"]:
            jl = prev["labels"][0]
            psi = _c_plus_meets_arc(prev["x"][0], prev["y"][0], prev["ap"][0], kplus[jl],
                                    gamma, h, rc)
            if psi is not None and not real(psi) < real(phi):
                psi = None
            if psi is not None and not real(psi) > real(arc_angle[-1]):
                # Crossed the arc within the last wall segment (the discrete C+ is bent by the
                # last emitted C-): reflect it at the last wall point, a small two-C- fan there.
                psi = arc_angle[-1]
        if psi is not None:  # wall reflection of C+ jl on the arc
            skip = 1
            wall_angle = psi
            km = 2.0 * psi - kplus[jl]
            k_wall = kplus[jl]
            if not real(km) < real(nu_e):
                # The reflection would overshoot K- = nu(M_e): end the arc here with the
                # reflected C- at exactly nu(M_e) (partial reflection of this last wave).
                km, k_wall, final = nu_e, 2.0 * psi - nu_e, True
        else:  # emission of the next C- from the arc
            skip = 0
            wall_angle = phi
            km = targets.pop(0)
            final = not targets
        km_line = km
        xw0, yw0 = _arc_point(wall_angle, h, rc)
        labels = (prev["labels"][skip:] if prev is not None else []) + [i]
        kplus.append(-km)
        kp = np.array([k_wall] + [kplus[j] for j in labels], dtype=dtype)
        theta = 0.5 * (km + kp)
        nu = 0.5 * (km - kp)
        nu[0] = wall_angle - k_wall
        theta[0] = wall_angle
        theta[-1] = 0.0 * h
        mu = _mu(nu, gamma)
        am, ap = theta - mu, theta + mu
        sa = np.tan(0.5 * (am[:-1] + am[1:])).tolist()
        nint = len(labels) - 1  # interior points crossing the C+ of ``prev``
        if nint:
            sb = np.tan(0.5 * (np.asarray(prev["ap"][skip:], dtype=dtype) + ap[1:-1])).tolist()
        xs, ys = [xw0], [yw0]
        for k in range(nint):
            xa, ya = xs[-1], ys[-1]
            xb, yb = prev["x"][skip + k], prev["y"][skip + k]
            xi = (yb - ya + sa[k] * xa - sb[k] * xb) / (sa[k] - sb[k])
            xs.append(xi)
            ys.append(ya + sa[k] * (xi - xa))
        xs.append(xs[-1] - ys[-1] / sa[-1])  # symmetry line y = 0
        ys.append(0.0 * h)
        # Book-keeping.
        ids = list(range(len(px), len(px) + len(xs)))
        px += xs
        py += ys
        pt += theta.tolist()
        pn += nu.tolist()
        minus_lines.append(ids)
        wall_ids.append(ids[0])
        axis_ids.append(ids[-1])
        if skip:
            plus_lines[prev["labels"][0]].append(ids[0])
        for k, j in enumerate(labels):
            plus_lines.setdefault(j, []).append(ids[k + 1])
        for key, v in (("x", xs[1:]), ("y", ys[1:]), ("theta", theta[1:].tolist()),
                       ("nu", nu[1:].tolist())):
            mesh[key] += v
        mesh["i"] += [i] * len(labels)
        mesh["j"] += labels
        for key, v in (("x", xw0), ("y", yw0), ("theta", wall_angle), ("nu", nu[0])):
            wall[key].append(v)
        arc_angle.append(wall_angle)
        prev = {"x": xs[1:], "y": ys[1:], "ap": ap[1:].tolist(), "labels": labels,
                "theta": theta, "nu": nu}

    # Straightening section (cancellation): the C+ from the last C- are straight (simple wave,
    # K- = nu(M_e)); wall points where they meet the wall streamline (Anderson 2003 sec. 11.7).
    n_arc = len(wall["x"])
    th_l, nu_l = prev["theta"], prev["nu"]
    ap_l = np.tan(th_l + _mu(nu_l, gamma)).tolist()
    sw = np.tan(0.5 * (th_l[:-1] + th_l[1:])).tolist()
    xq, yq = wall["x"][-1], wall["y"][-1]
    for k, j in enumerate(prev["labels"]):
        c, s = ap_l[k + 1], sw[k]
        xk, yk = prev["x"][k], prev["y"][k]
        xn = (yk - yq + s * xq - c * xk) / (s - c)
        xq, yq = xn, yq + s * (xn - xq)
        wall["x"].append(xq)
        wall["y"].append(yq)
        wall["theta"].append(th_l[k + 1])
        wall["nu"].append(nu_l[k + 1])
        px.append(xq)
        py.append(yq)
        pt.append(th_l[k + 1])
        pn.append(nu_l[k + 1])
        wall_ids.append(len(px) - 1)
        plus_lines[j].append(len(px) - 1)
    px += [xq]
    py += [0.0 * h]
    pt += [0.0 * h]
    pn += [nu_l[-1]]
    axis_ids.append(len(px) - 1)

    a, b = [], []
    for idx in minus_lines + list(plus_lines.values()) + [wall_ids, axis_ids]:
        a += idx[:-1]
        b += idx[1:]
    px, py, pt, pn = (np.array(v, dtype=dtype) for v in (px, py, pt, pn))
    a, b = np.array(a), np.array(b)
    segments = ((px[a], py[a], pt[a], pn[a]), (px[b], py[b], pt[b], pn[b]))
    mesh = {k: np.array(v, dtype=int if k in ("i", "j") else dtype) for k, v in mesh.items()}
    wall = {k: np.array(v, dtype=dtype) for k, v in wall.items()}
    return mesh, wall, n_arc, segments

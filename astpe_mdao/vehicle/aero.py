"""UCDA external aerodynamics of the SEM: surface flow, viscous flow, forces, moments, loads.

The outer mold line of :mod:`astpe_mdao.vehicle.geometry` is cut into spanwise strips; each strip
is a two-dimensional streamline marched from its leading edge with the modified shock-expansion
method of AIAA 2010-1122 section II.B (:func:`astpe_mdao.vehicle.shock_expansion.march`):
compressions blend the oblique-shock (wedge) and Taylor-Maccoll (cone) solutions with the weight
of paper eq. 1 from the local spanwise curvature, expansions are Prandtl-Meyer turns. Strips
(half vehicle; rows of the panel arrays):

* lower surface under the engine (|y| <= inner_span/2, three strips, the inner two carry the
  control surface): forebody wedge and inlet ramps up to the cowl lip, then -- a new leading
  edge at the lip -- the cowl underside, the exposed nozzle ramp aft of the cowl trailing edge and
  the control surface (deflected by ``delta``, trailing edge down positive);
* lower surface outboard of the engine (two strips): waverider, then the side body;
* upper surface (four strips) from the leading edge to the tail.

The captured stream tube is not part of the external flow: the inlet, combustor and nozzle
internal surfaces belong to the propulsion model. Until the nozzle model replaces it, the exposed
nozzle ramp is fed *power-off*: the cowl-underside flow turned by the ramp's inclination
(Prandtl-Meyer), as in the paper's Figure 8 airframe "neglecting the engine flowpath". The base
is at freestream pressure (gauge pressures are integrated).

Panels are flat quadrilaterals between the strip edges; the flow inclination of a panel is the
impact angle asin(-V.n) of its outward normal n. Elastic modes rotate every panel by the local
slope of the modal deflection, sum_k eta_k dphi_k/dx (vertical mode shapes given at the
structural nodes, linear in between). Skin friction and heating (Eckert reference temperature,
:mod:`astpe_mdao.vehicle.viscous`) use the run length from each strip's leading edge.

Forces are summed over both halves. Body axes (DESIGN.md section 3): ``F_x`` forward, ``F_z``
down, ``M_y`` nose-up about the moment reference point. Lift and drag are in wind axes. The line
load (N/m) at the structural nodes is the distributed normal force positive *up* (lift
direction), lumped by linear hat functions; ``Q_eta`` are the generalised forces of the mode
shapes (positive up) from the same nodal forces.

Everything is complex-step safe (DESIGN.md section 4).
"""

from dataclasses import dataclass

import numpy as np

from astpe_mdao.constants import R_AIR
from astpe_mdao.numerics.csmath import cs_interp, cs_max, cs_min, cs_where, real
from astpe_mdao.vehicle.shock_expansion import blend_weight, march
from astpe_mdao.vehicle.viscous import panel_friction


@dataclass(frozen=True)
class Discretisation:
    """Panel counts. Defaults give 9 strips x 20 panels = 180 surface points (issue target ~200).

    Attributes
    ----------
    forebody : int
        Panels along the waverider forebody.
    per_ramp : int
        Panels on each inlet ramp after the forebody (up to the lip).
    cowl, nozzle, flap : int
        Panels on the cowl underside, the exposed nozzle ramp and the control surface.
    upper_strips, outer_strips : int
        Spanwise strips on the upper surface and outboard of the engine (lower surface).
    """

    forebody: int = 6
    per_ramp: int = 2
    cowl: int = 3
    nozzle: int = 4
    flap: int = 3
    upper_strips: int = 4
    outer_strips: int = 2

    def n_points(self, n_ramps):
        """Panels per strip for ``n_ramps`` inlet ramps after the forebody."""
        return self.forebody + self.per_ramp * n_ramps + self.cowl + self.nozzle + self.flap


#: Strips under the engine: two carry the control surface, the third is the rest of the width.
N_INNER = 3


@dataclass
class Panels:
    """Panel arrays, shape (n_strips, n_points) unless stated; half vehicle (y >= 0).

    Attributes
    ----------
    centroid : ndarray (3, n_strips, n_points)
        Panel centroids (x, y, z), m.
    normal : ndarray (3, n_strips, n_points)
        Outward unit normals (before elastic rotation).
    area : ndarray
        Panel areas, m^2.
    s0, s1 : ndarray
        Run length from the strip's leading edge to the panel's start and end, m.
    restart : ndarray of bool
        Panel starts a new leading edge (cowl lip).
    curvature : ndarray
        Convex spanwise curvature of the contour at the centroid, 1/m (paper eq. 1 inverted).
    r_eq : ndarray
        Equivalent-cone radius sqrt(A/pi) of the local cross-section, m.
    surface : ndarray of int
        0 lower under the engine, 1 lower outboard, 2 upper.
    segment : ndarray of int
        0 forebody, 1 ramps, 2 cowl, 3 nozzle, 4 control surface, 5 side body, 6 upper.
    flap : ndarray of bool
        Control-surface panels.
    flap_rest_centroid, flap_rest_normal, flap_rest_area, flap_rest_length : ndarray
        The control-surface panels undeflected (for the increments due to deflection).
    """

    centroid: np.ndarray
    normal: np.ndarray
    area: np.ndarray
    s0: np.ndarray
    s1: np.ndarray
    restart: np.ndarray
    curvature: np.ndarray
    r_eq: np.ndarray
    surface: np.ndarray
    segment: np.ndarray
    flap: np.ndarray
    flap_rest_centroid: np.ndarray
    flap_rest_normal: np.ndarray
    flap_rest_area: np.ndarray
    flap_rest_length: np.ndarray


def _quad(X, Y, Z):
    """Centroids, unit normals (+z facing for a z-up surface), areas and lengths of the quads of
    node grids ``X, Y, Z`` of shape (n_edges, n_nodes): strip k lies between edges k and k+1.

    Returns arrays of shape (3, n_edges - 1, n_nodes - 1) (centroid, normal) and
    (n_edges - 1, n_nodes - 1) (area, strip-centreline length of the panel).
    """
    P = (X, Y, Z)
    p00 = [c[:-1, :-1] for c in P]
    p10 = [c[:-1, 1:] for c in P]
    p01 = [c[1:, :-1] for c in P]
    p11 = [c[1:, 1:] for c in P]
    d1 = [p11[i] - p00[i] for i in range(3)]
    d2 = [p01[i] - p10[i] for i in range(3)]
    cr = [
        d1[1] * d2[2] - d1[2] * d2[1],
        d1[2] * d2[0] - d1[0] * d2[2],
        d1[0] * d2[1] - d1[1] * d2[0],
    ]
    twice = np.sqrt(cr[0] ** 2 + cr[1] ** 2 + cr[2] ** 2)
    ok = real(twice) > 0.0
    safe = cs_where(ok, twice, 1.0 + 0.0 * twice)
    n = [cs_where(ok, c / safe, (0.0 if i < 2 else 1.0) + 0.0 * c) for i, c in enumerate(cr)]
    c = [0.25 * (p00[i] + p10[i] + p01[i] + p11[i]) for i in range(3)]
    dm = [0.5 * (p10[i] + p11[i] - p00[i] - p01[i]) for i in range(3)]
    length = np.sqrt(dm[0] ** 2 + dm[1] ** 2 + dm[2] ** 2)
    return np.array(c), np.array(n), 0.5 * twice, length


def _spanwise_curvature(fun, x, y, sign):
    """Convex curvature (1/m) of the contour z = fun(x, y) across the span, paper eq. 1.

    ``sign`` = +1 for a lower surface (convex when z'' > 0), -1 for an upper one. Central
    differences with a step of 1e-4 (1 + y) m.
    """
    h = 1e-4 * (1.0 + real(y))
    zm, z0, zp = fun(np.stack([x, x, x]), np.stack([y - h, y, y + h]))
    d1 = (zp - zm) / (2.0 * h)
    d2 = (zp - 2.0 * z0 + zm) / (h * h)
    return sign * d2 / (1.0 + d1 * d1) ** 1.5


def _s(n):
    return np.linspace(0.0, 1.0, n + 1)


def _s_le(n):
    """Node fractions clustered quadratically at a leading edge (where slopes vary fastest)."""
    return np.linspace(0.0, 1.0, n + 1) ** 2


def _surface(pieces, edges, fun, sign):
    """Panels of one surface from its pieces.

    ``pieces`` are (X, Z, restart, segment, flap) with X, Z node grids (n_edges, m + 1) (Z may be
    None: evaluated from ``fun``); ``flap`` is a boolean per strip.
    """
    out = {k: [] for k in ("c", "n", "a", "l", "r", "seg", "flap")}
    ne = len(edges)
    Yn = None
    for X, Z, restart, seg, flap in pieces:
        if Yn is None or Yn.shape != X.shape:
            Yn = np.broadcast_to(np.asarray(edges)[:, None], X.shape) + 0.0 * X
        Zn = fun(X, Yn) if Z is None else Z
        c, n, a, length = _quad(X, Yn, Zn)
        m = a.shape[1]
        out["c"].append(c)
        out["n"].append(sign * n)
        out["a"].append(a)
        out["l"].append(length)
        r = np.zeros((ne - 1, m), dtype=bool)
        r[:, 0] = restart
        out["r"].append(r)
        out["seg"].append(np.full((ne - 1, m), seg))
        out["flap"].append(np.repeat(np.asarray(flap, dtype=bool)[:, None], m, axis=1))
    res = {k: np.concatenate(v, axis=-1) for k, v in out.items()}
    res["curv"] = _spanwise_curvature(fun, res["c"][0], res["c"][1], sign)
    return res


def build_panels(g, delta, disc=Discretisation()):
    """Panels of the SEM outer mold line for control-surface deflection ``delta`` (rad).

    Parameters
    ----------
    g : astpe_mdao.vehicle.geometry.SEMGeometry
    delta : scalar
        Control-surface deflection, rad, trailing edge down positive.
    disc : Discretisation

    Returns
    -------
    Panels
    """
    p = g.params
    fb = p.forebody_length
    wi = 0.5 * p.inner_span
    fs = 0.5 * p.flap_span
    nr = len(np.atleast_1d(p.ramp_angles))
    n = disc.n_points(nr)
    tn = p.nozzle_ramp_angle
    b = g.half_span_max

    def zl(x, y):
        return g.z_lower(x, y)

    def zo(x, y):
        return g.z_lower_outer(x, y)

    def zu(x, y):
        return g.z_upper(x, y)

    # --- lower, under the engine: 3 strips, the inner two carry the control surface ----------
    edges = np.array([0.0 * fs, 0.5 * fs, fs, wi])
    ne = len(edges)

    def rows(x):
        return np.broadcast_to(x, (ne, len(x))) + 0.0 * edges[:, None]

    pieces = [(rows(fb * _s_le(disc.forebody)), None, False, 0, [False] * 3)]
    ramp_x = [fb, *list(g.corner_x[2:]), g.x_lip]
    for i in range(nr):
        x = rows(ramp_x[i] + (ramp_x[i + 1] - ramp_x[i]) * _s(disc.per_ramp))
        pieces.append((x, g.engine_lower_z(x), False, 1, [False] * 3))
    x = rows(g.x_lip + (g.x_cowl_te - g.x_lip) * _s(disc.cowl))
    pieces.append((x, g.z_lip - p.cowl_thickness + 0.0 * x, True, 2, [False] * 3))
    x = rows(g.x_cowl_te + (g.x_hinge - g.x_cowl_te) * _s(disc.nozzle))
    pieces.append((x, g.nozzle_ramp_z(x), False, 3, [False] * 3))
    sf = _s(disc.flap)[None, :]
    ang = (tn - delta) + 0.0 * edges[:, None]
    ang = cs_where(np.arange(ne)[:, None] < 2, ang, tn + 0.0 * ang)  # the third strip: no flap
    x = g.x_hinge + sf * p.flap_chord * np.cos(ang)
    z = g.z_hinge + sf * p.flap_chord * np.sin(ang)
    pieces.append((x, z, False, 4, [True, True, False]))
    inner = _surface(pieces, edges, zl, -1.0)
    inner["curv"] = cs_where(inner["seg"] > 0, 0.0 * inner["curv"], inner["curv"])
    inner["surface"] = np.zeros(inner["seg"].shape, dtype=int)

    # --- lower, outboard of the engine ---------------------------------------------------
    oedges = wi + (b - wi) * _s(disc.outer_strips)
    xle = g.vwa_le(oedges)[:, None]
    x0 = xle + (fb - xle) * _s_le(disc.forebody)[None, :]
    x1 = np.broadcast_to(fb + (g.x_tail - fb) * _s(n - disc.forebody), (len(oedges), n -
                         disc.forebody + 1)) + 0.0 * oedges[:, None]
    no = disc.outer_strips
    outer = _surface([(x0, None, False, 0, [False] * no), (x1, None, False, 5, [False] * no)],
                     oedges, zo, -1.0)
    outer["surface"] = np.ones(outer["seg"].shape, dtype=int)

    # --- upper ---------------------------------------------------------------------------
    uedges = b * _s(disc.upper_strips)
    xle = g.vwa_le(uedges)[:, None]
    nu = disc.upper_strips
    n2 = (n - disc.forebody) // 2
    n3 = n - disc.forebody - n2
    pieces = [(xle + (fb - xle) * _s_le(disc.forebody)[None, :], None, False, 6, [False] * nu)]
    for a0, a1, m in ((fb, p.boattail_start, n2), (p.boattail_start, g.x_tail, n3)):
        x = np.broadcast_to(a0 + (a1 - a0) * _s(m), (nu + 1, m + 1)) + 0.0 * uedges[:, None]
        pieces.append((x, None, False, 6, [False] * nu))
    upper = _surface(pieces, uedges, zu, 1.0)
    upper["surface"] = np.full(upper["seg"].shape, 2)

    parts = (inner, outer, upper)

    def cat(key, axis=0):
        return np.concatenate([q[key] for q in parts], axis=axis)

    centroid, normal = cat("c", 1), cat("n", 1)
    length, restart = cat("l"), cat("r")
    # Run length from each strip's leading edge (restarting at the cowl lip).
    s0 = np.zeros_like(length)
    s1 = np.zeros_like(length)
    run = 0.0 * length[:, 0]
    for j in range(length.shape[1]):
        run = cs_where(restart[:, j], 0.0 * run, run)
        s0[:, j] = run
        run = run + length[:, j]
        s1[:, j] = run
    # Equivalent-cone radius of the local section (for the blend weight only).
    # Interpolated in x / length so that the stations move with the geometry (complex step).
    xi = np.linspace(0.0, 1.0, 17)
    areas = g.section(xi[1:] * g.x_tail, n=16)["area"]
    areas = np.concatenate([0.0 * areas[:1], areas])  # the sharp nose has no section
    t = cs_min(cs_max(centroid[0] / g.x_tail, 0.0), 1.0)
    r_eq = np.sqrt(cs_interp(t, xi, areas) / np.pi)
    # Undeflected control surface (the same panels at delta = 0), strips 0 and 1.
    x = g.x_hinge + sf * p.flap_chord * np.cos(tn) + 0.0 * edges[:3, None]
    z = g.z_hinge + sf * p.flap_chord * np.sin(tn) + 0.0 * edges[:3, None]
    yv = np.broadcast_to(edges[:3, None], x.shape) + 0.0 * x
    rc, rn, ra, rl = _quad(x, yv, z)
    return Panels(
        centroid=centroid,
        normal=normal,
        area=cat("a"),
        s0=s0,
        s1=s1,
        restart=restart,
        curvature=cat("curv"),
        r_eq=r_eq,
        surface=cat("surface"),
        segment=cat("seg"),
        flap=cat("flap"),
        flap_rest_centroid=rc,
        flap_rest_normal=-rn,
        flap_rest_area=ra,
        flap_rest_length=rl,
    )


@dataclass
class AeroResult:
    """External-aero results (SI units; arrays over the panels have shape (n_strips, n_points)).

    Attributes
    ----------
    F_x, F_z, M_y : scalar
        Body-axis force (forward, down) and pitching moment (nose up) about the reference point.
    lift, drag : scalar
        Wind-axis forces.
    C_L, C_D, C_M : scalar
        On ``S_ref`` (planform area), q_inf and ``L_ref`` (body length).
    S_ref, L_ref, q_inf : scalar
    line_load : ndarray (n_nodes,)
        Normal force per unit length, positive up, at the structural nodes, N/m.
    x_nodes : ndarray (n_nodes,)
    Q_eta : ndarray (n_modes,)
        Generalised aerodynamic forces of the mode shapes, N*m per unit eta (N for unit shapes).
    hinge_moment : scalar
        Control-surface hinge moment, N*m, positive trailing edge up.
    dF_x, dF_z, dM_y : scalar
        Force and moment increments (body axes) due to the control-surface deflection.
    p, T, mach, rho, u : ndarray
        Surface (boundary-layer edge) state at the panel centroids.
    tau_w, q_w, cf : ndarray
        Wall shear stress [Pa], heat flux into the wall [W/m^2], skin-friction coefficient.
    turbulent_fraction : ndarray
        Turbulent share of each panel's length (0 laminar, 1 turbulent).
    panels : Panels
    p_cowl_te, M_cowl_te, T_cowl_te : scalar
        Surface state of the last cowl-underside panel of the innermost strip (the external
        stream at the cowl trailing edge, where the exhaust plume meets it).
    """

    F_x: complex
    F_z: complex
    M_y: complex
    lift: complex
    drag: complex
    C_L: complex
    C_D: complex
    C_M: complex
    S_ref: complex
    L_ref: complex
    q_inf: complex
    line_load: np.ndarray
    x_nodes: np.ndarray
    Q_eta: np.ndarray
    hinge_moment: complex
    dF_x: complex
    dF_z: complex
    dM_y: complex
    p: np.ndarray
    T: np.ndarray
    mach: np.ndarray
    rho: np.ndarray
    u: np.ndarray
    tau_w: np.ndarray
    q_w: np.ndarray
    cf: np.ndarray
    turbulent_fraction: np.ndarray
    panels: Panels
    p_cowl_te: complex = None
    M_cowl_te: complex = None
    T_cowl_te: complex = None


def _rotate(v, eps):
    """Rotate vectors (3, ...) in the x-z plane by ``eps`` (x towards z)."""
    c, s = np.cos(eps), np.sin(eps)
    return np.array([v[0] * c - v[2] * s, v[1] + 0.0 * eps, v[0] * s + v[2] * c])


def _mode_slope(x, length, n_nodes, mode_shape):
    """Slope dphi/dx of each mode at ``x``: central differences at the (evenly spaced) nodes,
    linear between; in x / length so that the nodes move with the geometry."""
    xi = np.linspace(0.0, 1.0, n_nodes)
    d = np.gradient(mode_shape, xi, axis=1) / length
    return np.array([cs_interp(x / length, xi, d[k]) for k in range(d.shape[0])])


def external_aero(
    g,
    mach,
    alpha,
    delta,
    p_inf,
    T_inf,
    *,
    x_ref,
    z_ref=0.0,
    eta=None,
    mode_shape=None,
    n_nodes=21,
    T_wall=300.0,
    gamma=1.4,
    R=R_AIR,
    transition=250.0,
    disc=Discretisation(),
    panels=None,
    power_on=False,
):
    """Surface flow, friction, heating, forces, moments and loads of the SEM.

    Parameters
    ----------
    g : astpe_mdao.vehicle.geometry.SEMGeometry
    mach, alpha, delta : scalar
        Freestream Mach number, angle of attack (rad, nose up), control deflection (rad, TE down).
    p_inf, T_inf : scalar
        Freestream static pressure [Pa] and temperature [K].
    x_ref, z_ref : scalar
        Moment reference point, m (geometry frame: x aft from the nose, z up).
    eta : array_like (n_modes,), optional
        Generalised coordinates of the elastic modes.
    mode_shape : array_like (n_modes, n_nodes), optional
        Vertical deflection (m, positive up) of each mode at the structural nodes.
    n_nodes : int
        Structural nodes, evenly spaced from nose to tail.
    T_wall : scalar
        Wall temperature for friction and heating, K.
    gamma, R : float
        Perfect-gas properties of the air.
    transition : float
        Transition criterion Re_theta / M_e (see :func:`astpe_mdao.vehicle.viscous.eckert`).
    disc : Discretisation
    panels : Panels, optional
        ``build_panels(g, delta, disc)`` when the caller already has it (geometry and deflection
        unchanged); built here otherwise.
    power_on : bool, optional
        The engine runs: the nozzle ramp and control surface under the engine (strips of
        surface 0, segments 3 and 4) are wetted by the exhaust, whose loads the nozzle model
        (:mod:`astpe_mdao.vehicle.flowpath`) carries, so they are left out of every force,
        moment, line load and control-surface output here (their surface states stay the
        power-off ones). Default False: the power-off airframe of the paper's Figure 8.

    Returns
    -------
    AeroResult

    Raises
    ------
    ShockDetachedError, ExpansionLimitError
        From the surface-flow march.
    """
    if panels is None:
        panels = build_panels(g, delta, disc)
    x_nodes = g.x_tail * np.linspace(0.0, 1.0, n_nodes)
    nrm = panels.normal
    if eta is not None and len(eta) > 0:
        eta = np.asarray(eta)
        slope = _mode_slope(panels.centroid[0], g.x_tail, n_nodes, np.asarray(mode_shape))
        wp = np.tensordot(eta, slope, axes=1)
        nrm = _rotate(nrm, np.arctan(wp))
    ca, sa = np.cos(alpha), np.sin(alpha)
    vhat = (ca, 0.0, sa)
    vn = vhat[0] * nrm[0] + vhat[2] * nrm[2]
    # Inclination in the strip's streamline plane (x-z): drop the normal's spanwise part.
    theta = np.arcsin(-vn / np.sqrt(nrm[0] ** 2 + nrm[2] ** 2))
    w = blend_weight(panels.curvature, panels.r_eq)
    flow = march(theta, w, mach, p_inf, T_inf, gamma=gamma, restart=panels.restart)
    u = flow.mach * np.sqrt(gamma * R * flow.T)
    vis = _viscous(flow, panels.s0, panels.s1, T_wall, gamma, R, transition)
    # Panel forces (geometry frame) on the half vehicle.
    t = [vhat[i] - vn * nrm[i] for i in range(3)]
    tn = np.sqrt(t[0] ** 2 + t[1] ** 2 + t[2] ** 2)
    tn = cs_where(real(tn) > 1e-12, tn, 1.0 + 0.0 * tn)
    dp = flow.p - p_inf
    f = [(-dp * nrm[i] + vis.tau_w * t[i] / tn) * panels.area for i in range(3)]
    if power_on:
        jet = (panels.surface == 0) & ((panels.segment == 3) | (panels.segment == 4))
        f = [cs_where(jet, 0.0, fi) for fi in f]
    r = panels.centroid
    fx, fz = 2.0 * np.sum(f[0]), 2.0 * np.sum(f[2])
    my = 2.0 * np.sum((r[2] - z_ref) * f[0] - (r[0] - x_ref) * f[2])
    q_inf = 0.5 * gamma * p_inf * mach * mach
    s_ref = g.planform_area()
    l_ref = g.length
    lift = -sa * fx + ca * fz
    drag = ca * fx + sa * fz
    # Control surface: hinge moment and increments against the undeflected surface.
    fl = panels.flap & (not power_on)
    rh = (g.x_hinge, g.z_hinge)
    my_h = 2.0 * np.sum(cs_where(fl, (r[2] - rh[1]) * f[0] - (r[0] - rh[0]) * f[2], 0.0))
    hinge = -my_h
    f_fl = [2.0 * np.sum(cs_where(fl, f[i], 0.0)) for i in range(3)]
    m_fl = 2.0 * np.sum(cs_where(fl, (r[2] - z_ref) * f[0] - (r[0] - x_ref) * f[2], 0.0))
    if power_on:
        f0, m0 = [0.0 * fx] * 3, 0.0 * fx
    else:
        f0, m0 = _flap_rest_loads(
            panels, flow, fl, vhat, p_inf, x_ref, z_ref, (T_wall, gamma, R, transition)
        )
    # External state under the cowl at its trailing edge (innermost strip): the stream the
    # exhaust plume meets.
    cowl = (panels.surface[0] == 0) & (panels.segment[0] == 2)
    j_te = int(np.nonzero(cowl)[0][-1])
    # Line load: vertical panel forces lumped on the structural nodes with hat functions.
    fz_panel = 2.0 * f[2]
    nodal = lump_to_nodes(r[0].ravel(), fz_panel.ravel(), x_nodes)
    trib = np.concatenate([[0.5 * (x_nodes[1] - x_nodes[0])],
                           0.5 * (x_nodes[2:] - x_nodes[:-2]),
                           [0.5 * (x_nodes[-1] - x_nodes[-2])]])
    line_load = nodal / trib
    if mode_shape is not None and np.shape(mode_shape)[0] > 0:
        q_eta = np.asarray(mode_shape) @ nodal
    else:
        q_eta = np.zeros(0)
    return AeroResult(
        F_x=-fx,
        F_z=-fz,
        M_y=my,
        lift=lift,
        drag=drag,
        C_L=lift / (q_inf * s_ref),
        C_D=drag / (q_inf * s_ref),
        C_M=my / (q_inf * s_ref * l_ref),
        S_ref=s_ref,
        L_ref=l_ref,
        q_inf=q_inf,
        line_load=line_load,
        x_nodes=x_nodes,
        Q_eta=q_eta,
        hinge_moment=hinge,
        dF_x=-(f_fl[0] - f0[0]),
        dF_z=-(f_fl[2] - f0[2]),
        dM_y=m_fl - m0,
        p=flow.p,
        T=flow.T,
        mach=flow.mach,
        rho=flow.p / (R * flow.T),
        u=u,
        tau_w=vis.tau_w,
        q_w=vis.q_w,
        cf=vis.cf,
        turbulent_fraction=vis.turbulent_fraction,
        panels=panels,
        p_cowl_te=flow.p[0, j_te],
        M_cowl_te=flow.mach[0, j_te],
        T_cowl_te=flow.T[0, j_te],
    )


@dataclass
class _Viscous:
    tau_w: np.ndarray
    q_w: np.ndarray
    cf: np.ndarray
    turbulent_fraction: np.ndarray


def _viscous(flow, s0, s1, T_wall, gamma, R, transition):
    """Panel-mean wall shear and heat flux (transition continuous, see ``panel_friction``)."""
    pf = panel_friction(
        s0, s1, flow.p, flow.T, flow.mach, T_wall,
        gamma=gamma, R=R, transition_re_theta_over_me=transition,
    )
    ds = s1 - s0
    tau = pf.shear / ds
    rho = flow.p / (R * flow.T)
    u2 = flow.mach * flow.mach * gamma * R * flow.T
    return _Viscous(
        tau_w=tau,
        q_w=pf.heat / ds,
        cf=tau / (0.5 * rho * u2),
        turbulent_fraction=1.0 - pf.laminar_fraction,
    )


def _flap_rest_loads(panels, flow, fl, vhat, p_inf, x_ref, z_ref, visc):
    """Loads on the undeflected control surface: the flow ahead of the hinge, unturned."""
    rows = np.nonzero(fl.any(axis=1))[0]
    j0 = int(np.argmax(fl[rows[0]]))
    cols = np.nonzero(fl[rows[0]])[0]
    nf = len(cols)

    class _S:  # the pre-hinge state on every undeflected panel
        p = np.repeat(flow.p[rows, j0 - 1][:, None], nf, axis=1)
        T = np.repeat(flow.T[rows, j0 - 1][:, None], nf, axis=1)
        mach = np.repeat(flow.mach[rows, j0 - 1][:, None], nf, axis=1)

    s_h = panels.s0[rows, j0][:, None]
    s1 = s_h + np.cumsum(panels.flap_rest_length, axis=1)
    s0 = s1 - panels.flap_rest_length
    vis = _viscous(_S, s0, s1, *visc)
    p, tau = _S.p, vis.tau_w
    nrm = panels.flap_rest_normal
    r = panels.flap_rest_centroid
    a = panels.flap_rest_area
    vn = vhat[0] * nrm[0] + vhat[2] * nrm[2]
    t = [vhat[i] - vn * nrm[i] for i in range(3)]
    tn = np.sqrt(t[0] ** 2 + t[1] ** 2 + t[2] ** 2)
    f = [(-(p - p_inf) * nrm[i] + tau * t[i] / tn) * a for i in range(3)]
    fs = [2.0 * np.sum(fi) for fi in f]
    m = 2.0 * np.sum((r[2] - z_ref) * f[0] - (r[0] - x_ref) * f[2])
    return fs, m


def lump_to_nodes(x, f, x_nodes):
    """Nodal forces from point forces by linear (hat-function) shares.

    A force at ``x`` between nodes ``x_i`` and ``x_i+1`` gives ``1 - t`` of itself to node ``i``
    and ``t`` to node ``i+1``, ``t = (x - x_i) / (x_i+1 - x_i)``; forces outside the node range
    go to the end segment by the same (extrapolated) shares. The total force and its moment
    about any point are kept. Complex-step safe (the segment search uses the real parts only).

    Parameters
    ----------
    x : array_like
        Stations of the point forces, same length as ``f``.
    f : array_like
        The point forces (real or complex).
    x_nodes : array_like
        Ascending node stations, at least two.

    Returns
    -------
    numpy.ndarray
        The nodal forces, one per node.
    """
    xn = real(x_nodes)
    i = np.clip(np.searchsorted(xn, real(x), side="right") - 1, 0, len(xn) - 2)
    t = (x - x_nodes[i]) / (x_nodes[i + 1] - x_nodes[i])
    out = np.zeros(len(xn), dtype=np.result_type(f, t))
    np.add.at(out, i, (1.0 - t) * f)
    np.add.at(out, i + 1, t * f)
    return out

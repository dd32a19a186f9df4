"""Osculating-cone waverider from a given shock wave (inverse design, on-design inviscid aero).

Source: Sobieczky, H., Dougherty, F. C. and Jones, K. D., "Hypersonic waverider design from given
shock waves", Proc. First International Hypersonic Waverider Symposium, University of Maryland,
College Park, 17-19 Oct. 1990 (the method of osculating cones); AIAA 2010-1122 (Starkey et al.),
section II.A, uses it for the ASTPE forebody and gives the radius of curvature as its eq. 1.

Method
------
Coordinates: x streamwise (freestream direction, nose region near x = 0, base plane x = L),
y spanwise (right half, y >= 0; the vehicle is symmetric), z up. The shock surface has the same
shock angle beta everywhere. It is defined by its trace in the base plane, chosen here (our
choice of the one family the paper leaves open) as

* a flat segment z = 0 for 0 <= y <= w_f (``flat_half_width``), then
* a circular arc of radius R_s (``arc_radius``), tangent to the flat part, centre (w_f, R_s),
  y = w_f + R_s sin(phi), z = R_s (1 - cos(phi)), ending at the tip half-span b
  (sin(phi_tip) = (b - w_f) / R_s <= 1).

Two parameters (w_f, R_s) besides the half-span. The arc is concave seen from below, so the centres
of curvature lie above the curve (inside the vehicle side). The curvature jumps from 0 to 1/R_s at
y = w_f; the lower surface then has a spanwise step there (wedge and cone streamlines leave the
same leading-edge point with the same initial deflection but part downstream), a known property
of osculating-cone waveriders built on curves without continuous curvature.

Osculating planes. At each point of the curve (parametrised by arc length sigma) the osculating
plane contains the freestream direction and the local unit normal n of the curve, pointing to the
centre of curvature; R = (1 + z'^2)^(3/2) / |z''| (eq. 1 of AIAA 2010-1122, the same formula with
the curve written as z(y)) is R_s on the arc and infinite on the flat part. On the arc the local
cone has its axis parallel to x through the centre of curvature and its apex at
x_a = L - R / tan(beta); it carries the Taylor-Maccoll flow of :func:`cone_field` (one flow field
for all planes, since M and beta are the same everywhere). Flat planes carry the two-dimensional
wedge flow with the same shock angle, deflection theta_w = theta_from_beta(M, beta) (NACA 1135
eq. 138), uniform oblique-shock pressure.

Leading edge. A prescribed planform x_LE(y) (default the power law x_LE = L (y / b)^(1/n), the
planform family of the variable wedge-angle waverider, see shared/reference/waverider_and_mixing.md
section 1.3, so both methods can be compared on the same planform; any vectorised callable is
accepted). In each plane the shock lies d = (L - x) tan(beta) along n from the base shock point,
so the LE is the point with d_LE = (L - x_LE) tan(beta) whose own spanwise coordinate
y_LE = y_s + d_LE n_y satisfies x_LE = x_LE(y_LE); solved per plane by bisection on x in
[x_a, L] (directly for flat planes, where n_y = 0). The root must be unique (checked on a
129-point sample of [x_a, L]): a planform steeper than the fan of arc planes (e.g. an elliptic LE,
vertical at the tip) meets a plane twice and is rejected as a self-intersecting leading edge.

Surfaces. Upper: freestream surface, lines parallel to x from the LE. Lower: the streamline from
the LE. In a cone plane, with spherical coordinates (r, theta) about the local apex and axis,
dr / (r dtheta) = V_r / V_theta. With s = ln(r / r_LE) as the independent variable the
Taylor-Maccoll system (Anderson MCF eq. 10.15) becomes dtheta/ds = V_theta/V_r,
dV_r/ds = V_theta (V_theta/V_r), dV_theta/ds = f(theta, V_r, V_theta) (V_theta/V_r); it is
regular up to the cone (theta - theta_c ~ exp(-2 s)) and is tabulated once from the shock state
with the DOP853 tableau of ``gasdynamics.cones``; a point at given x (x - x_a = r cos(theta)) is
found by Newton on s, with theta(s) from one DOP853 step off the nearest table node. Flat planes:
straight wedge streamline at theta_w. The lower surface is sampled at n_points equally spaced x
from x_LE to L on n_planes planes equally spaced in sigma (the flat/arc junction is a plane).

Aerodynamics (on design, inviscid). Surface pressure from the conical field along each streamline
(isentropic, p/p_inf = (p02/p01) (T/T_inf)^(g/(g-1)); uniform oblique-shock pressure on flat
planes); gauge pressure p - p_inf is integrated over bilinear quadrilateral panels between
neighbouring streamlines (vector area = half the cross product of the diagonals, pressure = mean of
the four corners). The upper surface is at p_inf and the base is excluded (base at p_inf), so
neither contributes. Lift and drag are returned per unit p_inf (force / p_inf, m^2); CL, CD on the
planform area with q_inf = gamma p_inf M^2 / 2. Volume by the divergence theorem
(V = L A_base + sum over lower panels of x_centroid A_x).

Accuracy: the streamline table and the Newton solve are exact to ~1e-9 in ln r (checked against
scipy solve_ivp); panel sums converge at first order in the grid spacing because of the spanwise
step at the flat/arc junction (measured for M 8, beta 12 deg: totals change < 0.2 % from 41 x 41 to
81 x 81 and half that again to 161 x 161). Generation takes ~0.12 s at 41 x 41 (0.045 s of it
:func:`cone_field`).

Spanwise radius of curvature of the lower surface (input to the wedge/cone blending of AIAA
2010-1122, eq. 1 and the interpolation after it): radius of curvature of the lower-surface
cross-section x = const through each grid point, from second-order finite differences in sigma
(neighbouring planes evaluated at the same x; central where possible, else one-sided, never
across the flat/arc junction; where no stencil exists, at the apex of the planform, the value of
the next point downstream on the same streamline). Straight sections give very large values
(>~ 1e8 L from rounding), not infinity.

Real-valued only: generation is a design-time step (the cone field and the bisection are real
algorithms); complex inputs raise ValueError.
"""

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from astpe_mdao.errors import GeometryError
from astpe_mdao.gasdynamics.cones import _DP_AM, _DP_BV, ConeField, _mach_from_v, cone_field
from astpe_mdao.gasdynamics.isentropic_flow import _t0_t
from astpe_mdao.gasdynamics.shocks import beta_max_deflection, oblique_shock_from_beta

_H_TABLE = 0.1  # step in s = ln(r / r_LE) of the streamline table (DOP853, error << 1e-12 rad)
_S_TABLE = 18.0  # table end: theta - theta_c ~ exp(-2 s) (beta - theta_c) < 1e-16 rad there
_FD = 1e-3  # finite-difference step in sigma for the spanwise curvature, as a fraction of S


@dataclass(frozen=True)
class OsculatingConeWaverider:
    """Osculating-cone waverider geometry and on-design inviscid aerodynamics.

    Per-plane arrays have shape (n_planes,), surface arrays (n_planes, n_points) with plane 0 on
    the symmetry plane, the last plane at the tip, point 0 at the LE and the last point in the
    base plane. Only the right half (y >= 0) is stored; totals are for the whole vehicle.
    """

    mach: float
    shock_angle: float
    length: float
    half_span: float
    gamma: float
    wedge_angle: float  # theta_w of the flat (two-dimensional) planes
    cone_angle: float  # theta_c of the common conical flow
    field: ConeField
    sigma: np.ndarray  # arc length along the base shock curve
    shock_y: np.ndarray  # base-plane shock point
    shock_z: np.ndarray
    radius: np.ndarray  # local radius of curvature of the shock curve (inf: planar)
    normal_y: np.ndarray  # unit normal of the osculating plane (towards the centre of curvature)
    normal_z: np.ndarray
    apex_x: np.ndarray  # local cone apex (-inf: planar)
    le_x: np.ndarray
    le_y: np.ndarray
    le_z: np.ndarray
    X: np.ndarray  # lower surface (streamlines)
    Y: np.ndarray
    Z: np.ndarray
    X_upper: np.ndarray  # upper (freestream) surface
    Y_upper: np.ndarray
    Z_upper: np.ndarray
    thickness: np.ndarray  # upper minus lower, along the plane normal
    p_ratio: np.ndarray  # on-design p / p_inf on the lower surface
    spanwise_radius: np.ndarray  # radius of curvature of the lower-surface section x = const
    axis_distance: np.ndarray  # distance to the local cone axis (inf: planar)
    lift: float  # lift / p_inf [m^2]
    drag: float  # drag / p_inf [m^2]
    lift_to_drag: float
    CL: float
    CD: float
    planform_area: float
    volume: float
    base_area: float


# --- conical streamline table in s = ln(r / r_LE) ----------------------------------------------


def _rhs_s(y, k):
    """d(theta, V_r, V_theta)/ds of the Taylor-Maccoll system (Anderson MCF eq. 10.15)."""
    th, vr, vt = y
    a = k * (1.0 - vr * vr - vt * vt)
    f = (vt * vt * vr - a * (2.0 * vr + vt / np.tan(th))) / (a - vt * vt)
    q = vt / vr
    return np.stack([q, vt * q, f * q])


def _dp_step(y, h, k):
    """One DOP853 step (tableau of ``gasdynamics.cones``) of ``_rhs_s``; y (3, N), h (N,)."""
    ks = np.empty((12,) + y.shape)
    for i in range(12):
        yi = y + h * np.tensordot(_DP_AM[i, :i], ks[:i], axes=1) if i else y
        ks[i] = _rhs_s(yi, k)
    return y + h * np.tensordot(_DP_BV, ks, axes=1)


class _Streamline:
    """theta, V_r, V_theta along any conical streamline as functions of s = ln(r / r_LE)."""

    def __init__(self, field, gamma):
        self.k = k = 0.5 * (gamma - 1.0)
        self.theta_c = field.cone_angle
        y = [field.shock_angle, float(field.v_r[0]), float(field.v_theta[0])]
        nodes = [y]
        h = _H_TABLE
        for _ in range(round(_S_TABLE / h)):  # scalar DOP853 march (Python floats)
            ks = []
            for i in range(12):
                yi = [y[c] + h * sum(_DP_AM[i, j] * ks[j][c] for j in range(i)) for c in range(3)]
                th, vr, vt = yi
                a = k * (1.0 - vr * vr - vt * vt)
                f = (vt * vt * vr - a * (2.0 * vr + vt / math.tan(th))) / (a - vt * vt)
                q = vt / vr
                ks.append((q, vt * q, f * q))
            y = [y[c] + h * sum(_DP_BV[j] * ks[j][c] for j in range(12)) for c in range(3)]
            nodes.append(y)
        self.nodes = np.array(nodes).T  # (3, K)
        self.s_end = _H_TABLE * (self.nodes.shape[1] - 1)

    def __call__(self, s):
        """State (theta, V_r, V_theta), each shaped like ``s`` (s >= 0)."""
        s = np.asarray(s, dtype=float)
        flat = s.ravel()
        idx = np.clip(np.floor(flat / _H_TABLE).astype(int), 0, self.nodes.shape[1] - 1)
        h = np.where(flat < self.s_end, flat - idx * _H_TABLE, 0.0)
        y = _dp_step(self.nodes[:, idx], h, self.k)
        return tuple(v.reshape(s.shape) for v in y)


# --- shock curve and osculating planes ------------------------------------------------------------


def _default_planform(length, half_span, exponent):
    def x_le(y):
        return length * (np.abs(y) / half_span) ** (1.0 / exponent)

    return x_le


class _Design:
    """Shared state of one design: curve, flows, planform; builds planes and surface points."""

    def __init__(self, mach, beta, length, b, w_f, r_s, planform, gamma, field):
        self.m, self.beta, self.L, self.b, self.w_f, self.r_s = mach, beta, length, b, w_f, r_s
        self.g, self.planform, self.field = gamma, planform, field
        self.tanb = math.tan(beta)
        self.phi_tip = math.asin((b - w_f) / r_s) if b > w_f else 0.0
        self.S = w_f + (r_s * self.phi_tip if b > w_f else 0.0)
        sh = oblique_shock_from_beta(mach, beta, gamma)
        self.theta_w, self.p_wedge = float(sh.theta), float(sh.p_ratio)
        self.tanw = math.tan(self.theta_w)
        self.stream = _Streamline(field, gamma)

    def is_cone(self, sigma):
        """Cone planes: the arc (the junction plane itself is planar unless w_f = 0)."""
        return (sigma > self.w_f) | (self.w_f == 0.0)

    def planes(self, sigma):
        """Base shock point, normal, radius, apex and LE of the planes at arc lengths ``sigma``.

        Negative sigma gives the mirror image (y -> -y) of the plane at -sigma.
        """
        sig = np.abs(sigma)
        cone = self.is_cone(sig)
        with np.errstate(invalid="ignore"):  # r_s = inf for a fully flat curve
            phi = np.where(cone, (sig - self.w_f) / self.r_s, 0.0)
            ys = np.where(cone, self.w_f + self.r_s * np.sin(phi), sig)
            zs = np.where(cone, self.r_s * (1.0 - np.cos(phi)), 0.0)
        ny, nz = -np.sin(phi), np.cos(phi)
        radius = np.where(cone, self.r_s, np.inf)
        apex = np.where(cone, self.L - self.r_s / self.tanb, -np.inf)
        x_le = self._leading_edge(ys, ny, apex, cone)
        d_le = (self.L - x_le) * self.tanb
        sgn = np.where(sigma < 0.0, -1.0, 1.0)
        return {
            "cone": cone,
            "ys": sgn * ys,
            "zs": zs,
            "ny": sgn * ny,
            "nz": nz,
            "R": radius,
            "xa": apex,
            "x_le": x_le,
            "d_le": d_le,
            "y_le": sgn * (ys + d_le * ny),
            "z_le": zs + d_le * nz,
        }

    def _planform(self, y):
        x = np.asarray(self.planform(y), dtype=float)
        if x.shape != np.shape(y) or not np.all(np.isfinite(x)):
            raise ValueError("osculating_cone_waverider: le_planform must be a vectorised callable "
                             "returning finite values shaped like its argument")
        return x

    def _leading_edge(self, ys, ny, apex, cone):
        """x_LE per plane: x = x_LE(y_s + (L - x) tan(beta) n_y), bisection on [x_a, L]."""
        L = self.L
        x_le = self._planform(ys)  # exact for flat planes (n_y = 0)
        if np.any(x_le > L * (1.0 + 1e-12)):
            i = int(np.argmax(x_le))
            raise GeometryError(
                f"osculating cone: leading edge x_LE = {x_le[i]:.6g} m at y = {ys[i]:.6g} m lies "
                f"downstream of the base plane x = {L:.6g} m"
            )
        if np.any(cone):
            ys_c, ny_c, xa = ys[cone], ny[cone], apex[cone]

            def h(x):
                return x - self._planform(ys_c + (L - x) * self.tanb * ny_c)

            lo, hi = xa.copy(), np.full_like(xa, L)
            h_lo = h(lo)
            if np.any(h_lo > 0.0):
                i = int(np.argmax(h_lo))
                raise GeometryError(
                    f"osculating cone: the planform lies upstream of the local cone apex "
                    f"x_a = {xa[i]:.6g} m in the plane through y_s = {ys_c[i]:.6g} m (leading "
                    "edge outside the shock); increase arc_radius or move the planform aft"
                )
            # The root must be unique (one sign change of h on a sampling grid of [x_a, L]);
            # otherwise the planform is steeper than the fan of osculating planes can follow.
            xg = xa[:, None] + (L - xa)[:, None] * np.linspace(0.0, 1.0, 129)
            yg = ys_c[:, None] + (L - xg) * self.tanb * ny_c[:, None]
            pos = (xg - self._planform(yg)) > 1e-12 * L
            changes = np.sum(pos[:, 1:] != pos[:, :-1], axis=1)
            if np.any(changes > 1):
                i = int(np.argmax(changes))
                raise GeometryError(
                    "osculating cone: the leading edge is not single-valued in the plane "
                    f"through y_s = {ys_c[i]:.6g} m (the planform is steeper than the fan of "
                    "osculating planes; self-intersecting leading edge)"
                )
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                neg = h(mid) <= 0.0
                lo = np.where(neg, mid, lo)
                hi = np.where(neg, hi, mid)
            x_le = x_le.copy()
            x_le[cone] = np.minimum(0.5 * (lo + hi), L)
        return x_le

    def lower(self, pl, x):
        """Lower-surface points of planes ``pl`` (arrays shaped (P, 1)) at stations x (P, J).

        Returns d (distance from the base shock point along n), p / p_inf, axis distance.
        """
        cone = np.broadcast_to(pl["cone"], x.shape)
        d = pl["d_le"] - (x - pl["x_le"]) * self.tanw
        p = np.full(x.shape, self.p_wedge)
        eta = np.full(x.shape, np.inf)
        if np.any(cone):
            xa = np.broadcast_to(pl["xa"], x.shape)[cone]
            x_le = np.broadcast_to(pl["x_le"], x.shape)[cone]
            radius = np.broadcast_to(pl["R"], x.shape)[cone]
            th, vr, vt = self._cone_points(np.maximum(x[cone], x_le) - xa, x_le - xa)
            eta_c = (np.maximum(x[cone], x_le) - xa) * np.tan(th)
            d[cone] = radius - eta_c
            eta[cone] = eta_c
            mach = _mach_from_v(np.sqrt(vr * vr + vt * vt), self.g)
            t_ratio = _t0_t(self.m, self.g) / _t0_t(mach, self.g)
            p[cone] = self.field.p0_ratio * t_ratio ** (self.g / (self.g - 1.0))
        return d, p, eta

    def _cone_points(self, xt, xt_le):
        """Polar angle and velocity on the streamline from the LE (axial distance xt_le from the
        apex) at axial distance xt; Newton on s for s + ln cos(theta(s)) = ln(xt / r_LE)."""
        cb = math.cos(self.beta)
        with np.errstate(divide="ignore"):
            target = np.log(xt) - np.log(xt_le / cb)  # ln(xt / r_LE)
        s = np.clip(target - math.log(cb), 0.0, self.stream.s_end)
        for _ in range(30):
            th, vr, vt = self.stream(s)
            res = s + np.log(np.cos(th)) - target
            ds = res / (1.0 - np.tan(th) * vt / vr)
            s_new = np.clip(s - ds, 0.0, self.stream.s_end)
            done = np.all(np.abs(s_new - s) <= 1e-13 * (1.0 + s))
            s = s_new
            if done:
                break
        else:
            raise GeometryError("osculating cone: streamline Newton did not converge")
        return self.stream(s)


def _vector_areas(X, Y, Z):
    """Vector areas (3, P-1, J-1) of the bilinear panels: half the cross product of diagonals."""
    p = np.stack([X, Y, Z])
    d1 = p[:, 1:, 1:] - p[:, :-1, :-1]
    d2 = p[:, :-1, 1:] - p[:, 1:, :-1]
    return 0.5 * np.cross(d1, d2, axis=0)


def _check_args(mach, beta, length, b, w_f, r_s, exponent, n_planes, n_points, gamma):
    vals = {
        "mach": mach,
        "shock_angle": beta,
        "length": length,
        "half_span": b,
        "flat_half_width": w_f,
        "arc_radius": r_s,
        "planform_exponent": exponent,
        "gamma": gamma,
    }
    for name, v in vals.items():
        if np.ndim(v) != 0 or np.iscomplexobj(v) or np.isnan(v):
            raise ValueError(f"osculating_cone_waverider: {name} must be a real scalar, got {v!r}")
    for name, v in (("n_planes", n_planes), ("n_points", n_points)):
        if int(v) != v or v < 3:
            raise ValueError(f"osculating_cone_waverider: {name} must be an integer >= 3, got {v}")
    if not mach > 1.0 or not gamma > 1.0:
        raise ValueError(f"osculating_cone_waverider: need Mach > 1, gamma > 1 ({mach}, {gamma})")
    mu, bmax = math.asin(1.0 / mach), float(beta_max_deflection(mach, gamma))
    if not mu < beta < bmax:
        raise ValueError(
            f"osculating_cone_waverider: shock angle {beta} rad must lie between the Mach angle "
            f"{mu:.6g} rad and the weak-wedge limit {bmax:.6g} rad"
        )
    if not (0.0 < length < np.inf and 0.0 < b < np.inf and exponent > 0.0):
        raise ValueError("osculating_cone_waverider: length, half_span, planform_exponent > 0")
    if not 0.0 <= w_f <= b:
        raise ValueError(f"osculating_cone_waverider: need 0 <= flat_half_width <= half_span, "
                         f"got {w_f} and {b}")
    if w_f < b and not (0.0 < r_s < np.inf and b - w_f <= r_s):
        raise ValueError(
            f"osculating_cone_waverider: arc_radius {r_s} must be finite and >= half_span - "
            f"flat_half_width = {b - w_f} (the arc ends at the tip half-span)"
        )


def osculating_cone_waverider(
    mach,
    shock_angle,
    length,
    half_span,
    flat_half_width,
    arc_radius,
    planform_exponent=0.5,
    le_planform: Callable | None = None,
    n_planes=41,
    n_points=41,
    gamma=1.4,
):
    """Osculating-cone waverider for a flat + circular-arc base shock curve (module docstring).

    Parameters
    ----------
    mach : float
        Design Mach number.
    shock_angle : float
        Shock angle beta [rad], constant along the shock (weak wedge branch).
    length : float
        Nose-to-base length L [m] (base plane at x = L).
    half_span : float
        Half-span b [m] of the base shock curve (and of the default planform).
    flat_half_width : float
        Half-width w_f [m] of the flat (planar-shock) part, 0 <= w_f <= b.
    arc_radius : float
        Radius R_s [m] of the outer circular arc, >= b - w_f (ignored when w_f = b).
    planform_exponent : float, optional
        n of the default planform x_LE = L (y / b)^(1/n) (0.5, the value of the VWA examples in
        shared/reference/waverider_and_mixing.md).
    le_planform : callable, optional
        Vectorised x_LE(y) for y >= 0 [m], overriding the default planform.
    n_planes, n_points : int, optional
        Osculating planes (spanwise, equally spaced in arc length) and points per streamline.
    gamma : float, optional
        Ratio of specific heats.

    Returns
    -------
    OsculatingConeWaverider

    Raises
    ------
    ValueError
        Bad arguments (non-scalar or complex, Mach <= 1, beta outside (mu, beta_max), arc shorter
        than the span, n_planes or n_points < 3, bad planform callable).
    GeometryError
        Leading edge outside the shock or downstream of the base, self-intersecting or
        negative-thickness surface.
    """
    args = (mach, shock_angle, length, half_span, flat_half_width, arc_radius, planform_exponent,
            n_planes, n_points, gamma)
    _check_args(*args)
    m, beta, L, b, w_f = (float(v) for v in (mach, shock_angle, length, half_span,
                                             flat_half_width))
    r_s, g = float(arc_radius), float(gamma)
    n_planes, n_points = int(n_planes), int(n_points)
    planform = le_planform or _default_planform(L, b, float(planform_exponent))
    field = cone_field(m, beta, g)
    des = _Design(m, beta, L, b, w_f, r_s, planform, g, field)

    # Planes equally spaced in arc length, with one on the flat/arc junction.
    S = des.S
    if 0.0 < w_f < b:
        n_f = min(max(1, round((n_planes - 1) * w_f / S)), n_planes - 2)
        sigma = np.concatenate([np.linspace(0.0, w_f, n_f + 1),
                                np.linspace(w_f, S, n_planes - n_f)[1:]])
    else:
        sigma = np.linspace(0.0, S, n_planes)
    pl = des.planes(sigma)
    col = {k: v[:, None] for k, v in pl.items()}
    frac = np.linspace(0.0, 1.0, n_points)
    X = pl["x_le"][:, None] + (L - pl["x_le"])[:, None] * frac
    d, p, eta = des.lower(col, X)
    Y, Z = col["ys"] + d * col["ny"], col["zs"] + d * col["nz"]
    ones = np.ones_like(X)
    Xu, Yu, Zu = X.copy(), col["y_le"] * ones, col["z_le"] * ones
    thick = col["d_le"] - d

    tol = 1e-12 * L
    if np.any(thick < -tol):
        raise GeometryError(f"osculating cone: negative thickness {thick.min():.3e} m")
    if np.any(d < -tol):
        raise GeometryError("osculating cone: lower surface outside the shock")
    if np.any(np.diff(pl["y_le"]) < -tol) or np.any(np.diff(Y[:, -1]) < -tol):
        raise GeometryError(
            "osculating cone: self-intersecting surface (leading edge or base section folds back "
            "in span)"
        )

    r_span = _spanwise_radius(des, sigma, X, Y, Z)

    # On-design inviscid aerodynamics (gauge pressure on the lower surface only).
    A = _vector_areas(X, Y, Z)
    pm = 0.25 * (p[1:, 1:] + p[:-1, 1:] + p[1:, :-1] + p[:-1, :-1]) - 1.0
    drag = -2.0 * np.sum(pm * A[0])
    lift = -2.0 * np.sum(pm * A[2])
    ye, xe = pl["y_le"], pl["x_le"]
    planform_area = float(np.sum((ye[1:] - ye[:-1]) * (L - 0.5 * (xe[1:] + xe[:-1]))))
    poly_y = np.concatenate([ye, Y[::-1, -1]])
    poly_z = np.concatenate([pl["z_le"], Z[::-1, -1]])
    base_half = 0.5 * abs(np.sum(poly_y * np.roll(poly_z, -1) - np.roll(poly_y, -1) * poly_z))
    xc = 0.25 * (X[1:, 1:] + X[:-1, 1:] + X[1:, :-1] + X[:-1, :-1])
    volume = 2.0 * (L * base_half + np.sum(xc * A[0]))
    planform_area *= 2.0
    q = 0.5 * g * m * m
    return OsculatingConeWaverider(
        mach=m,
        shock_angle=beta,
        length=L,
        half_span=b,
        gamma=g,
        wedge_angle=des.theta_w,
        cone_angle=field.cone_angle,
        field=field,
        sigma=sigma,
        shock_y=pl["ys"],
        shock_z=pl["zs"],
        radius=pl["R"],
        normal_y=pl["ny"],
        normal_z=pl["nz"],
        apex_x=pl["xa"],
        le_x=pl["x_le"],
        le_y=pl["y_le"],
        le_z=pl["z_le"],
        X=X,
        Y=Y,
        Z=Z,
        X_upper=Xu,
        Y_upper=Yu,
        Z_upper=Zu,
        thickness=thick,
        p_ratio=p,
        spanwise_radius=r_span,
        axis_distance=eta,
        lift=float(lift),
        drag=float(drag),
        lift_to_drag=float(lift / drag),
        CL=float(lift / (q * planform_area)),
        CD=float(drag / (q * planform_area)),
        planform_area=planform_area,
        volume=float(volume),
        base_area=float(2.0 * base_half),
    )


def _spanwise_radius(des, sigma, X, Y, Z):
    """Radius of curvature of the lower-surface section x = const at every grid point.

    Second-order finite differences in sigma with neighbouring planes evaluated at the same x
    (central, else backward, else forward; never across the flat/arc junction or past the tip;
    negative sigma is the mirror image). Points without a stencil take the next valid value
    downstream on their streamline.
    """
    h = _FD * des.S
    cone0 = des.is_cone(sigma)[:, None]
    pts = {0: (Y, Z)}
    ok = {0: np.ones(X.shape, dtype=bool)}
    for k in (-2, -1, 1, 2):
        sk = sigma + k * h
        pl = des.planes(np.minimum(sk, des.S))
        col = {kk: v[:, None] for kk, v in pl.items()}
        d, _, _ = des.lower(col, X)
        pts[k] = (col["ys"] + d * col["ny"], col["zs"] + d * col["nz"])
        same = des.is_cone(np.abs(sk))[:, None] == cone0
        ok[k] = same & (sk <= des.S)[:, None] & (X >= col["x_le"] - 1e-12 * des.L)
    stencils = (((-1, 0, 1), "c"), ((-2, -1, 0), "b"), ((0, 1, 2), "f"))
    radius = np.full(X.shape, np.nan)
    for ks, kind in stencils:
        use = np.isnan(radius) & ok[ks[0]] & ok[ks[1]] & ok[ks[2]]
        (y0, z0), (y1, z1), (y2, z2) = (pts[k] for k in ks)
        if kind == "c":
            yp, zp = (y2 - y0) / (2 * h), (z2 - z0) / (2 * h)
        elif kind == "b":
            yp, zp = (3 * y2 - 4 * y1 + y0) / (2 * h), (3 * z2 - 4 * z1 + z0) / (2 * h)
        else:
            yp, zp = (-3 * y0 + 4 * y1 - y2) / (2 * h), (-3 * z0 + 4 * z1 - z2) / (2 * h)
        ypp, zpp = (y0 - 2 * y1 + y2) / h**2, (z0 - 2 * z1 + z2) / h**2
        with np.errstate(divide="ignore", invalid="ignore"):
            r = (yp * yp + zp * zp) ** 1.5 / np.abs(yp * zpp - zp * ypp)
        radius = np.where(use, r, radius)
    for j in range(X.shape[1] - 2, -1, -1):
        radius[:, j] = np.where(np.isnan(radius[:, j]), radius[:, j + 1], radius[:, j])
    if np.any(np.isnan(radius)):
        raise GeometryError("osculating cone: spanwise curvature undefined on a streamline")
    return radius

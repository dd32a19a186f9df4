"""Starkey-Lewis variable-wedge-angle (VWA) waverider forebody: geometry, closed-form properties
and strip-theory inviscid aerodynamics.

Source and status
-----------------
The model is that of R. P. Starkey and M. J. Lewis, "Simple Analytical Model for Parametric
Studies of Hypersonic Waveriders", *J. Spacecraft and Rockets* 36(4), 1999, 516-523. The primary
paper was **not available**: the formulation here is the **reconstruction** of
``../shared/reference/waverider_and_mixing.md`` section 1 from a public MATLAB restatement
that cites the paper (repository ``Aby0808/Scramjet-Intake-Optimization``, ``Var_Wdg_waverider.m``
at commit 2c931688f1eaeeb000a09624a80a7d58eb3f1cf0), tagged there as follows:

- [S2] (second-hand, from the MATLAB code): the seven geometric inputs (length L, total span W_t,
  inner span W_i, planform exponent n, variable-wedge exponent m, centreline wedge angle theta,
  leading-edge angle delta), the power-law planform b(x) = W_i/2 + A x^n with
  A = (W_t - W_i)/2 / L^n, the flat inner strip h = x tan(theta), and the outer lower surface.
- [D] (derived in the note, re-derived here): in eta = (y - W_i/2)/(b(x) - W_i/2) the outer lower
  surface is h = x [tan(theta) - (tan(theta) - tan(delta)) eta^(1/m)]; its streamwise slope at
  fixed y depends on eta only, tan(theta_l) = tan(theta) + ((n - m)/m)(tan(theta) - tan(delta))
  eta^(1/m); the closed forms of planform area, volume and base area (note section 1.4); m = n with
  delta = beta reduces to the planar-shock ("caret") power-law waverider, whose inviscid
  L/D is cot(theta).
- [U] (reconstruction, chosen here): the outer formulas use y - W_i/2 (the MATLAB code uses y and
  is discontinuous at y = W_i/2 when W_i > 0); the upper surface is the freestream stream surface
  through the leading edge, depth x_LE(y) tan(delta) (the MATLAB upper surface is an empty stub);
  the aerodynamic model below. The paper's own symbols, upper surface, pressure model and numbers
  are unknown: nothing here is "the paper's value".

Frame: x streamwise from the nose (0 <= x <= L), y spanwise (the vehicle is symmetric in y),
depth h positive downward below the plane through the nose; plotting coordinate z = -h.

Aerodynamics (strip theory, [U] model choice following the note section 1.4)
-------------------------------------------------------------------------
Each point of the outer lower surface carries the pressure of a planar wedge flow at its local
streamwise slope theta_l(eta) plus the angle of attack alpha (nose-up alpha increases the
deflection, as for the inlet ramps of :mod:`astpe_mdao.propulsion.inlet`): the exact weak oblique
shock (NACA Report 1135 eqs. 138, 150) for a positive deflection, a Prandtl-Meyer expansion from
the freestream (NACA 1135 eq. 171 and the isentropic pressure ratio, eq. 44) for a negative one.
The inner strip carries Cp(theta + alpha). The upper (freestream) surface has no streamwise slope,
so it is deflected by -alpha (expansion for alpha > 0, oblique shock for alpha < 0) and carries
no axial force. The base is at freestream pressure. Because y = W_i/2 + eta A x^n, the planform
Jacobian factorises, dy dx = A x^n dx d(eta), so for any f(eta) the outer-part planform integral
is S_outer * int_0^1 f(eta) d(eta) with S_outer = (W_t - W_i) L / (n + 1): the x-integral is
analytic and only the eta-integral is numerical (Gauss-Legendre, after the substitution
eta = u^2 that makes eta^(1/m) = u^(2/m) at least C^1 for m <= 2, so the rule converges to
round-off at 48 nodes for every allowed m). Shock-shock and leading-edge interactions, the
spanwise flow and the shock-layer pressure on the upper surface above the design Mach number are
neglected (tangent-wedge approximation).

Every function is vectorised and complex-step safe (DESIGN.md section 4): branches are decided on
real parts, the values are computed on the complex inputs.
"""

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from astpe_mdao.errors import AstpeAnalysisError, GeometryError, ShockDetachedError
from astpe_mdao.gasdynamics._util import first_index
from astpe_mdao.gasdynamics.expansion import _nu, nu_max, prandtl_meyer_inverse
from astpe_mdao.gasdynamics.shocks import (
    _beta_cubic,
    _sin2_beta_max,
    _tan_theta,
    _tan_theta_and_slope,
)
from astpe_mdao.numerics.csmath import cs_abs, real, result_dtype

#: Upper bound of the centreline wedge angle, rad. The detachment angle of a wedge in a gas with
#: gamma = 1.4 tends to 45.58 deg as M -> infinity (NACA Report 1135 eq. 168, chart 2), so no
#: wedge steeper than 45 deg carries an attached shock at any Mach number.
THETA_UPPER = np.radians(45.0)
#: Upper bound of the exponents n and m (chosen here): with eta = u^2 the quadrature integrand
#: u^(2/m) stays C^1 for m <= 2; the reconstruction itself is defined for any n, m > 0.
EXPONENT_UPPER = 2.0
#: Relative tolerance on the planform boundary for points passed to the geometry functions.
_EDGE_TOL = 1e-12


@dataclass(frozen=True)
class VWAParams:
    """The seven geometric design variables of the VWA waverider (m, rad).

    Attributes
    ----------
    length : scalar
        Streamwise length L, nose to base.
    span : scalar
        Total span W_t at the base.
    inner_span : scalar
        Span W_i of the flat two-dimensional centre strip (0 for a pointed planform).
    n : scalar
        Planform power-law exponent: half-span b(x) = W_i/2 + A x^n.
    m : scalar
        Variable-wedge exponent (m = n: constant wedge angle, the caret waverider).
    theta : scalar
        Centreline wedge angle.
    le_angle : scalar
        Leading-edge angle delta: the leading edge lies at depth x_LE tan(delta).
    """

    length: complex
    span: complex
    inner_span: complex
    n: complex
    m: complex
    theta: complex
    le_angle: complex

    @property
    def A(self):
        """Planform constant A = (W_t - W_i)/2 / L^n."""
        return 0.5 * (self.span - self.inner_span) / self.length**self.n


@dataclass(frozen=True)
class VWAProperties:
    """Closed-form integral properties (note section 1.4 [D], with the inner strip).

    Attributes
    ----------
    planform_area : scalar
        S_p = W_i L + (W_t - W_i) L / (n + 1), m^2.
    volume : scalar
        V = W_i L^2 tan(theta)/2 + (W_t - W_i) L^2/(n + 2) [tan(theta)/(m + 1)
        + tan(delta)(m/(m + 1) - n/(n + 1))], m^3.
    base_area : scalar
        S_b = dV/dL at fixed A: W_i L tan(theta) + (W_t - W_i) L [same bracket], m^2.
    tau : scalar
        Volumetric efficiency V^(2/3) / S_p.
    """

    planform_area: complex
    volume: complex
    base_area: complex
    tau: complex


@dataclass(frozen=True)
class VWAAero:
    """Inviscid strip-theory aerodynamics; coefficients on the planform area S_p.

    Arrays have the broadcast shape S of ``mach`` and ``alpha`` (scalars for scalar inputs);
    per-node arrays have shape S + (n_eta,).

    Attributes
    ----------
    CL, CD : array
        Lift and inviscid (pressure) drag coefficients, wind axes.
    L_over_D : array
        CL / CD.
    CN, CA : array
        Normal (up) and axial (downstream) force coefficients, body axes.
    eta : ndarray, shape (n_eta,)
        Quadrature nodes in eta (0 centre of the outer part, 1 leading edge).
    theta_local : ndarray, shape (n_eta,)
        Local streamwise wedge angle theta_l at the nodes, rad.
    cp_lower : array, shape S + (n_eta,)
        Lower-surface pressure coefficient at the nodes.
    cp_upper : array, shape S + (n_eta,)
        Upper-surface pressure coefficient at the nodes (uniform in eta: Cp(-alpha)).
    cp_inner : array
        Pressure coefficient on the inner strip, Cp(theta + alpha).
    le_shock_offset : array
        beta(M, theta + alpha) - alpha - delta, rad: the angle, in body axes, between the shock of
        the centreline wedge and the leading-edge line. Zero on design (shock on the leading
        edge), positive when the shock lies below the leading edge (spillage round the edge,
        below the design Mach number), negative when it lies above it (leading edge inside the
        shock layer, above the design Mach number). Where theta + alpha < 0 the nose wave is the
        Mach wave and beta is the Mach angle.
    """

    CL: np.ndarray
    CD: np.ndarray
    L_over_D: np.ndarray
    CN: np.ndarray
    CA: np.ndarray
    eta: np.ndarray
    theta_local: np.ndarray
    cp_lower: np.ndarray
    cp_upper: np.ndarray
    cp_inner: np.ndarray
    le_shock_offset: np.ndarray


# ---------------------------------------------------------------------------------------------
# Input checks and complex-safe helpers
# ---------------------------------------------------------------------------------------------


def _scalar(name, value):
    """A real or complex numpy scalar; ValueError for arrays."""
    v = np.asarray(value)
    if v.ndim != 0:
        raise ValueError(f"vwa_params: {name} must be a scalar, got shape {v.shape}")
    if not np.issubdtype(v.dtype, np.number):
        raise ValueError(f"vwa_params: {name} must be a number, got {value!r}")
    return v.astype(complex if np.iscomplexobj(v) else float)[()]


def _check_range(name, value, lo, hi, lo_open=True, hi_open=True):
    """ValueError naming the argument, its value and the allowed interval (decided on Re)."""
    v = float(np.real(value))  # the real part only, for the comparison and message
    ok = np.isfinite(v)
    ok = ok and (v > lo if lo_open else v >= lo)
    ok = ok and (v < hi if hi_open else v <= hi)
    if not ok:
        interval = f"{'(' if lo_open else '['}{lo:.6g}, {hi:.6g}{')' if hi_open else ']'}"
        raise ValueError(f"vwa_params: {name} = {v:.6g} outside the allowed range {interval}")


def _pow(base, expo):
    """base**expo for base >= 0 (real part), exactly 0 at base = 0, complex-step safe."""
    base = np.asarray(base)
    pos = real(base) > 0.0
    safe = np.where(pos, base, 1.0)
    return np.where(pos, safe**expo, 0.0 * safe * expo)


def _theta_max(mach, gamma):
    """Detachment angle (NACA 1135 eq. 168 then eq. 138); real inputs."""
    beta = np.arcsin(np.sqrt(_sin2_beta_max(mach, gamma)))
    return np.arctan(_tan_theta(mach, beta, gamma))


def _weak_shock_beta(mach, theta, gamma, newton_steps=2):
    """Weak-shock wave angle for deflection ``theta`` >= 0 (no checks), complex safe.

    The algorithm of :func:`astpe_mdao.gasdynamics.oblique_shock` without its input checks and
    result packaging: the weak root of the cubic in sin^2(beta) (NACA 1135 eq. 150, Thompson 1972
    section 7.4), the Mach angle at zero deflection, then Newton polish steps on NACA 1135
    eq. 138 in complex arithmetic.
    """
    beta = _beta_cubic(mach, theta, gamma, False)
    zero = real(theta) == 0.0
    if np.any(zero):
        beta = np.where(zero, np.arcsin(1.0 / mach), beta)
    tan_th = np.tan(theta)
    for _ in range(newton_steps):
        f, df = _tan_theta_and_slope(mach, beta, gamma)
        f = f - tan_th
        ok = np.abs(real(df)) > 1e-8
        step = np.where(ok, f / np.where(ok, df, 1.0), 0.0)
        step = np.where(np.abs(real(step)) < 1e-3, step, 0.0)
        beta = beta - step
    return beta


def _surface_cp(mach, deflection, gamma, what):
    """Pressure coefficient and wave angle of planar flow deflected by ``deflection``.

    Positive deflection: weak oblique shock, Cp = 4 (M^2 sin^2 beta - 1) / ((gamma + 1) M^2)
    (NACA 1135 eq. 128, p2/p1 = 1 + 2 gamma/(gamma + 1)(M^2 sin^2 beta - 1), with
    Cp = 2 (p2/p1 - 1)/(gamma M^2)). Negative deflection: Prandtl-Meyer expansion from the
    freestream, nu(M2) = nu(M) - deflection (NACA 1135 eq. 171), p2/p1 from the isentropic
    relation (eq. 44); the returned wave angle there is the Mach angle of the freestream.

    Raises
    ------
    ShockDetachedError
        A positive deflection exceeds the detachment angle.
    AstpeAnalysisError
        An expansion would turn the flow beyond the maximum Prandtl-Meyer angle (vacuum).
    """
    dtype = result_dtype(mach, deflection, gamma)
    mach, deflection = (np.array(a, dtype=dtype) for a in np.broadcast_arrays(mach, deflection))
    cp = np.empty(deflection.shape, dtype)
    beta = np.empty(deflection.shape, dtype)
    comp = real(deflection) >= 0.0
    if np.any(comp):
        mc, dc = mach[comp], deflection[comp]
        th_max = _theta_max(real(mc), real(gamma))
        detached = real(dc) > th_max + 1e-13
        if np.any(detached):
            i = first_index(detached)
            raise ShockDetachedError(
                f"shock detached on the VWA waverider {what}: deflection "
                f"{np.degrees(real(dc[i])):.4f} deg exceeds the detachment angle "
                f"{np.degrees(th_max[i]):.4f} deg at Mach {real(mc[i]):.4f}"
            )
        b = _weak_shock_beta(mc, dc, gamma)
        s = np.sin(b)
        cp[comp] = 4.0 * (mc * mc * s * s - 1.0) / ((gamma + 1.0) * mc * mc)
        beta[comp] = b
    exp = ~comp
    if np.any(exp):
        me, de = mach[exp], deflection[exp]
        nu2 = _nu(me, gamma) - de
        numax = real(nu_max(real(gamma)))
        vacuum = real(nu2) >= numax
        if np.any(vacuum):
            i = first_index(vacuum)
            raise AstpeAnalysisError(
                f"expansion to vacuum on the VWA waverider {what}: turning "
                f"{np.degrees(-real(de[i])):.4f} deg at Mach {real(me[i]):.4f} exceeds "
                f"nu_max - nu(M) = {np.degrees(numax - real(_nu(me[i], gamma))):.4f} deg"
            )
        m2 = prandtl_meyer_inverse(nu2, gamma)
        g1 = 0.5 * (gamma - 1.0)
        p_ratio = ((1.0 + g1 * me * me) / (1.0 + g1 * m2 * m2)) ** (gamma / (gamma - 1.0))
        cp[exp] = 2.0 * (p_ratio - 1.0) / (gamma * me * me)
        beta[exp] = np.arcsin(1.0 / me)
    return cp, beta


@lru_cache(maxsize=16)
def _nodes(n_eta):
    """Gauss-Legendre nodes u in (0, 1) and weights for int_0^1 f(eta) d(eta), eta = u^2."""
    x, w = np.polynomial.legendre.leggauss(n_eta)
    u = 0.5 * (x + 1.0)
    eta = u * u
    weight = w * u  # 0.5 w (Legendre on [0, 1]) times d(eta)/du = 2u
    eta.setflags(write=False)
    weight.setflags(write=False)
    return eta, u, weight


# ---------------------------------------------------------------------------------------------
# Parameters
# ---------------------------------------------------------------------------------------------


def vwa_design_shock_angle(design_mach, theta, gamma=1.4):
    """Weak-shock wave angle beta(M_design, theta) of the centreline wedge, rad.

    Raises
    ------
    ValueError
        Mach <= 1 or theta < 0.
    ShockDetachedError
        theta exceeds the detachment angle at ``design_mach``.
    """
    if np.any(real(design_mach) <= 1.0):
        raise ValueError(f"vwa_design_shock_angle: Mach must be > 1, got {real(design_mach)}")
    if np.any(real(theta) < 0.0):
        raise ValueError(f"vwa_design_shock_angle: theta must be >= 0, got {real(theta)}")
    _, beta = _surface_cp(design_mach, theta, gamma, "design point (centreline wedge)")
    return beta[()] if beta.ndim == 0 else beta


def vwa_params(
    length, span, inner_span, n, m, theta, *, design_mach=None, le_angle=None, gamma=1.4
):
    """Validated VWA parameters; the leading-edge angle defaults to the design shock angle.

    Parameters
    ----------
    length : scalar
        L > 0, m.
    span : scalar
        W_t > 0, m.
    inner_span : scalar
        W_i in [0, W_t), m.
    n : scalar
        Planform exponent in (0, 2].
    m : scalar
        Variable-wedge exponent in (0, 2].
    theta : scalar
        Centreline wedge angle in (0, 45 deg), rad.
    design_mach : scalar, optional
        Design Mach number (> 1). Gives le_angle = beta(design_mach, theta): the leading edge lies
        on the centreline-wedge shock at design. Give exactly one of design_mach and le_angle.
    le_angle : scalar, optional
        Leading-edge angle delta in (0, 90 deg), rad.
    gamma : scalar, optional
        Ratio of specific heats (> 1), used for the design shock angle.

    Returns
    -------
    VWAParams

    Raises
    ------
    ValueError
        An argument outside its range (the message names it, its value and the range), or
        neither/both of design_mach and le_angle given.
    ShockDetachedError
        theta is beyond the detachment angle at design_mach.
    astpe_mdao.errors.GeometryError
        The thickness would be negative somewhere. For m >= n it never is; for m < n the
        thickness x [tan(theta)(1 - eta^(1/m)) - tan(delta)(eta^(1/n) - eta^(1/m))] is
        non-negative on 0 <= eta <= 1 iff tan(theta) >= tan(delta)(1 - m/n), because
        (eta^(1/n) - eta^(1/m)) / (1 - eta^(1/m)) increases monotonically in eta to its limit
        1 - m/n at the leading edge (derived here). Equivalently the lower-surface slope at the
        leading edge, tan(theta_l(1)), must be >= 0, the slope of the upper surface.
    """
    vals = {
        "length": _scalar("length", length),
        "span": _scalar("span", span),
        "inner_span": _scalar("inner_span", inner_span),
        "n": _scalar("n", n),
        "m": _scalar("m", m),
        "theta": _scalar("theta", theta),
    }
    gamma = _scalar("gamma", gamma)
    _check_range("length", vals["length"], 0.0, np.inf)
    _check_range("span", vals["span"], 0.0, np.inf)
    _check_range("inner_span", vals["inner_span"], 0.0, float(np.real(vals["span"])), False)
    _check_range("n", vals["n"], 0.0, EXPONENT_UPPER, hi_open=False)
    _check_range("m", vals["m"], 0.0, EXPONENT_UPPER, hi_open=False)
    _check_range("theta", vals["theta"], 0.0, float(THETA_UPPER))
    _check_range("gamma", gamma, 1.0, np.inf)
    if (design_mach is None) == (le_angle is None):
        raise ValueError("vwa_params: give exactly one of design_mach and le_angle")
    if le_angle is None:
        design_mach = _scalar("design_mach", design_mach)
        _check_range("design_mach", design_mach, 1.0, np.inf)
        le_angle = vwa_design_shock_angle(design_mach, vals["theta"], gamma)
    le_angle = _scalar("le_angle", le_angle)
    _check_range("le_angle", le_angle, 0.0, 0.5 * np.pi)
    p = VWAParams(le_angle=le_angle, **vals)
    nr, mr = float(np.real(p.n)), float(np.real(p.m))
    if mr < nr:
        tt, td = np.tan(float(np.real(p.theta))), np.tan(float(np.real(p.le_angle)))
        margin = tt - td * (1.0 - mr / nr)
        if margin < 0.0:
            raise GeometryError(
                f"VWA waverider has negative thickness near the leading edge: with m = {mr:.6g}"
                f" < n = {nr:.6g}, tan(theta) = {tt:.6g} must be >= tan(delta)(1 - m/n) = "
                f"{td * (1.0 - mr / nr):.6g} (theta = {np.degrees(np.arctan(tt)):.4f} deg, "
                f"delta = {np.degrees(np.arctan(td)):.4f} deg)"
            )
    return p


# ---------------------------------------------------------------------------------------------
# Geometry
# ---------------------------------------------------------------------------------------------


def _check_x(p, x, where):
    xr, lr = real(x), float(np.real(p.length))
    if np.any(xr < 0.0) or np.any(xr > lr * (1.0 + _EDGE_TOL)):
        bad = xr[(xr < 0.0) | (xr > lr * (1.0 + _EDGE_TOL))].flat[0]
        raise ValueError(f"{where}: x = {bad:.6g} outside the vehicle [0, L = {lr:.6g}]")


def _halfspan(p, x):
    return 0.5 * p.inner_span + p.A * _pow(x, p.n)


def vwa_halfspan(p, x):
    """Planform half-span b(x) = W_i/2 + A x^n, m, for 0 <= x <= L.

    Raises
    ------
    ValueError
        Any x outside [0, L].
    """
    x = np.asarray(x)
    _check_x(p, x, "vwa_halfspan")
    return _halfspan(p, x)


def _le_x(p, ya):
    """x_LE(|y|) without checks; 0 on the inner strip."""
    yo = ya - 0.5 * p.inner_span
    return p.length * _pow(yo / (0.5 * (p.span - p.inner_span)), 1.0 / p.n)


def vwa_le_x(p, y):
    """Leading-edge station x_LE(y) = L ((|y| - W_i/2) / ((W_t - W_i)/2))^(1/n), 0 for |y| <= W_i/2.

    Raises
    ------
    ValueError
        Any |y| > W_t/2.
    """
    y = np.asarray(y)
    ya = cs_abs(y)
    half = 0.5 * float(np.real(p.span))
    if np.any(real(ya) > half * (1.0 + _EDGE_TOL)):
        bad = real(y)[real(ya) > half * (1.0 + _EDGE_TOL)].flat[0]
        raise ValueError(f"vwa_le_x: y = {bad:.6g} outside the span [-{half:.6g}, {half:.6g}]")
    return _le_x(p, ya)


def _eta(p, x, y, where):
    """Checked (x, |y|, eta, outer-mask) of points on the planform; eta = 0 on the inner strip."""
    x, y = np.broadcast_arrays(np.asarray(x), np.asarray(y))
    _check_x(p, x, where)
    ya = cs_abs(y)
    b = _halfspan(p, x)
    scale = float(np.real(p.span))
    outside = real(ya) - real(b) > _EDGE_TOL * scale
    if np.any(outside):
        i = first_index(outside)
        raise ValueError(
            f"{where}: point (x, y) = ({real(x).flat[i]:.6g}, {real(y).flat[i]:.6g}) outside the "
            f"planform, half-span b(x) = {real(b).flat[i]:.6g}"
        )
    outer = real(ya) > 0.5 * float(np.real(p.inner_span))
    den = p.A * _pow(x, p.n)
    den = np.where(outer, den, 1.0)
    eta = np.where(outer, (ya - 0.5 * p.inner_span) / den, 0.0 * ya)
    return x, ya, eta, outer


def _lower(p, x, eta):
    """h(x, eta) = x [tan(theta) - (tan(theta) - tan(delta)) eta^(1/m)] (eta = 0: inner strip)."""
    tt, td = np.tan(p.theta), np.tan(p.le_angle)
    return x * (tt - (tt - td) * _pow(eta, 1.0 / p.m))


def _upper(p, x, eta):
    """Freestream surface through the leading edge, x_LE tan(delta) = x eta^(1/n) tan(delta)."""
    return x * _pow(eta, 1.0 / p.n) * np.tan(p.le_angle)


def vwa_lower_depth(p, x, y):
    """Lower-surface depth h(x, y) below the nose plane, m (positive downward).

    Inner strip (|y| <= W_i/2): h = x tan(theta). Outer part:
    h = x [tan(theta) - (tan(theta) - tan(delta)) eta^(1/m)], eta = (|y| - W_i/2) / (A x^n).

    Raises
    ------
    ValueError
        A point outside the planform (0 <= x <= L, |y| <= b(x)).
    """
    x, _, eta, _ = _eta(p, x, y, "vwa_lower_depth")
    return _lower(p, x, eta)


def vwa_upper_depth(p, x, y):
    """Upper-surface depth, the freestream surface through the leading edge: x_LE(y) tan(delta).

    Raises
    ------
    ValueError
        A point outside the planform.
    """
    x, _, eta, _ = _eta(p, x, y, "vwa_upper_depth")
    return _upper(p, x, eta)


def vwa_thickness(p, x, y):
    """Local thickness h_lower - h_upper, m (zero on the leading edge).

    Raises
    ------
    ValueError
        A point outside the planform.
    """
    x, _, eta, _ = _eta(p, x, y, "vwa_thickness")
    return _lower(p, x, eta) - _upper(p, x, eta)


def _tan_local_wedge(p, eta):
    tt, td = np.tan(p.theta), np.tan(p.le_angle)
    return tt + (p.n - p.m) / p.m * (tt - td) * _pow(eta, 1.0 / p.m)


def vwa_local_wedge_angle(p, eta):
    """Local streamwise wedge angle theta_l(eta), rad (note section 1.3 [D]).

    tan(theta_l) = tan(theta) + ((n - m)/m)(tan(theta) - tan(delta)) eta^(1/m): the slope
    dh/dx at fixed y of the outer lower surface, which depends on eta alone.

    Raises
    ------
    ValueError
        Any eta outside [0, 1].
    """
    eta = np.asarray(eta)
    er = real(eta)
    if np.any(er < 0.0) or np.any(er > 1.0 + _EDGE_TOL):
        raise ValueError(f"vwa_local_wedge_angle: eta must lie in [0, 1], got {er.min():.6g}"
                         f" .. {er.max():.6g}")
    return np.arctan(_tan_local_wedge(p, eta))


def vwa_properties(p):
    """Planform area, volume, base area and volumetric efficiency in closed form.

    Note section 1.4 [D] for the outer part (the x-integral of the thickness is
    int_0^L A x^(n+1) dx and the eta-integral of its bracket is
    tan(theta)/(m + 1) + tan(delta)(m/(m + 1) - n/(n + 1))), plus the inner strip: area W_i L,
    volume W_i L^2 tan(theta)/2, base area W_i L tan(theta).

    Returns
    -------
    VWAProperties
    """
    L, Wo, Wi = p.length, p.span - p.inner_span, p.inner_span
    tt, td = np.tan(p.theta), np.tan(p.le_angle)
    bracket = tt / (p.m + 1.0) + td * (p.m / (p.m + 1.0) - p.n / (p.n + 1.0))
    area = Wi * L + Wo * L / (p.n + 1.0)
    volume = 0.5 * Wi * L * L * tt + Wo * L * L / (p.n + 2.0) * bracket
    base = Wi * L * tt + Wo * L * bracket
    return VWAProperties(
        planform_area=area, volume=volume, base_area=base, tau=volume ** (2.0 / 3.0) / area
    )


def vwa_surface_grid(p, n_x, n_eta):
    """Structured surface grid of the half vehicle (y >= 0) for plotting or meshing.

    Columns run from the centreline to the leading edge. With W_i > 0 the first
    ``max(2, round(n_eta W_i / W_t))`` columns (at most n_eta - 1) cover the inner strip
    0 <= y <= W_i/2 and the rest the outer part at uniform eta in (0, 1], so the crease at
    y = W_i/2 is a grid line. Rows are uniform in x from the nose (row 0, collapsed) to the base.

    Parameters
    ----------
    p : VWAParams
    n_x : int
        Number of stations in x (>= 2).
    n_eta : int
        Number of spanwise points per station (>= 2, >= 3 when W_i > 0).

    Returns
    -------
    X, Y, Zlower, Zupper : ndarray, shape (n_x, n_eta)
        Coordinates, m, with z = -depth (upward positive); Zlower = Zupper on the leading edge.
    """
    n_x, n_eta = int(n_x), int(n_eta)
    has_inner = float(np.real(p.inner_span)) > 0.0
    if n_x < 2 or n_eta < (3 if has_inner else 2):
        raise ValueError(
            f"vwa_surface_grid: need n_x >= 2 and n_eta >= {3 if has_inner else 2}, got "
            f"n_x = {n_x}, n_eta = {n_eta}"
        )
    x = p.length * np.linspace(0.0, 1.0, n_x)[:, None]
    if has_inner:
        frac = float(np.real(p.inner_span / p.span))
        n_in = int(min(max(2, round(n_eta * frac)), n_eta - 1))
    else:
        n_in = 0
    zeta = np.linspace(0.0, 1.0, n_in)[None, :] if n_in else np.zeros((1, 0))
    eta = np.linspace(0.0, 1.0, n_eta - n_in + (1 if n_in else 0))[1 if n_in else 0 :][None, :]
    X = np.broadcast_to(x, (n_x, n_eta)) + 0.0 * p.length
    Y_in = 0.5 * p.inner_span * zeta + 0.0 * x
    Y_out = 0.5 * p.inner_span + eta * p.A * _pow(x, p.n)
    Y = np.concatenate([Y_in, Y_out], axis=1)
    eta_all = np.concatenate([0.0 * Y_in, eta + 0.0 * x], axis=1)
    return X, Y, -_lower(p, X, eta_all), -_upper(p, X, eta_all)


# ---------------------------------------------------------------------------------------------
# Aerodynamics
# ---------------------------------------------------------------------------------------------


def vwa_aero(p, mach, alpha, gamma=1.4, n_eta=48):
    """Inviscid strip-theory forces of the VWA waverider at (mach, alpha), on or off design.

    With S_in = W_i L, S_out = (W_t - W_i) L/(n + 1), S_p = S_in + S_out, the planform integrals
    are (module docstring; note section 1.4 [D] for the outer part)

        CN = [S_in Cp(theta + a) + S_out int Cp_l d(eta)] / S_p - Cp(-a)
        CA = [S_in Cp(theta + a) tan(theta) + S_out int Cp_l tan(theta_l) d(eta)] / S_p

    with Cp_l = Cp(theta_l(eta) + a), then CL = CN cos a - CA sin a, CD = CN sin a + CA cos a.
    On design with m = n and delta = beta, CL/CD = cot(theta) exactly.

    Parameters
    ----------
    p : VWAParams
    mach : array_like
        Freestream Mach number (> 1).
    alpha : array_like
        Angle of attack, rad, nose up positive; broadcast against ``mach``.
    gamma : scalar, optional
        Ratio of specific heats.
    n_eta : int, optional
        Number of Gauss-Legendre nodes in eta (in u = sqrt(eta)).

    Returns
    -------
    VWAAero

    Raises
    ------
    ValueError
        Mach <= 1, gamma <= 1 or n_eta < 2.
    ShockDetachedError
        A strip deflection (theta_l + alpha on the lower surface, -alpha on the upper) exceeds
        the detachment angle at ``mach``.
    AstpeAnalysisError
        An expansion beyond the maximum Prandtl-Meyer turning (vacuum), or CD exactly 0. (A
        negative inviscid CD is returned: suction on the forward-facing lower surface at large
        negative alpha is a thrust.)
    """
    n_eta = int(n_eta)
    if n_eta < 2:
        raise ValueError(f"vwa_aero: n_eta must be >= 2, got {n_eta}")
    dtype = result_dtype(mach, alpha, gamma, *(getattr(p, f) for f in p.__dataclass_fields__))
    mach, alpha = (np.asarray(a, dtype=dtype) for a in np.broadcast_arrays(mach, alpha))
    if np.any(real(mach) <= 1.0):
        raise ValueError(f"vwa_aero: Mach must be > 1, got {real(mach).min():.6g}")
    if np.real(gamma) <= 1.0:
        raise ValueError(f"vwa_aero: gamma must be > 1, got {np.real(gamma):.6g}")
    eta, _, weight = _nodes(n_eta)
    tan_l = _tan_local_wedge(p, eta)
    theta_l = np.arctan(tan_l)
    a = alpha[..., None]
    # One evaluation for all surfaces: [lower strips (n_eta), inner strip, upper surface].
    defl = np.concatenate(
        [theta_l + a, p.theta + a, -a], axis=-1, dtype=dtype
    )
    try:
        cp, beta = _surface_cp(mach[..., None], defl, gamma, "surface")
    except ShockDetachedError as err:
        which = _which_surface(defl, mach[..., None], gamma, n_eta)
        raise ShockDetachedError(f"{err.reason} ({which})") from err
    cp_lower, cp_inner, cp_up = cp[..., :n_eta], cp[..., n_eta], cp[..., n_eta + 1]
    s_in = p.inner_span * p.length
    s_out = (p.span - p.inner_span) * p.length / (p.n + 1.0)
    s_p = s_in + s_out
    i_cp = cp_lower @ weight
    i_cpt = (cp_lower * tan_l) @ weight
    cn = (s_in * cp_inner + s_out * i_cp) / s_p - cp_up
    ca = (s_in * cp_inner * np.tan(p.theta) + s_out * i_cpt) / s_p
    ca_, sa_ = np.cos(alpha), np.sin(alpha)
    cl = cn * ca_ - ca * sa_
    cd = cn * sa_ + ca * ca_
    if np.any(real(cd) == 0.0):
        raise AstpeAnalysisError("VWA waverider: inviscid drag CD = 0 exactly, L/D undefined")
    offset = beta[..., n_eta] - alpha - p.le_angle

    def _o(v):
        return v[()] if np.ndim(v) == 0 else v

    return VWAAero(
        CL=_o(cl),
        CD=_o(cd),
        L_over_D=_o(cl / cd),
        CN=_o(cn),
        CA=_o(ca),
        eta=np.array(eta),
        theta_local=theta_l,
        cp_lower=cp_lower,
        cp_upper=np.broadcast_to(cp_up[..., None], cp_lower.shape).copy(),
        cp_inner=_o(cp_inner),
        le_shock_offset=_o(offset),
    )


def _which_surface(defl, mach, gamma, n_eta):
    """Name the surface of the first detached deflection (for the error message)."""
    d = np.broadcast_to(real(defl), np.broadcast_shapes(defl.shape, mach.shape))
    th_max = _theta_max(np.broadcast_to(real(mach), d.shape), real(gamma))
    k = first_index(d > th_max + 1e-13) % (n_eta + 2)
    if k < n_eta:
        return f"lower surface, strip eta = {_nodes(n_eta)[0][k]:.4f}"
    return "inner strip" if k == n_eta else "upper surface (negative angle of attack)"

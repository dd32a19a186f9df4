"""TPS sizing (TPSOPT, AIAA 2010-1122 sec. II.D): minimum-mass and "size to limit" modes.

The vehicle surface is divided into patches (a body-station range and a wetted area each). Every
patch carries the same TPS concept (a layer stack of :func:`astpe_mdao.thermal.materials.concept`,
outside in); one of its layers, the insulation, is sized. A patch holds heat-flux points at
positions s in [0, 1] along it, each with its own heat-flux history; within a patch the sized
thickness is a combination of shape functions, t(s) = sum_j c_j P_j(2 s - 1) (Legendre
polynomials), whose coefficients are the design variables, as in the paper ("the thickness
distribution within each patch is described by shape functions"). The transient conduction of
:func:`astpe_mdao.thermal.conduction.solve_slab` runs for every point at once.

Constraints: at every point the maximum bondline temperature (the back face of the stack: the
inner face of its ``bondline`` layer) stays at or below the bondline material's limit, and the
maximum surface temperature at or below the surface material's limit (each material's
``T_limit``, the multi-use limit of the library; or values given here).

* :func:`minimum_mass`: SLSQP (scipy.optimize.minimize) over the coefficients; the mass is linear
  in them; the constraint gradients come from one complex-step conduction run per iterate (the
  points are independent, so perturbing every point's thickness at once gives each point's own
  derivative), chained through the shape functions. The iteration history is kept (Figure 20).
* :func:`size_to_limit`: a Newton solve per patch for the uniform insulation thickness that puts
  the hottest point's bondline exactly at its limit (what the coupled trim/TPS/structure loop
  uses). Complex-step safe: the Newton iteration runs on the real parts, then two Newton steps
  in complex arithmetic with the real slope carry the perturbation of the inputs (the
  heat-flux scale).

Outputs include ``mass_tps`` and the TPS mass distribution along the body axis for the beam
model (each patch's mass spread uniformly over its station range).
"""

from dataclasses import dataclass, field

import numpy as np
from numpy.polynomial import legendre

from astpe_mdao.errors import AstpeAnalysisError
from astpe_mdao.numerics.csmath import cs_max, real
from astpe_mdao.thermal.conduction import Layer, Table, solve_slab
from astpe_mdao.thermal.materials import concept


class TPSSizingError(AstpeAnalysisError):
    """The TPS sizing did not converge or no thickness meets the temperature limits."""


@dataclass
class Patch:
    """A TPS patch: body-station range [x0, x1] (m), wetted area (m^2), and the positions s in
    [0, 1] of its heat-flux points."""

    name: str
    x0: float
    x1: float
    area: float
    s: np.ndarray = field(default_factory=lambda: np.array([0.5]))


class TPSProblem:
    """Patches, their heat-flux histories and the concept: the thermal response of a design.

    Parameters
    ----------
    patches : sequence of Patch
    t : array_like (n_t,)
        Times of the heat pulse, s.
    q : array_like (n_t, n_points)
        Convective heat flux into the surface at every point (points in patch order), W/m^2.
    concept_name : str
        TPS concept of every patch (:func:`astpe_mdao.thermal.materials.concept`).
    sized : str
        Name of the sized (insulation) layer of the concept.
    T0 : float
        Initial temperature, K.
    emissivity : float
        Surface emissivity (re-radiation).
    back : str or tuple
        Back-face condition of :func:`~astpe_mdao.thermal.conduction.solve_slab`.
    bondline_limit, surface_limit : float, optional
        Temperature limits, K; default the ``T_limit`` of the concept's bondline and surface
        materials.
    h0 : array_like (n_t,), optional
        Total enthalpy of the flow along the pulse, J/kg. Given, the heat flux ``q`` is the
        cold-wall flux and the hot-wall factor 1 - h_w / h_0 (h_w = c_p T_w,
        :func:`astpe_mdao.thermal.heating.hot_wall_factor`) is applied with the wall temperature
        of the conduction solution itself, by fixed-point iteration of the whole history,
        under-relaxed by one half, until the surface temperature changes by less than
        ``hot_wall_tol`` (K) anywhere (at most ``hot_wall_iterations`` solves; the last change is
        ``hot_wall_change``). About 12 solves on the demo case.
    properties : {"temperature", "reference"}
        ``"temperature"``: every layer's k, rho, c_p as functions of temperature (the library
        tables, run by the compiled table kernel); ``"reference"``: each evaluated once at its
        layer's reference temperature, the middle of its operating range (T0 + T_limit) / 2, a
        cheaper approximation (the constant-property kernel).
    """

    def __init__(self, patches, t, q, concept_name="tps_a", sized="qfelt", T0=300.0,
                 emissivity=0.85, back="adiabatic", bondline_limit=None, surface_limit=None,
                 properties="temperature", h0=None, hot_wall_iterations=40,
                 hot_wall_tol=0.01):
        self.h0 = None if h0 is None else np.asarray(h0, dtype=float)
        self.hot_wall_iterations = int(hot_wall_iterations)
        self.hot_wall_tol = float(hot_wall_tol)
        self.hot_wall_change = None
        if properties not in ("temperature", "reference"):
            raise ValueError(f"properties must be 'temperature' or 'reference', got "
                             f"{properties!r}")
        self.properties = properties
        self.patches = list(patches)
        if not self.patches:
            raise ValueError("patches: at least one patch is needed")
        self.t = np.asarray(t, dtype=float)
        self.point_patch = np.concatenate([np.full(len(p.s), i)
                                           for i, p in enumerate(self.patches)])
        self.s = np.concatenate([np.asarray(p.s, dtype=float) for p in self.patches])
        if np.any((self.s < 0.0) | (self.s > 1.0)):
            raise ValueError("Patch.s: point positions must lie in [0, 1]")
        q = np.asarray(q)
        if q.shape != (self.t.size, self.s.size):
            raise ValueError(f"q must have shape (n_t, n_points) = ({self.t.size}, "
                             f"{self.s.size}), got {q.shape}")
        self.q = q
        self.layers = concept(concept_name)
        names = [lay.name for lay in self.layers]
        if sized not in names:
            raise ValueError(f"sized = {sized!r} is not a layer of concept {concept_name!r}: "
                             f"{', '.join(names)}")
        self.sized = names.index(sized)
        self.T0, self.emissivity, self.back = T0, emissivity, back
        roles = [lay.role for lay in self.layers]
        bond = roles.index("bondline") if "bondline" in roles else len(self.layers) - 1
        self.bondline_limit = (self.layers[bond].material.T_limit if bondline_limit is None
                               else bondline_limit)
        self.surface_limit = (self.layers[0].material.T_limit if surface_limit is None
                              else surface_limit)
        self.areal_fixed = sum(lay.rho(T0) * lay.thickness for i, lay in enumerate(self.layers)
                               if i != self.sized)
        self.rho_sized = self.layers[self.sized].rho(T0)
        self.n_points = self.s.size

    def layer_stack(self, thickness):
        """Conduction layers with the sized layer's thickness per point."""
        out = []
        for i, lay in enumerate(self.layers):
            th = thickness if i == self.sized else lay.thickness
            n = max(lay.n_cells, 8) if i == self.sized else lay.n_cells
            if self.properties == "reference":
                Tr = 0.5 * (self.T0 + lay.material.T_limit)
                k, rho, cp = (float(np.real(f(np.array(Tr)))) for f in (lay.k, lay.rho, lay.cp))
            else:
                k, rho, cp = (self._table(lay, name) for name in ("k", "rho", "cp"))
            out.append(Layer(lay.name, th, k, rho, cp, n))
        return out

    def respond(self, thickness, q_scale=1.0):
        """The conduction result at every point for sized thicknesses ``thickness`` (n_points,)
        and a heat-flux scale (scalar or per point)."""
        th = np.asarray(thickness)
        if np.any(real(th) <= 0.0):
            raise TPSSizingError("a sized thickness is not positive")
        layers = self.layer_stack(th)
        q = self.q * q_scale
        try:
            return self._respond(layers, q)
        except ArithmeticError as exc:  # the conduction's nonlinear iteration
            raise TPSSizingError(f"transient conduction: {exc}") from exc

    def _respond(self, layers, q):
        from astpe_mdao.thermal.heating import hot_wall_factor

        r = solve_slab(layers, self.t, q, self.T0, emissivity=self.emissivity, back=self.back)
        if self.h0 is None:
            return r
        # Fixed point on the wall-temperature history, under-relaxed by one half (the plain
        # iteration alternates: the hotter wall takes less heat, so it comes out cooler).
        Tw = r.T_front
        for _ in range(self.hot_wall_iterations):
            f = hot_wall_factor(Tw, self.h0[:, None])
            r = solve_slab(layers, self.t, q * cs_max(f, 0.0 * f), self.T0,
                           emissivity=self.emissivity, back=self.back)
            self.hot_wall_change = float(np.max(np.abs(real(r.T_front - Tw))))
            if self.hot_wall_change < self.hot_wall_tol:
                break
            Tw = 0.5 * (Tw + r.T_front)
        else:
            raise TPSSizingError(f"hot-wall iteration: the wall temperature still changes by "
                                 f"{self.hot_wall_change:.3g} K after "
                                 f"{self.hot_wall_iterations} iterations")
        return r

    def temperatures(self, thickness, q_scale=1.0):
        """(maximum bondline temperature, maximum surface temperature) per point, K."""
        r = self.respond(thickness, q_scale)
        return r.T_max[:, -1], r.T_max[:, 0]

    def patch_masses(self, thickness):
        """TPS mass of every patch, kg: its area times the mean areal mass of its points."""
        areal = self.areal_fixed + self.rho_sized * np.asarray(thickness)
        return np.array([p.area * np.mean(areal[self.point_patch == i])
                         for i, p in enumerate(self.patches)])

    def mass_distribution(self, thickness, x_nodes):
        """TPS mass per length at the stations ``x_nodes`` (kg/m): every patch's mass spread
        uniformly over [x0, x1] (overlapping patches add)."""
        m = self.patch_masses(thickness)
        x = np.asarray(x_nodes)
        out = 0.0 * x + 0.0 * m[0]
        for p, mp in zip(self.patches, m, strict=True):
            inside = (real(x) >= p.x0) & (real(x) <= p.x1)
            out = out + np.where(inside, mp / (p.x1 - p.x0), 0.0)
        return out

    @staticmethod
    def _table(layer, name):
        """The layer's property as a conduction ``Table`` (the compiled kernel) when the
        material holds it as a table, else its callable (an effective model)."""
        props = getattr(layer.material, "props", {})
        if name in props:
            try:
                return Table.from_property(props[name])
            except (AttributeError, TypeError, ValueError):
                pass
        return getattr(layer, name)

    def shape_matrix(self, n_shape):
        """Values of the shape functions at the points: (n_points, n_shape)."""
        return legendre.legvander(2.0 * self.s - 1.0, n_shape - 1)


def _complex_slope(problem, thickness, q_scale):
    """d T_bond_max / d t per point by one complex-step run (the points are independent)."""
    h = 1e-30
    tb, ts = problem.temperatures(np.asarray(thickness, dtype=complex) + 1j * h, q_scale)
    return np.imag(tb) / h, np.imag(ts) / h, np.real(tb), np.real(ts)


@dataclass
class SizingResult:
    """Result of :func:`size_to_limit` or :func:`minimum_mass` (SI units).

    Attributes
    ----------
    thickness : ndarray (n_points,)
        Sized layer thickness at every point, m.
    patch_thickness : ndarray (n_patches,)
        Mean sized thickness of every patch, m.
    layer_thickness : ndarray (n_patches, n_layers)
        Every layer's thickness per patch (the sized one its mean), m.
    mass_tps : scalar
        Total TPS mass, kg.
    patch_mass : ndarray (n_patches,)
    T_bond_max, T_surf_max : ndarray (n_points,)
        Maximum bondline and surface temperatures, K.
    history : list of dict
        Iterations: ``mass``, ``max_bond`` (K), ``max_violation`` (K above the limits).
    iterations : int
    coefficients : ndarray, optional
        Shape-function coefficients per patch (minimum_mass).
    """

    thickness: np.ndarray
    patch_thickness: np.ndarray
    layer_thickness: np.ndarray
    mass_tps: complex
    patch_mass: np.ndarray
    T_bond_max: np.ndarray
    T_surf_max: np.ndarray
    history: list
    iterations: int
    coefficients: np.ndarray = None


def _result(problem, thickness, history, iterations, q_scale=1.0, coefficients=None):
    tb, ts = problem.temperatures(thickness, q_scale)
    pm = problem.patch_masses(thickness)
    pt = np.array([np.mean(thickness[problem.point_patch == i])
                   for i in range(len(problem.patches))])
    lt = np.array([[pt[i] if j == problem.sized else lay.thickness
                    for j, lay in enumerate(problem.layers)] for i in range(pt.size)])
    return SizingResult(thickness=np.asarray(thickness), patch_thickness=pt, layer_thickness=lt,
                        mass_tps=np.sum(pm), patch_mass=pm, T_bond_max=tb, T_surf_max=ts,
                        history=history, iterations=iterations, coefficients=coefficients)


def size_to_limit(problem, t_start=0.02, q_scale=1.0, tol=1e-4, maxiter=30, t_min=1e-4):
    """Uniform sized thickness per patch that puts its hottest point's bondline at the limit.

    Newton's method per patch (all patches at once) on r_p(t_p) = max_i T_bond,i - T_limit over
    the patch's points, the slope d T_bond / d t of the hottest point by complex step; steps are
    limited to halving and doubling the thickness. Converged when |r_p| <= ``tol`` (K). With a
    complex ``q_scale`` the iteration converges the real problem, then two Newton steps in
    complex arithmetic with the real slopes give the exact first-order perturbation.

    Raises
    ------
    TPSSizingError
        If the Newton iteration does not converge (e.g. no thickness reaches the limit: the
        bondline stays below it even at ``t_min``, which is reported as ``t_min``).
    """
    P = len(problem.patches)
    pp = problem.point_patch
    t = np.full(P, float(t_start))
    q_r = np.real(q_scale)
    limit = problem.bondline_limit
    history = []

    def hottest(tb):
        return np.array([np.flatnonzero(pp == i)[np.argmax(real(tb)[pp == i])]
                         for i in range(P)])

    for it in range(1, maxiter + 1):  # noqa: B007 (reported after the loop)
        dtb, _, tb, ts = _complex_slope(problem, t[pp], q_r)
        j = hottest(tb)
        r = tb[j] - limit
        history.append({"mass": float(np.sum(problem.patch_masses(t[pp]))),
                        "max_bond": float(np.max(tb)), "max_violation": float(max(0.0,
                                                                                 np.max(r)))})
        at_min = (t <= t_min * (1 + 1e-12)) & (r < 0.0)
        if np.all((np.abs(r) <= tol) | at_min):
            break
        step = -r / dtb[j]
        t_new = np.clip(t + step, 0.5 * t, 2.0 * t)
        t = np.where(at_min, t, np.maximum(t_new, t_min))
    else:
        raise TPSSizingError(f"size to limit: not converged in {maxiter} Newton iterations "
                             f"(bondline residuals {np.round(r, 3).tolist()} K)")
    if np.iscomplexobj(q_scale):
        slope = dtb[j]
        tc = t.astype(complex)
        for _ in range(2):
            tb_c, _ = problem.temperatures(tc[pp], q_scale)
            rc = tb_c[j] - limit
            tc = np.where(at_min, tc, tc - rc / slope)
        t = tc
    return _result(problem, t[pp], history, it, q_scale)


def minimum_mass(problem, t_init, n_shape=2, t_min=1e-3, maxiter=200, ftol=1e-7):
    """Minimum-mass sized thickness under the temperature limits, by SLSQP.

    Parameters
    ----------
    problem : TPSProblem
    t_init : float or array_like (n_patches,)
        Initial uniform thickness of every patch, m (the initial design).
    n_shape : int
        Shape functions per patch (1: uniform thickness; 2: linear; ...).
    t_min : float
        Minimum thickness at every point, m.

    Returns
    -------
    SizingResult
        With ``coefficients`` (n_patches, n_shape) and the iteration ``history`` (Figure 20).
    """
    from scipy.optimize import minimize

    P = len(problem.patches)
    pp = problem.point_patch
    V = problem.shape_matrix(n_shape)  # (n_points, n_shape)
    n_pts = problem.n_points
    c0 = np.zeros((P, n_shape))
    c0[:, 0] = np.broadcast_to(np.asarray(t_init, dtype=float), (P,))

    scale = 0.01  # the optimiser's variables are the coefficients in cm (well scaled)

    def thickness(x):
        c = (x * scale).reshape(P, n_shape)
        return np.sum(V * c[pp], axis=1)

    # mass is linear in c: d mass / d c_{p,j} = area_p rho mean_i(V_ij)
    grad_mass = np.zeros((P, n_shape))
    for i, p in enumerate(problem.patches):
        grad_mass[i] = p.area * problem.rho_sized * np.mean(V[pp == i], axis=0)
    grad_mass = grad_mass.ravel() * scale
    cache = {}

    def evaluate(c):
        key = c.tobytes()
        if key not in cache:
            cache.clear()
            dtb, dts, tb, ts = _complex_slope(problem, thickness(c), 1.0)
            cache[key] = (dtb, dts, tb, ts)
        return cache[key]

    history = []

    def mass(c):
        return float(np.sum(problem.patch_masses(thickness(c))))

    def cons(c):
        _, _, tb, ts = evaluate(c)
        return np.concatenate([1.0 - tb / problem.bondline_limit,
                               1.0 - ts / problem.surface_limit,
                               thickness(c) / t_min - 1.0])

    def cons_jac(c):
        dtb, dts, _, _ = evaluate(c)
        J = np.zeros((3 * n_pts, P * n_shape))
        for i in range(n_pts):
            cols = slice(pp[i] * n_shape, (pp[i] + 1) * n_shape)
            J[i, cols] = -dtb[i] / problem.bondline_limit * V[i]
            J[n_pts + i, cols] = -dts[i] / problem.surface_limit * V[i]
            J[2 * n_pts + i, cols] = V[i] / t_min
        return J * scale

    def record(c):
        _, _, tb, ts = evaluate(c)
        history.append({"mass": mass(c), "max_bond": float(np.max(tb)),
                        "max_violation": float(max(0.0, np.max(tb - problem.bondline_limit),
                                                   np.max(ts - problem.surface_limit)))})

    x0 = c0.ravel() / scale
    record(x0)
    res = minimize(mass, x0, jac=lambda c: grad_mass, method="SLSQP",
                   constraints=[{"type": "ineq", "fun": cons, "jac": cons_jac}],
                   callback=record, options={"maxiter": maxiter, "ftol": ftol})
    c = res.x.reshape(P, n_shape) * scale
    out = _result(problem, thickness(res.x), history, int(res.nit), coefficients=c)
    viol = max(np.max(real(out.T_bond_max)) - problem.bondline_limit,
               np.max(real(out.T_surf_max)) - problem.surface_limit)
    # SLSQP may end on "positive directional derivative in linesearch" at a feasible optimum
    # (round-off of the conduction's constraint values): accept a design within 0.01 K.
    if viol > 0.01 or (not res.success and res.status not in (8,)):
        raise TPSSizingError(f"minimum-mass TPS: SLSQP stopped ({res.message}); largest limit "
                             f"violation {viol:.3g} K")
    return out

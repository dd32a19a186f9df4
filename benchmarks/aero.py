"""Speed and accuracy of the UCDA external aerodynamics, side by side with a SciPy peer.

Run:  .venv/bin/python benchmarks/aero.py

1. One external-aero evaluation of the baseline SEM (cases/sem_aero.toml, 180 surface panels):
   real, and complex step (the cost of one column of the cs Jacobian), with and without
   rebuilding the geometry. Targets (issue 3): <= 10 ms real, complex <= 3x real.
2. The same modified shock-expansion march done by a SciPy peer: every oblique shock by
   ``scipy.optimize.brentq`` on the theta-beta-M relation, every cone by ``solve_ivp`` on the
   Taylor-Maccoll equation with ``brentq`` on the shock angle, every Prandtl-Meyer inverse by
   ``brentq``: the pressures agree to the cone table's accuracy and the time ratio is printed.
3. The osculating-cone waverider generation (41 x 41) and one VWA strip-theory evaluation.
"""

import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from astpe_mdao.atmosphere import atmosphere
from astpe_mdao.case import load_case
from astpe_mdao.studies.sem_aero import sem_params
from astpe_mdao.vehicle.aero import build_panels, external_aero
from astpe_mdao.vehicle.geometry import body_properties, build_geometry
from astpe_mdao.vehicle.shock_expansion import blend_weight, march
from astpe_mdao.vehicle.waverider import vwa_aero, vwa_params
from astpe_mdao.vehicle.waverider.osculating_cone import osculating_cone_waverider

ROOT = Path(__file__).resolve().parents[1]
G = 1.4


def best(fun, n=30, repeat=5):
    t = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(n):
            fun()
        t.append((time.perf_counter() - t0) / n)
    return min(t)


# --- SciPy peer of the march ------------------------------------------------------------------
def _beta(m, th):
    f = lambda b: np.tan(th) - 2 / np.tan(b) * (m**2 * np.sin(b) ** 2 - 1) / (  # noqa: E731
        m**2 * (G + np.cos(2 * b)) + 2
    )
    bmax = np.arcsin(np.sqrt((G + 1) / (4 * G) - 1 / (G * m**2)
                             + np.sqrt((G + 1) * ((G + 1) / 16 + (G - 1) / (2 * m**2)
                                                  + 1 / m**4) / G)))
    return brentq(f, np.arcsin(1 / m) + 1e-12, bmax, xtol=1e-15)


def _wedge(m, th):
    return _jump(m, _beta(m, th), th)


def _jump(m, b, th):
    """Oblique-shock jump at wave angle b (deflection th): M2, p2/p1, T2/T1."""
    mn = m * np.sin(b)
    pr = 1 + 2 * G / (G + 1) * (mn**2 - 1)
    rr = (G + 1) * mn**2 / ((G - 1) * mn**2 + 2)
    mn2 = np.sqrt((1 + 0.5 * (G - 1) * mn**2) / (G * mn**2 - 0.5 * (G - 1)))
    return mn2 / np.sin(b - th), pr, pr / rr


def _tm(theta, y):
    vr, vt = y
    a2 = 0.5 * (G - 1) * (1 - vr**2 - vt**2)
    dvt = (vr * vt**2 - a2 * (2 * vr + vt / np.tan(theta))) / (a2 - vt**2)
    return [vt, dvt]


def _cone_from_beta(m, b):
    """Cone angle, surface Mach, p ratio and T ratio behind a conical shock at angle b."""
    d = _theta_of_beta(m, b)
    m2, pr, tr = _jump(m, b, d)
    v = 1 / np.sqrt(2 / ((G - 1) * m2**2) + 1)
    vr, vt = v * np.cos(b - d), -v * np.sin(b - d)
    ev = lambda t, y: y[1]  # noqa: E731
    ev.terminal = True
    sol = solve_ivp(_tm, (b, 1e-6), [vr, vt], events=ev, rtol=1e-12, atol=1e-14)
    tc = sol.t_events[0][0]
    vc = sol.y_events[0][0][0]
    mc = np.sqrt(2 / (G - 1) * vc**2 / (1 - vc**2))
    t0 = 1 + 0.5 * (G - 1) * m**2
    # Total pressure behind the shock, isentropic to the surface.
    p02 = pr * (1 + 0.5 * (G - 1) * m2**2) ** (G / (G - 1))
    ps = p02 / (1 + 0.5 * (G - 1) * mc**2) ** (G / (G - 1))
    ts = t0 / (1 + 0.5 * (G - 1) * mc**2)
    return tc, mc, ps, ts


def _theta_of_beta(m, b):
    return np.arctan(2 / np.tan(b) * (m**2 * np.sin(b) ** 2 - 1) / (m**2 * (G + np.cos(2 * b)) + 2))


def _cone(m, tc):
    if tc <= 1e-9:
        return m, 1.0, 1.0
    mu = np.arcsin(1 / m)
    lo = mu + 1e-13
    if _cone_from_beta(m, lo)[0] >= tc:
        # Below ~1e-4 rad the shock is indistinguishable from the Mach cone (beta - mu ~ 1e-13)
        # and the pressure rise (~theta^2) is below 1e-7: the peer leaves the state unchanged.
        return m, 1.0, 1.0
    b = brentq(lambda b: _cone_from_beta(m, b)[0] - tc, lo, min(mu + 2.5 * tc + 0.3, 1.4),
               xtol=1e-14)
    _, mc, ps, ts = _cone_from_beta(m, b)
    return mc, ps, ts


def _nu(m):
    k = np.sqrt((G + 1) / (G - 1))
    return k * np.arctan(np.sqrt(m**2 - 1) / k) - np.arctan(np.sqrt(m**2 - 1))


def peer_march(theta, weight, restart, m0, p0, t0):
    n_s, n_p = theta.shape
    M, P, T = np.zeros(theta.shape), np.zeros(theta.shape), np.zeros(theta.shape)
    for i in range(n_s):
        m, p, t, prev = m0, p0, t0, 0.0
        for j in range(n_p):
            if restart[i, j]:
                m, p, t, prev = m0, p0, t0, 0.0
            d = theta[i, j] - prev
            if abs(d) < 1e-10:  # no turn (round-off)
                pass
            elif d > 0:
                mw, pw, tw = _wedge(m, d)
                w = weight[i, j]
                if w < 1:
                    mc, pc, tc = _cone(m, d)
                else:
                    mc, pc, tc = mw, pw, tw
                m, p, t = w * mw + (1 - w) * mc, p * (w * pw + (1 - w) * pc), t * (
                    w * tw + (1 - w) * tc)
            elif d < 0:
                nu = _nu(m) - d
                m2 = brentq(lambda x, nu=nu: _nu(x) - nu, 1.0 + 1e-12, 200.0, xtol=1e-15)
                r = (1 + 0.5 * (G - 1) * m**2) / (1 + 0.5 * (G - 1) * m2**2)
                p, t, m = p * r ** (G / (G - 1)), t * r, m2
            M[i, j], P[i, j], T[i, j] = m, p, t
            prev = theta[i, j]
    return M, P, T


def main():
    case = load_case(ROOT / "cases" / "sem_aero.toml")
    params = sem_params(case.data["vehicle"])
    atm = atmosphere(np.array([case.flight.altitude]), **case.atmosphere_options())
    p_inf, t_inf = float(atm.p[0]), float(atm.T[0])
    m, a = case.flight.mach, case.flight.alpha
    g = build_geometry(params)
    x_ref = float(body_properties(g)["x_centroid"])
    r = external_aero(g, m, a, 0.0, p_inf, t_inf, x_ref=x_ref)
    npan = r.p.size
    print(f"baseline SEM (cases/sem_aero.toml): {npan} surface panels, M {m:g}, "
          f"{case.flight.altitude / 1e3:g} km")
    t_real = best(lambda: external_aero(g, m, a, 0.0, p_inf, t_inf, x_ref=x_ref))
    t_cplx = best(lambda: external_aero(g, m + 1e-30j, a, 0.0, p_inf, t_inf, x_ref=x_ref))
    t_geo = best(lambda: build_geometry(params))
    pc = params.__class__(**{k: (v + 0j if k == "span" else v) for k, v in params.__dict__.items()})
    t_geo_c = best(lambda: build_geometry(pc))
    print(f"  external aero, real:            {t_real * 1e3:7.2f} ms  (target <= 10 ms)")
    print(f"  external aero, complex step:    {t_cplx * 1e3:7.2f} ms  "
          f"ratio {t_cplx / t_real:.2f} (target <= 3)")
    print(f"  + geometry rebuild, real/cplx:  {t_geo * 1e3:7.2f} / {t_geo_c * 1e3:.2f} ms")

    # The march alone against the SciPy peer, on the same panels and weights.
    pan = build_panels(g, 0.0)
    vn = np.cos(a) * pan.normal[0] + np.sin(a) * pan.normal[2]
    theta = np.arcsin(-vn / np.sqrt(pan.normal[0] ** 2 + pan.normal[2] ** 2))
    w = blend_weight(pan.curvature, pan.r_eq)
    ours = march(theta, w, m, p_inf, t_inf, restart=pan.restart)
    t_ours = best(lambda: march(theta, w, m, p_inf, t_inf, restart=pan.restart))
    t0 = time.perf_counter()
    Mp, Pp, Tp = peer_march(theta, w, pan.restart, m, p_inf, t_inf)
    t_peer = time.perf_counter() - t0
    dp = np.max(np.abs(ours.p / Pp - 1))
    dm = np.max(np.abs(ours.mach / Mp - 1))
    print(f"  march only, ours:               {t_ours * 1e3:7.2f} ms")
    print(f"  march, SciPy peer (brentq/solve_ivp): {t_peer * 1e3:7.1f} ms  "
          f"-> ours is {t_peer / t_ours:.0f}x faster")
    print(f"  agreement: max |p/p_peer - 1| = {dp:.2e}, max |M/M_peer - 1| = {dm:.2e}")

    # The OpenMDAO component: a flight-condition change reuses the geometry and panels; a
    # geometry change rebuilds them; the complex-step Jacobian costs one complex run per input.
    import openmdao.api as om

    from astpe_mdao.components.ucda import ExternalAeroComp
    from astpe_mdao.vehicle.geometry import SEMParams

    prob = om.Problem(reports=False)
    prob.model.add_subsystem("aero", ExternalAeroComp(n_ramps=len(params.ramp_angles)),
                             promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for name in SEMParams.names():
        prob.set_val(name, getattr(params, name))
    prob.set_val("mach", m)
    prob.set_val("p_inf", p_inf)
    prob.set_val("T_inf", t_inf)
    prob.set_val("x_mrp", x_ref)
    prob.run_model()
    k = [0]

    def flight():
        k[0] += 1
        prob.set_val("alpha", 1e-3 * (k[0] % 7))
        prob.run_model()

    def geometry():
        k[0] += 1
        prob.set_val("span", 0.6 + 1e-3 * (k[0] % 7))
        prob.run_model()

    t_fl, t_ge = best(flight, n=10, repeat=3), best(geometry, n=10, repeat=3)
    t0 = time.perf_counter()
    prob.compute_totals(of=["F_z"], wrt=["alpha"])  # warm-up
    t0 = time.perf_counter()
    prob.model.run_linearize()
    t_lin = time.perf_counter() - t0
    n_in = len(prob.model.aero._var_rel_names["input"])
    print(f"  component run_model, flight change (cached geometry): {t_fl * 1e3:6.2f} ms")
    print(f"  component run_model, geometry change:                 {t_ge * 1e3:6.2f} ms")
    print(f"  component cs Jacobian ({n_in} inputs):                 {t_lin * 1e3:6.0f} ms")

    t0 = time.perf_counter()
    for _ in range(5):
        osculating_cone_waverider(8.0, np.radians(12.0), 1.0, 0.25, 0.1, 0.3)
    t_oc = (time.perf_counter() - t0) / 5
    p = vwa_params(1.0, 0.5, 0.0, 0.5, 0.7, np.radians(6.0), design_mach=8.0)
    t_vwa = best(lambda: vwa_aero(p, 8.0, np.radians(2.0)), n=50)
    print(f"osculating-cone waverider generation (41 x 41, Mach 8): {t_oc * 1e3:.0f} ms")
    print(f"VWA strip-theory evaluation (48 strips):                {t_vwa * 1e3:.2f} ms")


if __name__ == "__main__":
    main()

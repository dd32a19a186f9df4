"""Peer comparison of astpe_mdao surface-pressure methods against PySAGAS (``hypysagas``).

Environment (PySAGAS is GPL-3.0: it is an external reference only, imported by this script and
never by the ``astpe_mdao`` package; keep it out of the project venv)::

    python3 -m venv ../benchvenv
    ../benchvenv/bin/pip install -e ".[bench]" hypysagas
    ../benchvenv/bin/python benchmarks/aero_pysagas.py

(run from the repository root; the venv is a sibling of it, outside the repository). Tested
with hypysagas 0.15.3 on numpy 2.4 / Python 3.11.

What is compared, gamma = 1.4, Mach 5, 8 and 12, 2-D surfaces extruded over a unit span and
triangulated for PySAGAS (two triangles per 2-D segment):

1. Flat plate at incidence alpha = 5, 10, 15 deg and wedges of half-angle delta = 5, 10, 15 deg at
   alpha = 0 and 5 deg. Lower/upper surface pressure ratio p/p_inf and the normal and axial
   force coefficients C_N, C_A (gauge pressure p - p_inf, body axes x along the chord, y up,
   per unit planform area chord x span, q = gamma p M^2 / 2). PySAGAS: ``pysagas.cfd.OPM``
   (oblique shock on windward cells, Prandtl-Meyer on leeward cells, both from the freestream).
   astpe_mdao: ``gasdynamics.oblique_shock`` / ``prandtl_meyer`` (+ ``prandtl_meyer_inverse``,
   ``isentropic``) on the face inclination, and ``vehicle.shock_expansion.march`` when that
   module is importable (otherwise its column is skipped).
2. Two-panel surfaces (5 deg ramp then 10 deg total; 10 deg ramp then back to 0 deg). PySAGAS is
   a local-inclination method: every cell sees the freestream, whatever lies upstream. The exact
   inviscid 2-D answer on the second panel (ahead of where reflected waves from the shock
   coalescence reach the wall) is the wave sequence from the local state, which is what a
   shock-expansion march computes.
3. Wall time of one PySAGAS ``OPM.solve`` on 200 triangular cells against the astpe_mdao
   local-inclination evaluation of the same 200 cell inclinations and the march, best of a few
   repeats.

PySAGAS integrates absolute pressure on open surfaces; its net force here is corrected by
``p_inf * sum(n A)`` (the force of a uniform p_inf on the same open surface) to get the gauge
force, so the coefficients use PySAGAS's own force integration.
"""

import importlib.metadata
import time

import numpy as np
from pysagas import Cell, FlowState, Vector
from pysagas.cfd import OPM

from astpe_mdao.gasdynamics.expansion import prandtl_meyer, prandtl_meyer_inverse
from astpe_mdao.gasdynamics.isentropic_flow import isentropic
from astpe_mdao.gasdynamics.shocks import oblique_shock

try:  # written concurrently by another helper; skip its column when absent
    from astpe_mdao.vehicle.shock_expansion import march
except ImportError:  # pragma: no cover - depends on the checkout
    march = None

GAMMA = 1.4
P_INF = 1197.0  # Pa, ~30 km (US Standard Atmosphere 1976); ratios do not depend on it
T_INF = 226.5  # K
MACHS = (5.0, 8.0, 12.0)
SPAN = 1.0
CHORD = 1.0


# --------------------------------------------------------------------------- geometry (PySAGAS)
def surface_cells(x, y, lower):
    """Triangulate a 2-D polyline (x, y) extruded over z in [0, SPAN] into PySAGAS cells.

    ``Cell.n`` is minus the right-hand normal of (p0, p1, p2) and PySAGAS applies F = n p A, so
    the vertex order is chosen with the right-hand normal pointing out of the body (down for the
    lower surface, up for the upper one).
    """
    cells = []
    for i in range(len(x) - 1):
        p00 = Vector(float(x[i]), float(y[i]), 0.0)
        p10 = Vector(float(x[i + 1]), float(y[i + 1]), 0.0)
        p01 = Vector(float(x[i]), float(y[i]), SPAN)
        p11 = Vector(float(x[i + 1]), float(y[i + 1]), SPAN)
        if lower:
            cells += [Cell(p00, p10, p01), Cell(p10, p11, p01)]
        else:
            cells += [Cell(p00, p01, p10), Cell(p10, p01, p11)]
    return cells


def wedge_cells(delta, n_seg=1):
    """Lower and upper faces of a wedge of half-angle ``delta`` (0: flat plate), chord CHORD."""
    x = np.linspace(0.0, CHORD, n_seg + 1)
    return surface_cells(x, -x * np.tan(delta), True), surface_cells(x, x * np.tan(delta), False)


def pysagas_solve(cells, mach, alpha):
    """Run PySAGAS OPM; return per-cell p/p_inf, gauge force (Fx, Fy) and the solve time."""
    fs = FlowState(mach=mach, pressure=P_INF, temperature=T_INF, aoa=np.rad2deg(alpha))
    solver = OPM(cells, verbosity=0)
    t = time.perf_counter()
    res = solver.solve(freestream=fs)
    dt = time.perf_counter() - t
    p = np.array([c.attributes["pressure"] for c in cells]) / P_INF
    closure = sum((c.n * c.A).vec for c in cells) * P_INF
    f = res.net_force.vec - closure
    return p, f[0], f[1], dt


# ------------------------------------------------------------------------ astpe_mdao evaluations
def astpe_local(mach, theta, gamma=GAMMA):
    """Local-inclination p/p_inf from the freestream: oblique shock (theta >= 0) or P-M (< 0).

    NACA 1135 eqs. 138/150 (``oblique_shock``) and eq. 171 with isentropic p0/p (eq. 44).
    """
    theta = np.atleast_1d(np.asarray(theta, dtype=float))
    out = np.ones_like(theta)
    comp = theta >= 0.0
    if np.any(comp):
        out[comp] = oblique_shock(mach, theta[comp], gamma).p_ratio
    if np.any(~comp):
        m2 = prandtl_meyer_inverse(prandtl_meyer(mach, gamma) - theta[~comp], gamma)
        out[~comp] = isentropic(mach, gamma).p0_p / isentropic(m2, gamma).p0_p
    return out


def astpe_march(mach, theta):
    """p/p_inf from ``shock_expansion.march`` along streams theta (n_streams, n_points).

    theta is the local inclination of each point to the freestream (positive = compression),
    weight 1 = pure wedge (oblique-shock) compression. Returns None (and reports why once) if the
    call fails, so an API change in that concurrently written module does not stop the script.
    """
    theta = np.atleast_2d(theta)
    try:
        flow = march(theta, np.ones_like(theta), mach, P_INF, T_INF, gamma=GAMMA)
    except Exception as exc:  # noqa: BLE001 - report and skip the column
        if not _MARCH_FAILED:
            _MARCH_FAILED.append(f"{type(exc).__name__}: {exc}")
            print(f"   [march failed, column shows nan: {_MARCH_FAILED[0]}]")
        return np.full(theta.shape, np.nan)
    return np.asarray(flow.p) / P_INF


_MARCH_FAILED = []


def pysagas_chain(mach, thetas):
    """The same wave sequence as :func:`astpe_exact_chain` with PySAGAS's own relations.

    Uses the static ``OPM._solve_oblique`` / ``OPM._solve_pm`` (private PySAGAS helpers) from the
    local state at each corner: shows that the panel-2 disagreement is the local-inclination
    method, not the shock or expansion relations.
    """
    m, p, prev, out = mach, 1.0, 0.0, []
    for th in thetas:
        turn = th - prev
        if turn > 0.0:
            m, p, _ = OPM._solve_oblique(turn, m, p, 1.0, GAMMA)
        elif turn < 0.0:
            m, p, _ = OPM._solve_pm(-turn, m, p, 1.0, GAMMA)
        prev = th
        out.append(p)
    return np.array(out)


def astpe_exact_chain(mach, thetas):
    """Exact 2-D inviscid wave sequence on successive flat panels (the shock-expansion answer).

    Each corner turns the local flow by the inclination change: an oblique shock for a
    compression (NACA 1135 eq. 138), a Prandtl-Meyer expansion for an expansion (eq. 171).
    """
    m, p, prev, out = mach, 1.0, 0.0, []
    for th in thetas:
        turn = th - prev
        if turn >= 0.0:
            s = oblique_shock(m, turn, GAMMA)
            m, p = float(s.mach2), p * float(s.p_ratio)
        else:
            m2 = float(prandtl_meyer_inverse(prandtl_meyer(m, GAMMA) - turn, GAMMA))
            p *= float(isentropic(m, GAMMA).p0_p / isentropic(m2, GAMMA).p0_p)
            m = m2
        prev = th
        out.append(p)
    return np.array(out)


def coefficients(p_low, p_up, delta, mach):
    """C_N, C_A of a wedge (per unit planform CHORD x SPAN) from face pressure ratios."""
    q_over_p = 0.5 * GAMMA * mach**2
    cp_l, cp_u = (p_low - 1.0) / q_over_p, (p_up - 1.0) / q_over_p
    # Faces of length CHORD / cos(delta): normal force (y) CHORD (cp_l - cp_u) per unit span,
    # axial force (x) CHORD tan(delta) (cp_l + cp_u).
    return cp_l - cp_u, np.tan(delta) * (cp_l + cp_u)


def rel(a, b):
    """Relative difference (a - b) / b, blank where the reference is ~0."""
    return f"{(a - b) / b:+9.2e}" if abs(b) > 1e-12 else "      -  "


def ratio(a, b):
    return f"{a / b:8.5f}" if abs(b) > 1e-12 else "    -   "


# ------------------------------------------------------------------------------------ sections
def section_wedges():
    print("\n1. Flat plate / wedge, per-face p/p_inf and C_N, C_A (planform reference)")
    print("   PySAGAS = OPM (freestream oblique shock / Prandtl-Meyer per cell); "
          "astpe = gasdynamics on face inclination"
          + ("; march = shock_expansion.march" if march else "; march column skipped "
             "(astpe_mdao.vehicle.shock_expansion not importable)"))
    hdr = (f"{'M':>4s} {'delta':>5s} {'alpha':>5s} {'qty':>6s} {'PySAGAS':>12s} {'astpe':>12s} "
           f"{'ratio':>8s} {'rel.diff':>9s}")
    if march:
        hdr += f" {'march':>12s} {'rel.diff':>9s}"
    print(hdr)
    configs = [(0.0, a) for a in (5.0, 10.0, 15.0)]
    configs += [(d, a) for a in (0.0, 5.0) for d in (5.0, 10.0, 15.0)]
    worst = {"p": 0.0, "C": 0.0, "march": 0.0}
    for mach in MACHS:
        for d_deg, a_deg in configs:
            delta, alpha = np.deg2rad(d_deg), np.deg2rad(a_deg)
            low, up = wedge_cells(delta)
            pl_s, fxl, fyl, _ = pysagas_solve(low, mach, alpha)
            pu_s, fxu, fyu, _ = pysagas_solve(up, mach, alpha)
            q = 0.5 * GAMMA * P_INF * mach**2
            cn_s = (fyl + fyu) / (q * CHORD * SPAN)
            ca_s = (fxl + fxu) / (q * CHORD * SPAN)
            # Face inclinations to the freestream (positive = compression).
            th_l, th_u = delta + alpha, delta - alpha
            pl_a, pu_a = astpe_local(mach, [th_l, th_u])
            cn_a, ca_a = coefficients(pl_a, pu_a, delta, mach)
            rows = [("p_low", pl_s[0], pl_a), ("p_up", pu_s[0], pu_a),
                    ("C_N", cn_s, cn_a), ("C_A", ca_s, ca_a)]
            if march:
                pm_l, pm_u = astpe_march(mach, np.array([[th_l], [th_u]]))[:, -1]
                cn_m, ca_m = coefficients(pm_l, pm_u, delta, mach)
                marched = [pm_l, pm_u, cn_m, ca_m]
            for k, (name, s, a) in enumerate(rows):
                line = (f"{mach:4.0f} {d_deg:5.0f} {a_deg:5.0f} {name:>6s} {s:12.6f} {a:12.6f} "
                        f"{ratio(a, s)} {rel(a, s)}")
                if abs(s) > 1e-12:
                    key = "p" if name.startswith("p") else "C"
                    worst[key] = max(worst[key], abs(a - s) / abs(s))
                if march:
                    line += f" {marched[k]:12.6f} {rel(marched[k], s)}"
                    if abs(s) > 1e-12:
                        worst["march"] = max(worst["march"], abs(marched[k] - s) / abs(s))
                print(line)
    print(f"   max |rel. diff| astpe vs PySAGAS: p/p_inf {worst['p']:.2e}, "
          f"C_N/C_A {worst['C']:.2e}" + (f", march {worst['march']:.2e}" if march else ""))


def section_two_ramp():
    print("\n2. Two-panel surfaces (lower surface, alpha = 0, 10 segments per panel), p/p_inf on "
          "each panel")
    print("   exact = oblique shock / P-M turn from the LOCAL state at each corner "
          "(2-D inviscid, shock-expansion); PySAGAS and astpe-local use the freestream")
    hdr = (f"{'M':>4s} {'panels':>9s} {'pan':>3s} {'PySAGAS':>10s} {'astpe-loc':>10s} "
           f"{'exact2D':>10s} {'PyS-chain':>10s} {'exact/PyS':>9s} {'rel.diff':>9s}")
    if march:
        hdr += f" {'march':>10s} {'rel.diff':>9s}"
    print(hdr)
    n_seg = 10
    worst_m = 0.0
    for mach in MACHS:
        for angles in ((5.0, 10.0), (10.0, 0.0)):
            th = np.deg2rad(angles)
            x = np.linspace(0.0, CHORD, 2 * n_seg + 1)
            slope = np.repeat(np.tan(th), n_seg)
            y = -np.concatenate(([0.0], np.cumsum(slope * np.diff(x))))
            cells = surface_cells(x, y, True)
            p_s, _, _, _ = pysagas_solve(cells, mach, 0.0)
            p_s = p_s[[0, -1]]  # one cell of each panel (all cells of a panel are equal)
            p_loc = astpe_local(mach, th)
            p_ex = astpe_exact_chain(mach, th)
            p_ch = pysagas_chain(mach, th)
            if march:
                p_m = astpe_march(mach, np.repeat(th, 2 * n_seg)[None, :])[0, [0, -1]]
            label = f"{angles[0]:.0f}->{angles[1]:.0f}"
            for k in range(2):
                line = (f"{mach:4.0f} {label:>9s} {k + 1:3d} {p_s[k]:10.5f} {p_loc[k]:10.5f} "
                        f"{p_ex[k]:10.5f} {p_ch[k]:10.5f} {ratio(p_ex[k], p_s[k])} "
                        f"{rel(p_ex[k], p_s[k])}")
                if march:
                    line += f" {p_m[k]:10.5f} {rel(p_m[k], p_s[k])}"
                    worst_m = max(worst_m, abs(p_m[k] - p_ex[k]) / p_ex[k])
                print(line)
    if march:
        print(f"   max |march - exact2D| / exact2D = {worst_m:.2e}")
    print(
        "   Panel 1 agrees (both see the freestream). PyS-chain (PySAGAS's own oblique/P-M "
        "relations marched from the local\n"
        "   state) reproduces exact2D, so the panel-2 gap is the local-inclination METHOD, not "
        "the relations.\n"
        "   5->10 deg: exact > local: two 5 deg shocks lose less total pressure than one 10 deg "
        "shock (closer to isentropic\n"
        "   compression), so the second panel is compressed more. 10->0 deg: PySAGAS returns "
        "p_inf on the parallel panel\n"
        "   (method 0); the exact flow expands by 10 deg from the post-shock state, whose Mach "
        "is lower than an isentropic\n"
        "   compression would give, so the expansion removes a smaller fraction of the pressure "
        "and p stays above p_inf.\n"
        "   Both gaps grow with the hypersonic similarity parameter K = M theta."
    )


def section_timing(repeats=5):
    print(f"\n3. Timing, 200 triangular cells (100 segments x 2), Mach 8, alpha = 0, best of "
          f"{repeats}")
    # A smooth lower surface whose inclination goes from +15 deg (compression) to -5 deg.
    n_seg = 100
    incl = np.deg2rad(np.linspace(15.0, -5.0, n_seg))
    x = np.linspace(0.0, CHORD, n_seg + 1)
    y = -np.concatenate(([0.0], np.cumsum(np.tan(incl) * np.diff(x))))
    cells = surface_cells(x, y, True)
    mach = 8.0
    t_s, p_s = np.inf, None
    for _ in range(repeats):
        p_s, _, _, dt = pysagas_solve(cells, mach, 0.0)  # fresh OPM each time (it caches)
        t_s = min(t_s, dt)
    theta = np.repeat(incl, 2)  # one inclination per triangular cell, as PySAGAS sees them

    def best(fun):
        t, r = np.inf, None
        for _ in range(repeats):
            t0 = time.perf_counter()
            r = fun()
            t = min(t, time.perf_counter() - t0)
        return t, r

    t_a, p_a = best(lambda: astpe_local(mach, theta))
    dev = np.max(np.abs(p_a - p_s) / p_s)
    print(f"   PySAGAS OPM.solve            {t_s * 1e3:9.2f} ms   ({t_s / 200 * 1e6:7.1f} us/cell)")
    print(f"   astpe local inclination      {t_a * 1e3:9.2f} ms   ({t_a / 200 * 1e6:7.1f} us/cell)"
          f"   PySAGAS/astpe {t_s / t_a:7.1f}x   max |rel dp| {dev:.1e}")
    if march:
        for shape in ((1, 200), (20, 10)):
            th = theta.reshape(shape)  # the same 200 inclinations (timing only)
            t_m, p_m = best(lambda th=th: astpe_march(mach, th))
            print(f"   astpe march {str(shape):<16s} {t_m * 1e3:9.2f} ms   "
                  f"({t_m / 200 * 1e6:7.1f} us/cell)   PySAGAS/march {t_s / t_m:7.1f}x")
            if shape[0] == 1:
                d = (p_m[0] - p_s) / p_s
                print(f"     (march along the one stream differs from PySAGAS by {d.min():+.1%} "
                      f"to {d.max():+.1%}: the history effect of section 2)")
    else:
        print("   astpe march: skipped (astpe_mdao.vehicle.shock_expansion not importable)")


def main():
    print(f"astpe_mdao vs PySAGAS (hypysagas {importlib.metadata.version('hypysagas')}), "
          f"gamma = {GAMMA}, p_inf = {P_INF} Pa, T_inf = {T_INF} K")
    section_wedges()
    section_two_ramp()
    section_timing()


if __name__ == "__main__":
    main()

"""Plots of the SEM study (``sem_aero``): geometry and the Figure 8-style surface pressures.

Drawn from the design the run ended on (the summary values, else the case), recomputing the
surface flow with the physics package, so they exist also when the driver changed the design.
"""

import dataclasses

import numpy as np

from astpe_mdao.post.plots import _plt


def sem_design(case, values):
    """(SEMParams, flight dict) of the run's final design."""
    p = case.definition.sem_params(case.data["vehicle"])
    kw = {}
    for name in p.names():
        if name in values:
            v = np.asarray(values[name]["value"], dtype=float)
            kw[name] = v.reshape(np.shape(getattr(p, name))) if name == "ramp_angles" else float(
                v.ravel()[0]
            )
    p = dataclasses.replace(p, **kw)
    flight = {k: getattr(case.flight, k) for k in ("mach", "altitude", "alpha", "delta")}
    for k in flight:
        if k in values:
            flight[k] = float(np.ravel(values[k]["value"])[0])
    return p, flight


def _solve(case, values):
    from astpe_mdao.atmosphere import atmosphere
    from astpe_mdao.vehicle.aero import external_aero
    from astpe_mdao.vehicle.geometry import body_properties, build_geometry

    p, f = sem_design(case, values)
    g = build_geometry(p, gamma=case.vehicle.engine.gamma)
    atm = atmosphere(np.array([f["altitude"]]), **case.atmosphere_options())
    aero = case.vehicle.aero
    x_ref = aero.moment_reference
    if x_ref is None:
        x_ref = body_properties(g)["x_centroid"]
    r = external_aero(
        g,
        f["mach"],
        f["alpha"],
        f["delta"],
        float(atm.p[0]),
        float(atm.T[0]),
        x_ref=x_ref,
        T_wall=aero.wall_temperature,
        gamma=case.vehicle.engine.gamma,
        transition=aero.transition_re_theta,
    )
    return g, f, r, float(atm.p[0])


def surface_pressure(case, values, path):
    """Surface pressure over freestream along the keel line, lower and upper (cf. Figure 8)."""
    plt = _plt()
    g, f, r, p_inf = _solve(case, values)
    pan = r.panels
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    x = pan.centroid[0]
    names = {0: "lower surface, engine module", 1: "lower surface, outboard", 2: "upper surface"}
    colors = {0: "C3", 1: "C1", 2: "C0"}
    done = set()
    for k in range(x.shape[0]):
        s = int(pan.surface[k, 0])
        keel = s != 1 and (k == 0 or pan.surface[k - 1, 0] != s)
        lab = names[s] + (" (keel strip)" if keel else "") if s not in done or keel else None
        done.add(s)
        pr = r.p[k] / p_inf
        segs = np.split(np.arange(x.shape[1]), np.nonzero(pan.restart[k])[0])
        for idx in segs:
            if len(idx):
                ax.plot(x[k, idx], pr[idx], "-", color=colors[s], lw=2.2 if keel else 0.8,
                        label=lab)
                lab = None
    ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
    ax.set_ylabel("p / p_inf")
    ax.legend(fontsize=8)
    ax.set_title(
        f"{case.name}: modified shock-expansion surface pressure, M = {f['mach']:g}, "
        f"h = {f['altitude'] / 1e3:g} km, alpha = {np.degrees(f['alpha']):g} deg, "
        f"delta = {np.degrees(f['delta']):g} deg",
        fontsize=9,
    )
    # Keel-line side view for orientation.
    xs = np.linspace(1e-4, 1.0, 400) * g.x_tail
    ax2.plot(xs, g.z_upper(xs, 0 * xs), "k-", lw=1.5, label="upper keel line")
    xl = xs[xs <= g.x_lip]
    ax2.plot(xl, g.z_lower(xl, 0 * xl), "k-", lw=1.5, label="forebody and ramps")
    xc = xs[(xs >= g.x_lip) & (xs <= g.x_cowl_te)]
    ax2.plot(xc, g.z_lip - g.params.cowl_thickness + 0 * xc, "k-", lw=2.5, label="cowl")
    xd = np.linspace(g.x_shoulder, g.x_combustor_exit, 50)
    ax2.plot(xd, g.body_wall_z(xd), "0.4", lw=1, label="engine duct (internal)")
    xn = np.linspace(g.x_combustor_exit, g.x_hinge, 20)
    ax2.plot(xn, g.nozzle_ramp_z(xn), "k-", lw=1.5)
    ang = g.params.nozzle_ramp_angle - f["delta"]
    c = g.params.flap_chord
    ax2.plot([g.x_hinge, g.x_hinge + c * np.cos(ang)], [g.z_hinge, g.z_hinge + c * np.sin(ang)],
             "C3-", lw=2.5, label="control surface")
    ax2.set_aspect("equal", adjustable="datalim")
    ax2.set_xlabel("x from the nose, m")
    ax2.set_ylabel("z, m")
    ax2.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def sem_planform(case, values, path):
    """Planform and cross-sections of the SEM."""
    from astpe_mdao.vehicle.geometry import build_geometry

    plt = _plt()
    p, _ = sem_design(case, values)
    g = build_geometry(p, gamma=case.vehicle.engine.gamma)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.8), gridspec_kw={"width_ratios": [2, 1]})
    x = np.linspace(0.0, 1.0, 300) * g.x_tail
    b = g.halfspan(x)
    a1.fill_between(x, -b, b, color="0.85")
    a1.plot(x, b, "k-", x, -b, "k-")
    wi = 0.5 * p.inner_span
    a1.plot([0, g.x_tail], [wi, wi], "C3--", lw=0.8, label="engine module")
    a1.plot([0, g.x_tail], [-wi, -wi], "C3--", lw=0.8)
    a1.set_aspect("equal")
    a1.set_xlabel("x, m")
    a1.set_ylabel("y, m")
    a1.set_title("planform", fontsize=9)
    a1.legend(fontsize=8)
    for xs in (0.5 * p.forebody_length, p.forebody_length, 0.5 * (g.x_lip + g.x_cowl_te),
               0.97 * g.x_tail):
        y = np.linspace(0.0, 1.0, 200) * g.halfspan(np.array([xs]))[0]
        zu, zl = g.z_upper(xs + 0 * y, y), g.z_lower(xs + 0 * y, y)
        line, = a2.plot(np.r_[-y[::-1], y], np.r_[zu[::-1], zu], label=f"x = {xs:.2f} m")
        a2.plot(np.r_[-y[::-1], y], np.r_[zl[::-1], zl], color=line.get_color())
    a2.set_aspect("equal")
    a2.set_xlabel("y, m")
    a2.set_ylabel("z, m")
    a2.set_title("cross-sections", fontsize=9)
    a2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)

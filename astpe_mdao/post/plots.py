"""Plots that ``astpe run`` writes into ``DIR/plots/`` (matplotlib, Agg backend, no screen)."""

from pathlib import Path

import numpy as np

from astpe_mdao.errors import AstpeAnalysisError


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _design(case, values):
    """Inlet design and flight point that a run ended on, and its design geometry.

    Taken from the run's summary values when there are any (an optimisation changes the ramps),
    else from the case (a failed analysis has no values, but its design is valid: the case
    loader checked it), so the plots are drawn in both cases.
    """
    from astpe_mdao.vehicle.inlet import inlet_geometry

    inl = case.vehicle.inlet
    d = {
        "design_mach": inl.design_mach,
        "ramp_angles": np.asarray(inl.ramp_angles),
        "capture_height": inl.capture_height,
        "mach": case.flight.mach,
        "alpha": case.flight.alpha,
    }
    for k in d:
        if k in values:
            d[k] = np.asarray(values[k]["value"], dtype=float).reshape(np.shape(d[k]))
    g = inlet_geometry(d["design_mach"], d["ramp_angles"], d["capture_height"], inl.gamma)
    return d, g


def inlet_flowpath(case, values, path):
    """Ramp surfaces, cowl, and the ramp shocks at the flight condition (body frame)."""
    from astpe_mdao.gasdynamics import oblique_shock

    plt = _plt()
    inl = case.vehicle.inlet
    d, g = _design(case, values)
    cx, cy = g.corner_x, g.corner_y
    xl, yl, xs, ys = g.x_lip, g.y_lip, g.x_shoulder, g.y_shoulder
    fig, ax = plt.subplots(figsize=(9, 3.6))
    wall_x = np.r_[cx, xs, xs + 0.4 * xl]
    wall_y = np.r_[cy, ys, ys]
    ax.plot(wall_x, wall_y, "k-", lw=2, label="ramps and isolator wall")
    ax.plot([xl, xs + 0.4 * xl], [yl, yl], "k-", lw=3, label="cowl")
    mach, alpha = float(d["mach"]), float(d["alpha"])
    direction = -alpha
    m = mach
    for i, theta in enumerate(d["ramp_angles"]):
        deflection = theta + alpha if i == 0 else theta
        try:
            s = oblique_shock(m, deflection, gamma=inl.gamma)
        except AstpeAnalysisError:
            break
        phi = direction + s.beta
        length = (yl - cy[i]) / np.sin(phi)  # drawn up to the lip height
        ax.plot(
            [cx[i], cx[i] + length * np.cos(phi)],
            [cy[i], cy[i] + length * np.sin(phi)],
            "r--",
            lw=1,
            label="ramp shocks" if i == 0 else None,
        )
        direction = direction + deflection
        m = s.mach2
    if abs(mach - d["design_mach"]) < 1e-9 and abs(alpha) < 1e-12:
        ax.plot([xl, xs], [yl, ys], "b--", lw=1, label="cowl shock")
    ax.plot([xl], [yl], "ko")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(
        f"{case.name}: flowpath at M = {mach:g}, alpha = {np.degrees(alpha):g} deg "
        f"(design M = {float(d['design_mach']):g})"
    )
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def inlet_off_design(case, values, path):
    """Mass capture, recovery, kinetic-energy efficiency and throat Mach number against Mach.

    The sweep re-evaluates the physics (no recording) at the case altitude and angle of attack;
    points where the inlet unstarts or the model does not apply are left out and counted.
    """
    from astpe_mdao.atmosphere import atmosphere
    from astpe_mdao.vehicle.inlet import inlet_flow

    plt = _plt()
    inl = case.vehicle.inlet
    state = atmosphere(case.flight.altitude, **case.atmosphere_options())
    d, g = _design(case, values)
    dm = float(d["design_mach"])
    m_flight = float(d["mach"])  # the sweep always includes the flight point
    machs = np.linspace(max(1.05, min(0.5 * dm, 0.9 * m_flight)), max(1.6 * dm, 1.1 * m_flight), 61)
    rows, failed = [], 0
    for m in machs:
        try:
            f = inlet_flow(m, d["alpha"], state.p, state.T, d["ramp_angles"], g, gamma=inl.gamma)
        except AstpeAnalysisError:
            failed += 1
            continue
        rows.append(
            (
                m,
                f.mass_capture,
                f.p0_recovery,
                f.ke_efficiency,
                f.ke_efficiency_throat,
                f.mach_throat,
            )
        )
    if not rows:
        raise AstpeAnalysisError("off-design sweep: the inlet failed at every Mach number")
    r = np.real(np.array(rows))
    fig, axes = plt.subplots(2, 2, figsize=(9, 6), sharex=True)
    spec = [
        ("mass capture A0/Ac", r[:, 1]),
        ("p0 recovery (cowl plane)", r[:, 2]),
        ("kinetic-energy efficiency", None),
        ("isolator-entrance Mach", r[:, 5]),
    ]
    for ax, (label, y) in zip(axes.flat, spec, strict=True):
        if y is None:
            ax.plot(r[:, 0], r[:, 3], "-", label="cowl plane")
            ax.plot(r[:, 0], r[:, 4], "--", label="isolator entrance")
            ax.legend(fontsize=8)
        else:
            ax.plot(r[:, 0], y, "-")
        ax.axvline(dm, color="0.5", lw=0.8, ls=":", label="design Mach")
        ax.axvline(float(d["mach"]), color="r", lw=0.8, ls=":", label="flight Mach")
        if label.startswith("mass capture"):
            ax.legend(fontsize=8)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("freestream Mach number")
    note = f" ({failed} of {len(machs)} points outside the model)" if failed else ""
    fig.suptitle(
        f"{case.name}: off design at {case.flight.altitude / 1e3:g} km, alpha = "
        f"{np.degrees(float(d['alpha'])):g} deg{note}",
        fontsize=10,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write_plots(case, db_path, plots_dir, values, extra=None):
    """Write the study's plots (``case.definition.plots``) and, when the run had a driver, its
    history plots (``extra``: the summary's study analyses, e.g. study sem's
    control-effectiveness sweep)."""
    from astpe_mdao.post.report import history_plots

    plots_dir = Path(plots_dir)
    written = list(case.definition.plots(case, values, extra, plots_dir))
    if case.driver.type != "none" and Path(db_path).exists():
        import openmdao.api as om

        written += history_plots(om.CaseReader(str(db_path)), plots_dir)
    return written

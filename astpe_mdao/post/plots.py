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
    from astpe_mdao.propulsion.inlet import inlet_geometry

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
    from astpe_mdao.propulsion.inlet import inlet_flow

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
    """Write the study's plots and, when the run had a driver, its history plots (``extra``:
    the summary's study analyses, e.g. study sem's control-effectiveness sweep)."""
    from astpe_mdao.post.report import history_plots

    plots_dir = Path(plots_dir)
    written = []
    if case.study == "inlet":  # drawn from the case, so also when the flight point failed
        p = plots_dir / "inlet_flowpath.png"
        inlet_flowpath(case, values, p)
        written.append(p)
        p = plots_dir / "inlet_off_design.png"
        inlet_off_design(case, values, p)
        written.append(p)
    if case.study == "sem_aero":
        from astpe_mdao.post.sem_plots import sem_planform, surface_pressure

        p = plots_dir / "sem_planform.png"
        sem_planform(case, values, p)
        written.append(p)
        p = plots_dir / "surface_pressure.png"
        try:
            surface_pressure(case, values, p)
            written.append(p)
        except AstpeAnalysisError:
            pass  # the flight point itself failed; its reason is in the summary
    if case.study == "sem" and values:
        from astpe_mdao.post import sem_power_plots as sp
        from astpe_mdao.post.nozzle_plots import nozzle_pressure_contours
        from astpe_mdao.post.sem_plots import surface_pressure

        for name, fun in (
            ("fig08_surface_pressure.png", lambda p: surface_pressure(case, values, p)),
            ("fig10_combustor.png", lambda p: sp.combustor_profiles(case, values, p)),
            ("fig12_nozzle_pressure.png",
             lambda p: nozzle_pressure_contours(sp.nozzle_flow(case, values).flow, p,
                                                length_label="m")),
        ):
            try:
                written.append(fun(plots_dir / name) or plots_dir / name)
            except AstpeAnalysisError:
                pass
        sweep = (extra or {}).get("control_effectiveness")
        if sweep:
            p = plots_dir / "fig13_control_effectiveness.png"
            written.append(sp.control_effectiveness(case, sweep, p))
    if case.study == "beam" and values:
        from astpe_mdao.post import beam_plots as bp

        for name, fun in (("fig21_thickness_EI_GJ.png", bp.distributions),
                          ("fig22_frequencies.png", bp.frequencies),
                          ("fig23_mode_shapes.png", bp.mode_shapes)):
            written.append(fun(case, values, plots_dir / name))
    if case.study == "tps" and values:
        from astpe_mdao.post import tps_plots as tp

        opt = (extra or {}).get("tps_optimisation")
        written.append(tp.thickness(case, values, opt, plots_dir / "fig19_tps_thickness.png"))
        if opt and opt.get("status") == "ok":
            written.append(tp.history(case, opt, plots_dir / "fig20_tps_history.png"))
    if case.study == "combustor":
        from astpe_mdao.post.combustor_plots import combustor_profiles

        p = plots_dir / "combustor_profiles.png"
        try:
            combustor_profiles(case, values, p)
            written.append(p)
        except AstpeAnalysisError:
            pass  # thermal choking: the reason is in the summary
    if case.driver.type != "none" and Path(db_path).exists():
        import openmdao.api as om

        written += history_plots(om.CaseReader(str(db_path)), plots_dir)
    return written

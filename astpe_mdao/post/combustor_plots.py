"""Figure 10-style plots of the combustor study: M and p, then T and mass fractions, along x."""

import numpy as np

from astpe_mdao.post.plots import _plt


def combustor_profiles(case, values, path):
    """Re-solve the combustor at the run's final inputs and plot its profiles."""
    from astpe_mdao.chemistry.mechanism import load_mechanism
    from astpe_mdao.vehicle.combustor import run_combustor

    c = case.vehicle.combustor
    v = {}
    for name, (key, _) in case.definition.inputs.items():
        v[name] = getattr(c, key.rsplit(".", 1)[1])
        if name in values:
            v[name] = float(np.ravel(values[name]["value"])[0])
    spec = case.definition.combustor_spec(case.data["vehicle"])
    from dataclasses import replace

    from astpe_mdao.components.combustor import SPEC_INPUTS

    # the geometry and injection inputs at the run's final values (a DOE or optimisation)
    spec = replace(spec, **{k: float(np.ravel(values[k]["value"])[0])
                            for k in SPEC_INPUTS if k in values})
    r = run_combustor(spec, v["p_in"], v["T_in"], v["M_in"], v["phi"], v["area_ratio"],
                      mixing_length=v["mixing_length"],
                      mixing_efficiency=v["mixing_efficiency"], rtol=c.rtol, n_out=c.n_out)
    names = load_mechanism(spec.mechanism).species_names
    plt = _plt()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    a1.plot(r.x, r.mach, "C0-", label="frozen Mach number")
    a1.set_ylabel("M")
    b1 = a1.twinx()
    b1.plot(r.x, r.p / 1e5, "C3-", label="pressure")
    b1.set_ylabel("p, bar")
    lines = a1.get_lines() + b1.get_lines()
    a1.legend(lines, [ln.get_label() for ln in lines], fontsize=8, loc="upper right")
    a2.plot(r.x, r.T, "k-", label="T")
    a2.set_ylabel("T, K")
    b2 = a2.twinx()
    big = np.argsort(np.max(r.Y, axis=1))[::-1]
    shown = [k for k in big if names[k] not in ("N2", "AR")][:6]
    for k in shown:
        b2.plot(r.x, r.Y[k], "--", lw=1.2, label=names[k])
    b2.set_ylabel("mass fraction")
    lines = a2.get_lines() + b2.get_lines()
    a2.legend(lines, [ln.get_label() for ln in lines], fontsize=8, loc="center right")
    a2.set_xlabel("x from the combustor entry, m")
    # the duct's interior stations (throat, expansion breaks), each injectant's mixing region
    stations = spec.duct(v["area_ratio"]).x[1:-1]
    regions = [(pt.x, v["mixing_length"] if pt.mixing_length is None else pt.mixing_length)
               for pt in spec.fuel_ports()]
    if spec.pilot is not None:
        pl = spec.pilot
        regions.append((spec.fuel_ports()[0].x if pl.x is None else pl.x,
                        v["mixing_length"] if pl.mixing_length is None else pl.mixing_length))
    for ax in (a1, a2):
        for xs in stations:
            ax.axvline(xs, color="0.7", lw=0.8, ls=":")
        for x0, lm in regions:
            ax.axvspan(x0, x0 + lm, color="0.5", alpha=0.12, lw=0)
        if r.ignition_x is not None:
            ax.axvline(r.ignition_x, color="C1", lw=0.8)
    fig.suptitle(
        f"{case.name}: {r.status}, combustion efficiency {r.combustion_efficiency:.3f}, "
        f"phi = {v['phi']:g}\n(grey: mixing regions; dotted: duct stations; orange: ignition)",
        fontsize=9,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)

"""AIAA 2010-1122 Figure 6: L/D of a Mach 8, zero-incidence waverider design off design.

Both forebody methods on the same power-law planform (L = 1 m, half-span 0.25 m, n = 0.5) and the
same design shock angle (12 deg at Mach 8):

* variable wedge-angle (VWA) waverider, strip theory (:func:`vwa_aero`), with the leading edge on
  the design shock (delta = beta) and m = n;
* osculating-cone waverider (flat shock over |y| <= 0.1 m, circular arc of radius 0.3 m outboard),
  off design by modified shock-expansion along its traced streamlines (:func:`oc_off_design`);
  on design also by its exact conical-flow pressures.

The paper's curves include Euler CFD, which is not available here; the percentage panel shows
the VWA estimate against the osculating-cone one. Inviscid, base at freestream pressure.

``python -m astpe_mdao.post.figure6 OUTDIR`` writes ``figure6.png`` and ``figure6.csv``.
"""

import sys
from pathlib import Path

import numpy as np

from astpe_mdao.errors import AstpeAnalysisError
from astpe_mdao.gasdynamics import theta_from_beta
from astpe_mdao.post.style import plt as _plt
from astpe_mdao.post.style import save
from astpe_mdao.vehicle.waverider import vwa_aero, vwa_params
from astpe_mdao.vehicle.waverider.off_design import oc_off_design
from astpe_mdao.vehicle.waverider.osculating_cone import osculating_cone_waverider

DESIGN_MACH = 8.0
BETA = np.radians(12.0)
LENGTH, HALF_SPAN, EXPONENT = 1.0, 0.25, 0.5
FLAT_HALF_WIDTH, ARC_RADIUS = 0.1, 0.3


def designs():
    """The VWA and osculating-cone waveriders of the comparison."""
    theta = theta_from_beta(DESIGN_MACH, BETA)
    vwa = vwa_params(
        LENGTH, 2 * HALF_SPAN, 0.0, EXPONENT, EXPONENT, float(theta), le_angle=float(BETA)
    )
    oc = osculating_cone_waverider(
        DESIGN_MACH, BETA, LENGTH, HALF_SPAN, FLAT_HALF_WIDTH, ARC_RADIUS,
        planform_exponent=EXPONENT,
    )
    return vwa, oc


def sweep(machs=None, alphas_deg=None):
    """L/D tables: rows (sweep, x, VWA, OC) for a Mach sweep at alpha = 0 and an alpha sweep at
    the design Mach number. Points where a method fails (detached shock) are NaN in the table."""
    machs = np.linspace(4.0, 12.0, 17) if machs is None else np.asarray(machs)
    alphas = np.radians(np.linspace(-2.0, 8.0, 21) if alphas_deg is None else alphas_deg)
    vwa, oc = designs()
    rows = []
    for kind, xs in (("mach", machs), ("alpha", alphas)):
        for x in xs:
            m, a = (x, 0.0) if kind == "mach" else (DESIGN_MACH, x)
            vals = []
            for method in ("vwa", "oc"):
                try:
                    r = vwa_aero(vwa, m, a) if method == "vwa" else oc_off_design(oc, m, a)
                    vals.append(float(np.real(r.L_over_D)))
                except AstpeAnalysisError:
                    vals.append(np.nan)
            rows.append((kind, float(x if kind == "mach" else np.degrees(x)), *vals))
    return rows, oc


def write(outdir):
    """Write figure6.png and figure6.csv into ``outdir``; return their paths."""
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    rows, oc = sweep()
    csv = out / "figure6.csv"
    with open(csv, "w") as fh:
        fh.write("sweep,x,L_over_D_vwa,L_over_D_osculating_cone\n")
        for r in rows:
            fh.write(f"{r[0]},{r[1]:.6g},{r[2]:.6g},{r[3]:.6g}\n")
    return save(figure(rows, oc), out / "figure6.png"), csv


def figure(rows, oc):
    """The Figure 6 plot of the ``rows`` and the osculating-cone design ``oc`` of :func:`sweep`."""
    plt = _plt()
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.8), sharex="col", layout="constrained")
    for col, kind, label in ((0, "mach", "freestream Mach number, alpha = 0 [-]"),
                             (1, "alpha", "angle of attack at Mach 8 [deg]")):
        rr = [r for r in rows if r[0] == kind]
        x = np.array([r[1] for r in rr])
        v = np.array([r[2] for r in rr])
        o = np.array([r[3] for r in rr])
        ax = axes[0, col]
        first = col == 0
        ax.plot(x, v, "C0-o", ms=3,
                label="variable wedge angle (strip theory)" if first else None)
        ax.plot(x, o, "C3-s", ms=3,
                label="osculating cone (modified shock-expansion)" if first else None)
        xd = DESIGN_MACH if kind == "mach" else 0.0
        ax.plot([xd], [oc.lift_to_drag], "k*", ms=10,
                label="osculating cone, exact design flow" if first else None)
        ax.set_ylabel("L/D, inviscid [-]")
        ax.grid(alpha=0.3)
        ax2 = axes[1, col]
        ax2.plot(x, 100.0 * (v - o) / o, "k-", lw=1.2)
        ax2.axhline(0.0, color="0.6", lw=0.8)
        ax2.set_ylabel("VWA against osculating cone [%]")
        ax2.set_xlabel(label)
        ax2.grid(alpha=0.3)
    fig.legend(loc="outside lower center", ncol=3, fontsize=8, frameon=False)
    fig.suptitle("Mach 8, zero-incidence waverider design off design (cf. AIAA 2010-1122 Fig. 6)",
                 fontsize=10)
    return fig


if __name__ == "__main__":
    for p in write(sys.argv[1] if len(sys.argv) > 1 else "."):
        print(p)
